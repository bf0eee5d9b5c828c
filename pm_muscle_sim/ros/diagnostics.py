"""The nodes' ``/diagnostics``: one status per node, and the keys that readers look up.

A node publishes one ``DiagnosticStatus`` named ``<node name>: <role>`` (``plant`` for the
simulator, ``control`` for the controller) with string values under the keys below; a reader
(the closed-loop run, the benchmarks) finds a status by its role and reads the same keys.
"""

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

PERIOD_S = 1.0
"""How often the nodes publish their diagnostics [s of wall time]."""

HARDWARE_ID = 'pm_muscle'
PLANT = 'plant'
CONTROL = 'control'

LOCKSTEP_TIMEOUTS = 'lockstep_timeouts'
"""Simulator: periods advanced in lockstep without a command (after the first one)."""
WATCHDOG_TRIPS = 'watchdog_trips'
"""Controller: times its watchdog vented the valve for want of measurements."""
LOOP_JITTER_P99 = 'loop_jitter_p99_s'
"""Controller: p99 of |tick period − control period| over the last diagnostics period [s]."""
COMPUTE_TIME_P99 = 'compute_time_p99_s'
"""Controller: p99 of the law's compute time per tick over the last period [s]."""


def status_array(node, role, level, message, values, stamp):
    """Return a DiagnosticArray with ``node``'s one status of ``role``, stamped ``stamp``.

    ``values`` maps keys to strings.
    """
    status = DiagnosticStatus(name=f'{node.get_name()}: {role}', hardware_id=HARDWARE_ID,
                              level=level, message=message,
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
    array = DiagnosticArray(status=[status])
    array.header.stamp = stamp
    return array


def find_values(array, role):
    """Return {key: value} of the status of ``role`` in ``array``, or None if it has none."""
    for status in array.status:
        if status.name.endswith(f': {role}'):
            return {item.key: item.value for item in status.values}
    return None
