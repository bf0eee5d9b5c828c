"""The paper's muscle model, equations (1)-(4), in SI units.

    M ÿ + B(p) ẏ + K(p) y = Fc(p) − M g                     (1)
    Fc = 2.43 p − 1.29e-3 p²                    [N],     p gauge in kPa      (2)
    K  = 5.71 + 0.0307 p                        [N/mm]                      (3)
    B  = 1.01 + 0.00691 p  [N·s/mm] inflating (ṗ ≥ 0)                       (4)
         0.6 − 0.000803 p  [N·s/mm] deflating

The coefficients are the paper's (:mod:`pm_muscle_sim.model.paper`), converted to SI once here
through :mod:`pm_muscle_sim.model.units`, unless a :class:`MuscleCoefficients` describes another
muscle (the simulator's ``muscle.*`` parameters); the functions take the gauge pressure in Pa
and return N, N/m and N·s/m.  The contraction y is in metres, positive when the muscle shortens.
"""

import dataclasses

from pm_muscle_sim.model import paper, units
from pm_muscle_sim.model.checks import check_number

# The same in SI (p in Pa, forces in N, lengths in m).
FC_LINEAR = paper.FC_LINEAR / units.PA_PER_KPA                      # N/Pa
FC_QUADRATIC = paper.FC_QUADRATIC / units.PA_PER_KPA ** 2           # N/Pa²
K_CONSTANT = paper.K_CONSTANT / units.M_PER_MM                      # N/m
K_SLOPE = paper.K_SLOPE / units.M_PER_MM / units.PA_PER_KPA         # N/m per Pa
B_INFLATE_CONSTANT = paper.B_INFLATE_CONSTANT / units.M_PER_MM      # N·s/m
B_INFLATE_SLOPE = paper.B_INFLATE_SLOPE / units.M_PER_MM / units.PA_PER_KPA
B_DEFLATE_CONSTANT = paper.B_DEFLATE_CONSTANT / units.M_PER_MM
B_DEFLATE_SLOPE = paper.B_DEFLATE_SLOPE / units.M_PER_MM / units.PA_PER_KPA

MAX_MODEL_PRESSURE = -paper.B_DEFLATE_CONSTANT / paper.B_DEFLATE_SLOPE * units.PA_PER_KPA
"""Gauge pressure [Pa] at which the paper's deflation damping (4) reaches zero (≈ 7.47 bar).

Above it the model is not physical, so supply pressures are limited below it.
"""


@dataclasses.dataclass(frozen=True)
class MuscleCoefficients:
    """The coefficients of equations (2)-(4) in SI: the paper's by default (:data:`PAPER`).

    Fc = ``fc_linear``·p + ``fc_quadratic``·p² [N], K = ``k_constant`` + ``k_slope``·p [N/m],
    B = ``b_inflate_constant`` + ``b_inflate_slope``·p while inflating and
    ``b_deflate_constant`` + ``b_deflate_slope``·p while deflating [N·s/m], p the gauge
    pressure [Pa].  Each coefficient lies in its :data:`RANGES`, and the stiffness and both
    dampings are positive at atmospheric pressure; :meth:`check_pressure` holds them positive
    up to a supply pressure.
    """

    fc_linear: float = FC_LINEAR
    fc_quadratic: float = FC_QUADRATIC
    k_constant: float = K_CONSTANT
    k_slope: float = K_SLOPE
    b_inflate_constant: float = B_INFLATE_CONSTANT
    b_inflate_slope: float = B_INFLATE_SLOPE
    b_deflate_constant: float = B_DEFLATE_CONSTANT
    b_deflate_slope: float = B_DEFLATE_SLOPE

    def __post_init__(self) -> None:
        """Reject values that are not finite, outside their range or not physical at 0 Pa."""
        for name, (low, high) in RANGES.items():
            check_number(f'muscle coefficient {name}', getattr(self, name), low, high)
        self.check_pressure(0.0)

    def check_pressure(self, pressure: float) -> None:
        """Raise ValueError, saying which, if K or a damping is not positive at ``pressure``.

        The coefficients are affine in p, so holding them at 0 and at the supply pressure
        holds them over every pressure the muscle reaches.
        """
        for what, constant, slope in (
                ('the stiffness K', self.k_constant, self.k_slope),
                ('the inflation damping B', self.b_inflate_constant, self.b_inflate_slope),
                ('the deflation damping B', self.b_deflate_constant, self.b_deflate_slope)):
            value = constant + slope * pressure
            if not value > 0.0:
                raise ValueError(
                    f'{what} of the muscle is {value:.4g} at {pressure / 1e5:g} bar gauge: it '
                    'must stay positive up to the supply pressure (a smaller slope, a larger '
                    'constant or a lower supply_pressure_bar)')

    def scaled(self, force: float = 1.0, stiffness: float = 1.0,
               damping: float = 1.0) -> 'MuscleCoefficients':
        """Return the coefficients with Fc, K and both branches of B multiplied by gains."""
        return MuscleCoefficients(
            self.fc_linear * force, self.fc_quadratic * force, self.k_constant * stiffness,
            self.k_slope * stiffness, self.b_inflate_constant * damping,
            self.b_inflate_slope * damping, self.b_deflate_constant * damping,
            self.b_deflate_slope * damping)


