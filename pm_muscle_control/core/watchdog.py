"""The controller's measurement watchdog, as a pure counter (no ROS).

Every control period the controller asks :meth:`Watchdog.tick` whether to vent: it trips when
``periods`` periods in a row passed without a fresh measurement (:meth:`Watchdog.feed`), and
clears at the next one.  The node vents the valve while it is tripped.
"""

from pm_muscle_sim.model.checks import check_number


class Watchdog:
    """Trips after ``periods`` control periods in a row without a measurement."""

    def __init__(self, periods: int) -> None:
        """Watch for ``periods`` (an integer >= 1) missed periods."""
        self.periods = check_number('watchdog periods', periods, low=1, integer=True)
        self.missed = 0
        self._fresh = False

    def feed(self) -> None:
        """Note a fresh measurement: the next tick clears the count."""
        self._fresh = True

    def tick(self) -> bool:
        """End a control period; return True if the watchdog is tripped."""
        self.missed = 0 if self._fresh else self.missed + 1
        self._fresh = False
        return self.tripped

    @property
    def tripped(self) -> bool:
        """Whether ``periods`` periods in a row passed without a measurement."""
        return self.missed >= self.periods
