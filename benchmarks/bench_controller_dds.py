"""Benchmark: the controller node over DDS in real time at 100 Hz, against the simulator.

The simulator (real time, 100 Hz) and the controller (paper's H∞ law, 10 mm step) run in their
own processes.  The controller's own timing comes from its diagnostics, once a second: the p99
of |tick period − 10 ms| and of the law's compute time per tick, over that second (the table gives
the median second and the worst).  An observer in this process timestamps every muscle_state and
valve_voltage it receives: latency is the time from a measurement's arrival to the arrival of
the next command, which includes the observer's own delivery delays (an upper bound on the
controller's).  20 s per case.
"""

import os
import tempfile
import time

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from pm_muscle_sim import isolation, processes, topics

SECONDS = 20.0


class Observer(Node):

    def __init__(self, **kwargs):
        super().__init__('bench_observer', **kwargs)
        self.states, self.commands, self.diagnostics = [], [], []
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics, 10)
        self.create_subscription(JointState, topics.MUSCLE_STATE,
                                 lambda m: self.states.append(time.monotonic()),
                                 topics.MEASUREMENT_PUBLISHER_QOS)
        self.create_subscription(Float64, topics.VALVE_VOLTAGE,
                                 lambda m: self.commands.append(time.monotonic()),
                                 topics.COMMAND_QOS)

    def _on_diagnostics(self, msg):
        for status in msg.status:
            if status.name.startswith('pm_muscle_controller'):
                self.diagnostics.append({kv.key: kv.value for kv in status.values})


def measure(trigger):
    log_dir = tempfile.mkdtemp(prefix='pm_muscle-bench-')
    with isolation.claim_domain_id() as claim:
        isolation.isolate_this_process(claim)
        context = rclpy.Context()
        rclpy.init(args=[], context=context, domain_id=claim.domain_id)
        observer = Observer(context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(observer)
        started = [
            processes.start_node('simulator', claim.environment(),
                                 os.path.join(log_dir, 'sim.log')),
            processes.start_node('controller', claim.environment(),
                                 os.path.join(log_dir, 'controller.log'),
                                 {'trigger': trigger, 'reference.mode': 'step'}),
        ]
        try:
            while len(observer.commands) < 100:       # discovery and start-up
                executor.spin_once(timeout_sec=0.1)
            observer.states.clear()
            observer.commands.clear()
            observer.diagnostics.clear()
            end = time.monotonic() + SECONDS
            while time.monotonic() < end:
                executor.spin_once(timeout_sec=0.05)
        finally:
            for process in started:
                processes.stop_process(process)
            rclpy.try_shutdown(context=context)
    states, commands = np.array(observer.states), np.array(observer.commands)
    index = np.searchsorted(commands, states)
    valid = index < commands.size
    latency = commands[index[valid]] - states[valid]
    seconds = observer.diagnostics[1:]     # the first window overlaps the start-up
    jitter = [float(d['loop_jitter_p99_s']) for d in seconds]
    compute = [float(d['compute_time_p99_s']) for d in seconds]
    return jitter, compute, latency, commands.size


def run():
    rows = []
    for trigger in ('timer', 'measurement'):
        jitter, compute, latency, count = measure(trigger)
        rows.append((trigger, str(count),
                     f'{np.median(jitter) * 1e3:.3f} ms ({max(jitter) * 1e3:.3f} ms)',
                     f'{np.median(compute) * 1e6:.0f} µs ({max(compute) * 1e6:.0f} µs)',
                     f'{np.median(latency) * 1e3:.3f} ms',
                     f'{np.percentile(latency, 99) * 1e3:.3f} ms'))
    header = ('trigger', 'commands', 'tick jitter p99: median s (worst s)',
              'law compute p99: median s (worst s)',
              'latency median', 'latency p99')
    return 'Controller over DDS, real time, 100 Hz, 20 s', header, rows


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
