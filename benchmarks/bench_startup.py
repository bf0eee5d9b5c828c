"""Benchmark: how long the command line and the node modules take to start (issue 33).

Each command is a fresh interpreter, run round-robin with its peer ``python -c pass`` (the
interpreter alone) so that both see the same machine; the table gives the medians and the
spread over the repetitions.  The node modules are imported, not run: what a node then does
before its first message is discovery, which the lockstep benchmark reports.
"""

import pathlib
import statistics
import subprocess
import sys
import time

REPEATS = 9
VENV_BIN = pathlib.Path(sys.executable).parent
COMMANDS = {
    'python -c pass (the peer)': [sys.executable, '-c', 'pass'],
    'pm-muscle --help': [str(VENV_BIN / 'pm-muscle'), '--help'],
    'pm-muscle fit --help': [str(VENV_BIN / 'pm-muscle'), 'fit', '--help'],
    'import the simulator node': [sys.executable, '-c', 'import pm_muscle_sim.ros.simulator_node'],
    'import the controller node': [sys.executable, '-c',
                                   'import pm_muscle_control.ros.controller_node'],
    'import the recorder node': [sys.executable, '-c', 'import pm_muscle_ident.ros.recorder_node'],
    'import python-control (what --help no longer waits for)': [
        sys.executable, '-c', 'import control'],
}


def _seconds(command):
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def run():
    times = {name: [] for name in COMMANDS}
    for _ in range(REPEATS):
        for name, command in COMMANDS.items():
            times[name].append(_seconds(command))
    peer = statistics.median(times['python -c pass (the peer)'])
    rows = [(name, f'{statistics.median(values):.3f}',
             f'{min(values):.3f}–{max(values):.3f}',
             f'{statistics.median(values) / peer:.1f}×')
            for name, values in times.items()]
    return ('Start-up: fresh interpreters, medians of 9 round-robin runs',
            ('command', 'median [s]', 'range [s]', 'beside python -c pass'), rows)