RANGES: dict[str, tuple[float, float]] = {
    'fc_linear': (1e-5, 0.1),             # paper 2.43e-3 N/Pa
    'fc_quadratic': (-1e-6, 1e-6),        # paper −1.29e-9 N/Pa²
    'k_constant': (1.0, 1e7),             # paper 5710 N/m
    'k_slope': (-1.0, 1.0),               # paper 0.0307 N/m per Pa
    'b_inflate_constant': (1.0, 1e6),     # paper 1010 N·s/m
    'b_inflate_slope': (-0.1, 0.1),       # paper 6.91e-3 N·s/m per Pa
    'b_deflate_constant': (1.0, 1e6),     # paper 600 N·s/m
    'b_deflate_slope': (-0.1, 0.1),       # paper −8.03e-4 N·s/m per Pa
}
"""Each coefficient's accepted range (low, high), inclusive: the core's and the node's."""

PAPER = MuscleCoefficients()
"""The paper's muscle, eqs. (2)-(4)."""


def contractile_force(pressure: float, coefficients: MuscleCoefficients = PAPER) -> float:
    """Return the contractile force Fc [N] at gauge pressure ``pressure`` [Pa], eq. (2)."""
    c = coefficients
    return c.fc_linear * pressure + c.fc_quadratic * pressure * pressure


def stiffness(pressure: float, coefficients: MuscleCoefficients = PAPER) -> float:
    """Return the stiffness K [N/m] at gauge pressure ``pressure`` [Pa], eq. (3)."""
    return coefficients.k_constant + coefficients.k_slope * pressure


def damping(pressure: float, inflating: bool,
            coefficients: MuscleCoefficients = PAPER) -> float:
    """Return the damping B [N·s/m] at gauge pressure [Pa], eq. (4).

    ``inflating`` selects the inflation branch (ṗ ≥ 0) or the deflation branch.
    """
    c = coefficients
    if inflating:
        return c.b_inflate_constant + c.b_inflate_slope * pressure
    return c.b_deflate_constant + c.b_deflate_slope * pressure


def static_contraction(pressure: float, load_kg: float,
                       coefficients: MuscleCoefficients = PAPER,
                       external_force: float = 0.0) -> float:
    """Return the static contraction [m] at gauge pressure [Pa] under a load [kg].

    This is the equilibrium of (1), (Fc − M g − F)/K, held at the end stop y = 0 where the
    muscle cannot extend further; F [N] is an external force along the muscle's axis,
    positive extending it.
    """
    force = (contractile_force(pressure, coefficients) - load_kg * units.STANDARD_GRAVITY
             - external_force)
    return max(0.0, force / stiffness(pressure, coefficients))
