"""The empirical frequency response (``spa``) and its band, against known truth."""

import dataclasses
import math

import numpy as np
import pytest
import scipy.signal
import scipy.stats

from helpers import (closed_loop_record, CLOSED_LOOP_TRUTH as TRUTH,
                     CLOSED_LOOP_TS as TS)
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.region import Estimate
from pm_muscle_ident.core.spectral import check_model, default_lags, spa

PLANT = Estimate((TRUTH[0],), (TRUTH[1],), np.eye(2), TS)
OMEGA = np.logspace(math.log10(0.27), math.log10(27.0), 40)


def open_loop_record(seed, samples=12000):
    rng = np.random.default_rng(seed)
    u = prbs(samples, clock_period=50, levels=(0.0, 10.0), seed=1 + seed % 7)
    noise = scipy.signal.lfilter([1.0, 0.5], [1.0, -0.9], rng.normal(0.0, 2e-5, samples))
    return u, scipy.signal.lfilter([0.0, TRUTH[1]], [1.0, TRUTH[0]], u) + noise


def first_order(b_cm, a):
    pole = -math.exp(-a * TS)
    return Estimate((pole,), (b_cm * 1e-2 / a * (1.0 + pole),), np.eye(2), TS)


def test_the_band_holds_the_truth_and_refuses_a_wrong_pole():
    inside = 0
    for seed in range(10):
        estimate = spa(*open_loop_record(seed), TS, OMEGA)
        resolved = OMEGA >= estimate.resolved_from
        inside += not estimate.outside(PLANT.response(OMEGA))[resolved].any()
        wrong = estimate.outside(first_order(2 * 0.1439, 2 * 0.326).response(OMEGA))
        assert wrong[resolved].mean() > 0.5
    assert inside == 10


def test_in_closed_loop_the_reference_is_the_instrument():
    # Φyu/Φu is biased by the feedback; Φyr/Φur is not
    for law in ('pid', 'hinf'):
        u, y, r = closed_loop_record(law, 0, samples=12000)
        with_reference = spa(u, y, TS, OMEGA, reference=r)
        resolved = OMEGA >= with_reference.resolved_from
        assert with_reference.instrument == 'reference'
        assert not with_reference.outside(PLANT.response(OMEGA))[resolved].any()
        direct = spa(u, y, TS, OMEGA)
        error = np.abs(direct.response - PLANT.response(OMEGA))[resolved]
        assert error.max() > np.abs(with_reference.response
                                    - PLANT.response(OMEGA))[resolved].max()


@pytest.mark.parametrize('law', [None, 'hinf'])
def test_the_variance_is_the_spread_of_the_estimates(law):
    # E|Ĝ − G|² = Var Ĝ asymptotically; on these records the band is conservative: the
    # smoothing inflates Φv where G varies over the window, and the measured ratio is
    # 0.52 (open loop) and 0.59 (closed loop, the reference as instrument), so the band is
    # about 1.3 times as wide as the spread, never narrower
    ratios = []
    omega = np.logspace(math.log10(2.0), math.log10(20.0), 12)
    for seed in range(8):
        if law is None:
            u, y = open_loop_record(seed)
            estimate = spa(u, y, TS, omega)
        else:
            u, y, r = closed_loop_record(law, seed, samples=12000)
            estimate = spa(u, y, TS, omega, reference=r)
        error = np.abs(estimate.response - PLANT.response(omega)) ** 2
        ratios.append(error / estimate.variance)
    assert 0.4 < float(np.mean(ratios)) < 1.0


def test_the_check_is_centred_on_the_crossover_and_flags_a_wrong_model():
    u, y = open_loop_record(3)

    def loop(model):
        return lambda omega: 49.86 / (1j * omega) * 100.0 * model.response(omega)
    right = check_model(u, y, TS, PLANT.response, loop(PLANT))
    # |49.86·b/(jω(jω + a))| = 1 with b, a of Table 1's 4 kg, 5 bar
    k = 49.86 * 0.1439
    crossover = math.sqrt((-0.326 ** 2 + math.sqrt(0.326 ** 4 + 4 * k * k)) / 2)
    assert right.crossover == pytest.approx(crossover, rel=2e-3)
    assert right.checked[0] == pytest.approx(max(right.crossover / 10,
                                                 right.estimate.resolved_from))
    assert right.checked[1] == pytest.approx(10 * right.crossover)
    assert not right.flagged
    wrong = first_order(1.5 * 0.1439, 0.326)
    flagged = check_model(u, y, TS, wrong.response, loop(wrong))
    assert flagged.flagged and len(flagged.outside) > 10


