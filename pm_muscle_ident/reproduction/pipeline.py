"""The paper's loop-shaping design as a function, and the laws run against it (no ROS).

``pm-muscle design`` prints what :func:`loop_shaping_design` returns and ``pm-muscle
reproduce`` chains it after the fits (:mod:`~pm_muscle_ident.reproduction.fitting`).
"""

import dataclasses
import math
from typing import Any, Optional, Sequence

import control

from pm_muscle_control.core.rational import Rational
from pm_muscle_control.core.robust import (gapmetric, ncfmargin, ncfsyn, reduce_controller,
                                           select_nominal)
from pm_muscle_ident.core.region import response_of, worst_nu_gap
from pm_muscle_ident.files.models_file import Model
from pm_muscle_ident.reproduction.documents import PlantCheck
from pm_muscle_sim.model import units


@dataclasses.dataclass(frozen=True)
class Design:
    """A loop-shaping design on a nominal plant (positive feedback, u = K·y)."""

    nominal: int
    nominal_worst_gap: float
    weight: control.TransferFunction
    controller: control.StateSpace
    reduced: control.StateSpace
    gamma: float
    b_max: float
    margins: dict[str, float]
    checks: tuple[PlantCheck, ...]

    @property
    def robust(self) -> bool:
        """Whether every plant lies inside the robustness ball with a stable loop."""
        return all(check.inside for check in self.checks)

    @property
    def robust_to_data(self) -> Optional[bool]:
        """Whether every plant the data allow (each 99 % region) lies inside: None if unknown."""
        verdicts = [check.worst_inside for check in self.checks]
        return None if None in verdicts else all(verdicts)


def loop_shaping_design(models: Sequence[Model], weight: Any, nominal: Optional[int] = None,
                        order: Optional[int] = None, tol: float = 1e-3) -> Design:
    """Design the Glover–McFarlane controller for ``models`` with the weight W1 ``weight``.

    ``nominal`` is the index of the nominal plant (default: eq. 11, the min–max gap);
    ``order`` the reduced controller's (default: the unstable part and the stable states with
    Hankel singular values of at least 1 % of the largest).
    """
    systems = [m.with_pade_delay for m in models]
    worst = float('nan')
    if nominal is None:
        if len(systems) < 2:
            nominal = 0
        else:
            nominal, worst, _ = select_nominal(systems, tol=1e-3)
    plant = systems[nominal]
    K, _, gamma, info = ncfsyn(plant, weight, tol=tol)
    full_margin, _ = ncfmargin(plant, K, +1)
    if order is None:
        # Keep the kept poles and the stable states whose Hankel singular values reach 1 % of
        # the largest: the rest hardly carry any of the controller's input-output energy.
        _, details = reduce_controller(K, K.nstates)
        largest = max(details.hsv, default=0.0)
        order = details.unstable_order + sum(h >= 0.01 * largest for h in details.hsv)
    reduced, _ = reduce_controller(K, order, plant=plant, sign=+1)
    radius = 1.0 / gamma
    checks = []
    for model in models:
        plain, _ = gapmetric(model.with_pade_delay, plant)
        shaped, _ = gapmetric(control.minreal(model.with_pade_delay * weight, verbose=False),
                              info.Gs)
        margin, _ = ncfmargin(model.with_pade_delay, reduced, +1)
        region = _worst_case(model, models[nominal], weight, reduced, radius)
        checks.append(PlantCheck(model.name, float(plain), float(shaped), float(margin),
                                 inside_ball(shaped, radius, margin), *region))
    margins = {'b_max': float(info.emax), 'gamma': float(gamma),
               'margin_full': float(full_margin),
               'margin_reduced': float(ncfmargin(plant, reduced, +1)[0])}
    return Design(nominal, float(worst), weight, K, reduced, float(gamma), float(info.emax),
                  margins, tuple(checks))


def inside_ball(shaped_gap: float, radius: float, margin: float) -> bool:
    """Whether a plant is covered: its shaped gap strictly inside 1/γ, its loop stable.

    A plant on the ball's boundary is not covered (the guarantee of b > δ is strict), nor
    is one with a margin of 0 (a loop on its stability boundary).
    """
    return bool(shaped_gap < radius and margin > 0.0)


def _worst_case(model, nominal, weight, reduced, radius):
    """Return (worst shaped ν-gap, margin there, inside) of a model's region, or NaN, None."""
    estimate = model.region_estimate
    if estimate is None:
        return math.nan, math.nan, None
    worst = worst_nu_gap(estimate, response_of(nominal.system, nominal.delay_s),
                         response_of(weight), count=64)
    if worst.unstable:
        return 1.0, -1.0, False
    num, den = estimate.continuous(worst.theta)
    plant = dataclasses.replace(model, system=Rational(tuple(num), tuple(den))).with_pade_delay
    margin, _ = ncfmargin(plant, reduced, +1)
    return worst.gap, float(margin), inside_ball(worst.gap, radius, margin)


def error_driven_controller(spec: str):
    """Return the law ``spec`` names (``hinf``, ``pid`` or a controller file) in V/cm.

    Error-driven (u = C·(r − y): negative feedback) and continuous, as the models of a models
    file in cm/V take it; None for a discrete controller file.  Raises ValueError (a
    ControllerFileError) for a bad file.
    """
    from pm_muscle_control.core.laws import paper_hinf_controller, paper_pid_transfer_function
    from pm_muscle_control.files.controller_file import read_controller_file
    if spec == 'pid':
        return paper_pid_transfer_function()
    if spec == 'hinf':
        controller = paper_hinf_controller()
    else:
        (numerator, denominator, dt), _ = read_controller_file(spec)
        if dt:
            return None
        controller = control.tf(numerator, denominator)
    return controller * units.M_PER_CM       # V/m to V/cm
