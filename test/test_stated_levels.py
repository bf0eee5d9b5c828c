"""Every statistical verdict at its stated level, against seeded records of a known truth.

Each verdict the package states at a level (the residual tests at 1 %, the ±2.58σ
intervals and the 99 % parameter regions, the delay search's 1 % bound) is drawn on a few
hundred to a few thousand seeded records of a known model, and its rejection count (or its
misses) held inside the binomial limits of the stated level: the counts that a correct
level leaves with probability 1 − 2·10⁻³.  Where a count alone cannot tell a level from a
nearby one, the p-values' distribution (uniform for a correct test, Kolmogorov–Smirnov at
10⁻³) or the distances' law does.  The seeds are fixed, so each count is the same on every
run; the limits are the binomial ones, not the counts seen.
"""

import functools

import numpy as np
import pytest
import scipy.signal
import scipy.stats

from pm_muscle_ident.core.fit import _covariance, fit_pem
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.region import Estimate, region_points
from pm_muscle_ident.core.residuals import analyse, LAGS
from pm_muscle_ident.core.selection import DelayEstimate, estimate_delay

TS = 0.01
TAIL = 1e-3
STATED_LEVEL = 0.01
"""The residual tests' level as the docs state it (not read from the code it checks)."""
POLE, GAIN = -0.95, 0.05
TRUTH = np.array([POLE, GAIN])          # as FitResult.plant_parameters orders them
FITTED_RECORDS = 400
FITTED_SAMPLES = 3000
GAIN_OF_LAW = 2.0                       # the closed loop's proportional law u = r − k·y


def binomial_limits(trials, rate):
    """Return the counts (low, high) outside which a true ``rate`` falls with prob. 2·TAIL."""
    return (int(scipy.stats.binom.ppf(TAIL, trials, rate)),
            int(scipy.stats.binom.isf(TAIL, trials, rate)))


def assert_uniform(p_values):
    """Assert that the p-values are uniform on [0, 1], as those of a correct test are."""
    assert scipy.stats.kstest(p_values, 'uniform').pvalue > TAIL, np.quantile(
        p_values, [0.01, 0.1, 0.5, 0.9])


# The residual tests on the true innovations: the exact null hypothesis, thousands of
# records of the size of a 120 s record's held-out 30 %.
INNOVATION_RECORDS = 2000
HELD_OUT = 3600


@functools.cache
def innovation_analyses(kind):
    """Return the analyses of white innovations beside an input of ``kind``, seeded."""
    analyses = []
    for seed in range(INNOVATION_RECORDS):
        rng = np.random.default_rng(10_000 + seed)
        e = rng.normal(0.0, 1.0, HELD_OUT)
        if kind == 'prbs':
            u = prbs(HELD_OUT, clock_period=20, levels=(0.0, 1.0), seed=1 + seed % 7)
            analyses.append(analyse(e, u))
        elif kind == 'sine':
            t = np.arange(HELD_OUT)
            u = np.sin(2.0 * np.pi * t / 157.0 + rng.uniform(0.0, 2.0 * np.pi))
            analyses.append(analyse(e, u))
        else:
            # In closed loop u answers the output: u = r − k·y, y = G·u + e.
            r = prbs(HELD_OUT, clock_period=20, levels=(0.0, 1.0), seed=1 + seed % 7)
            closed = [1.0, POLE + GAIN_OF_LAW * GAIN]
            y = (scipy.signal.lfilter([0.0, GAIN], closed, r)
                 + scipy.signal.lfilter([1.0, POLE], closed, e))
            analyses.append(analyse(e, r - GAIN_OF_LAW * y, feedback=True))
    return analyses


@pytest.mark.parametrize('kind', ['prbs', 'sine', 'closed loop'])
def test_white_innovations_fail_each_test_at_its_1_percent(kind):
    analyses = innovation_analyses(kind)
    low, high = binomial_limits(INNOVATION_RECORDS, STATED_LEVEL)
    whiteness = np.array([a.whiteness_p for a in analyses])
    independence = np.array([a.cross_correlation_p for a in analyses])
    assert low <= sum(not a.whiteness_passed for a in analyses) <= high
    assert low <= sum(not a.cross_correlation_passed for a in analyses) <= high
    assert_uniform(whiteness)
    # The χ² test's degrees of freedom are the rank of the input's covariances: 2 for a
    # sine, all 51 (or 25) lags for a PRBS; counted as the lags, a sine's p-values crowd at 1.
    assert_uniform(independence)
    dof = {a.cross_correlation_dof for a in analyses}
    assert dof == {2} if kind == 'sine' else dof == {LAGS if kind == 'closed loop'
                                                     else 2 * LAGS + 1}


