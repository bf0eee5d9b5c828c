"""The watchdog of the controller: its trips and its clearing."""


import pytest

from pm_muscle_control.core.watchdog import Watchdog


def test_watchdog_trips_after_its_periods_and_clears_at_the_next_measurement():
    watchdog = Watchdog(3)
    watchdog.feed()
    # The period that consumes the measurement, then three without one: tripped at the third.
    assert [watchdog.tick() for _ in range(6)] == [False, False, False, True, True, True]
    watchdog.feed()
    assert not watchdog.tick() and watchdog.missed == 0
    assert [watchdog.tick() for _ in range(3)] == [False, False, True]
    with pytest.raises(ValueError, match='watchdog periods'):
        Watchdog(0)
