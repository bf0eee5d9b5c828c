"""The delay and the order of a fit, chosen from the data as MATLAB's ``delayest`` and ``aic``.

* **Delay.**  For each nk in 1…20 the structure and order asked for are fitted, and the
  delay whose fit has the smallest loss V(nk) (on the same samples) is chosen: the
  maximum-likelihood delay.  A smallest loss at the last delay searched widens the search
  (doubled, up to what the record allows); at the record's limit it is an error, never a
  delay chosen at the edge.  The delays the data cannot rule out are those within the 1 %
  likelihood-ratio bound of one parameter, N·(V(nk) − V_min)/V_min ≤ χ²₀.₉₉(1) (exact for
  white residuals).  MATLAB's ``delayest`` compares ARX fits instead, which is cheaper but
  biased whenever the noise is not ARX's 1/A (docs/identification.md has a case).
* **Order.**  Each order 1…3 is fitted with the structure and delay asked for (each with its
  own delay when the delay is chosen too), and the one with the smallest AIC is chosen, as
  MATLAB's ``aic`` (FPE and BIC beside it), or the smallest BIC.  An order that cannot be
  fitted (singular information matrix, an unstable model or one with no continuous
  equivalent) is reported and left out.  AIC's penalty of 2 per parameter is too small for
  output-error structures: an order too high fits a cancelling pole–zero pair to the noise,
  where BIC's ln N per parameter does not (docs/identification.md has the counts).
"""

import dataclasses
import math
from typing import Optional, Sequence, Union

import numpy as np

from pm_muscle_ident.core.chi2 import chi2_ppf
from pm_muscle_ident.core.errors import FitError
from pm_muscle_ident.core.fit import (as_records, check_fit_data, fit_pem, FitResult,
                                      linear_parameters, minimize_prediction_errors,
                                      predictor)
from pm_muscle_ident.core.model_choices import CRITERIA, MAX_DELAY, MAX_ORDER
from pm_muscle_ident.core.predictors import (Array, merged_arx_regressors, Records,
                                             RecordsLike, start_index)
from pm_muscle_sim.model.checks import check_number
_PROFILE_PASSES = 4
"""The most refits of a delay search: the profile's best delay is refitted until it stays."""


@dataclasses.dataclass(frozen=True)
class DelayEstimate:
    """The delay chosen, and the loss V(nk) of the fit for nk = 1, 2, … (inf: it failed)."""

    delay: int
    order: int
    structure: str
    losses: tuple[float, ...]
    samples: int

    @property
    def bound(self) -> float:
        """The largest loss of a delay the data cannot rule out: V_min·(1 + χ²₀.₉₉(1)/N)."""
        return min(self.losses) * (1.0 + chi2_ppf(0.99, 1) / self.samples)

    @property
    def consistent(self) -> tuple[int, ...]:
        """The delays the data cannot rule out (loss within :attr:`bound`)."""
        return tuple(nk for nk, loss in enumerate(self.losses, start=1) if loss <= self.bound)


