"""An rclpy session of the package's own: a claimed domain, a context, an executor, processes.

Every program that drives the package's nodes over topics — the valve-step demo, a closed-loop
run, the benchmarks, the test harness — does the same things: claim a ROS domain ID for the
run, isolate itself to it before rclpy initializes, create a context and an executor, start the
nodes as processes with their logs in one folder, spin until something happens while watching
that no process died, and stop everything on the way out, whatever happened.
:class:`RosSession` is that, once.

A session can also compose the nodes into its own process (:meth:`RosSession.compose`): the
same node classes with the same parameters, spun by the session's executor, as a component
container would run them.  A lockstep loop then costs no process start-up, discovery or
wake-up of another process per message, and its bag holds the same messages (a test).
"""

import contextlib
import os
import pathlib
import sys
import tempfile
import time
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence

import rclpy
import rclpy.exceptions
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.parameter import Parameter

from pm_muscle_control.ros import controller_node, controller_parameters
from pm_muscle_ident.ros import recorder_node
from pm_muscle_ident.session import isolation, processes
from pm_muscle_sim.ros import simulator_node, simulator_parameters
from pm_muscle_sim.ros.node_runner import ConfigurationError
from pm_muscle_sim.ros.parameters import ParameterSpec

COMPONENTS = {
    'simulator': (simulator_node.SimulatorNode, simulator_parameters.PARAMETERS),
    'controller': (controller_node.ControllerNode, controller_parameters.PARAMETERS),
    'ident_recorder': (recorder_node.RecorderNode, recorder_node.PARAMETERS),
}
"""The executables' node classes and their parameter tables."""
_BUILT_IN_PARAMETERS = {'use_sim_time': False}

SPIN_STEP_S = 0.05
"""Longest wait for work in one spin, so that deadlines and processes are checked often."""
PROBE_S = 0.3
"""How long a claimed domain is listened to for another system's nodes before it is used."""


def domain_for_run() -> isolation.DomainClaim:
    """Return the :class:`~pm_muscle_ident.session.isolation.DomainClaim` a run uses.

    The user's ``ROS_DOMAIN_ID`` if set (not locked: the user chose it); otherwise a claimed
    one on which no other ROS system answers within :data:`PROBE_S` (the package's range
    overlaps what users pick, and another system's nodes would take our commands).
    """
    chosen = isolation.user_domain()
    if chosen is not None:
        return isolation.DomainClaim(chosen, None)
    busy: list[int] = []
    while True:
        claim = isolation.claim_domain_id(skip=busy)
        if not foreign_nodes(claim):
            return claim
        busy.append(claim.domain_id)
        claim.release()


def component_parameters(table: Iterable[ParameterSpec], values: Mapping[str, Any],
                         executable: str = 'the node') -> list[Parameter]:
    """Return the rclpy Parameters of ``values`` for a node whose table is ``table``.

    Raises ValueError for a name the node does not declare, or a value of another type.
    """
    rows = {row.name: row.default for row in table}
    rows.update(_BUILT_IN_PARAMETERS)
    result = []
    for name, value in values.items():
        if name not in rows:
            raise ValueError(f'{executable} has no parameter {name!r}')
        default = rows[name]
        if (isinstance(default, float) and isinstance(value, int)
                and not isinstance(value, bool)):
            value = float(value)
        if type(value) is not type(default):
            raise ValueError(f'{executable} parameter {name!r} takes a '
                             f'{type(default).__name__}, got {value!r}')
        result.append(Parameter(name, value=value))
    return result


def foreign_nodes(claim: isolation.DomainClaim, seconds: float = PROBE_S) -> list[str]:
    """Return the names of the nodes that answer on ``claim``'s domain within ``seconds``."""
    saved = isolation.isolate_this_process(claim)
    context = rclpy.Context()
    try:
        rclpy.init(args=[], context=context, domain_id=claim.domain_id)
        probe = rclpy.create_node('pm_muscle_domain_probe', context=context,
                                  start_parameter_services=False)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(probe)
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            executor.spin_once(timeout_sec=SPIN_STEP_S)
        names = [name for name, _ in probe.get_node_names_and_namespaces()
                 if name != probe.get_name()]
        executor.shutdown()
        probe.destroy_node()
        return names
    finally:
        rclpy.try_shutdown(context=context)
        isolation.restore_environment(saved)