def test_the_default_window_resolves_the_lowest_frequency_asked_for():
    assert default_lags(12000, TS) == 30                      # spa's min(N/10, 30)
    assert default_lags(12000, TS, 10.0) == math.ceil(4 * math.pi / 0.1)
    assert default_lags(12000, TS, 0.01) == 1200              # at most N/10


@pytest.mark.parametrize('change, message', [
    (lambda u, y: (u[:-1], y), 'of one length'),
    (lambda u, y: (np.r_[u[:-1], np.nan], y), 'NaN'),
    (lambda u, y: (u[:10], y[:10]), 'too few'),
    (lambda u, y: (np.ones_like(u), y), 'constant'),
])
def test_unusable_records_are_refused(change, message):
    with pytest.raises(ValueError, match=message):
        spa(*change(*open_loop_record(0, 2000)), TS, OMEGA)


FAST = 30.0
"""A plant 30 times Table 1's gain: under the paper's W1 its loop crosses over at 14.6 rad/s
and the check reaches 146 rad/s, where the hold's lag is large (as the issue's records)."""
FAST_PLANT = Estimate((TRUTH[0],), (FAST * TRUTH[1],), np.eye(2), TS)


def fast_record(seed, samples=12000):
    rng = np.random.default_rng(seed)
    u = prbs(samples, clock_period=10, levels=(0.0, 10.0), seed=1 + seed % 7)
    noise = scipy.signal.lfilter([1.0, 0.5], [1.0, -0.9], rng.normal(0.0, 2e-5, samples))
    return u, scipy.signal.lfilter([0.0, FAST * TRUTH[1]], [1.0, TRUTH[0]], u) + noise


def fast_discrete(omega):
    """Return the fast plant's sampled response, b1·z⁻¹/(1 + f1·z⁻¹): what spa estimates."""
    shift = np.exp(-1j * np.asarray(omega) * TS)
    return FAST * TRUTH[1] * shift / (1.0 + TRUTH[0] * shift)


def fast_loop(omega):
    return 49.86 / (1j * omega) * 100.0 * FAST_PLANT.response(omega)


def test_the_check_flags_the_true_model_in_at_most_1_percent_of_records():
    # 200 seeded records of a known plant: a 1 % test flags at most 8 of them (the binomial
    # limit at a 1e-3 tail; Bonferroni's simultaneous band is conservative, so only the upper
    # limit holds it).  The pointwise 99 % band over the ~50 frequencies checked flags the
    # truth in about 45 % of them, and held against the continuous response (which spa does
    # not estimate) in about 60 %.
    records = 200
    flagged = pointwise = old = 0
    for seed in range(records):
        u, y = fast_record(seed)
        check = check_model(u, y, TS, fast_discrete, fast_loop)
        low, high = check.checked
        assert (low, high) == pytest.approx((1.467, 146.7), rel=1e-3)
        inside = (check.estimate.omega >= low) & (check.estimate.omega <= high)
        assert check.estimate.level == pytest.approx(1.0 - 0.01 / inside.sum())   # Bonferroni
        flagged += check.flagged
        band = dataclasses.replace(check.estimate, level=0.99)
        pointwise += bool(band.outside(check.model)[inside].any())
        old += bool(band.outside(FAST_PLANT.response(band.omega))[inside].any())
    assert flagged <= scipy.stats.binom.isf(1e-3, records, 0.01), flagged
    assert pointwise > records // 4 and old > pointwise, (pointwise, old)


def test_a_fit_of_the_true_plant_passes_and_a_wrong_gain_does_not():
    # On these noisy records the simultaneous band is about ±60 % of |G| wide: a gain 1.6
    # times the fit's is refused every time.
    from pm_muscle_ident.core.fit import fit_pem
    passed = caught = 0
    for seed in range(20):
        u, y = fast_record(seed)
        result = fit_pem(u, y, TS, structure='bj')
        passed += not check_model(u, y, TS, result.discrete_response, fast_loop).flagged
        caught += check_model(u, y, TS, lambda w: 1.6 * result.discrete_response(w),
                              fast_loop).flagged
    assert passed >= 19 and caught >= 18, (passed, caught)
