"""The nodes' ``/diagnostics``: one status per node, and the keys that readers look up.

A node publishes one ``DiagnosticStatus`` named ``<node name>: <role>`` (``plant`` for the
simulator, ``control`` for the controller) with string values under the keys below; a reader
(the closed-loop run, the benchmarks) finds a status by its role and reads the same keys.
"""

import time
from typing import Mapping, Optional

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

PERIOD_S = 1.0
"""How often the nodes publish their diagnostics [s of wall time]."""

HARDWARE_ID = 'pm_muscle'
PLANT = 'plant'
CONTROL = 'control'

LOCKSTEP_TIMEOUTS = 'lockstep_timeouts'
"""Simulator: periods advanced in lockstep without a command (after the first one)."""
LOAD_KG = 'load_kg'
"""Simulator: the load [kg] from the status's stamp on (exact: ``repr`` of the double)."""
EXTERNAL_FORCE_N = 'external_force_n'
"""Simulator: the external force [N, extending] from the status's stamp on (``repr``)."""
WATCHDOG_TRIPS = 'watchdog_trips'
"""Controller: times its watchdog vented the valve for want of measurements."""
LOOP_JITTER_P99 = 'loop_jitter_p99_s'
"""Controller: p99 of |tick period − control period| over the last diagnostics period [s]."""
COMPUTE_TIME_P99 = 'compute_time_p99_s'
"""Controller: p99 of the law's compute time per tick over the last period [s]."""


def status_array(node: Node, role: str, level: bytes, message: str,
                 values: Mapping[str, str], stamp: Time) -> DiagnosticArray:
    """Return a DiagnosticArray with ``node``'s one status of ``role``, stamped ``stamp``.

    ``values`` maps keys to strings.
    """
    status = DiagnosticStatus(name=f'{node.get_name()}: {role}', hardware_id=HARDWARE_ID,
                              level=level, message=message,
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
    array = DiagnosticArray(status=[status])
    array.header.stamp = stamp
    return array


def find_values(array: DiagnosticArray, role: str) -> Optional[dict[str, str]]:
    """Return {key: value} of the status of ``role`` in ``array``, or None if it has none."""
    for status in array.status:
        if status.name.endswith(f': {role}'):
            return {item.key: item.value for item in status.values}
    return None


class EventThrottle:
    """Decide the log lines of a recurring event: at most one per ``period_s``, with a count.

    A burst of events is one line a period, not one line an event, and the line says how many
    happened since the last one; the diagnostics keep the exact counts.  The caller logs the
    line (rclpy ties a log call's severity to its call site, so the call stays the caller's).
    """

    def __init__(self, period_s=1.0, clock=time.monotonic):
        """Allow one line per ``period_s`` of ``clock`` (seconds)."""
        self._period, self._clock = period_s, clock
        self._last = None
        self._unreported = 0

    def __call__(self, message):
        """Count one event; return the line to log now (``message`` and its count), or None."""
        self._unreported += 1
        now = self._clock()
        if self._last is not None and now - self._last < self._period:
            return None
        if self._unreported > 1:
            message += f' ({self._unreported} times in the last {now - self._last:.1f} s)'
        self._last, self._unreported = now, 0
        return message
