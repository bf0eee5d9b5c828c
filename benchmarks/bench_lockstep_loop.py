"""Benchmark: a closed loop in lockstep over DDS, simulator and driver in separate processes.

The simulator node runs in its own process in lockstep at a 100 Hz control rate; the valve
driver in this process answers every measurement (publishing one command per period, as a
controller does).  The real-time factor is simulated time over the wall time between the first
and the last answered measurement, so process start-up and discovery are reported apart.

Its peer, in the same run: a bare rclpy ping-pong between two processes
(:mod:`pingpong`), with either executor.  One round trip per period makes round trips per
second / 100 the ceiling of a 100 Hz lockstep loop; the table gives the loop's share of it.
"""

import os
import pathlib
import statistics
import subprocess
import sys

from pm_muscle_ident.runs.valve_step import run_valve_step
from pm_muscle_ident.runtime import isolation

SECONDS = 60.0
REPEATS = 3
ROUND_TRIPS = 6000
PINGPONG = str(pathlib.Path(__file__).with_name('pingpong.py'))


def ping_pong(kind):
    """Return round trips per second of the bare ping-pong with executor ``kind``."""
    with isolation.claim_domain_id() as claim:
        env = claim.environment()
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
    return float(done.stdout.split()[-1])


def run():
    factors, startups = [], []
    ceilings = {'single': [], 'events': []}
    for seed in range(REPEATS):
        result = run_valve_step(10.0, 1.0, SECONDS, simulator_parameters={'seed': seed})
        factors.append((result.time[-1] - result.time[0]) / result.wall_time)
        startups.append(result.startup_time)
        for kind in ceilings:       # interleaved, so that both see the same machine
            ceilings[kind].append(ping_pong(kind) / 100.0)
    loop = statistics.median(factors)
    rows = [('lockstep loop (simulator node + driver)', f'{loop:.1f}',
             f'{min(factors):.1f}-{max(factors):.1f}', '1.00',
             f'{statistics.median(startups):.2f} s')]
    for kind, name in (('single', 'SingleThreadedExecutor'), ('events', 'EventsExecutor')):
        ceiling = statistics.median(ceilings[kind])
        rows.append((f'bare ping-pong ceiling, {name}', f'{ceiling:.1f}',
                     f'{min(ceilings[kind]):.1f}-{max(ceilings[kind]):.1f}',
                     f'{loop / ceiling:.2f}', '—'))
    header = ('100 Hz, two processes', 'real-time factor (median)', f'range of {REPEATS} runs',
              'loop / this', 'start-up (median)')
    return (f'Closed loop in lockstep over DDS ({SECONDS:g} s simulated), and its ceiling',
            header, rows)


if __name__ == '__main__':
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    from run_all import print_table
    print_table(*run())
