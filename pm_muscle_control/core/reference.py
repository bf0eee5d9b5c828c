"""Reference generators for the controller: step, square and sine waves (no ROS)."""

import math

from pm_muscle_sim.model.checks import check_number

MODES = ('topic', 'step', 'square', 'sine')
REFERENCE_RANGE_M = (0.0, 0.1)
"""The references a controller accepts by default [m]: the muscle's stroke, with margin."""


class ReferenceGenerator:
    """r(t) [m] for t [s] since the controller started.

    ``step``: ``offset`` before ``start``, ``offset + amplitude`` from ``start`` on.
    ``square``: ``offset ± amplitude``, high for the first half of each ``period`` after
    ``start``.  ``sine``: ``offset + amplitude·sin(2π(t − start)/period)`` after ``start``.
    Before ``start`` every wave holds ``offset``.
    """

    def __init__(self, mode: str, amplitude: float, offset: float, period: float,
                 start: float) -> None:
        """Check and keep the wave's parameters."""
        if mode not in MODES[1:]:
            raise ValueError(f'mode must be one of {MODES[1:]}, got {mode!r}')
        self.mode = mode
        self.amplitude = check_number('amplitude', amplitude)
        self.offset = check_number('offset', offset)
        self.period = check_number('period', period, above=0.0)
        self.start = check_number('start', start)

    @property
    def extremes(self) -> tuple[float, float]:
        """Return (lowest, highest) reference of the wave [m]."""
        if self.mode == 'step':
            values = (self.offset, self.offset + self.amplitude)
        else:
            values = (self.offset - self.amplitude, self.offset + self.amplitude)
        return min(values), max(values)

    def __call__(self, t: float) -> float:
        """Return the reference at time ``t`` [s]."""
        if t < self.start:
            return self.offset
        if self.mode == 'step':
            return self.offset + self.amplitude
        phase = ((t - self.start) / self.period) % 1.0
        if self.mode == 'square':
            return self.offset + (self.amplitude if phase < 0.5 else -self.amplitude)
        return self.offset + self.amplitude * math.sin(2.0 * math.pi * phase)
