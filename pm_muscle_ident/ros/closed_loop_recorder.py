"""The recorder of a closed-loop run: it listens to the loop as ``ros2 bag record`` does.

It records ``muscle_state``, ``muscle_pressure``, ``tracked_reference`` and ``valve_voltage``
to a bag, from the controller's first answer until the run has its N periods.  It subscribes
reliably and keeps every sample, and the writers it records keep the last
:data:`~pm_muscle_sim.ros.topics.RECORDED_HISTORY_DEPTH` for retransmission, so that it may
fall behind a lockstep loop running many times faster than real time without losing a sample;
it does not sit in the loop.  Should a sample be lost all the same, it says so
(:attr:`ClosedLoopRecorder.failure`) rather than write a bag with a hole.  Messages are taken
serialized, as rosbag2 does: written without a round trip through Python objects.
"""

import collections
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

from pm_muscle_sim.interface.stamps import serialized_stamp_ns
from pm_muscle_sim.ros import diagnostics, topics

COMMAND_GRACE_S = 2.0
"""Wall time the last commands may trail the last reference before they count as lost."""


class ClosedLoopRecorder(Node):
    """Records a closed-loop run of ``samples`` periods of ``period_ns``."""

    def __init__(self, writer, samples, period_ns, **kwargs):
        """Subscribe the loop's topics; write to ``writer`` (a JournalBagWriter)."""
        # An internal node: no parameter services to wait on in every spin.
        super().__init__('pm_muscle_closed_loop_recorder', start_parameter_services=False,
                         **kwargs)
        self._writer = writer
        self._samples = samples
        self._period_ns = period_ns
        self._start = None
        self._references = collections.deque()
        self._commands = collections.deque()
        # What arrives before the controller's first answer names the start of the run.
        self._before_start = collections.deque(maxlen=64)
        self._recorded = collections.Counter()
        self._expected = {}
        self._references_complete_at = None
        self.failure = None
        self.lockstep_timeouts = 0
        self.watchdog_trips = 0
        recorded = topics.RECORDER_QOS
        self.create_subscription(JointState, topics.TRACKED_REFERENCE, self._on_reference,
                                 recorded, raw=True)
        self.create_subscription(Float64, topics.VALVE_VOLTAGE, self._on_command, recorded,
                                 raw=True)
        self.create_subscription(FluidPressure, topics.MUSCLE_PRESSURE, self._on_pressure,
                                 recorded, raw=True)
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state, recorded,
                                 raw=True)
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics,
                                 topics.DIAGNOSTICS_QOS)

    def _on_diagnostics(self, msg):
        plant = diagnostics.find_values(msg, diagnostics.PLANT)
        if plant is not None:
            self.lockstep_timeouts = int(plant[diagnostics.LOCKSTEP_TIMEOUTS])
        control = diagnostics.find_values(msg, diagnostics.CONTROL)
        if control is not None:
            self.watchdog_trips = int(control[diagnostics.WATCHDOG_TRIPS])

    @property
    def measurements(self):
        """Measurements (``muscle_state``) recorded so far."""
        return self._recorded[topics.MUSCLE_STATE]

    @property
    def done(self):
        """Whether every topic has its ``samples`` messages of the run."""
        self._check_commands()
        return all(self._recorded[topic] >= self._samples for topic in (
            topics.MUSCLE_STATE, topics.MUSCLE_PRESSURE, topics.TRACKED_REFERENCE,
            topics.VALVE_VOLTAGE))

    def controller_is_up(self):
        """Whether the controller's command publisher is discovered."""
        return self.count_publishers(topics.VALVE_VOLTAGE) > 0

    def _in_run(self, stamp):
        return (self._start is not None
                and self._start <= stamp < self._start + self._samples * self._period_ns)

    def _write(self, topic, stamp, data):
        expected = self._expected.get(topic, self._start)
        if stamp != expected and self.failure is None:
            self.failure = (f'{topic}: the sample of {(expected - self._start) * 1e-9:.2f} s '
                            'was lost (the recorder fell behind the loop)')
        self._expected[topic] = stamp + self._period_ns
        self._writer.write(topic, stamp, data)
        self._recorded[topic] += 1

    def _on_state(self, data):
        self._measurement(topics.MUSCLE_STATE, serialized_stamp_ns(data), data)

    def _on_pressure(self, data):
        self._measurement(topics.MUSCLE_PRESSURE, serialized_stamp_ns(data), data)

    def _measurement(self, topic, stamp, data):
        if self._start is None:
            self._before_start.append((topic, stamp, data))
        elif self._in_run(stamp):
            self._write(topic, stamp, data)

    def _on_reference(self, data):
        stamp = serialized_stamp_ns(data)
        if self._start is None:
            self._start = stamp
            early = list(self._before_start)
            self._before_start.clear()
            for topic, early_stamp, early_data in early:
                self._measurement(topic, early_stamp, early_data)
        if self._in_run(stamp):
            self._write(topics.TRACKED_REFERENCE, stamp, data)
            self._references.append(stamp)
            self._pair()
            if self._recorded[topics.TRACKED_REFERENCE] == self._samples:
                self._references_complete_at = time.monotonic()

    def _on_command(self, data):
        # On simulated time the controller publishes nothing before it answers the run's
        # first measurement, so every command is the run's, kept even when it arrives before
        # its reference (the controller sends the command first; the two topics are not
        # ordered with each other).
        if self._recorded[topics.VALVE_VOLTAGE] + len(self._commands) < self._samples:
            self._commands.append(data)
            self._pair()

    def _pair(self):
        # Each topic is reliable and in order, so the j-th command answers the j-th
        # reference, stamped alike.
        while self._references and self._commands:
            self._write(topics.VALVE_VOLTAGE, self._references.popleft(),
                        self._commands.popleft())

    def _check_commands(self):
        if (self.failure is None and self._references_complete_at is not None
                and self._recorded[topics.VALVE_VOLTAGE] < self._samples
                and time.monotonic() - self._references_complete_at > COMMAND_GRACE_S):
            self.failure = (f'{topics.VALVE_VOLTAGE}: '
                            f'{self._samples - self._recorded[topics.VALVE_VOLTAGE]} '
                            'command(s) lost (the recorder fell behind the loop)')
