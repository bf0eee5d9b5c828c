"""Nonlinear least squares by Levenberg–Marquardt, for the prediction-error fits (no ROS)."""

import dataclasses
import math
from typing import Any, Callable

import numpy as np
import numpy.typing as npt

from pm_muscle_ident.core.errors import FitError

Array = npt.NDArray[Any]


@dataclasses.dataclass(frozen=True)
class Minimum:
    """Where :func:`levenberg_marquardt` stopped: θ, ε(θ) and the evaluations of ε it took."""

    x: Array
    fun: Array
    evaluations: int


def predicted_reduction(gradient: Array, gram: Array, step: Array) -> float:
    """Return |ε|² − |ε + Jδ|², the cost reduction of ``step`` δ that the linear model predicts.

    ``gradient`` is Jᵀε and ``gram`` JᵀJ: |ε + Jδ|² = |ε|² + 2·gᵀδ + δᵀJᵀJδ.
    """
    return -float(2.0 * gradient @ step + step @ gram @ step)


def levenberg_marquardt(residuals: Callable[[Array], Array], jacobian: Callable[[Array], Array],
                        start: npt.ArrayLike, max_evaluations: int, xtol: float = 1e-12,
                        ftol: float = 1e-12, gtol: float = 1e-8) -> Minimum:
    """Minimize ``|residuals(θ)|²`` from ``start`` by Levenberg–Marquardt; return a Minimum.

    MINPACK's ``lmder`` (scipy's ``least_squares(method='lm')``) in outline, with its stopping
    tests: Moré's column scaling D (the largest column norms of the Jacobian so far), each
    step solving (JᵀJ + λD²)·δ = −Jᵀε; the damping λ is adapted by the ratio of actual to
    predicted reduction by Nielsen's rule, where MINPACK adjusts a trust radius.  It stops
    when the scaled step is within ``xtol`` of the scaled θ, when both the actual and the
    predicted relative reductions are within ``ftol``, or when ε is within ``gtol`` (cosine)
    of orthogonal to every column of J (a damping so large that the step itself is within
    ``xtol`` ends it too).  MINPACK factors J itself (a QR of thousands of
    rows per iteration); on a fit's few parameters the normal equations are a p × p
    product, solved as D⁻¹(JᵀJ)D⁻¹ + λI, whose diagonal the scaling keeps at most one, to
    the same minimum (tested against MINPACK; benchmarks/bench_fit.py times both).
    Raises FitError if ``max_evaluations`` of ``residuals`` do not reach a stopping test.
    """
    x = np.array(start, dtype=float)
    count = x.size
    identity = np.eye(count)
    errors = residuals(x)
    cost = float(errors @ errors)
    evaluations, damping, scale = 1, 1e-3, np.zeros(count)
    while True:
        columns = np.ascontiguousarray(jacobian(x).T)     # a row per parameter
        gram, gradient = columns @ columns.T, columns @ errors
        if not (np.all(np.isfinite(gram)) and np.all(np.isfinite(gradient))):
            raise FitError('the prediction-error minimization diverged (its gradient is not '
                           'finite)')
        scale = np.maximum(scale, np.sqrt(np.diag(gram)))
        scale[scale == 0.0] = 1.0
        if cost == 0.0 or np.max(np.abs(gradient) / (scale * math.sqrt(cost))) <= gtol:
            return Minimum(x, errors, evaluations)
        scaled_gram = gram / np.outer(scale, scale)
        scaled_gradient = gradient / scale
        while True:
            if evaluations >= max_evaluations:
                raise FitError('the prediction-error minimization did not converge in '
                               f'{max_evaluations} evaluations')
            step = -np.linalg.solve(scaled_gram + damping * identity, scaled_gradient) / scale
            if np.linalg.norm(scale * step) <= xtol * np.linalg.norm(scale * x):
                return Minimum(x, errors, evaluations)   # no step left can lower the cost
            predicted = predicted_reduction(gradient, gram, step)
            trial = x + step
            trial_errors = residuals(trial)
            evaluations += 1
            with np.errstate(over='ignore', invalid='ignore'):   # a step into instability
                trial_cost = float(trial_errors @ trial_errors)
            actual = cost - trial_cost       # NaN where the trial's errors are not finite
            ratio = actual / predicted if predicted > 0.0 else -1.0
            if ratio > 1e-4:
                break
            damping *= 4.0
        previous_cost = cost
        x, errors, cost = trial, trial_errors, trial_cost
        damping *= max(1.0 / 3.0, 1.0 - (2.0 * ratio - 1.0) ** 3)
        if (np.linalg.norm(scale * step) <= xtol * np.linalg.norm(scale * x)
                or (abs(actual) <= ftol * previous_cost and predicted <= ftol * previous_cost)):
            return Minimum(x, errors, evaluations)
