"""Closed-loop experiments through the real nodes, recorded to rosbag2 bags.

For each run of a case the simulator and the controller run in their own processes, as
``ros2 run`` starts them, on a domain ID of their own: the simulator in lockstep publishing
``/clock``, the controller answering each measurement (``trigger:=measurement``) with the
case's reference wave at the measurement's stamp.  A recorder node in this process writes
``muscle_state``, ``muscle_pressure``, ``tracked_reference`` and ``valve_voltage`` to a bag
until the run has its N samples.  The simulator holds its first measurement until the
controller and the recorder subscribe, and the run starts at the controller's first answer.

The recorder sits in the loop as a data-acquisition system does: the controller's output is
remapped to ``controller_voltage`` and the recorder forwards each command, unchanged, to the
valve's ``valve_voltage`` as it records it.  In lockstep the loop then cannot outrun the
recorder, so a bag never misses a sample however loaded the machine is (a listening recorder
would fall behind a loop that runs 20 times faster than real time, and drop messages).
"""

import collections
import os
import pathlib
import shutil
import struct
import time

from diagnostic_msgs.msg import DiagnosticArray
import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

from pm_muscle_ident.bags import SegmentedBagWriter
from pm_muscle_sim import isolation, processes, topics


CONTROLLER_VOLTAGE = 'controller_voltage'
"""Where the controller's ``valve_voltage`` is remapped to, for the recorder to forward."""


class ExperimentError(RuntimeError):
    """A closed-loop run that could not be completed, with the reason."""


def header_stamp_ns(data):
    """Return the header stamp [ns] of a serialized (CDR) message that starts with a Header.

    The recorder takes messages serialized, as rosbag2 does: it writes and forwards the bytes
    without a round trip through Python objects.
    """
    if len(data) < 12 or data[1] not in (0, 1):
        raise ValueError('not a CDR-serialized message with a header')
    order = '<' if data[1] == 1 else '>'
    sec, nanosec = struct.unpack_from(order + 'iI', data, 4)
    return sec * 1_000_000_000 + nanosec


class ClosedLoopRecorder(Node):
    """Records a closed-loop run until ``samples`` measurements from its start."""

    def __init__(self, writer, samples, **kwargs):
        """Subscribe the loop's topics; write to ``writer`` (a SegmentedBagWriter)."""
        # An internal node: no parameter services to wait on in every spin.
        super().__init__('pm_muscle_experiment_recorder', start_parameter_services=False,
                         **kwargs)
        self._writer = writer
        self._samples = samples
        self._start = None
        self._references = collections.deque()
        self._commands = collections.deque()
        # The measurement that starts the run arrives before the controller's answer does.
        self._before_start = collections.deque(maxlen=16)
        self.measurements = 0
        self.lockstep_timeouts = 0
        self.create_subscription(JointState, topics.TRACKED_REFERENCE, self._on_reference,
                                 topics.COMMAND_QOS, raw=True)
        self.create_subscription(Float64, CONTROLLER_VOLTAGE, self._on_command,
                                 topics.COMMAND_QOS, raw=True)
        self.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, self._on_diagnostics,
                                 topics.DIAGNOSTICS_QOS)
        self._valve_pub = self.create_publisher(Float64, topics.VALVE_VOLTAGE,
                                                topics.COMMAND_QOS)

    def attach_measurements(self):
        """Subscribe the measurements, once the controller's command publisher is known.

        The simulator in lockstep waits for this subscription and the controller's before its
        first measurement, so the loop cannot start before the recorder forwards commands.
        """
        reliable = topics.MEASUREMENT_PUBLISHER_QOS   # a bag must miss nothing
        self.create_subscription(FluidPressure, topics.MUSCLE_PRESSURE, self._on_pressure,
                                 reliable, raw=True)
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state, reliable,
                                 raw=True)

    def _on_diagnostics(self, msg):
        for status in msg.status:
            if status.name.endswith(': plant'):
                for item in status.values:
                    if item.key == 'lockstep_timeouts':
                        self.lockstep_timeouts = int(item.value)

    @property
    def done(self):
        """Whether the run has its ``samples`` measurements."""
        return self.measurements >= self._samples

    def controller_is_up(self):
        """Whether the controller's command publisher is discovered."""
        return self.count_publishers(CONTROLLER_VOLTAGE) > 0

    def _recording(self, stamp):
        return self._start is not None and stamp >= self._start and not self.done

    def _on_state(self, data):
        self._measurement(topics.MUSCLE_STATE, header_stamp_ns(data), data)

    def _on_pressure(self, data):
        self._measurement(topics.MUSCLE_PRESSURE, header_stamp_ns(data), data)

    def _measurement(self, topic, stamp, data):
        if self._start is None:
            self._before_start.append((topic, stamp, data))
        elif self._recording(stamp):
            self._writer.write(topic, stamp, data)
            if topic == topics.MUSCLE_STATE:
                self.measurements += 1

    def _on_reference(self, data):
        stamp = header_stamp_ns(data)
        if self._start is None:
            self._start = stamp
            for early in self._before_start:
                self._measurement(*early)
            self._before_start.clear()
        if self._recording(stamp):
            self._writer.write(topics.TRACKED_REFERENCE, stamp, data)
            self._references.append(stamp)
            self._pair()

    def _on_command(self, data):
        self._valve_pub.publish(data)
        if self._start is not None and not self.done:
            self._commands.append(data)
            self._pair()

    def _pair(self):
        # The controller publishes a period's reference then its command; each is reliable
        # and in order, so the j-th command answers the j-th reference, stamped alike.
        while self._references and self._commands:
            stamp = self._references.popleft()
            self._writer.write(topics.VALVE_VOLTAGE, stamp, self._commands.popleft())


