"""What ``pm-muscle fit`` prints of a fit beyond its Table 1 row (no ROS).

As MATLAB's ``present``: the discrete polynomials with ±1σ on every coefficient, the
continuous model with its standard deviations, the residual verdicts, and the tables of an
order or delay search.
"""

import math
from typing import Optional, Sequence

import numpy as np

from pm_muscle_ident.core.fit import FitResult
from pm_muscle_ident.core.predictors import closed_loop_bias
from pm_muscle_ident.core.residuals import LAGS, ResidualAnalysis
from pm_muscle_ident.core.selection import DelayEstimate, OrderCandidate
from pm_muscle_ident.files.models_file import Model, PADE_ORDER
from pm_muscle_ident.reproduction.fitting import FittedBag
from pm_muscle_ident.reproduction.formatting import frequency_span

STRUCTURE_NAMES = {'armax': 'ARMAX', 'arx': 'ARX', 'oe': 'OE', 'bj': 'BJ'}


def _with_std(value, std, digits=4):
    return f'{value:.{digits}g} (±{std:.2g})'


def _polynomial_with_std(name, coefficients, spreads, leading_one, power_offset=1):
    """Return ``A(z) = 1 − 0.9969 (±0.0003) z^-1``: q⁻¹ polynomials with their σ."""
    text = '1' if leading_one else ''
    for index, (value, spread) in enumerate(zip(coefficients, spreads)):
        term = f'{_with_std(abs(value), spread)} z^-{index + power_offset}'
        sign = '−' if value < 0 else '+'
        text = (f'{text} {sign} {term}' if text else
                (f'−{term}' if value < 0 else term))
    return f'{name}(z) = {text}'


def _tested(result: FitResult) -> ResidualAnalysis:
    """Return a fit's residual tests: every fit that pm-muscle fit reports has them."""
    if result.residuals is None:
        raise ValueError('a fit without its residual tests is not reported')
    return result.residuals


def parameter_lines(item: FittedBag, unit: str = 'cm') -> list[str]:
    """Return the lines that present the fit of a :class:`FittedBag` with its uncertainty."""
    result, model = item.result, item.model
    if result.covariance is None:
        raise ValueError('a fit without its covariance is not reported')
    spreads = np.sqrt(np.diag(result.covariance))
    n = result.order
    denominator_name = 'F' if result.structure in ('oe', 'bj') else 'A'
    lines = [f'{STRUCTURE_NAMES[result.structure]}({n}), input delay nk = {result.delay} '
             f'sample{"s" if result.delay > 1 else ""} (transport delay '
             f'{result.delay_s:g} s), {result.samples} samples, loss {result.loss:.4g}',
             '  ' + _polynomial_with_std(denominator_name, result.plant_denominator,
                                         spreads[:n], True),
             '  ' + _polynomial_with_std('B', result.b, spreads[n:], False, result.delay)]
    noise = (('C', result.c), ('D', result.d)) if result.structure == 'bj' else \
        (('C', result.c),) if result.structure == 'armax' else ()
    for k, (name, coefficients) in enumerate(noise):
        lines.append('  ' + _polynomial_with_std(name, coefficients,
                                                 result.noise_std[k * n:(k + 1) * n], True))
    if item.first_order is not None and item.first_order_std is not None:
        (b, a), (b_std, a_std) = item.first_order, item.first_order_std
        lines.append(f'  continuous: b = {_with_std(b, b_std)} {unit}/(V·s), '
                     f'a = {_with_std(a, a_std)} 1/s')
    else:
        numerator, denominator = model.system.numerator, model.system.denominator
        lines.append('  continuous numerator [' + unit + '/V]: ' + ', '.join(
            _with_std(v, s) for v, s in zip(numerator, model.numerator_std)))
        lines.append('  continuous denominator: ' + ', '.join(
            _with_std(v, s) for v, s in zip(denominator, model.denominator_std)))
    lines.append('  ' + residual_line(_tested(result)))
    lines.extend('  ' + warning for warning in warnings(result))
    return lines


def residual_line(analysis: ResidualAnalysis) -> str:
    """Return the residual verdicts of a fit's held-out data as one line."""
    closed = f', u at lags 1–{LAGS} (closed loop)' if analysis.cross_lags[0] > 0 else ''
    return (f'residuals ({analysis.samples} held-out samples, lags 1–{LAGS}{closed}, 1 % '
            f'tests): {analysis.verdicts()}')


def warnings(result: FitResult) -> list[str]:
    """Return what the residual tests and the records say not to trust, one line each."""
    bias = closed_loop_bias(result.structure) if result.feedback else ''
    found = [bias] if bias else []
    residuals = _tested(result)
    if not residuals.whiteness_passed:
        found.append('the residuals are not white: the ±σ above assume they are and '
                     'understate the uncertainty' + (
                         '; a noise model (--structure bj) may whiten them'
                         if result.structure != 'bj' else ''))
    if not residuals.cross_correlation_passed:
        found.append('the residuals depend on the input: the model misses part of the '
                     'dynamics (try another --order or --delay)')
    return found


