"""Figures of a recorded step response (pure; no ROS)."""

import dataclasses
import math

import numpy as np
import numpy.typing as npt


@dataclasses.dataclass(frozen=True)
class StepMetrics:
    """Figures of a step response, in the units of the samples.

    Attributes
    ----------
    initial, final:
        Output before the step and the mean over the last 5 % of the record.
    rise_time:
        Time from 10 % to 90 % of the change, NaN if it is never reached.
    settling_time:
        Time after the step after which the output stays within ``band`` of ``final``.
    overshoot:
        Largest excursion beyond ``final``, as a fraction of the change.

    """

    initial: float
    final: float
    rise_time: float
    settling_time: float
    overshoot: float


def step_metrics(time: npt.ArrayLike, output: npt.ArrayLike, step_time: float,
                 band: float) -> StepMetrics:
    """Return the :class:`StepMetrics` of ``output`` sampled at ``time``, stepped at ``step_time``.

    ``band`` is the half-width of the settling band, in the output's unit.
    """
    time = np.asarray(time, dtype=float)
    output = np.asarray(output, dtype=float)
    if time.shape != output.shape or time.ndim != 1 or time.size < 20:
        raise ValueError('time and output must be 1-D arrays of the same length (>= 20)')
    before = output[time < step_time]
    after_mask = time >= step_time
    if before.size == 0 or not after_mask.any():
        raise ValueError('the record must contain samples before and after the step')
    initial = float(before[-1])
    tail = output[-max(1, output.size // 20):]
    final = float(np.mean(tail))
    t_after, y_after = time[after_mask], output[after_mask]
    change = final - initial
    sign = 1.0 if change >= 0 else -1.0

    def crossing(fraction: float) -> float:
        reached = np.nonzero(sign * (y_after - initial) >= fraction * abs(change))[0]
        return float(t_after[reached[0]]) if reached.size else math.nan

    rise_time = crossing(0.9) - crossing(0.1) if change else math.nan
    outside = np.nonzero(np.abs(y_after - final) > band)[0]
    if outside.size == 0:
        settling_time = 0.0
    elif outside[-1] + 1 < t_after.size:
        settling_time = float(t_after[outside[-1] + 1] - step_time)
    else:
        settling_time = math.nan
    overshoot = (float(max(0.0, np.max(sign * (y_after - final))) / abs(change))
                 if change else 0.0)
    return StepMetrics(initial, final, float(rise_time), settling_time, overshoot)
