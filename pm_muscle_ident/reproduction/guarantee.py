"""The gap-metric guarantee of the sweep: local models held against each law's margin.

Vinnicombe's theorem: the loop [G, K] is stable wherever δν(G0, G) < b(G0, K), the
stability margin of K on the nominal plant G0; a loop-shaping law K = W1·K∞ also has it on
the shaped plants, δν(W1·G0, W1·G) < b(W1·G0, K∞).  No ROS.
"""

import math
from typing import Any, Mapping, Optional, Sequence

import control
import numpy as np
import scipy.optimize

from pm_muscle_control.core.rational import Rational
from pm_muscle_control.core.robust import gapmetric, ncfmargin
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.core.region import Estimate, response_of, worst_nu_gap

WORST_CASE_DIRECTIONS = 32
"""The directions a local model's 99 % region is sampled in (three shells each)."""


def controller_margin(nominal: Any, controller: Any, sign: int) -> float:
    """Return b(G0, K), the stability margin of ``controller`` on the ``nominal`` plant."""
    margin, _ = ncfmargin(nominal, controller, sign)
    return float(margin)


def shaped_first_order_nu_gap(first: tuple[float, float], second: tuple[float, float],
                              gain: float) -> float:
    """Return δν(W·G1, W·G2) for G = b/(s + a) and the integral weight W = gain/s.

    The chordal distance of the shaped plants is, in x = ω²,
    κ² = gain²·x·((b1·a2 − b2·a1)² + x·(b1 − b2)²) / (D1(x)·D2(x)), Dᵢ = x·(x + aᵢ²) + gain²·bᵢ²,
    whose peak is found on a logarithmic grid and refined; when b1·b2 > 0 and a1·a2 ≥ 0,
    conj(W·G2)·W·G1 has a positive real part on the whole axis, so the winding-number
    condition holds.  Other pairs take :func:`~pm_muscle_control.core.robust.gapmetric`.
    """
    (b1, a1), (b2, a2) = first, second
    if not (b1 * b2 > 0.0 and a1 * a2 >= 0.0):
        weight = control.tf([gain], [1.0, 0.0])
        return gapmetric(control.minreal(control.tf([b1], [1.0, a1]) * weight, verbose=False),
                         control.minreal(control.tf([b2], [1.0, a2]) * weight,
                                         verbose=False))[1]
    k2 = gain * gain

    def chordal_squared(x):
        numerator = k2 * x * ((b1 * a2 - b2 * a1) ** 2 + x * (b1 - b2) ** 2)
        return numerator / ((x * (x + a1 * a1) + k2 * b1 * b1)
                            * (x * (x + a2 * a2) + k2 * b2 * b2))
    log_x = np.linspace(-12.0, 12.0, 2401)
    values = chordal_squared(10.0 ** log_x)
    best = int(np.argmax(values))
    low, high = log_x[max(best - 1, 0)], log_x[min(best + 1, log_x.size - 1)]
    refined = scipy.optimize.minimize_scalar(lambda t: -chordal_squared(10.0 ** t),
                                             bounds=(low, high), method='bounded',
                                             options={'xatol': 1e-10})
    return math.sqrt(max(float(values[best]), -float(refined.fun)))


def nu_gaps(models: Sequence[Sequence[Any]], nominal: Any, weight: Any = None) -> np.ndarray:
    """Return the (load, supply) array of ν-gaps δν(G0, G) of the local models to ``nominal``.

    ``models`` is the (load, supply) array of local (b, a) [cm/V, 1/s] or None (then 1, the
    largest ν-gap); with ``weight`` W1 = gain/s, given as ((gain,), (1, 0)) like
    :data:`~pm_muscle_sim.model.paper.W1`, the gaps are between the shaped plants,
    δν(W1·G0, W1·G) (the nominal a first-order plant then).
    """
    gaps = np.ones((len(models), len(models[0])))
    if weight is not None:
        nominal_first_order = first_order_coefficients(Rational.of(nominal))
        (gain,), _ = weight
    for i, row in enumerate(models):
        for j, model in enumerate(row):
            if model is None:
                continue
            if weight is None:
                gaps[i, j] = gapmetric(control.tf([model[0]], [1.0, model[1]]), nominal)[1]
            else:
                gaps[i, j] = shaped_first_order_nu_gap(model, nominal_first_order, gain)
    return gaps


