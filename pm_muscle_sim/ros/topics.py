"""Topic names and QoS profiles shared by the package's nodes (the interface contract).

Measurements (``muscle_state``, ``muscle_pressure``) are published with the history and
durability of ``qos_profile_sensor_data`` (keep last 5, volatile) but **reliable** delivery:
a reliable writer matches both reliable and best-effort readers, whereas a best-effort writer
would leave a default (reliable) subscriber, such as ``ros2 topic echo``, unmatched.
Subscribers that prefer fresh data over complete data subscribe with
``qos_profile_sensor_data`` (best effort).  Commands (``valve_voltage``, ``reference``) are
reliable, keep last 10, as rclpy's default.

A recorder that listens to a loop running many times faster than real time must not lose a
message when it falls behind for a moment: the writers it records therefore keep the last
:data:`RECORDED_HISTORY_DEPTH` samples for retransmission (the simulator's measurements in
lockstep, the controller's commands and tracked references), and the recorder subscribes
reliably, keeping all.  A writer never blocks on a keep-last history.
"""

from rclpy.qos import (DurabilityPolicy, HistoryPolicy, qos_profile_sensor_data, QoSProfile,
                       ReliabilityPolicy)

from pm_muscle_sim.interface.names import (  # noqa: F401  (the contract's names, here too)
    EXTERNAL_FORCE, JOINT_NAME, MUSCLE_PRESSURE, MUSCLE_STATE, TRACKED_REFERENCE, VALVE_VOLTAGE)

REFERENCE = 'reference'
DIAGNOSTICS = '/diagnostics'
CLOCK = '/clock'

MEASUREMENT_PUBLISHER_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=qos_profile_sensor_data.depth,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
MEASUREMENT_SUBSCRIBER_QOS = qos_profile_sensor_data
COMMAND_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=10,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
CLOCK_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=1,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
DIAGNOSTICS_QOS = QoSProfile(depth=10)

RECORDED_HISTORY_DEPTH = 2000
"""Samples a recorded writer keeps: 20 s at 100 Hz, a second of wall time at 20x real time."""
RECORDED_PUBLISHER_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST, depth=RECORDED_HISTORY_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
"""What a recorded writer publishes with (measurements in lockstep, commands, references)."""
RECORDER_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_ALL, reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE)
"""What a recorder subscribes with: every sample, in order."""
