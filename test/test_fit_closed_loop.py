"""Direct prediction-error fits of closed-loop records, against a known linear plant."""

import numpy as np
import pytest

from helpers import (closed_loop_record, CLOSED_LOOP_TRUTH as TRUTH,
                     CLOSED_LOOP_TS as TS)
from pm_muscle_ident.core.fit import fit_pem
from pm_muscle_ident.core.predictors import closed_loop_bias

Z99 = 2.58
SEEDS = range(12)


@pytest.mark.parametrize('law', ['pid', 'hinf'])
def test_bj_fits_closed_loop_records_within_the_sigma_they_report(law):
    inside, normalized = 0, []
    for seed in SEEDS:
        u, y, _ = closed_loop_record(law, seed)
        result = fit_pem(u, y, TS, structure='bj', feedback=True)
        sigma = np.sqrt(np.diag(result.covariance))
        normalized.append((result.plant_parameters - TRUTH) / sigma)
        inside += bool(np.all(np.abs(normalized[-1]) <= Z99))
        assert result.feedback and result.residuals.cross_lags[0] == 1
    assert inside >= len(SEEDS) - 1
    # the reported σ is the estimates' spread (within the spread of a 12-sample estimate)
    assert np.all(np.std(normalized, axis=0) < 1.5)


@pytest.mark.parametrize('law', ['pid', 'hinf'])
def test_oe_is_biased_in_closed_loop_and_says_so(law):
    normalized = []
    for seed in SEEDS:
        u, y, _ = closed_loop_record(law, seed)
        result = fit_pem(u, y, TS, structure='oe', feedback=True)
        normalized.append((result.plant_parameters - TRUTH)
                          / np.sqrt(np.diag(result.covariance)))
    # its errors are several of its own σ: the feedback correlates u with the noise
    assert np.max(np.std(normalized, axis=0)) > 2.0
    assert 'biased on closed-loop records' in closed_loop_bias('oe')
    assert closed_loop_bias('bj') == closed_loop_bias('armax') == ''


def test_closed_loop_residuals_are_tested_at_the_lags_where_u_precedes_them():
    u, y, _ = closed_loop_record('hinf', 0)
    closed = fit_pem(u, y, TS, structure='bj', feedback=True).residuals
    as_open = fit_pem(u, y, TS, structure='bj').residuals
    assert closed.cross_correlation_passed
    assert closed.cross_lags == tuple(range(1, 26))
    assert closed.cross_correlation.size == 25 and as_open.cross_correlation.size == 51
    # the lags tested are those of the open-loop reading from 1 on
    np.testing.assert_allclose(closed.cross_correlation, as_open.cross_correlation[26:])
