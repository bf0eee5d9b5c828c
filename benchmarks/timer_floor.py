"""The peers of the controller's tick jitter: a bare 100 Hz loop, as precise as this OS allows.

``timer_floor.py KIND SECONDS`` runs a 100 Hz loop for SECONDS with the controller's real-time
option (SCHED_FIFO 80 and locked memory, :mod:`pm_muscle_control.ros.realtime`) and prints, as
JSON, the p99 of |tick period − 10 ms| over each second, the hypervisor's steal in each of
those seconds (:func:`steal_seconds`) and what the OS granted.  KIND is
``sleep`` (``time.sleep`` to each deadline: no ROS at all, the platform's floor) or ``rclpy``
(a timer of a bare node spun by the SingleThreadedExecutor, as the controller's).  The
controller's jitter beside them says how much of it is the platform's.
"""

import json
import os
import sys
import time

import numpy as np

from pm_muscle_control.ros import realtime

PERIOD_S = 0.01
TICKS_PER_SECOND = int(round(1.0 / PERIOD_S))
_CLOCK_TICK_S = 1.0 / os.sysconf('SC_CLK_TCK')


def steal_seconds():
    """Return the CPU time the hypervisor has taken from this guest so far [s], or None.

    The eighth field of /proc/stat's ``cpu`` line (all CPUs), in clock ticks: time when a
    virtual CPU had work but the host ran something else.  No priority inside the guest
    prevents it, so a loop's late ticks that coincide with it are the platform's.
    """
    try:
        with open('/proc/stat') as handle:
            fields = handle.readline().split()
        return int(fields[8]) * _CLOCK_TICK_S
    except (OSError, IndexError, ValueError):
        return None


def per_second_p99(ticks):
    periods = np.diff(np.asarray(ticks))
    per_second = TICKS_PER_SECOND
    return [float(np.percentile(np.abs(periods[i:i + per_second] - PERIOD_S), 99))
            for i in range(0, periods.size - per_second + 1, per_second)]


def per_second_steal(samples):
    """Return the steal [s] in each window of :func:`per_second_p99` (None if unreadable)."""
    if any(sample is None for sample in samples):
        return [None] * max(len(samples) - 1, 0)
    return [after - before for before, after in zip(samples, samples[1:])]


def _tick(ticks, steal):
    ticks.append(time.perf_counter())
    if len(ticks) % TICKS_PER_SECOND == 1:      # at the first tick of each window
        steal.append(steal_seconds())


def sleep_loop(seconds):
    status = realtime.enable_realtime(80)
    ticks, steal = [], []
    deadline = time.monotonic()
    end = deadline + seconds
    while deadline < end:
        deadline += PERIOD_S
        remaining = deadline - time.monotonic()
        if remaining > 0.0:
            time.sleep(remaining)
        _tick(ticks, steal)
    return ticks, steal, status


def rclpy_loop(seconds):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    rclpy.init()
    node = rclpy.create_node('bench_timer_floor', start_parameter_services=False)
    status = realtime.enable_realtime(80)      # after the node, as the controller does
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    ticks, steal = [], []
    node.create_timer(PERIOD_S, lambda: _tick(ticks, steal))
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.1)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()
    return ticks, steal, status


if __name__ == '__main__':
    kind, seconds = sys.argv[1], float(sys.argv[2])
    ticks, steal, status = {'sleep': sleep_loop, 'rclpy': rclpy_loop}[kind](seconds)
    p99 = per_second_p99(ticks)
    print(json.dumps({'p99': p99[1:], 'steal': per_second_steal(steal)[1:len(p99)],
                      'granted': str(status)}))