@pytest.mark.parametrize('verdict', ['whiteness_passed', 'cross_correlation_passed'])
def test_over_every_record_of_innovations_each_test_fails_1_not_2_percent(verdict):
    # 6000 records: 1 % gives 38–86 rejections (2·10⁻³), a level of 2 % about 120.
    analyses = [a for kind in ('prbs', 'sine', 'closed loop') for a in innovation_analyses(kind)]
    low, high = binomial_limits(len(analyses), STATED_LEVEL)
    assert low <= sum(not getattr(a, verdict) for a in analyses) <= high
    assert high < scipy.stats.binom.ppf(TAIL, len(analyses), 2.0 * STATED_LEVEL)


def test_the_open_loop_test_would_refuse_closed_loop_innovations():
    # Why closed-loop records are tested at the lags 1…M alone: u(t) answers ε(t).
    e = np.random.default_rng(3).normal(0.0, 1.0, HELD_OUT)
    r = prbs(HELD_OUT, clock_period=20, levels=(0.0, 1.0), seed=2)
    closed = [1.0, POLE + GAIN_OF_LAW * GAIN]
    y = (scipy.signal.lfilter([0.0, GAIN], closed, r)
         + scipy.signal.lfilter([1.0, POLE], closed, e))
    u = r - GAIN_OF_LAW * y
    assert not analyse(e, u).cross_correlation_passed
    assert analyse(e, u, feedback=True).cross_correlation_passed


# Fits of each structure whose degrees of freedom differ.
def fitted_record(structure, seed):
    """Return (u, y) of a seeded record of the truth with ``structure``'s noise."""
    rng = np.random.default_rng(seed)
    n = FITTED_SAMPLES
    e = rng.normal(0.0, 0.01, n)
    u = prbs(n, clock_period=5, levels=(0.0, 1.0), seed=1 + seed % 7)
    if structure == 'closed loop':
        # ARMAX truth A·y = B·u + C·e under u = r − k·y: (A + k·B)·y = B·r + C·e.
        closed = [1.0, POLE + GAIN_OF_LAW * GAIN]
        y = (scipy.signal.lfilter([0.0, GAIN], closed, u)
             + scipy.signal.lfilter([1.0, -0.5], closed, e))
        return u - GAIN_OF_LAW * y, y + 0.3
    noise = {'armax': ([1.0, -0.5], [1.0, POLE]), 'oe': ([1.0], [1.0]),
             'bj': ([1.0, 0.5], [1.0, -0.7])}[structure]
    y = scipy.signal.lfilter([0.0, GAIN], [1.0, POLE], u) + scipy.signal.lfilter(*noise, e)
    return u, y + 0.3


@functools.cache
def fitted(structure):
    """Return the fits of every record of ``structure`` with the true structure and delay."""
    results = []
    for seed in range(FITTED_RECORDS):
        u, y = fitted_record(structure, 20_000 + seed)
        closed = structure == 'closed loop'
        results.append(fit_pem(u, y, TS, structure='armax' if closed else structure,
                               delay=1, feedback=closed))
    return results


STRUCTURES = ['armax', 'oe', 'bj', 'closed loop']


@pytest.mark.parametrize('structure', STRUCTURES)
def test_a_fit_of_the_true_structure_fails_its_residual_tests_at_1_percent(structure):
    residuals = [result.residuals for result in fitted(structure)]
    _, high = binomial_limits(FITTED_RECORDS, STATED_LEVEL)
    # On held-out data the fitted parameters remove no degree of freedom, but their errors
    # add a little colour: BJ's p-values lean to 0 (a median of 0.41), still within the
    # level's limits.
    assert sum(not r.whiteness_passed for r in residuals) <= high
    assert sum(not r.cross_correlation_passed for r in residuals) <= high


