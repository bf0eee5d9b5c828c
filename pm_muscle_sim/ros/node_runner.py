"""The ``main`` shared by the package's node executables: spin, exit statuses, signals."""

import signal
import sys
from typing import Any, Callable, Optional, Union

import rclpy
import rclpy.exceptions
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

EXIT_CONFIGURATION = 2
"""Exit status for start-up parameters that cannot work."""

_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
_POLL_S = 0.1


class ConfigurationError(RuntimeError):
    """A node's start-up parameters are inconsistent; the message says how."""


def run_node(node_class: Callable[..., Node], name: str, args: Optional[list[str]] = None,
             events: Union[bool, Callable[[Any], bool]] = False,
             exit_status: Optional[Callable[[Any], Optional[int]]] = None) -> int:
    """Create ``node_class`` and spin it until SIGINT or SIGTERM; return the exit status.

    ``exit_status``, a function of the node, ends the spin early when it returns a status
    instead of None (a recorder whose experiments are done), checked between callbacks.

    ``events`` spins it with rclpy's ``EventsExecutor``, which takes each message as it comes
    instead of rebuilding a wait set of every entity each turn (the simulator in lockstep).
    Only for nodes whose timers run on the steady clock: under it, a controller's timers on
    simulated time fired out of turn with its measurements (its watchdog tripped in
    lockstep).  ``events`` may be a function of the created node that decides (the
    controller: when it counts its periods off /clock instead of a timer).

    The signals only set a flag that the spin loop checks between callbacks, and the node is
    destroyed (closing what it writes) before the context shuts down: rclpy's own handlers
    shut the context down under a running callback, which can surface as an error from inside
    rclpy instead of a clean stop.  Bad start-up parameters (a :class:`ConfigurationError`, or
    a value rclpy rejects against its descriptor: out of range, or of another type) print one
    line and give :data:`EXIT_CONFIGURATION`.
    """
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except _rclpy.RCLError as error:     # a malformed --ros-args, say
        print(f'{name}: invalid arguments: {str(error).split(", at ")[0]}', file=sys.stderr)
        return EXIT_CONFIGURATION
    stop = []
    previous = {s: signal.signal(s, lambda signum, frame: stop.append(signum))
                for s in _STOP_SIGNALS}
    node = None
    try:
        node = node_class()
        if callable(events):            # the node's configuration decides
            events = events(node)
        executor = EventsExecutor() if events else SingleThreadedExecutor()
        executor.add_node(node)
        while not stop and rclpy.ok():
            executor.spin_once(timeout_sec=_POLL_S)
            status = exit_status(node) if exit_status is not None else None
            if status is not None:
                return status
    except ConfigurationError as error:
        print(f'{name}: invalid configuration: {error}', file=sys.stderr)
        return EXIT_CONFIGURATION
    except (rclpy.exceptions.InvalidParameterValueException,
            rclpy.exceptions.InvalidParameterTypeException) as error:
        print(f'{name}: invalid parameter: {error}', file=sys.stderr)
        return EXIT_CONFIGURATION
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return 0
