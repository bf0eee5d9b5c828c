"""The recorder of a closed-loop run: it listens to the loop as ``ros2 bag record`` does.

It records ``muscle_state``, ``muscle_pressure``, ``tracked_reference`` and ``valve_voltage``
to a bag, from the controller's first answer until the run has its N periods.  It subscribes
reliably and keeps every sample, and the writers it records keep the last
:data:`~pm_muscle_sim.ros.topics.RECORDED_HISTORY_DEPTH` for retransmission, so that it may
fall behind a lockstep loop running many times faster than real time without losing a sample;
it does not sit in the loop.  Should a sample be lost all the same, it says so
(:attr:`ClosedLoopRecorder.failure`) rather than write a bag with a hole.  Messages are taken
serialized, as rosbag2 does: written without a round trip through Python objects.

A run with disturbances (:class:`~pm_muscle_sim.model.disturbances.Change` items) has the
recorder apply them too: when the measurement of a change's period arrives it publishes the
force on ``external_force`` or sets the simulator's ``load_kg`` through its parameter service.
The simulator applies each from the first period it advances after receiving it (at that
period, or later when the controller's command came first) and announces it on
``/diagnostics``, stamped with the period it acts from; the recorder writes those announced
values to the bag as ``external_force`` (std_msgs/Float64, N) and ``load_mass``
(std_msgs/Float64, kg), each stamped with the period it acts from, their values at the run's
start first.  So the bag says to the period what acted, whatever the loop's speed.
"""

import collections
import time

from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import serialize_message
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

from pm_muscle_sim.interface.names import EXTERNAL_FORCE, LOAD_MASS
from pm_muscle_sim.interface.stamps import serialized_stamp_ns, stamp_ns
from pm_muscle_sim.ros import diagnostics, topics

COMMAND_GRACE_S = 2.0
"""Wall time the last commands may trail the last reference before they count as lost."""


class ClosedLoopRecorder(Node):
    """Records a closed-loop run of ``samples`` periods of ``period_ns``."""

    def __init__(self, writer, samples, period_ns, changes=(), load_kg=None,
                 simulator='pm_muscle_sim', **kwargs):
        """Subscribe the loop's topics; write to ``writer`` (a JournalBagWriter).

        ``changes`` are the run's disturbances, applied as the module says; ``load_kg`` is
        the simulator's load at the start, ``simulator`` its node name.
        """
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
        self._changes = collections.deque(changes)
        self.applied = []           # (change, the stamp of the measurement it was sent at)
        self.announced = []         # (stamp [ns], force [N], load [kg]) as the simulator said
        self._acting = (0.0, load_kg)
        self._announcements = _announcements(changes, *self._acting)
        self._load_future = None
        if changes:
            self._force_pub = self.create_publisher(Float64, topics.EXTERNAL_FORCE,
                                                    topics.COMMAND_QOS)
            self._parameters = AsyncParameterClient(self, simulator)

    def _on_diagnostics(self, msg):
        plant = diagnostics.find_values(msg, diagnostics.PLANT)
        if plant is not None:
            self.lockstep_timeouts = int(plant[diagnostics.LOCKSTEP_TIMEOUTS])
            if self._announcements and self._start is not None:
                self._record_acting(stamp_ns(msg), float(plant[diagnostics.EXTERNAL_FORCE_N]),
                                    float(plant[diagnostics.LOAD_KG]))
        control = diagnostics.find_values(msg, diagnostics.CONTROL)
        if control is not None:
            self.watchdog_trips = int(control[diagnostics.WATCHDOG_TRIPS])

    @property
    def measurements(self) -> int:
        """Measurements (``muscle_state``) recorded so far."""
        return self._recorded[topics.MUSCLE_STATE]

    @property
    def done(self) -> bool:
        """Whether every topic has its ``samples`` messages and every change its record."""
        self._check_commands()
        return all(self._recorded[topic] >= self._samples for topic in (
            topics.MUSCLE_STATE, topics.MUSCLE_PRESSURE, topics.TRACKED_REFERENCE,
            topics.VALVE_VOLTAGE)) and len(self.announced) >= self._announcements

    def _record_acting(self, stamp, force, load):
        """Write the force and the load that act from ``stamp`` where they changed.

        A change the simulator applied after the run's last period is counted, not written:
        the run holds none of its samples.
        """
        if (force, load) == self._acting or stamp < self._start:
            return
        if self._in_run(stamp):
            if force != self._acting[0]:
                self._writer.write(EXTERNAL_FORCE, stamp,
                                   serialize_message(Float64(data=force)))
            if load != self._acting[1]:
                self._writer.write(LOAD_MASS, stamp, serialize_message(Float64(data=load)))
        self._acting = (force, load)
        self.announced.append((stamp, force, load))

    def _disturb(self, stamp):
        """Apply the changes whose period has come at the measurement stamped ``stamp``."""
        if self._load_future is not None and self._load_future.done():
            results = self._load_future.result().results
            if not all(result.successful for result in results) and self.failure is None:
                self.failure = ('the simulator refused the load change: '
                                + '; '.join(result.reason for result in results))
            self._load_future = None
        while (self._changes and self._load_future is None
               and stamp >= self._start + self._changes[0].period * self._period_ns):
            change = self._changes[0]
            if change.load_kg is not None:
                if not self._parameters.services_are_ready():
                    return      # tried again at the next measurement; the bag says when
                self._load_future = self._parameters.set_parameters(
                    [Parameter('load_kg', value=float(change.load_kg))])
            if change.force_n is not None:
                self._force_pub.publish(Float64(data=float(change.force_n)))
            self._changes.popleft()
            self.applied.append((change, stamp))

    def controller_is_up(self) -> bool:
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
            if self._changes and topic == topics.MUSCLE_STATE:
                self._disturb(stamp)

    def _on_reference(self, data):
        stamp = serialized_stamp_ns(data)
        if self._start is None:
            self._start = stamp
            if self._announcements:         # what acts from the start, before any change
                self._writer.write(EXTERNAL_FORCE, stamp,
                                   serialize_message(Float64(data=self._acting[0])))
                self._writer.write(LOAD_MASS, stamp,
                                   serialize_message(Float64(data=float(self._acting[1]))))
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


def _announcements(changes, force, load):
    """Return how many of ``changes`` change what acts (those the simulator announces)."""
    count = 0
    for change in changes:
        new = (force if change.force_n is None else change.force_n,
               load if change.load_kg is None else change.load_kg)
        count += new != (force, load)
        force, load = new
    return count
