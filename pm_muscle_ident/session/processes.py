"""Starting and stopping the package's nodes as separate processes, as a user runs them."""

import ctypes
import os
import signal
import subprocess
import sys
from typing import Any, Mapping, Optional, Sequence

from pm_muscle_control.ros import controller_node
from pm_muscle_ident.ros import recorder_node
from pm_muscle_sim.ros import simulator_node

NODE_EXECUTABLES = {
    'simulator': simulator_node,
    'controller': controller_node,
    'ident_recorder': recorder_node,
}
"""The package's node executables (setup.py's console scripts) and the modules that run them."""


def node_command(executable: str, parameters: Optional[Mapping[str, Any]] = None,
                 remaps: Optional[Mapping[str, str]] = None,
                 ros_args: Sequence[str] = ()) -> list[str]:
    """Return the command line that runs ``executable`` with ROS parameters and remaps.

    The node runs as ``python -m <module>`` with this interpreter, so it needs no install
    prefix on PATH; in a ROS 2 install ``ros2 run pm_muscle <executable>`` is equivalent.
    """
    command = [sys.executable, '-m', NODE_EXECUTABLES[executable].__name__, '--ros-args']
    for name, value in (parameters or {}).items():
        command += ['-p', f'{name}:={_ros_value(value)}']
    for source, target in (remaps or {}).items():
        command += ['-r', f'{source}:={target}']
    return command + list(ros_args)


def _ros_value(value):
    if isinstance(value, bool):
        return 'true' if value else 'false'
    return repr(value) if isinstance(value, float) else str(value)


_PR_SET_PDEATHSIG = 1


def _terminate_with_parent():
    # A node started for a run must not outlive it, even if the run is killed with SIGKILL.
    # SIGINT stops it as Ctrl-C does even when the run was started in the background of a
    # script, whose shell leaves SIGINT ignored, an inheritance that would make it deaf.
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass   # not Linux: the run's own clean-up still stops the node


def start_node(executable: str, env: Mapping[str, str], log_path: str,
               parameters: Optional[Mapping[str, Any]] = None,
               remaps: Optional[Mapping[str, str]] = None,
               ros_args: Sequence[str] = ()) -> subprocess.Popen[bytes]:
    """Start ``executable`` in its own process group, with output to ``log_path``.

    The node gets SIGTERM if the process that started it dies.
    """
    log = open(log_path, 'ab')
    try:
        return subprocess.Popen(
            node_command(executable, parameters, remaps, ros_args), env=env,
            stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
            start_new_session=True, preexec_fn=_terminate_with_parent)
    finally:
        log.close()


def stop_process(process: subprocess.Popen[Any], timeout: float = 10.0) -> int:
    """Stop ``process`` with SIGINT, then SIGTERM, then SIGKILL; return its exit status."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
        if process.poll() is not None:
            break
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            break
        try:
            process.wait(timeout)
        except subprocess.TimeoutExpired:
            continue
    return process.wait()
