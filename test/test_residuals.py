"""The residual analysis: resid's correlations and band, and tests at the 1 % level."""

import numpy as np
import pytest
import scipy.signal
import scipy.stats

from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.residuals import analyse, LAGS

SAMPLES = 3000
RUNS = 300


def test_the_statistics_are_resids_correlations_and_the_ljung_box_sum():
    rng = np.random.default_rng(1)
    e = rng.normal(size=500)
    u = prbs(500, clock_period=7, levels=(0.0, 1.0), seed=5)
    found = analyse(e, u)
    e0, u0 = e - e.mean(), u - u.mean()
    n = e.size
    direct = np.array([e0[k:] @ e0[:n - k] for k in range(1, LAGS + 1)]) / (e0 @ e0)
    assert found.autocorrelation == pytest.approx(direct, abs=1e-12)
    cross = np.array([e0[max(k, 0):n + min(k, 0)] @ u0[max(-k, 0):n - max(k, 0)]
                      for k in range(-LAGS, LAGS + 1)])
    assert found.cross_correlation == pytest.approx(
        cross / np.sqrt((e0 @ e0) * (u0 @ u0)), abs=1e-12)
    q = n * (n + 2) * np.sum(direct ** 2 / (n - np.arange(1, LAGS + 1)))
    assert found.whiteness_p == pytest.approx(scipy.stats.chi2.sf(q, LAGS), rel=1e-9)
    assert found.band == pytest.approx(2.576 / np.sqrt(n))


def _pass_rates(make):
    passes = np.zeros(2)
    for seed in range(RUNS):
        e, u = make(np.random.default_rng(seed), seed)
        analysis = analyse(e, u)
        passes += (analysis.whiteness_passed, analysis.cross_correlation_passed)
    return passes / RUNS


def test_white_errors_independent_of_the_input_pass_both_tests_99_percent_of_the_time():
    # A PRBS held for many samples, as an identification experiment's: its few directions
    # are what the cross-correlation test's pseudo-inverse keeps.  Binomial(300, 0.01):
    # more than 9 failures has probability 0.1 %.
    def make(rng, seed):
        u = prbs(SAMPLES, clock_period=20, levels=(0.0, 10.0), seed=1 + seed % 100)
        return rng.normal(size=SAMPLES), u
    rates = _pass_rates(make)
    assert np.all(rates >= 1 - 9 / RUNS) and np.all(rates < 1.0 - 0.5 / RUNS), rates


def test_coloured_errors_fail_whiteness_and_input_in_them_fails_independence():
    u = prbs(SAMPLES, clock_period=20, levels=(0.0, 10.0), seed=3)
    rng = np.random.default_rng(0)
    coloured = scipy.signal.lfilter([1.0], [1.0, -0.3], rng.normal(size=SAMPLES))
    analysis = analyse(coloured, u)
    assert not analysis.whiteness_passed and analysis.cross_correlation_passed
    # Errors that still hold the input two samples back, as a model a delay short leaves.
    leaking = rng.normal(size=SAMPLES) + 0.05 * np.r_[0.0, 0.0, u[:-2] - u.mean()]
    analysis = analyse(leaking, u)
    assert not analysis.cross_correlation_passed
    assert np.argmax(np.abs(analysis.cross_correlation)) - LAGS in range(1, 20)


def test_a_lag_by_lag_reading_of_the_band_is_not_a_1_percent_test():
    # What the module's docstring warns of: white errors have some lag outside the 99 %
    # band of one lag far more often than 1 % of the time (about 1 − 0.99^25 ≈ 22 %).
    outside = 0
    for seed in range(RUNS):
        rng = np.random.default_rng(seed)
        analysis = analyse(rng.normal(size=SAMPLES), rng.normal(size=SAMPLES))
        outside += analysis.worst_autocorrelation > analysis.band
    assert 0.12 < outside / RUNS < 0.35


def test_the_summary_is_what_a_models_file_records():
    rng = np.random.default_rng(2)
    analysis = analyse(rng.normal(size=SAMPLES), rng.normal(size=SAMPLES))
    summary = analysis.summary().to_document()
    assert set(summary) == {'whiteness_passed', 'cross_correlation_passed', 'whiteness_p',
                            'cross_correlation_p', 'worst_autocorrelation',
                            'worst_cross_correlation'}
    assert summary['worst_autocorrelation'] == pytest.approx(
        np.max(np.abs(analysis.autocorrelation)))
    assert analysis.verdicts().startswith('white (p ')
