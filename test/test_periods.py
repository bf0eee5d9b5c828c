"""Control periods on the measurements' stamps: one admitted a period, skips, jumps back."""

import numpy as np
import pytest

from pm_muscle_control.core.periods import StampedPeriods

PERIOD = 10_000_000
SPAN = 5
"""The watchdog's span: periods back beyond which a stamp is a jump."""


def admitted(periods, stamps):
    return [periods.admit(stamp) for stamp in stamps]


def test_a_burst_runs_the_law_once_a_period_of_its_stamps():
    # 10 kHz for 0.1 s: the periods 0, 10, ..., 100 ms (to the nearest) each run once.
    results = admitted(StampedPeriods(PERIOD, SPAN), [k * 100_000 for k in range(1000)])
    runs = [k for k, result in enumerate(results) if result.run]
    assert runs == [0] + [100 * p - 50 for p in range(1, 10)] + [950]
    assert not any(result.skipped or result.jumped_back_ns for result in results)


@pytest.mark.parametrize('seed', range(5))
def test_jitter_neither_drops_nor_skips(seed):
    # Under a quarter of a period, the first stamp's included.
    rng = np.random.default_rng(seed)
    jitter = rng.uniform(-0.249, 0.249, 1000) * PERIOD
    stamps = [1_000_000_000 + k * PERIOD + int(j) for k, j in enumerate(jitter)]
    results = admitted(StampedPeriods(PERIOD, SPAN), stamps)
    assert all(result.run and not result.skipped for result in results)
    beyond = StampedPeriods(PERIOD, SPAN)       # 0.6 of a period early: a neighbour's
    admitted(beyond, [k * PERIOD for k in range(10)])
    assert not beyond.admit(10 * PERIOD - int(0.6 * PERIOD)).run


def test_periods_without_a_measurement_are_counted_as_skipped():
    results = admitted(StampedPeriods(PERIOD, SPAN), [0, PERIOD, 4 * PERIOD, 5 * PERIOD])
    assert [result.skipped for result in results] == [0, 0, 2, 0]
    assert all(result.run for result in results)


def test_a_stamp_more_than_a_period_back_restarts_the_numbering():
    periods = StampedPeriods(PERIOD, SPAN)
    admitted(periods, [5 * PERIOD + k * PERIOD for k in range(100)])
    back = periods.admit(0)          # a simulator's /clock restarting at 0
    assert back.run and back.jumped_back_ns == 104 * PERIOD and back.skipped == 0
    assert [r.run for r in admitted(periods, [PERIOD // 3, PERIOD, 2 * PERIOD])] == \
        [False, True, True]


def test_a_stamp_back_by_just_over_the_watchdogs_span_is_a_jump():
    periods = StampedPeriods(PERIOD, SPAN)
    admitted(periods, [k * PERIOD for k in range(10)])
    back = periods.admit(4 * PERIOD - 1)         # the span and a nanosecond back
    assert back.run and back.jumped_back_ns == SPAN * PERIOD + 1


def test_a_stamp_back_by_less_than_a_period_is_dropped_not_a_jump():
    periods = StampedPeriods(PERIOD, SPAN)
    admitted(periods, [0, PERIOD, 2 * PERIOD])
    late = periods.admit(2 * PERIOD - PERIOD // 2)
    assert not late.run and late.jumped_back_ns == 0
    assert periods.admit(3 * PERIOD).run


def test_shuffled_stamps_within_the_span_are_late_and_never_rerun_the_law():
    # A burst whose stamps come out of order: each period runs once, the stragglers of
    # periods already run are late, and nothing restarts.
    rng = np.random.default_rng(1)
    stamps = np.arange(1000) * PERIOD
    for start in range(0, 1000, 4):
        rng.shuffle(stamps[start:start + 4])
    results = admitted(StampedPeriods(PERIOD, SPAN), stamps.tolist())
    assert not any(result.jumped_back_ns for result in results)
    ran = [stamp for stamp, result in zip(stamps, results) if result.run]
    assert ran == sorted(ran) and len(set(ran)) == len(ran)
    assert sum(result.late for result in results) == 1000 - len(ran) > 200
    assert all(result.late == (not result.run) for result in results)


@pytest.mark.parametrize('jump_periods', [0, 1.5, None])
def test_the_jump_back_must_be_a_positive_number_of_periods(jump_periods):
    with pytest.raises(ValueError, match='positive number of periods'):
        StampedPeriods(PERIOD, jump_periods)


@pytest.mark.parametrize('period', [0, -1, 0.01, 1e7])
def test_the_period_must_be_a_positive_integer_of_ns(period):
    with pytest.raises(ValueError, match='positive number of ns'):
        StampedPeriods(period, SPAN)