def guarantee(models: Sequence[Sequence[Any]], nominal: Any, margins: Mapping[str, float],
              weight: Any = None, shaped_margins: Optional[Mapping[str, float]] = None
              ) -> tuple[np.ndarray, Optional[np.ndarray], dict[str, np.ndarray]]:
    """Hold the local models against Vinnicombe's gap-metric guarantee.

    ``models`` is the (load, supply) array of local (b, a) or None, ``nominal`` the nominal
    plant G0 (cm/V) and ``margins`` maps a controller K to b(G0, K): the loop [G, K] is stable
    wherever δν(G0, G) < b(G0, K).  For a loop-shaping controller K = W1·K∞, ``weight`` W1
    (as :func:`nu_gaps` takes it) and ``shaped_margins`` ({controller: b(W1·G0, K∞)}) give
    the same theorem on the shaped plants, a second sufficient condition.  Returns
    (δν(G0, G), δν(W1·G0, W1·G) or None, {controller: the array of points where either
    condition guarantees stability}).
    """
    gaps = nu_gaps(models, nominal)
    shaped = nu_gaps(models, nominal, weight) if weight is not None else None
    inside = {}
    for name, margin in margins.items():
        inside[name] = gaps < margin
        if shaped is not None and shaped_margins is not None and name in shaped_margins:
            inside[name] |= shaped < shaped_margins[name]
    return gaps, shaped, inside


def law_margins(nominal: Any, controllers: Mapping[str, tuple[Any, int]], weight: Any
                ) -> tuple[dict[str, float], dict[str, float]]:
    """Return ({law: b(G0, K)}, {law: b(W1·G0, K∞)}) of ``controllers`` on ``nominal``.

    ``controllers`` maps a law to (controller [V/cm], feedback sign); ``weight`` is W1 as
    :data:`~pm_muscle_sim.model.paper.W1` gives it.  A loop-shaping law K = W1·K∞ also
    carries the guarantee of its shaped plant, where K∞ = K/W1 is proper (the reduced
    design's K is biproper, so its K∞ is not): only those laws have a shaped margin.
    """
    margins = {law: controller_margin(nominal, controller, sign)
               for law, (controller, sign) in controllers.items()}
    weight = control.tf(*weight)
    shaped = {}
    for law, (controller, sign) in controllers.items():
        inner = control.minreal(controller / weight, verbose=False)
        if law != 'pid' and _degree(inner.num) <= _degree(inner.den):
            shaped[law] = controller_margin(control.minreal(nominal * weight, verbose=False),
                                            inner, sign)
    return margins, shaped


def _degree(polynomials):
    """Return the degree of a SISO transfer function's numerator or denominator."""
    return np.trim_zeros(np.ravel(polynomials[0][0]), 'f').size - 1


def worst_local_gaps(estimate: Estimate, nominal: Any, weight: Any) -> tuple[float, float]:
    """Return the worst (δν(G0, G), δν(W1·G0, W1·G)) over a local model's 99 % region.

    ``nominal`` is G0's (numerator, denominator) [cm/V] and ``weight`` W1 as
    :data:`~pm_muscle_sim.model.paper.W1` gives it.
    """
    plant = response_of(control.tf(*nominal))
    shaping = response_of(control.tf(*weight))
    return (worst_nu_gap(estimate, plant, count=WORST_CASE_DIRECTIONS).gap,
            worst_nu_gap(estimate, plant, shaping, count=WORST_CASE_DIRECTIONS).gap)