def estimate_delay(u: RecordsLike, y: RecordsLike, ts: float, structure: str = 'armax',
                   order: int = 1, validation_fraction: float = 0.3,
                   max_delay: int = MAX_DELAY) -> DelayEstimate:
    """Return the :class:`DelayEstimate` of input ``u`` to output ``y`` (see the module).

    The delays searched are 1…``max_delay`` at first; while the smallest loss is at the
    last of them the search is doubled, up to a quarter of the shortest record's estimation
    samples.  Raises :class:`~pm_muscle_ident.core.fit.FitError` for unusable data, if no
    delay can be fitted, or if the loss still falls at the longest delay the record allows
    (the delay may be longer than the search).
    """
    us, ys = check_fit_data(u, y, ts, order, validation_fraction, structure, 1)
    splits = [int(round(part.size * (1.0 - validation_fraction))) for part in us]
    ue = [part[:split] - part[:split].mean() for part, split in zip(us, splits)]
    ye = [part[:split] - part[:split].mean() for part, split in zip(ys, splits)]
    allowed = max(1, min(splits) // 4)
    longest = min(max_delay, allowed)
    best, theta = 1, minimize_prediction_errors(structure, ue, ye, order, 1)[0]
    while True:
        best, losses, common, theta = _delay_profile(structure, ue, ye, order, longest, theta,
                                                     best)
        if best < longest or longest == 1:
            break
        if longest == allowed:
            raise FitError(f'the smallest loss of the delay search is at its last delay, nk = '
                           f'{longest} ({longest * ts:g} s), the longest this record allows '
                           '(a quarter of its estimation samples): the delay may be longer; '
                           'fit a longer record, or give the delay with --delay')
        longest = min(allowed, 2 * longest)
    return DelayEstimate(best, order, structure, tuple(losses),
                         sum(split - common for split in splits))


def _delay_profile(structure: str, ue: Records, ye: Records, order: int, longest: int,
                   theta: Array, fitted: int) -> tuple[int, list[float], int, Array]:
    """Return (best delay, losses of 1…``longest``, the samples skipped, θ at the best).

    θ, fitted at the delay ``fitted``, is refitted at the profile's best delay until that
    delay stays.
    """
    # Equation-error predictors start where their lags are known: compare on common samples.
    common = start_index(order, order, longest) if structure in ('arx', 'armax') else 0
    losses: list[float] = []
    best = fitted
    for _ in range(_PROFILE_PASSES):
        losses = [_profile_loss(structure, ue, ye, order, nk, theta, common)
                  for nk in range(1, longest + 1)]
        best = int(np.argmin(losses)) + 1
        if best == fitted:
            break
        theta = minimize_prediction_errors(structure, ue, ye, order, best,
                                           warm_start=theta)[0]
        fitted = best
    return best, losses, common, theta


def _profile_loss(structure: str, ue: Records, ye: Records, order: int, nk: int, theta: Array,
                  common: int) -> float:
    """Return the loss at delay ``nk`` with θ's denominator and noise model held.

    The prediction errors are affine in B and the offsets (:func:`linear_parameters`), which
    are fitted by least squares: the loss profile over the delays, exact at the delay θ was
    fitted at and an upper bound of the others' fits.  ``ue`` and ``ye`` are one record or
    lists of records; the loss is over the samples from ``common`` of each.
    """
    linear = linear_parameters(structure, order, len(as_records(ue)))
    if structure == 'arx':
        regressors, target = merged_arx_regressors(ue, ye, order, nk)
        errors = target - regressors @ np.linalg.lstsq(regressors, target, rcond=None)[0]
    else:
        errors_of = predictor(structure, ue, ye, order, nk)
        trial = np.array(theta, dtype=float)
        trial[linear] = 0.0
        base = errors_of.residuals(trial)
        if not np.all(np.isfinite(base)):
            return math.inf
        columns = errors_of.jacobian(trial)[:, linear]
        errors = base + columns @ np.linalg.lstsq(columns, -base, rcond=None)[0]
    if common:
        skip = common - start_index(order, order, nk)
        lengths = [part.size - start_index(order, order, nk) for part in as_records(ye)]
        errors = np.concatenate([part[skip:] for part in
                                 np.split(errors, np.cumsum(lengths)[:-1])])
    return float(errors @ errors) / errors.size


@dataclasses.dataclass(frozen=True)
class OrderCandidate:
    """One order of an order search: its fit, or why it failed.

    ``delay`` is the order's :class:`DelayEstimate` when the delay was chosen too.
    """

    order: int
    result: Optional[FitResult] = None
    error: str = ''
    delay: Optional[DelayEstimate] = None


def _candidate(u: RecordsLike, y: RecordsLike, ts: float, structure: str, order: int,
               delay: Union[int, str], validation_fraction: float,
               feedback: bool) -> OrderCandidate:
    estimate: Optional[DelayEstimate] = None
    try:
        if delay == 'auto':
            estimate = estimate_delay(u, y, ts, structure, order, validation_fraction)
            delay = estimate.delay
        result = fit_pem(u, y, ts, order=order, validation_fraction=validation_fraction,
                         structure=structure, delay=_delay(delay), feedback=feedback)
    except FitError as error:
        return OrderCandidate(order, error=str(error), delay=estimate)
    return OrderCandidate(order, result, delay=estimate)


def fit_auto(u: RecordsLike, y: RecordsLike, ts: float, structure: str = 'armax',
             order: Union[int, str] = 1, delay: Union[int, str] = 1,
             validation_fraction: float = 0.3, criterion: str = 'aic',
             feedback: bool = False) -> tuple[FitResult, Optional[DelayEstimate],
                                              Sequence[OrderCandidate]]:
    """Fit with ``order`` and ``delay`` each given or ``'auto'``; return (fit, delay, orders).

    ``delay`` is the chosen fit's :class:`DelayEstimate` (None when the delay was given),
    ``orders`` the order search's :class:`OrderCandidate` (empty when the order was given);
    ``criterion`` one of :data:`CRITERIA`; ``feedback`` as :func:`fit_pem` takes it.  Raises
    :class:`~pm_muscle_ident.core.fit.FitError` for unusable data, or if no order can be
    fitted, with each order's reason.
    """
    if criterion not in CRITERIA:
        raise FitError(f'criterion must be one of {", ".join(CRITERIA)}, got {criterion!r}')
    if order != 'auto':
        candidate = _candidate(u, y, ts, structure, _order(order), delay, validation_fraction,
                               feedback)
        if candidate.result is None:
            raise FitError(candidate.error)
        return candidate.result, candidate.delay, ()
    check_fit_data(u, y, ts, 1, validation_fraction, structure,
                   1 if delay == 'auto' else _delay(delay))
    candidates = tuple(_candidate(u, y, ts, structure, n, delay, validation_fraction,
                                  feedback) for n in range(1, MAX_ORDER + 1))
    fitted = [(candidate, candidate.result) for candidate in candidates
              if candidate.result is not None]
    if not fitted:
        raise FitError('no order could be fitted: ' + '; '.join(
            f'order {candidate.order}: {candidate.error}' for candidate in candidates))
    index = 1 + CRITERIA.index(criterion)      # (FPE, AIC, BIC)
    best, result = min(fitted, key=lambda pair: pair[1].information_criteria[index])
    return result, best.delay, candidates


def _order(order: object) -> int:
    return check_number('order', order, 1, MAX_ORDER, integer=True, error=FitError)


def _delay(delay: object) -> int:
    return check_number('the delay nk', delay, 1, integer=True, error=FitError)
