"""Benchmark: a closed loop in lockstep over DDS, the simulator in its own process or composed.

The simulator node runs in lockstep at a 100 Hz control rate, in its own process or composed
into this one (as the reproduction's runs compose their nodes); the valve driver in this
process answers every measurement (publishing one command per period, as a controller does).
The real-time factor is simulated time over the wall time between the first and the last
answered measurement, so start-up and discovery are reported apart.

Its peers, in the same run: a bare rclpy ping-pong (:mod:`pingpong`) between two processes
with either executor, and composed in one process with the EventsExecutor.  One round trip
per period makes round trips per second / 100 the ceiling of a 100 Hz lockstep loop; the table
gives each loop's share of the ceiling of its own layout and executor (the EventsExecutor).

The controller's loop, in the same runs: the simulator and the controller executables in
lockstep, each in its own process as ``ros2 run`` starts them, the law (the PID) on the timer
and on each measurement, both on simulated time: simulated seconds over 10 s of wall time,
read from the simulator's diagnostics once the loop runs.

Start-up, in the same runs: a closed loop as a launch file starts it (the controller and the
simulator executables, each in its own process) from the start to its first command; and the
controller's process alone (Python and its imports), beside the same with python-control
loaded, as the controller loaded it before its laws were built with numpy alone.
"""

import os
import pathlib
import statistics
import subprocess
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from std_msgs.msg import Float64

from pm_muscle_ident.experiments.closed_loop_run import node_parameters
from pm_muscle_ident.experiments.valve_step import run_valve_step
from pm_muscle_ident.files.case_file import load_case
from pm_muscle_ident.session import isolation
from pm_muscle_ident.session.ros_session import RosSession
from pm_muscle_sim.ros import diagnostics, topics

SECONDS = 60.0
REPEATS = 3
ROUND_TRIPS = 6000
PINGPONG = str(pathlib.Path(__file__).with_name('pingpong.py'))


def ping_pong(kind, composed=False):
    """Return round trips per second of the bare ping-pong with executor ``kind``."""
    with isolation.claim_domain_id() as claim:
        env = claim.environment()
        if composed:
            done = subprocess.run([sys.executable, PINGPONG, 'both', kind, str(ROUND_TRIPS)],
                                  env=env, capture_output=True, text=True, timeout=120)
            if done.returncode != 0:
                raise RuntimeError(f'ping-pong (composed) failed: {done.stderr.strip()[-300:]}')
            if 'lost' in done.stderr:
                print(f'ping-pong (composed): {done.stderr.strip()}', file=sys.stderr)
            return float(done.stdout.split()[-1])
        pong = subprocess.Popen([sys.executable, PINGPONG, 'pong', kind, '120'], env=env,
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            done = subprocess.run([sys.executable, PINGPONG, 'ping', kind, str(ROUND_TRIPS)],
                                  env=env, capture_output=True, text=True, timeout=120)
        finally:
            try:
                pong.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pong.kill()
                pong.wait()
    if done.returncode != 0:
        raise RuntimeError(f'ping-pong ({kind}) failed: {done.stderr.strip()[-300:]}')
    if 'lost' in done.stderr:
        print(f'ping-pong ({kind}): {done.stderr.strip()}', file=sys.stderr)
    return float(done.stdout.split()[-1])


class _FirstCommand(Node):
    """Notes the wall time of the first valve command it hears."""

    def __init__(self, **kwargs):
        super().__init__('bench_first_command', start_parameter_services=False, **kwargs)
        self.first = None
        self.create_subscription(Float64, topics.VALVE_VOLTAGE, self._on_command,
                                 topics.RECORDER_QOS, raw=True)

    def _on_command(self, data):
        if self.first is None:
            self.first = time.monotonic()


class _SimulatedTime(Node):
    """Keeps the simulator's last reported simulated time."""

    def __init__(self, **kwargs):
        super().__init__('bench_simulated_time', start_parameter_services=False, **kwargs)
        self.seconds = None
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics, 10)

    def _on_diagnostics(self, msg):
        plant = diagnostics.find_values(msg, diagnostics.PLANT)
        if plant is not None:
            self.seconds = float(plant['sim_time_s'])


