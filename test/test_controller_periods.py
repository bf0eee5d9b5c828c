"""The controller node's control periods, from the measurements' stamps."""


import numpy as np
import pytest

from helpers import in_process_controller, integrated, INTEGRATOR


def test_a_burst_of_measurements_advances_the_law_once_a_period(ros):
    # 10 kHz for 0.1 s: the law runs on the first measurement of each of its 11 periods, as
    # many as 0.1 s of a 100 Hz sensor, so the integrator adds 0.1 V/s × 0.1 s; not 1000 runs.
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    for k in range(1000):
        node._on_state(joint_state(5_000_000_000 + k * 100_000, 0.0))
    assert node._counts['ticks'] == 11
    assert node._counts['dropped_measurements'] == 989
    assert node._counts['skipped_periods'] == 0
    assert node._output == pytest.approx(integrated(node, 11), rel=1e-12)
    assert integrated(node, 11) < 0.0115 < 0.5 < integrated(node, 1000)


def test_periods_without_a_measurement_hold_its_input_or_restart_the_law(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    for k in (0, 1, 3):              # period 2 skipped: the law runs it on the held input
        node._on_state(joint_state(k * 10_000_000, 0.0))
    assert node._counts['skipped_periods'] == 1 and node._counts['ticks'] == 3
    assert node._output == pytest.approx(integrated(node, 4), rel=1e-12)
    before = node._output
    node._on_state(joint_state(8 * 10_000_000, 0.0))     # four skipped: the watchdog's three
    assert node._counts['skipped_periods'] == 5 and node._counts['ticks'] == 4
    # The stale law starts again from its output, bumplessly, and integrates on from there.
    assert node._output == pytest.approx(before, rel=1e-12)
    node._on_state(joint_state(9 * 10_000_000, 0.0))
    step = integrated(node, 3) - integrated(node, 2)
    assert node._output == pytest.approx(before + step, rel=1e-9)
    # Exactly the watchdog's three skipped is already as long a gap: a restart, not a hold.
    before = node._output
    node._on_state(joint_state(13 * 10_000_000, 0.0))
    assert node._counts['skipped_periods'] == 8
    assert node._output == pytest.approx(before, rel=1e-12)


def test_time_back_at_zero_restarts_the_reference_with_a_warning(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **dict(INTEGRATOR, **{
        'reference.mode': 'square', 'reference.offset_m': 0.02, 'reference.amplitude_m': 0.005,
        'reference.period_s': 2.0}))
    for k in range(150):             # 1.5 s: the square wave's low half
        node._on_state(joint_state(10_000_000_000 + k * 10_000_000, 0.02))
    assert node._reference == 0.015
    node._on_state(joint_state(0, 0.02))                  # /clock restarted at 0
    assert node._counts['time_jumps'] == 1 and node._reference == 0.025
    # On the timer the node clock is the period's time: back at 0 there too.
    timed = in_process_controller(ros, **{'use_sim_time': True, 'reference.mode': 'step'})
    timed._start_ns = 5_000_000_000
    timed._current_reference()
    assert timed._counts['time_jumps'] == 1 and timed._start_ns == 0


def test_unstamped_measurements_are_timed_by_their_arrival(ros):
    # A DAQ that leaves the header empty: the node clock at arrival times the periods.
    from helpers import joint_state

    class Clock:
        ns = 0

        def now(self):
            return type('Now', (), {'nanoseconds': Clock.ns})()
    node = in_process_controller(ros, **INTEGRATOR)
    node.get_clock = Clock
    for arrival in (1000, 1004, 1010, 1011, 1020, 1040):    # ms: 4 and 11 in periods that ran
        Clock.ns = arrival * 1_000_000
        node._on_state(joint_state(0, 0.0))
    assert node._counts['unstamped_measurements'] == 6
    assert node._counts['ticks'] == 4 and node._counts['dropped_measurements'] == 2
    assert node._counts['skipped_periods'] == 1      # nothing arrived at 1030 ms
    # A stamp of 0 while the clock is in its first period (a simulation's start) is a stamp.
    fresh = in_process_controller(ros, **INTEGRATOR)
    fresh.get_clock = Clock
    Clock.ns = 0
    fresh._on_state(joint_state(0, 0.0))
    Clock.ns = 3_000_000                  # the next measurement, stamped 10 ms, comes early
    fresh._on_state(joint_state(10_000_000, 0.0))
    assert fresh._counts['unstamped_measurements'] == 0 and fresh._counts['ticks'] == 2


def test_shuffled_stamps_in_a_burst_are_late_and_never_restart_the_reference(ros):
    # Four periods at a time come out of order: each period runs the law once, the stragglers
    # are counted late, and nothing is a jump back in time.
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    stamps = np.arange(400) * 10_000_000 + 5_000_000_000
    rng = np.random.default_rng(2)
    for start in range(0, 400, 4):
        rng.shuffle(stamps[start:start + 4])
    for stamp in stamps:
        node._on_state(joint_state(int(stamp), 0.0))
    ticks, late = node._counts['ticks'], node._counts['late_measurements']
    assert node._counts['time_jumps'] == 0 and ticks + late == 400 and late > 100
    assert node._counts['dropped_measurements'] == 0
    # Never more than 4 s of integration in 4 s of stamps (each restart made it 1.65 s a
    # second); a skip as long as the watchdog's restarts the law from its output, so less.
    assert integrated(node, ticks) * (1 - 1e-9) <= node._output
    assert node._output <= integrated(node, 400) * (1 + 1e-9)
