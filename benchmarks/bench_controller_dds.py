"""Benchmark: the controller node over DDS in real time at 100 Hz, against the simulator.

The simulator (real time, 100 Hz) and the controller (paper's H∞ law, 10 mm step) run in their
own processes.  The controller's own timing comes from its diagnostics, once a second: the p99
of |tick period − 10 ms| and of the law's compute time per tick, over that second (the table
gives the median second of all runs and the worst second of each).  An observer in this process
timestamps every muscle_state and valve_voltage it receives: latency is the time from a
measurement's arrival to the arrival of the next command, which includes the observer's own
delivery delays (an upper bound on the controller's).  Three runs of 20 s per case,
interleaved; the timer case also with ``realtime:=true`` (SCHED_FIFO 80 and locked memory where
the OS grants them: the column says what it granted).  Its peers, interleaved with it, run the
same option (:mod:`timer_floor`): a bare 100 Hz ``time.sleep`` loop, the platform's floor, and a
bare rclpy timer spun as the controller's.  Beside each run's worst second stands the time the
hypervisor took from the guest in that second (steal, from /proc/stat, both vCPUs): a loop
late while the host ran something else is late for a reason no priority inside the guest
reaches.
"""

import json
import os
import pathlib
import subprocess
import sys
import time
import typing

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
from timer_floor import per_second_steal, steal_seconds

from pm_muscle_ident.session import isolation
from pm_muscle_ident.session.ros_session import RosSession
from pm_muscle_sim.ros import diagnostics, topics

SECONDS = 20.0
REPEATS = 3
TIMER_FLOOR = str(pathlib.Path(__file__).with_name('timer_floor.py'))
REPOSITORY = str(pathlib.Path(__file__).resolve().parent.parent)
FLOORS = {'sleep': 'peer: bare time.sleep loop, no ROS',
          'rclpy': 'peer: bare rclpy timer, SingleThreadedExecutor'}


class Observer(Node):

    def __init__(self, **kwargs):
        super().__init__('bench_observer', **kwargs)
        self.states, self.commands, self.diagnostics, self.steal = [], [], [], []
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics, 10)
        self.create_subscription(JointState, topics.MUSCLE_STATE,
                                 lambda m: self.states.append(time.monotonic()),
                                 topics.MEASUREMENT_PUBLISHER_QOS)
        self.create_subscription(Float64, topics.VALVE_VOLTAGE,
                                 lambda m: self.commands.append(time.monotonic()),
                                 topics.COMMAND_QOS)

    def _on_diagnostics(self, msg):
        values = diagnostics.find_values(msg, diagnostics.CONTROL)
        if values is not None:
            self.diagnostics.append(values)
            self.steal.append(steal_seconds())


class Run(typing.NamedTuple):
    """One run's per-second tick jitter p99 and steal [s], and the rest of its figures."""

    jitter: list
    steal: list
    compute: list = ()
    latency: np.ndarray = np.zeros(0)
    commands: int = 0
    granted: str = 'off'


def measure(trigger, realtime=False):
    with RosSession() as session:
        observer = session.add_node(Observer)
        session.start('simulator')
        session.start('controller', {'trigger': trigger, 'reference.mode': 'step',
                                     'realtime': realtime})
        session.spin_until(lambda: len(observer.commands) >= 100, 120.0,
                           'discovery and start-up')
        observer.states.clear()
        observer.commands.clear()
        observer.diagnostics.clear()
        observer.steal.clear()
        session.spin_for(SECONDS)
    states, commands = np.array(observer.states), np.array(observer.commands)
    index = np.searchsorted(commands, states)
    valid = index < commands.size
    latency = commands[index[valid]] - states[valid]
    seconds = observer.diagnostics[1:]     # the first window overlaps the start-up
    jitter = [float(d[diagnostics.LOOP_JITTER_P99]) for d in seconds]
    # Each diagnostics message closes the controller's second: the steal between two
    # arrivals is that second's (to the message's delivery delay).
    steal = per_second_steal(observer.steal)
    compute = [float(d[diagnostics.COMPUTE_TIME_P99]) for d in seconds]
    granted = seconds[-1].get('realtime', 'off') if seconds else 'off'
    return Run(jitter, steal, compute, latency, commands.size, granted)


def floor(kind):
    """Return the :class:`Run` of the bare loop ``kind`` (jitter, steal and what was granted)."""
    with isolation.claim_domain_id() as claim:
        env = claim.environment()
        env['PYTHONPATH'] = os.pathsep.join(filter(None, (REPOSITORY, env.get('PYTHONPATH'))))
        done = subprocess.run([sys.executable, TIMER_FLOOR, kind, str(SECONDS + 1.0)],
                              env=env, capture_output=True, text=True, timeout=SECONDS + 60.0)
    if done.returncode != 0:
        raise RuntimeError(f'timer_floor.py {kind} failed: {done.stderr.strip()[-300:]}')
    result = json.loads(done.stdout)
    return Run(result['p99'], result['steal'], granted=result['granted'])


def worst_seconds(runs):
    """Return the worst second's jitter of each run and the steal in that second, as text."""
    jitter = ' / '.join(f'{max(run.jitter) * 1e3:.2f}' for run in runs)
    steal = []
    for run in runs:
        value = run.steal[int(np.argmax(run.jitter))] if len(run.steal) == len(run.jitter) \
            else None
        steal.append('?' if value is None else f'{value * 1e3:.0f}')
    total = [sum(run.steal) for run in runs if run.steal and None not in run.steal]
    whole = f'{sum(total) * 1e3:.0f} ms' if len(total) == len(runs) else '?'
    return f'{jitter} ms', f'{" / ".join(steal)} ms', whole


def run():
    cases = (('timer', False), ('timer', True), ('measurement', False))
    results = {case: [] for case in cases}
    floors = {kind: [] for kind in FLOORS}
    for _ in range(REPEATS):            # interleaved, so that every case sees the same machine
        for case in cases:
            results[case].append(measure(*case))
        for kind in FLOORS:
            floors[kind].append(floor(kind))
    rows = []
    for (trigger, _), runs in results.items():
        jitter = [j for run in runs for j in run.jitter]
        compute = [c for run in runs for c in run.compute]
        latency = np.concatenate([run.latency for run in runs])
        rows.append((trigger, runs[-1].granted, '/'.join(str(run.commands) for run in runs),
                     f'{np.median(jitter) * 1e3:.3f} ms', *worst_seconds(runs),
                     f'{np.median(compute) * 1e6:.0f} µs ({max(compute) * 1e6:.0f} µs)',
                     f'{np.median(latency) * 1e3:.3f} ms',
                     f'{np.percentile(latency, 99) * 1e3:.3f} ms'))
    for kind, title in FLOORS.items():
        runs = floors[kind]
        jitter = [j for run in runs for j in run.jitter]
        rows.append((title, runs[-1].granted, '—', f'{np.median(jitter) * 1e3:.3f} ms',
                     *worst_seconds(runs), '—', '—', '—'))
    header = ('trigger', 'realtime option', 'commands per run',
              'tick jitter p99: median second', 'worst second of each run',
              'steal in that second', 'steal over the runs',
              'law compute p99: median s (worst s)', 'latency median', 'latency p99')
    return (f'Controller over DDS, real time, 100 Hz, {REPEATS} runs of {SECONDS:g} s each',
            header, rows)


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