def controller_loop(trigger, wall_s=10.0):
    """Return the real-time factor of a lockstep loop of the two executables on ``trigger``."""
    with RosSession(events=True) as session:
        probe = session.add_node(_SimulatedTime)
        session.start('simulator', {'publish_clock': True, 'lockstep': True,
                                    'lockstep_timeout_s': 30.0, 'lockstep_subscribers': 1,
                                    'model': 'ideal'})
        session.start('controller', {'use_sim_time': True, 'law': 'pid', 'trigger': trigger,
                                     'reference.mode': 'step', 'reference.amplitude_m': 0.02})
        session.spin_until(lambda: probe.seconds is not None and probe.seconds > 1.0, 60.0,
                           'the loop running')
        start, simulated = time.monotonic(), probe.seconds
        session.spin_for(wall_s)
        return (probe.seconds - simulated) / (time.monotonic() - start)


def closed_loop_startup():
    """Return the wall time [s] from starting the controller and the simulator executables.

    Each in its own process, as a launch file starts them, to the loop's first command.
    """
    case = load_case('case1')
    controller, simulator = node_parameters(case, case.runs[0], 'hinf')
    simulator['lockstep_subscribers'] = 1       # the controller: no recorder here
    with RosSession(events=True) as session:
        probe = session.add_node(_FirstCommand)
        start = time.monotonic()
        session.start('controller', controller)
        session.start('simulator', simulator)
        session.spin_until(lambda: probe.first is not None, 60.0, 'the first command')
        return probe.first - start


def import_time(modules):
    """Return the wall time [s] of a Python process that imports ``modules`` and exits."""
    start = time.monotonic()
    subprocess.run([sys.executable, '-c', f'import {modules}'], check=True)
    return time.monotonic() - start


CONTROLLER_MODULE = 'pm_muscle_control.ros.controller_node'


def run():
    layouts = {'two processes': False, 'one process (composed)': True}
    factors = {layout: [] for layout in layouts}
    startups = {layout: [] for layout in layouts}
    ceilings = {('single', False): [], ('events', False): [], ('events', True): []}
    closed = ('closed loop (controller + simulator executables, two processes): start to the '
              'first command')
    alone = 'the controller process: Python and its imports'
    previous = 'the same with python-control loaded, as before (previous)'
    startups.update({closed: [], alone: [], previous: []})
    loops = {'timer': [], 'measurement': []}
    for seed in range(REPEATS):
        for layout, composed in layouts.items():
            result = run_valve_step(10.0, 1.0, SECONDS, simulator_parameters={'seed': seed},
                                    composed=composed)
            factors[layout].append((result.time[-1] - result.time[0]) / result.wall_time)
            startups[layout].append(result.startup_time)
        for kind, composed in ceilings:     # interleaved, so that all see the same machine
            ceilings[kind, composed].append(ping_pong(kind, composed) / 100.0)
        for trigger, values in loops.items():
            values.append(controller_loop(trigger))
        startups[closed].append(closed_loop_startup())
        startups[alone].append(import_time(CONTROLLER_MODULE))
        startups[previous].append(import_time(f'control, {CONTROLLER_MODULE}'))
    rows = []
    for layout, composed in layouts.items():
        loop = statistics.median(factors[layout])
        ceiling = statistics.median(ceilings['events', composed])
        rows.append((f'lockstep loop (simulator node + driver), {layout}', f'{loop:.1f}',
                     f'{min(factors[layout]):.1f}-{max(factors[layout]):.1f}',
                     f'{loop / ceiling:.2f}', f'{statistics.median(startups[layout]):.2f} s'))
    for trigger, values in loops.items():
        rows.append((f'lockstep loop (simulator + controller executables, PID on the {trigger}, '
                     'simulated time), two processes', f'{statistics.median(values):.1f}',
                     f'{min(values):.1f}-{max(values):.1f}', '—', '—'))
    names = {'single': 'SingleThreadedExecutor', 'events': 'EventsExecutor'}
    for (kind, composed), values in ceilings.items():
        layout = 'one process' if composed else 'two processes'
        rows.append((f'bare ping-pong ceiling, {names[kind]}, {layout}',
                     f'{statistics.median(values):.1f}', f'{min(values):.1f}-{max(values):.1f}',
                     '—', '—'))
    for label in (closed, alone, previous):
        values = startups[label]
        rows.append((f'start-up: {label}', '—', f'{min(values):.2f}-{max(values):.2f} s', '—',
                     f'{statistics.median(values):.2f} s'))
    header = ('100 Hz', 'real-time factor (median)', f'range of {REPEATS} runs',
              'loop / its ceiling (EventsExecutor)', 'start-up (median)')
    return (f'Closed loop in lockstep over DDS ({SECONDS:g} s simulated), and its ceiling',
            header, rows)


if __name__ == '__main__':
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    from run_all import print_table
    print_table(*run())
