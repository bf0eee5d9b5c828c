"""Tests of the delay and order searches (pm_muscle_ident.core.selection)."""

import numpy as np
import pytest
import scipy.signal

from pm_muscle_ident.core import selection
from pm_muscle_ident.core.errors import FitError
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.selection import estimate_delay

TS = 0.01


def delayed_plant(samples, nk, seed=0, clock_period=20):
    """Return (u [V], y [m]) of a first-order plant whose input acts ``nk`` samples later."""
    u = prbs(samples, clock_period=clock_period, levels=(0.0, 10.0), seed=3)
    x = scipy.signal.lfilter([0.0] * nk + [1.5e-4], [1.0, -0.97], u)
    e = np.random.default_rng(seed).normal(0.0, 2e-5, samples)
    return u, x + scipy.signal.lfilter([1.0, -0.5], [1.0, -0.97], e)


@pytest.mark.parametrize('structure', ['armax', 'oe'])
def test_a_delay_beyond_the_first_search_is_found_by_widening_it(structure):
    # 0.3 s: nk = 31, past the 1-20 searched first, where the loss is still falling.
    u, y = delayed_plant(6000, 31)
    estimate = estimate_delay(u, y, TS, structure)
    assert estimate.delay == 31
    assert len(estimate.losses) == 40 and estimate.consistent == (31,)


def test_a_loss_still_falling_at_the_longest_delay_the_record_allows_is_an_error(monkeypatch):
    # A loss that falls with every delay: the search widens to a quarter of the 4200
    # estimation samples, then says the delay may be longer.
    u, y = delayed_plant(6000, 4)
    searched = []

    def falling(structure, ue, ye, order, nk, theta, common):
        searched.append(nk)
        return 1.0 / nk
    monkeypatch.setattr(selection, '_profile_loss', falling)
    with pytest.raises(FitError, match=r'smallest loss of the delay search is at its last '
                                       r'delay, nk = 1050 \(10\.5 s\), the longest this record '
                                       'allows'):
        estimate_delay(u, y, TS)
    assert max(searched) == 1050 and 20 in searched and 640 in searched


def test_a_delay_inside_the_first_search_searches_no_further():
    u, y = delayed_plant(6000, 4)
    estimate = estimate_delay(u, y, TS)
    assert estimate.delay == 4 and len(estimate.losses) == 20
