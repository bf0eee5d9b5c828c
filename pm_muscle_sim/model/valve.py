"""Physical model of the proportional valve and the muscle's air volume (ours, not the paper's).

The paper models only the muscle; the dominant ≈ 3 s time constant of its identified models
comes from the valve and the pressure dynamics, modelled here as:

* **Valve.** A proportional pressure-regulating valve, the usual way to drive a pneumatic
  muscle: the voltage u ∈ [0, 10] V sets a pressure setpoint p_set = p_supply·(u/10)^k, whose
  exponent k (the valve's characteristic) spreads the muscle's steep low-pressure range over the
  voltage range.  The valve's pilot stage opens the fill orifice (supply → muscle) in proportion
  to p_set − p and the exhaust orifice (muscle → atmosphere) in proportion to p − p_set, fully
  at a pressure error of one proportional band.  At 10 V the muscle settles at supply pressure,
  at 0 V it vents to atmosphere, in between at p_set.
* **Orifice flow.** ISO 6358: ṁ = C·ρ₀·p_up·φ(p_dn/p_up), choked (φ = 1) below the critical
  pressure ratio b, elliptic above it, and linear (laminar) in the last 0.1 % before equal
  pressures, which keeps the flow Lipschitz so that a fixed-step integrator stays stable as the
  pressure settles.  Flow reverses when the pressures do.
* **Volume.** V(y) = V₀ + (dV/dy)·y: the muscle's volume grows as it contracts and bulges.
  Polytropic air: ṗ = n/V · (R·T·(ṁ_in − ṁ_out) − p·dV/dt).

The parameters are a few physical scalars shared by every load and supply pressure, all in SI.
"""

import dataclasses
import math

from pm_muscle_sim.model.checks import check_number

GAS_CONSTANT_AIR = 287.05
"""Specific gas constant of dry air [J/(kg·K)]."""

ISO_REFERENCE_DENSITY = 1.185
"""Air density at ISO 8778 reference conditions [kg/m³] (ρ₀ in ISO 6358)."""

MAX_VOLTAGE = 10.0
"""The valve's full-scale command [V]; its input range is 0 to this."""

LAMINAR_PRESSURE_RATIO = 0.999
"""Pressure ratio above which an orifice's flow is linearized (laminar region)."""


@dataclasses.dataclass(frozen=True)
class ValveParameters:
    """Physical parameters of the valve and the muscle volume (all SI).

    Attributes
    ----------
    characteristic_exponent:
        Exponent k of the setpoint characteristic p_set = p_supply·(u/10)^k [-].
    proportional_band:
        Pressure error at which the pilot opens an orifice fully [Pa].
    fill_conductance:
        Sonic conductance C of the fill orifice fully open [m³/(s·Pa)].
    exhaust_conductance:
        Sonic conductance C of the exhaust orifice fully open [m³/(s·Pa)].
    critical_pressure_ratio:
        ISO 6358 critical pressure ratio b [-], the same for both orifices.
    dead_volume:
        Air volume of the muscle and its tubing at zero contraction [m³].
    volume_per_contraction:
        Growth of that volume per metre of contraction, dV/dy [m³/m].
    polytropic_index:
        Polytropic exponent n of the air in the muscle [-] (1 isothermal, 1.4 adiabatic).
    air_temperature:
        Supply air temperature [K].

    """

    characteristic_exponent: float = 2.0
    proportional_band: float = 6.022e4
    fill_conductance: float = 6.497e-11
    exhaust_conductance: float = 4.288e-10
    critical_pressure_ratio: float = 0.5982
    dead_volume: float = 4.839e-5
    volume_per_contraction: float = 1.650e-3
    polytropic_index: float = 1.2
    air_temperature: float = 293.15

    def __post_init__(self) -> None:
        """Reject values that are not finite or outside their physical range."""
        for name, (low, high) in RANGES.items():
            check_number(f'valve parameter {name}', getattr(self, name), low, high)


RANGES: dict[str, tuple[float, float]] = {
    'characteristic_exponent': (1.0, 4.0),
    'proportional_band': (1e3, 1e6),
    # ISO 6358 C of pneumatic valves: about 1e-10 for a small proportional valve, 1e-8 for
    # a large one; beyond 1e-7 is a pipe, not a valve.
    'fill_conductance': (1e-13, 1e-7),
    'exhaust_conductance': (1e-13, 1e-7),
    # below the laminar region's start, where the flow function is linearized
    'critical_pressure_ratio': (0.0, 0.99),
    # from a millilitre (a small muscle with short tubing) to ten litres
    'dead_volume': (1e-6, 1e-2),
    # up to 50 ml per millimetre of contraction, thirty times the calibrated muscle's
    'volume_per_contraction': (0.0, 0.05),
    'polytropic_index': (1.0, 1.4),
    'air_temperature': (200.0, 400.0),
}
"""Each parameter's accepted range (low, high), inclusive: the core's and the node's."""


def pressure_setpoint(voltage: float, supply_pressure: float,
                      params: ValveParameters) -> float:
    """Return the valve's pressure setpoint [Pa gauge] for a voltage [V].

    The voltage saturates at the valve's 0-10 V range, as the real valve's input stage does.
    """
    fraction = min(max(voltage / MAX_VOLTAGE, 0.0), 1.0)
    return supply_pressure * float(fraction ** params.characteristic_exponent)


def regulator_openings(setpoint: float, pressure: float,
                       params: ValveParameters) -> tuple[float, float]:
    """Return the (fill, exhaust) opening fractions for the muscle's gauge ``pressure`` [Pa]."""
    error = (setpoint - pressure) / params.proportional_band
    if error >= 0.0:
        return min(error, 1.0), 0.0
    return 0.0, min(-error, 1.0)


def orifice_mass_flow(conductance: float, upstream: float, downstream: float,
                      critical_ratio: float) -> float:
    """Return the ISO 6358 mass flow [kg/s] through an orifice from absolute pressures [Pa].

    Positive from ``upstream`` to ``downstream``; the flow reverses when the pressures do.
    """
    if upstream < downstream:
        return -orifice_mass_flow(conductance, downstream, upstream, critical_ratio)
    if upstream <= 0.0 or conductance <= 0.0:
        return 0.0
    ratio = downstream / upstream
    if ratio <= critical_ratio:
        flow_function = 1.0
    elif ratio < LAMINAR_PRESSURE_RATIO:
        x = (ratio - critical_ratio) / (1.0 - critical_ratio)
        flow_function = math.sqrt(1.0 - x * x)
    else:
        x = (LAMINAR_PRESSURE_RATIO - critical_ratio) / (1.0 - critical_ratio)
        flow_function = (math.sqrt(1.0 - x * x) * (1.0 - ratio)
                         / (1.0 - LAMINAR_PRESSURE_RATIO))
    return conductance * ISO_REFERENCE_DENSITY * upstream * flow_function