def order_table(candidates: Sequence[OrderCandidate], chosen: FitResult,
                criterion: str) -> list[str]:
    """Return the lines of an order search: loss, FPE, AIC, BIC, fit % and verdicts."""
    lines = [f'order search ({criterion.upper()} chooses order {chosen.order}):',
             f'  {"order":>5}{"delay":>6}{"loss":>12}{"FPE":>12}{"AIC":>12}{"BIC":>12}'
             f'{"fit %":>7}   residuals']
    for candidate in candidates:
        result = candidate.result
        if result is None:
            lines.append(f'  {candidate.order:>5}      failed: {candidate.error}')
            continue
        fpe, aic, bic = result.information_criteria
        mark = ' *' if result is chosen else ''
        lines.append(f'  {result.order:>5}{result.delay:>6}{result.loss:>12.4e}{fpe:>12.4e}'
                     f'{aic:>12.1f}{bic:>12.1f}{result.fit_percent:>7.1f}   '
                     f'{_tested(result).verdicts()}{mark}')
    fitted = [candidate.result for candidate in candidates if candidate.result is not None]
    by_aic = min(fitted, key=lambda result: result.information_criteria[1])
    by_bic = min(fitted, key=lambda result: result.information_criteria[2])
    if by_aic.order != by_bic.order:
        lines.append(f'  AIC and BIC disagree (AIC: order {by_aic.order}, BIC: order '
                     f'{by_bic.order}): AIC may choose an order that fits a cancelling '
                     'pole-zero pair to the noise (docs/identification.md)')
    return lines


def delay_lines(estimate: DelayEstimate, sample_time: float) -> list[str]:
    """Return the lines of a delay search: the chosen delay and the loss of each."""
    consistent = estimate.consistent
    span = (f'{consistent[0]}' if len(consistent) == 1
            else f'{consistent[0]}–{consistent[-1]}' if list(consistent) == list(
                range(consistent[0], consistent[-1] + 1)) else ', '.join(map(str, consistent)))
    lines = [f'delay search ({STRUCTURE_NAMES[estimate.structure]}({estimate.order}), '
             f'nk = 1–{len(estimate.losses)}): nk = {estimate.delay} '
             f'({(estimate.delay - 1) * sample_time:g} s); the data cannot rule out nk = '
             f'{span} (1 % likelihood-ratio bound)']
    best = min(estimate.losses)
    excess = ['failed' if math.isinf(loss) else f'{estimate.samples * (loss / best - 1):.1f}'
              for loss in estimate.losses]
    lines.append('  N·(V − V_min)/V_min by nk: ' + ', '.join(
        f'{nk}: {value}' for nk, value in enumerate(excess, start=1)))
    return lines


def delay_note(models: Sequence[Model]) -> Optional[str]:
    """Return the line that says how the models' delays enter gap and design, or None."""
    delayed = [model for model in models if model.delay_s > 0.0]
    if not delayed:
        return None
    return (f'delays as Padé approximations of order {PADE_ORDER} (exp(−sT) ≈ '
            f'(1 − sT/2 + (sT)²/12)/(1 + sT/2 + (sT)²/12)): ' + ', '.join(
                f'{model.name} {model.delay_s:g} s' for model in delayed))


def spectral_lines(item: FittedBag) -> list[str]:
    """Return the lines of a fit held against each record's empirical frequency response."""
    lines = []
    for number, check in enumerate(item.spectral, start=1):
        record = f'record {number}: ' if len(item.spectral) > 1 else ''
        estimate = check.estimate
        if estimate is None:
            lines.append(f'  {record}spa: no empirical response: {check.reason}')
            continue
        instrument = ('the reference as instrument (closed loop)'
                      if estimate.instrument == 'reference' else 'open loop')
        how = f'spa: Blackman–Tukey, Hann window of {estimate.lags} lags, {instrument}'
        if check.crossover is None:
            lines.append(f'  {record}{how}; the shaped loop never crosses 1: nothing checked')
        elif check.checked is None:
            lines.append(f'  {record}{how}; the record is too short to resolve the crossover '
                         f'band (it resolves from {estimate.resolved_from:.3g} rad/s)')
        else:
            low, high = check.checked
            where = (f'LEAVES the simultaneous 99 % band at {len(check.outside)} of its '
                     f'frequencies, {frequency_span(check.outside)}'
                     if check.flagged else 'stays inside the simultaneous 99 % band')
            lines.append(f'  {record}{how}; shaped-loop crossover {check.crossover:.3g} rad/s, '
                         f'checked {low:.3g}–{high:.3g} rad/s: the fit {where}')
    return lines