@pytest.mark.parametrize('structure', STRUCTURES)
def test_sigma_is_the_spread_and_the_intervals_hold_the_truth_at_99_percent(structure):
    results = fitted(structure)
    estimates = np.array([r.plant_parameters for r in results])
    sigmas = np.array([np.sqrt(np.diag(r.covariance)) for r in results])
    z = (estimates - TRUTH) / sigmas
    # The standardized errors are N(0, 1): their spread within 3 standard errors of 1.
    spread = z.std(axis=0, ddof=1)
    assert np.all(np.abs(spread - 1.0) <= 3.0 / np.sqrt(2.0 * FITTED_RECORDS)), spread
    assert np.all(np.abs(z.mean(axis=0)) <= 3.0 / np.sqrt(FITTED_RECORDS)), z.mean(axis=0)
    low, high = binomial_limits(FITTED_RECORDS, 0.01)
    for misses in np.sum(np.abs(z) > 2.576, axis=0):
        assert low <= misses <= high


@pytest.mark.parametrize('structure', STRUCTURES)
def test_the_99_percent_region_holds_the_truth_at_its_level(structure):
    results = fitted(structure)
    distances = []
    for result in results:
        estimate = Estimate.of_fit(result)
        inverse = np.linalg.inv(estimate.covariance)
        deviation = TRUTH - estimate.parameters
        distances.append(float(deviation @ inverse @ deviation))
    # The region is the ellipsoid of the χ²(p) 99 % quantile; its boundary points say so.
    boundary = region_points(Estimate.of_fit(results[0]), count=16)[:16]
    theta = Estimate.of_fit(results[0]).parameters
    inverse = np.linalg.inv(results[0].covariance)
    radii = [float((point - theta) @ inverse @ (point - theta)) for point in boundary]
    assert radii == pytest.approx([scipy.stats.chi2.ppf(0.99, 2)] * 16, rel=1e-9)
    distances = np.array(distances)
    low, high = binomial_limits(FITTED_RECORDS, 0.01)
    assert low <= np.sum(distances > radii[0]) <= high
    # The truth's distances follow χ²(2): the region's level is its coverage.
    assert_uniform(scipy.stats.chi2.cdf(distances, 2))


def test_the_covariance_is_scaled_by_the_samples_less_the_parameters():
    # On a linear regression with fixed regressors, λ = εᵀε/(N − p) is unbiased exactly;
    # on a short record (N = 20, p = 5) over N it would be 25 % low.  2000 draws hold the
    # mean within 1 %.
    rng = np.random.default_rng(7)
    regressors = rng.normal(size=(20, 5))
    hat = regressors @ np.linalg.pinv(regressors)
    information = regressors.T @ regressors
    ratios = []
    for _ in range(2000):
        residuals = (np.eye(20) - hat) @ rng.normal(0.0, 0.1, 20)
        covariance = _covariance(regressors, residuals)
        ratios.append(np.trace(covariance @ information) / 5 / 0.01)
    assert np.mean(ratios) == pytest.approx(1.0, abs=0.03)


# The delay search: the delays within the 1 % bound hold the true one.
def test_the_delay_bound_is_chi_squared_one_at_99_percent():
    samples = 1000
    quantile = scipy.stats.chi2.ppf(0.99, 1)                      # 6.635
    for excess, ruled_out in ((quantile - 0.01, False), (quantile + 0.01, True),
                              (scipy.stats.chi2.ppf(0.99, 2) - 0.01, True)):
        losses = (1.0, 1.0 + excess / samples, 2.0)
        estimate = DelayEstimate(1, 1, 'arx', losses, samples)
        assert estimate.consistent == ((1,) if ruled_out else (1, 2)), excess


def test_the_delays_the_data_cannot_rule_out_hold_the_true_one_in_99_percent():
    records, delay, missed, ambiguous = 300, 4, 0, 0
    for seed in range(records):
        rng = np.random.default_rng(30_000 + seed)
        u = rng.normal(size=1200)
        e = rng.normal(0.0, 1.0, 1200)
        y = (scipy.signal.lfilter([0.0] * delay + [0.12], [1.0, -0.5], u)
             + scipy.signal.lfilter([1.0], [1.0, -0.5], e))
        estimate = estimate_delay(u, y, TS, structure='arx', max_delay=8)
        missed += delay not in estimate.consistent
        ambiguous += len(estimate.consistent) > 1
    _, high = binomial_limits(records, 0.01)
    assert missed <= high
    # Weak enough a signal that the bound has work to do.
    assert ambiguous >= 30, ambiguous
