"""Several records of one system, one model (MATLAB's ``merge``), against a known truth.

Each record is 30 s at 100 Hz of y = 0.05·q⁻³/(1 − 0.95·q⁻¹)·u + v with coloured noise
v = (1 − 0.5·q⁻¹)/(1 − 0.95·q⁻¹)·e (the ARMAX truth), a 0–1 PRBS input of its own, its own
operating point and its own initial state: each starts from where an earlier input left it.
"""

import functools

import numpy as np
import pytest
import scipy.signal

from pm_muscle_ident.core.fit import fit_pem, FitError
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.selection import estimate_delay, fit_auto

TS = 0.01
F, B, DELAY = -0.95, 0.05, 3
TRUTH = np.array([F, B])
SAMPLES = 3000


def record(seed):
    """Return (u, y) of record ``seed``: its own input, offsets and starting state."""
    rng = np.random.default_rng(100 + seed)
    run_in = 500          # dropped: the record starts wherever this left the plant
    u = prbs(SAMPLES + run_in, clock_period=20, levels=(0.0, 1.0), seed=1 + seed % 7)
    u[:run_in] = rng.uniform(0.0, 1.0)
    x = scipy.signal.lfilter([0.0] * DELAY + [B], [1.0, F], u)
    v = scipy.signal.lfilter([1.0, -0.5], [1.0, F], rng.normal(0.0, 0.01, u.size))
    return u[run_in:] + 0.3 * seed, (x + v)[run_in:] + 0.05 * seed


def merged(count, structure='armax'):
    records = [record(seed) for seed in range(count)]
    return ([u for u, _ in records], [y for _, y in records])


@functools.cache
def spreads(structure):
    """Return {records: (estimate, σ)} of merges of 1, 4 and 16 records."""
    out = {}
    for count in (1, 4, 16):
        result = fit_pem(*merged(count), TS, structure=structure, delay=DELAY)
        assert result.records == count
        out[count] = (result.plant_parameters, np.sqrt(np.diag(result.covariance)))
    return out


@pytest.mark.parametrize('structure', ['armax', 'bj'])
def test_sigma_shrinks_as_one_over_the_root_of_the_records(structure):
    fits = spreads(structure)
    for count in (4, 16):
        ratio = fits[count][1] / fits[1][1]
        # σ ∝ 1/√(records) for records of one length: 1/2 and 1/4, up to the noise in each
        # record's own σ estimate
        assert np.all(np.abs(ratio * np.sqrt(count) - 1.0) < 0.25), (count, ratio)


@pytest.mark.parametrize('structure', ['armax', 'bj'])
def test_the_merged_estimate_is_within_its_sigma_of_the_truth(structure):
    for count, (estimate, sigma) in spreads(structure).items():
        assert np.all(np.abs(estimate - TRUTH) <= 3.0 * sigma), (count, estimate, sigma)


def test_each_record_keeps_its_own_initial_state_and_operating_point():
    # OE's initial states are the records' own: joined end to end as one record, the jumps
    # between them would be transients the fit bends to.
    us, ys = merged(4)
    result = fit_pem(us, ys, TS, structure='oe', delay=DELAY)
    joined = fit_pem(np.concatenate(us), np.concatenate(ys), TS, structure='oe', delay=DELAY)
    sigma = np.sqrt(np.diag(result.covariance))
    assert np.all(np.abs(result.plant_parameters - TRUTH) <= 4.0 * sigma)
    assert result.fit_percent > joined.fit_percent


def test_a_merge_is_one_record_when_it_holds_one():
    us, ys = merged(1)
    alone = fit_pem(us[0], ys[0], TS, delay=DELAY)
    listed = fit_pem(us, ys, TS, delay=DELAY)
    np.testing.assert_allclose(listed.plant_parameters, alone.plant_parameters, rtol=1e-12)
    np.testing.assert_allclose(listed.covariance, alone.covariance, rtol=1e-9)
    assert listed.fit_percent == pytest.approx(alone.fit_percent)


def test_the_delay_and_the_order_are_chosen_from_all_the_records():
    us, ys = merged(4)
    assert estimate_delay(us, ys, TS).delay == DELAY
    result, delay, orders = fit_auto(us, ys, TS, order='auto', delay='auto',
                                     criterion='bic')
    assert (result.order, result.delay, result.records) == (1, DELAY, 4)
    assert [candidate.order for candidate in orders] == [1, 2, 3]


@pytest.mark.parametrize('change, message', [
    (lambda us, ys: (us, ys[:-1]), '4 input records for 3 output records'),
    (lambda us, ys: (us[:-1] + [us[-1][:100]], ys[:-1] + [ys[-1][:100]]),
     'record 4: too short: 100 samples'),
    (lambda us, ys: (us[:-1] + [us[-1][:-1]], ys), 'record 4: u and y must be 1-D'),
    (lambda us, ys: (us, ys[:-1] + [np.r_[ys[-1][:-1], np.nan]]),
     'record 4: the data contain NaN'),
])
def test_a_bad_record_of_a_merge_is_named(change, message):
    with pytest.raises(FitError, match=message):
        fit_pem(*change(*merged(4)), TS)
