"""Identification against a known truth: Monte Carlo over records with coloured noise and a delay.

Each record is 60 s at 100 Hz of y = 0.05·q⁻³/(1 − 0.95·q⁻¹)·u + v, a 0–1 PRBS input held
for 0.2 s, and coloured noise v: C/A·e for the ARMAX truth, (1 + 0.5·q⁻¹)/(1 − 0.7·q⁻¹)·e for
the Box–Jenkins truth.  The records are seeded: the counts below are exact for this seed set,
and the limits leave room only for the rounding of another machine's linear algebra.
"""

import functools

import numpy as np
import pytest
import scipy.signal

from pm_muscle_ident.core.fit import fit_pem
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.selection import estimate_delay, fit_auto

TS = 0.01
F, B, DELAY = -0.95, 0.05, 3
TRUTH = np.array([F, B])            # as FitResult.plant_parameters orders them
RECORDS = 50
SAMPLES = 6000
Z99 = 2.58


def record(seed, truth):
    """Return (u, y) of record ``seed`` of the ``truth`` structure ('armax' or 'bj')."""
    rng = np.random.default_rng(seed)
    u = prbs(SAMPLES, clock_period=20, levels=(0.0, 1.0), seed=1 + seed % 7)
    x = scipy.signal.lfilter([0.0] * DELAY + [B], [1.0, F], u)
    e = rng.normal(0.0, 0.01, SAMPLES)
    if truth == 'armax':
        v = scipy.signal.lfilter([1.0, -0.5], [1.0, F], e)
    else:
        v = scipy.signal.lfilter([1.0, 0.5], [1.0, -0.7], e)
    return u, x + v


@functools.cache
def monte_carlo(truth):
    """Fit every record with the true structure and delay, and with the delay nk = 1."""
    estimates, deviations, inside, passed, wrong_delay_failed = [], [], 0, 0, 0
    for seed in range(RECORDS):
        u, y = record(seed, truth)
        result = fit_pem(u, y, TS, structure=truth, delay=DELAY)
        deviation = np.sqrt(np.diag(result.covariance))
        estimates.append(result.plant_parameters)
        deviations.append(deviation)
        inside += bool(np.all(np.abs(result.plant_parameters - TRUTH) <= Z99 * deviation))
        passed += (result.residuals.whiteness_passed
                   and result.residuals.cross_correlation_passed)
        wrong = fit_pem(u, y, TS, structure=truth, delay=1).residuals
        wrong_delay_failed += not (wrong.whiteness_passed and wrong.cross_correlation_passed)
    return (np.array(estimates), np.array(deviations), inside, passed, wrong_delay_failed)


@pytest.mark.parametrize('truth', ['armax', 'bj'])
def test_the_reported_sigma_is_the_spread_of_the_estimates(truth):
    estimates, deviations, *_ = monte_carlo(truth)
    ratio = estimates.std(axis=0, ddof=1) / np.median(deviations, axis=0)
    assert np.all((0.7 <= ratio) & (ratio <= 1.4)), ratio
    # Unbiased: the mean estimate is the truth to within its standard error (×3).
    assert np.all(np.abs(estimates.mean(axis=0) - TRUTH)
                  <= 3.0 * estimates.std(axis=0) / np.sqrt(RECORDS))


@pytest.mark.parametrize('truth', ['armax', 'bj'])
def test_the_truth_lies_inside_the_99_percent_interval_of_nearly_every_record(truth):
    inside = monte_carlo(truth)[2]
    # Two parameters, each inside ±2.58σ with probability 0.99: 49 of 50 expected.
    assert inside >= 47


@pytest.mark.parametrize('truth', ['armax', 'bj'])
def test_the_residual_tests_pass_the_true_model_and_fail_a_wrong_delay(truth):
    _, _, _, passed, wrong_delay_failed = monte_carlo(truth)
    # Two tests at the 1 % level each: 49 of 50 expected to pass both.
    assert passed >= 47
    # Two samples of delay missing leave the input in the residuals.
    assert wrong_delay_failed >= 48


@pytest.mark.parametrize('truth, criterion', [('armax', 'aic'), ('bj', 'bic')])
def test_auto_finds_the_true_delay_and_order(truth, criterion):
    # AIC over-fits output-error structures (selection.py): BJ is chosen by BIC.
    chosen = []
    for seed in range(10):
        u, y = record(seed, truth)
        result, delay, orders = fit_auto(u, y, TS, structure=truth, order='auto',
                                         delay='auto', criterion=criterion)
        chosen.append((result.order, result.delay))
        assert [candidate.order for candidate in orders] == [1, 2, 3]
        assert delay.delay == result.delay and delay.order == result.order
    assert chosen.count((1, DELAY)) >= 9, chosen


@pytest.mark.parametrize('truth', ['armax', 'bj'])
def test_the_delay_search_rules_out_every_delay_but_the_true_one(truth):
    u, y = record(0, truth)
    estimate = estimate_delay(u, y, TS, structure=truth)
    assert estimate.delay == DELAY and estimate.consistent == (DELAY,)
    assert len(estimate.losses) == 20 and np.argmin(estimate.losses) == DELAY - 1
    assert estimate.bound < min(loss for nk, loss in enumerate(estimate.losses, 1)
                                if nk != DELAY)
