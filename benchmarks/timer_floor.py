"""The peers of the controller's tick jitter: a bare 100 Hz loop, as precise as this OS allows.

``timer_floor.py KIND SECONDS`` runs a 100 Hz loop for SECONDS with the controller's real-time
option (SCHED_FIFO 80 and locked memory, :mod:`pm_muscle_ident.ros.realtime`) and prints, as
JSON, the p99 of |tick period − 10 ms| over each second and what the OS granted.  KIND is
``sleep`` (``time.sleep`` to each deadline: no ROS at all, the platform's floor) or ``rclpy``
(a timer of a bare node spun by the SingleThreadedExecutor, as the controller's).  The
controller's jitter beside them says how much of it is the platform's.
"""

import json
import sys
import time

import numpy as np

from pm_muscle_ident.ros import realtime

PERIOD_S = 0.01


def per_second_p99(ticks):
    periods = np.diff(np.asarray(ticks))
    per_second = int(round(1.0 / PERIOD_S))
    return [float(np.percentile(np.abs(periods[i:i + per_second] - PERIOD_S), 99))
            for i in range(0, periods.size - per_second + 1, per_second)]


def sleep_loop(seconds):
    status = realtime.enable_realtime(80)
    ticks = []
    deadline = time.monotonic()
    end = deadline + seconds
    while deadline < end:
        deadline += PERIOD_S
        remaining = deadline - time.monotonic()
        if remaining > 0.0:
            time.sleep(remaining)
        ticks.append(time.perf_counter())
    return ticks, status


def rclpy_loop(seconds):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    rclpy.init()
    node = rclpy.create_node('bench_timer_floor', start_parameter_services=False)
    status = realtime.enable_realtime(80)      # after the node, as the controller does
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    ticks = []
    node.create_timer(PERIOD_S, lambda: ticks.append(time.perf_counter()))
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.1)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()
    return ticks, status


if __name__ == '__main__':
    kind, seconds = sys.argv[1], float(sys.argv[2])
    ticks, status = {'sleep': sleep_loop, 'rclpy': rclpy_loop}[kind](seconds)
    print(json.dumps({'p99': per_second_p99(ticks)[1:], 'granted': str(status)}))
