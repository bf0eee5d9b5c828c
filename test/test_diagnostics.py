"""The nodes' diagnostics helpers: the keys' status lookup and the throttled event lines."""

from pm_muscle_sim.ros.diagnostics import EventThrottle


def test_a_burst_of_events_is_one_line_a_second_with_its_count():
    now = [0.0]
    throttle = EventThrottle(period_s=1.0, clock=lambda: now[0])
    lines = []
    for k in range(250):                 # 100 events a second for 2.5 s
        now[0] = k * 0.01
        lines.append(throttle('no muscle_state'))
    printed = [(k * 0.01, line) for k, line in enumerate(lines) if line is not None]
    assert [t for t, _ in printed] == [0.0, 1.0, 2.0]
    assert printed[0][1] == 'no muscle_state'
    assert printed[1][1] == 'no muscle_state (100 times in the last 1.0 s)'
    assert printed[2][1] == 'no muscle_state (100 times in the last 1.0 s)'


def test_events_further_apart_than_the_period_are_each_a_line_without_a_count():
    now = [0.0]
    throttle = EventThrottle(period_s=1.0, clock=lambda: now[0])
    for t in (0.0, 1.5, 3.0):
        now[0] = t
        assert throttle('resumed') == 'resumed'
    now[0] = 3.5
    assert throttle('resumed') is None
    now[0] = 4.0
    assert throttle('resumed') == 'resumed (2 times in the last 1.0 s)'