def recording_path(bag):
    """Return where the bag ``bag`` is recorded until the run is complete."""
    bag = pathlib.Path(bag)
    return bag.with_name(bag.name + '.recording')


def run_closed_loop(case, run, law_label, law, bag, log_dir, wall_timeout=600.0,
                    storage='mcap'):
    """Run one closed-loop experiment and record it to ``bag``; return the wall time [s].

    ``case`` is a :class:`~pm_muscle_ident.experiments.Case` and ``run`` one of its runs;
    ``law`` is the controller's ``law`` parameter (``hinf``, ``pid`` or a controller file),
    ``law_label`` its name in the bag's condition.  Raises :class:`ExperimentError` if a node
    dies, fails to start, or the run exceeds ``wall_timeout``; the bag is then not written.
    The bag is recorded under :func:`recording_path` and renamed when complete, so ``bag``
    exists only whole; an unfinished recording that a killed run left there is discarded.
    """
    bag = pathlib.Path(bag)
    if bag.exists():
        raise FileExistsError(f'{bag} exists: a bag is never overwritten')
    shutil.rmtree(recording_path(bag), ignore_errors=True)
    log_dir = pathlib.Path(log_dir)
    log_dir.mkdir(parents=True, exist_ok=True)
    samples, sample_time = case.samples, case.sample_time_s
    condition = {'case': case.name, 'run': run.label, 'law': law_label, 'controller': str(law),
                 'load_kg': run.load_kg, 'supply_pressure_bar': run.supply_pressure_bar,
                 'reference': run.reference, 'samples': samples,
                 'sample_time_s': sample_time, 'settle_s': case.settle_s}
    rate = 1.0 / sample_time
    # On sim time the watchdog counts simulated periods, as lockstep needs.
    controller_parameters = {'law': str(law), 'use_sim_time': True, 'trigger': 'measurement',
                             'rate_hz': rate, **run.controller_parameters()}
    simulator_parameters = {'load_kg': run.load_kg,
                            'supply_pressure_bar': run.supply_pressure_bar,
                            'publish_rate_hz': rate, 'publish_clock': True, 'lockstep': True,
                            # the controller and this recorder see the run from its start
                            'lockstep_subscribers': 2}
    started = time.monotonic()
    with isolation.claim_domain_id() as claim:
        isolation.isolate_this_process(claim)
        context = rclpy.Context()
        rclpy.init(args=[], context=context, domain_id=claim.domain_id)
        nodes = {}
        writer = SegmentedBagWriter(recording_path(bag), condition, storage=storage)
        completed = False
        executor = recorder = None
        try:
            recorder = ClosedLoopRecorder(writer, samples, context=context)
            executor = EventsExecutor(context=context)
            executor.add_node(recorder)
            # The controller first: the recorder must know its command publisher before it
            # subscribes the measurements, for which the simulator holds its first one
            # (lockstep_subscribers), or the first command could be lost.
            nodes['controller'] = processes.start_node(
                'controller', claim.environment(), str(log_dir / f'{bag.name}.controller.log'),
                controller_parameters, remaps={topics.VALVE_VOLTAGE: CONTROLLER_VOLTAGE})
            _spin_until(executor, recorder.controller_is_up, nodes, started, 60.0,
                        'the controller did not come up', log_dir)
            nodes['simulator'] = processes.start_node(
                'simulator', claim.environment(), str(log_dir / f'{bag.name}.simulator.log'),
                simulator_parameters)
            recorder.attach_measurements()
            _spin_until(executor, lambda: recorder.done, nodes, started, wall_timeout,
                        f'the run did not finish in {wall_timeout:g} s', log_dir)
            if recorder.lockstep_timeouts:
                raise ExperimentError(
                    f'the loop stalled: the simulator advanced {recorder.lockstep_timeouts} '
                    f'period(s) without a command; see the logs in {log_dir}')
            completed = True
        finally:
            for process in nodes.values():
                processes.stop_process(process)
            if executor is not None:
                executor.shutdown()
            if recorder is not None:
                recorder.destroy_node()
            writer.close()
            rclpy.try_shutdown(context=context)
            if not completed:
                shutil.rmtree(writer.path, ignore_errors=True)
    os.replace(writer.path, bag)
    return time.monotonic() - started


def _spin_until(executor, predicate, nodes, started, timeout, failure, log_dir):
    try:
        processes.spin_until(executor, predicate, nodes, started + timeout, failure,
                             error=ExperimentError)
    except ExperimentError as error:
        raise ExperimentError(f'{error}; see the logs in {log_dir}') from None