class RosSession:
    """A context manager: an isolated rclpy context, its executor and the processes started.

    ``log_dir`` receives one log per started process (a temporary folder by default);
    ``claim`` is a :class:`~pm_muscle_ident.session.isolation.DomainClaim` to use (by default
    :func:`domain_for_run`'s, released with the session); ``events`` selects rclpy's
    ``EventsExecutor`` (it takes each event as it comes instead of rebuilding a wait set of
    every entity each turn; spun with ``spin_once``, as here, its timers work on either
    clock) instead of the ``SingleThreadedExecutor``; ``error`` is the exception a failed wait
    raises.
    """

    def __init__(self, log_dir=None, claim=None, events=False, error=RuntimeError):
        """Prepare the session; it starts on ``with``."""
        self.log_dir = pathlib.Path(log_dir or tempfile.mkdtemp(prefix='pm_muscle-'))
        self.claim = claim
        self._owns_claim = claim is None
        self._events = events
        self.error = error
        self.context = self.executor = None
        self._processes = []
        self._nodes = []
        self._output = contextlib.ExitStack()
        self._log_path = None

    def __enter__(self):
        """Claim the domain, isolate this process to it and create the context and executor."""
        self.log_dir.mkdir(parents=True, exist_ok=True)
        if self.claim is None:
            self.claim = domain_for_run()
        self._saved_environment = isolation.isolate_this_process(self.claim)
        self.context = rclpy.Context()
        rclpy.init(args=[], context=self.context, domain_id=self.claim.domain_id)
        executor = EventsExecutor if self._events else SingleThreadedExecutor
        self.executor = executor(context=self.context)
        return self

    def __exit__(self, *exc):
        """Stop every process, destroy the nodes and shut the context down."""
        self.close()

    def close(self) -> None:
        """Stop every process (SIGINT, then harder), destroy the nodes, end the context."""
        for process in self._processes:
            processes.stop_process(process)
        self._processes = []
        if self.executor is not None:
            self.executor.shutdown()
        for node in self._nodes:
            node.destroy_node()
        self._nodes = []
        self._output.close()
        self._log_path = None
        if self.context is not None:
            rclpy.try_shutdown(context=self.context)
            isolation.restore_environment(self._saved_environment)
            self.context = None
        if self._owns_claim and self.claim is not None:
            self.claim.release()

    def add_node(self, factory: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
        """Create ``factory(*args, context=..., **kwargs)`` (a Node class) and spin it."""
        node = factory(*args, context=self.context, **kwargs)
        self._nodes.append(node)
        self.executor.add_node(node)
        return node

    def compose(self, executable: str, parameters: Optional[Mapping[str, Any]] = None,
                name: Optional[str] = None) -> Any:
        """Create the node of ``executable`` in this process with ``parameters``; return it.

        ``parameters`` are checked against the node's table (a name it does not declare is an
        error, an integer is taken for a floating-point parameter), as a params file would be.
        The composed nodes' output (rcutils writes it to this process's standard error, as a
        node process's) goes to one log, ``<log_dir>/<name>.log``, named by the first call's
        ``name`` (default: its executable), until the session closes.  A node that refuses its
        configuration raises :attr:`error` with the reason, where its process would exit with
        status 2.
        """
        node_class, table = COMPONENTS[executable]
        overrides = component_parameters(table, parameters or {}, executable)
        self._redirect_output(self.log_dir / f'{name or executable}.log')
        try:
            node = node_class(context=self.context, parameter_overrides=overrides)
        except (ConfigurationError, rclpy.exceptions.ParameterException) as problem:
            raise self.error(f'the {executable} node refused its configuration: '
                             f'{problem}') from problem
        self._nodes.append(node)
        self.executor.add_node(node)
        return node

    def _redirect_output(self, log_path):
        """Send this process's standard error (where rcutils logs) to ``log_path``, once."""
        if self._log_path is not None:
            return
        self._log_path = log_path
        log = self._output.enter_context(open(log_path, 'ab'))
        sys.stderr.flush()
        saved = os.dup(2)
        os.dup2(log.fileno(), 2)

        def restore():
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
        self._output.callback(restore)

    def start(self, executable: str, parameters: Optional[Mapping[str, Any]] = None,
              remaps: Optional[Mapping[str, str]] = None, ros_args: Sequence[str] = (),
              name: Optional[str] = None, may_exit: bool = False) -> Any:
        """Start one of the package's executables in its own process on this domain.

        Its output goes to ``<log_dir>/<name>.log`` (``name`` defaults to the executable).
        A waiting :meth:`spin_until` fails if the process exits, unless ``may_exit`` and its
        status is 0.
        """
        name = name or executable
        taken = {process.name for process in self._processes}
        if name in taken:
            name = f'{name}-{len(self._processes)}'
        log_path = self.log_dir / f'{name}.log'
        # The session keeps its name, log and whether it may exit on the process itself.
        process: Any = processes.start_node(executable, self.claim.environment(),
                                            str(log_path), parameters, remaps, ros_args)
        process.name, process.log_path, process.may_exit = name, log_path, may_exit
        self._processes.append(process)
        return process

    def failure(self, process: Any) -> str:
        """Return the message of a wait that ``process`` ended by exiting."""
        return (f'the {process.name} exited with status {process.returncode}; '
                f'see {process.log_path}')

    def spin_until(self, predicate: Callable[[], Any], timeout: float,
                   message: str = 'the condition') -> None:
        """Spin until ``predicate()`` holds; raise :attr:`error` if a process dies or time passes.

        ``timeout`` is in seconds of wall time from now; ``message`` names what was awaited.
        """
        deadline = time.monotonic() + timeout
        while not predicate():
            for process in self._processes:
                if process.poll() is not None and not (process.may_exit
                                                       and process.returncode == 0):
                    raise self.error(self.failure(process))
            if time.monotonic() > deadline:
                raise self.error(f'timed out after {timeout:g} s waiting for {message}')
            self.executor.spin_once(timeout_sec=SPIN_STEP_S)

    def spin_for(self, seconds: float) -> None:
        """Spin for ``seconds`` of wall time."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=SPIN_STEP_S)
