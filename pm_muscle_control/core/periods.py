"""Control periods on the measurements' stamps: which measurement runs the law (no ROS).

A controller triggered by its measurements must still advance its law once per control
period: a sensor that publishes faster than the controller's rate (a 1 kHz DAQ before a
100 Hz law), or a burst of queued messages, would otherwise run an integrator many times a
period and wind it up.  :class:`StampedPeriods` numbers the periods on the grid of the first
stamp, each stamp in the period nearest to it, so that a jitter under a quarter of a period
(against a first stamp that may have jittered as much) moves no stamp into a neighbour's
period, and admits the first measurement of each period:

* a measurement in the period that ran last is **dropped** (and counted);
* a measurement of a period before it is **late** (shuffled stamps within a burst): dropped
  too, and counted apart, so that the law never runs twice over the same time;
* a measurement after periods that had none reports how many were **skipped**, so that the
  caller holds the law's input over them as the watchdog does;
* a stamp further back than the watchdog's span (``jump_periods`` periods) before the last
  one is a **jump back** in time (a simulator's ``/clock`` restarting at 0): the numbering
  restarts there and the caller restarts its reference.
"""

import dataclasses
from typing import Optional


@dataclasses.dataclass(frozen=True)
class Admission:
    """What to do with one measurement.

    ``run``: whether it runs the law (the first of its period); ``skipped``: periods without
    a measurement just before it; ``jumped_back_ns``: how far the stamps went back (0 if
    they did not; the numbering then restarted at this measurement); ``late``: a stamp of
    a period before the last one run, dropped.
    """

    run: bool
    skipped: int = 0
    jumped_back_ns: int = 0
    late: bool = False


class StampedPeriods:
    """Number the control periods of stamped measurements; admit one measurement a period."""

    def __init__(self, period_ns: int, jump_periods: int) -> None:
        """Use periods of ``period_ns`` (positive integer nanoseconds).

        A stamp more than ``jump_periods`` periods (a positive integer: the watchdog's) before
        the last one restarts the numbering; a nearer one is late.
        """
        if not (isinstance(period_ns, int) and period_ns > 0):
            raise ValueError(f'the period must be a positive number of ns, got {period_ns!r}')
        if not (isinstance(jump_periods, int) and jump_periods > 0):
            raise ValueError('a jump back must be a positive number of periods, got '
                             f'{jump_periods!r}')
        self.period_ns = period_ns
        self.jump_ns = jump_periods * period_ns
        self.restart()

    def restart(self) -> None:
        """Forget the periods: the next measurement is the first of a new numbering."""
        self._origin: Optional[int] = None
        self._last_period = 0
        self._last_stamp: Optional[int] = None

    def admit(self, stamp_ns: int) -> Admission:
        """Return the :class:`Admission` of a measurement stamped ``stamp_ns`` (integer ns)."""
        jumped = 0
        if self._last_stamp is not None and stamp_ns < self._last_stamp - self.jump_ns:
            jumped = self._last_stamp - stamp_ns
            self.restart()
        if self._origin is None:
            self._origin, self._last_period, self._last_stamp = stamp_ns, 0, stamp_ns
            return Admission(True, 0, jumped)
        period = (stamp_ns - self._origin + self.period_ns // 2) // self.period_ns
        if period <= self._last_period:
            return Admission(False, late=period < self._last_period)
        skipped = period - self._last_period - 1
        self._last_period, self._last_stamp = period, stamp_ns
        return Admission(True, skipped)
