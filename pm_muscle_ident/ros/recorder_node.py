"""The ``ident_recorder`` executable: node ``pm_muscle_ident``, PRBS experiments into bags.

It starts at the first measurement.  For each operating condition it sets ``load_kg`` and
``supply_pressure_bar`` on the simulator through the ROS parameter service (skipped with
``set_simulator:=false``, against real hardware), resets it, holds the valve at the PRBS's
low level for ``settle_s`` so the muscle settles (the first command answering the measurement
taken before the change: at least one period), then drives ``valve_voltage`` with the PRBS
for ``prbs.duration_s`` and records ``valve_voltage``, ``muscle_state`` and ``muscle_pressure``
into a rosbag2 bag
(:mod:`pm_muscle_ident.files.bags`: version 9, MCAP or sqlite3, the Jazzy type store, the
offered QoS, the condition in the bag). The valve is answered measurement by measurement and
every message is recorded at its measurement's stamp (the node clock plays no part), so with
the simulator in lockstep an experiment runs deterministically and faster than real time.

With ``campaign:=true`` it runs the paper's nine conditions (2, 4, 8 kg × 4.5, 5.0, 5.5 bar)
into ``output`` as a folder of bags, showing progress; otherwise one experiment into the bag
``output``.  It never overwrites a bag; SIGINT and SIGTERM close the bag being written.
"""

import pathlib
import sys
from typing import Any, Mapping, Optional

from rcl_interfaces.srv import SetParameters
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64
from std_srvs.srv import Trigger

from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name, PrbsExperiment
from pm_muscle_ident.files.bags import BagWriteError, JournalBagWriter, partial_path, STORAGES
from pm_muscle_sim.interface.stamps import serialized_stamp_ns
from pm_muscle_sim.ros import topics
from pm_muscle_sim.ros.node_runner import ConfigurationError, EXIT_CONFIGURATION, run_node
from pm_muscle_sim.ros.parameters import declare_parameters, ParameterSpec
from pm_muscle_sim.ros.serialized import PatchedMessage

NODE_NAME = 'pm_muscle_ident'
CLOSE_WAIT_S = 1.0
"""Wall time a finished bag waits for its last period's pressure."""
MAX_EARLY_PRESSURES = 16
_DEFAULT = PrbsExperiment()

PARAMETERS = (
    ParameterSpec('output', '', 'bag to write, or the folder of a campaign', read_only=True),
    ParameterSpec('campaign', False, "run the paper's nine conditions", read_only=True),
    ParameterSpec('resume', False, 'in a campaign, skip the conditions whose bag exists (to '
                  'finish an interrupted campaign)', read_only=True),
    ParameterSpec('storage', 'mcap', "bag storage: 'mcap' or 'sqlite3'", read_only=True),
    ParameterSpec('load_kg', 4.0, 'load of a single experiment', 0.1, 50.0, 'kg', read_only=True),
    ParameterSpec('supply_pressure_bar', 5.0, 'supply of a single experiment', 1.0, 7.0, 'bar',
                  read_only=True),
    ParameterSpec('set_simulator', True, 'set the condition on the simulator through its '
                  'parameter service (false against real hardware)', read_only=True),
    ParameterSpec('simulator', 'pm_muscle_sim', 'name of the simulator node, relative to this '
                  "node's namespace or absolute", read_only=True),
    ParameterSpec('settle_s', _DEFAULT.settle_s, 'time at the low level before recording', 0.0,
                  600.0, 's', read_only=True),
    ParameterSpec('prbs.low_v', _DEFAULT.low_v, 'PRBS low level', 0.0, 10.0, 'V', read_only=True),
    ParameterSpec('prbs.high_v', _DEFAULT.high_v, 'PRBS high level', 0.0, 10.0, 'V',
                  read_only=True),
    ParameterSpec('prbs.clock_period_s', _DEFAULT.clock_period_s, 'PRBS clock period', 0.01, 100.0,
                  's', read_only=True),
    ParameterSpec('prbs.duration_s', _DEFAULT.duration_s, 'recorded time per experiment', 1.0,
                  36000.0, 's', read_only=True),
    ParameterSpec('prbs.seed', _DEFAULT.seed, 'PRBS register seed', 1, 2 ** 20 - 1,
                  read_only=True),
    ParameterSpec('sample_time_s', _DEFAULT.sample_time_s, 'period of the measurements', 0.001,
                  1.0, 's', read_only=True),
)
"""The recorder's parameters, declared from this table."""


def experiment_of(values: Mapping[str, Any]) -> PrbsExperiment:
    """Return the :class:`PrbsExperiment` that the parameter ``values`` describe."""
    return PrbsExperiment(low_v=values['prbs.low_v'], high_v=values['prbs.high_v'],
                          clock_period_s=values['prbs.clock_period_s'],
                          duration_s=values['prbs.duration_s'], seed=values['prbs.seed'],
                          settle_s=values['settle_s'], sample_time_s=values['sample_time_s'])


class RecorderNode(Node):
    """Drives PRBS experiments on the valve and records them (a state machine per condition)."""

    def __init__(self, **kwargs):
        """Declare the parameters and start the first experiment."""
        super().__init__(NODE_NAME, **kwargs)
        values = declare_parameters(self, PARAMETERS)
        if not values['output']:
            raise ConfigurationError('output:=<bag or folder> is required')
        if values['storage'] not in STORAGES:
            raise ConfigurationError(f'storage must be one of {sorted(STORAGES)}')
        try:
            self._experiment = experiment_of(values)
            self._sequence = self._experiment.sequence()
        except ValueError as error:
            raise ConfigurationError(str(error)) from error
        self._config = values
        self._conditions, self._bags = self._plan(values)
        # The first bag's path is claimed before anything is commanded: a second recorder
        # with the same output stops here, without a single valve command.
        self._claimed = self._claim(0, ConfigurationError) if self._conditions else None
        self._command_pub = self.create_publisher(Float64, topics.VALVE_VOLTAGE,
                                                  topics.COMMAND_QOS)
        # The bag takes serialized messages: recorded as they come, as ros2 bag record does,
        # and the commands as patched bytes (serialized.py), without rclpy's conversions.
        self._command = PatchedMessage(Float64(), ('data',))
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state,
                                 topics.MEASUREMENT_PUBLISHER_QOS, raw=True)
        self.create_subscription(FluidPressure, topics.MUSCLE_PRESSURE, self._on_pressure,
                                 topics.MEASUREMENT_PUBLISHER_QOS, raw=True)
        # A relative name resolves in this node's namespace, as ROS names do (/rig1/...).
        simulator = values['simulator'].rstrip('/')
        self._set_client = self.create_client(SetParameters, f'{simulator}/set_parameters')
        self._reset_client = self.create_client(Trigger, f'{simulator}/reset')
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._pending = None
        self.create_timer(1.0, self._retry_condition, clock=self._steady)
        self._index = -1
        self._record = None         # the bag being recorded
        self._closing = None        # the last one, until its last period's pressure is in
        self._closing_since = 0
        self.create_timer(CLOSE_WAIT_S / 4, self._close_overdue, clock=self._steady)
        self._all_done = False
        self.failed = None
        self._failure_status = 0
        # The first condition starts at the first measurement: the command that ends its
        # settling's first period then always answers one, whatever the order in which the
        # simulator and this node came up (else the record's noise could shift by a sample).
        self._state = 'waiting'
        self.get_logger().info(f'{len(self._conditions)} experiment(s); waiting for the first '
                               f'{topics.MUSCLE_STATE}')

    @staticmethod
    def _plan(values):
        """Return the conditions to run and their bags; refuse to overwrite any bag."""
        output = pathlib.Path(values['output'])
        if values['campaign']:
            conditions = [c for c in CAMPAIGN if not (
                values['resume'] and (output / campaign_bag_name(*c)).exists())]
            bags = [output / campaign_bag_name(*c) for c in conditions]
        else:
            conditions = [(values['load_kg'], values['supply_pressure_bar'])]
            bags = [output]
        for bag in bags:
            if bag.exists() or partial_path(bag).exists():
                raise ConfigurationError(f'{bag} exists: a bag is never overwritten (an '
                                         f'interrupted one: pm-muscle recover {bag})')
        return conditions, bags

    # Experiments --------------------------------------------------------------------------

    @property
    def finished(self) -> bool:
        """Whether the node is done: every bag written and closed, or a failure."""
        return self._all_done and self._closing is None

    @property
    def exit_status(self) -> Optional[int]:
        """None while recording; then 0 when every bag was written, else the failure's status.

        1 for a failed experiment, 2 (:data:`EXIT_CONFIGURATION`) for a bag that appeared at
        its path meanwhile: a bag is never overwritten.
        """
        if not self.finished:
            return None
        return self._failure_status if self.failed else 0

    def _next_condition(self):
        self._index += 1
        if self._index >= len(self._conditions):
            self._all_done = True
            self.get_logger().info(f'done: {len(self._bags)} bag(s) in '
                                   f'{self._config["output"]}')
            return
        self._state = 'configuring'
        self._count = 0
        if self._claimed is None:
            self._claimed = self._claim(self._index)
            if self._claimed is None:
                return
        load, supply = self._conditions[self._index]
        if not self._config['set_simulator']:
            self._start_settling()
            return
        if not self._set_client.wait_for_service(timeout_sec=30.0):
            self._fail(f'no parameter service of {self._config["simulator"]}')
            return
        self._request = SetParameters.Request(parameters=[
            Parameter('load_kg', value=float(load)).to_parameter_msg(),
            Parameter('supply_pressure_bar', value=float(supply)).to_parameter_msg()])
        self._send_condition()

    def _send_condition(self):
        self._sent_at = self._steady.now().nanoseconds
        self._pending = self._set_client.call_async(self._request)
        self._pending.add_done_callback(self._on_set)

    def _retry_condition(self):
        # Fast DDS can drop the answer to a request sent just after discovery: ask again.
        if self._state == 'configuring' and self._pending is not None \
                and not self._pending.done() \
                and self._steady.now().nanoseconds - self._sent_at > 5e9:
            self.get_logger().warning('no answer from the simulator yet: asking again')
            self._pending.remove_done_callback(self._on_set)
            self._send_condition()

    def _on_set(self, future):
        self._pending = None
        results = future.result().results
        if not all(r.successful for r in results):
            self._fail('the simulator refused the condition: '
                       + '; '.join(r.reason for r in results if not r.successful))
            return
        if self._reset_client.wait_for_service(timeout_sec=5.0):
            self._reset_client.call_async(Trigger.Request()).add_done_callback(
                lambda _: self._start_settling())
        else:
            self._start_settling()

    def _start_settling(self):
        load, supply = self._conditions[self._index]
        self.get_logger().info(f'experiment {self._index + 1}/{len(self._conditions)}: '
                               f'{load:g} kg, {supply:g} bar: settling')
        # Answer the measurement a lockstep simulator is waiting on since the condition changed:
        # the first period at the low level.  With at least one such period, the record is the
        # experiment from the reset on, as the core replays it.
        self._state = 'settling'
        self._count = 1
        self._command_pub.publish(Float64(data=self._experiment.low_v))
        if self._count >= self._experiment.settle_samples:
            self._start_recording()

    def _claim(self, index, error=None):
        """Return the writer of bag ``index``, its path claimed (atomically); None on failure.

        A path another recorder claimed meanwhile, or one that cannot be written (under a
        file, on a read-only disk), fails the node with status 2, or raises ``error``.
        """
        condition = self._experiment.condition(*self._conditions[index])
        bag = self._bags[index]
        try:
            bag.parent.mkdir(parents=True, exist_ok=True)
        except OSError as failure:          # a file in the way, a read-only disk
            reason = f'cannot write {bag}: {failure.strerror or failure}'
        else:
            try:
                return JournalBagWriter(bag, condition, storage=self._config['storage'],
                                        namespace=self.get_namespace())
            except FileExistsError as failure:     # another recorder took the path meanwhile
                reason = str(failure)
            except OSError as failure:
                reason = f'cannot write {bag}: {failure.strerror or failure}'
        if error is not None:
            raise error(reason)
        self._fail(reason, EXIT_CONFIGURATION)
        return None

    def _start_recording(self):
        self._close_bag()
        self._record = _Record(self._claimed)
        self._claimed = None
        self._state = 'recording'
        self._count = 0

    def _end_recording(self):
        # The last period's pressure is published after its measurement, on its own topic:
        # keep the bag open until it is in (or for CLOSE_WAIT_S), so that every recorded
        # measurement has its pressure.
        record, self._record = self._record, None
        self._close_bag()           # the one before, if it still waits
        self._closing = record
        self._closing_since = self._steady.now().nanoseconds
        if self._closing.complete or not self.count_publishers(topics.MUSCLE_PRESSURE):
            self._close_bag()

    def _close_overdue(self):
        if (self._closing is not None and self._steady.now().nanoseconds
                - self._closing_since > CLOSE_WAIT_S * 1e9):
            self.get_logger().warning(f'no {topics.MUSCLE_PRESSURE} of the last period within '
                                      f'{CLOSE_WAIT_S:g} s: the bag closes without it')
            self._close_bag()

    def _close_bag(self):
        """Close the bag waiting for its last pressure, and the one being recorded, if any."""
        for record in (self._closing, self._record):
            if record is None:
                continue
            try:
                record.writer.close()
            except BagWriteError as error:      # a full disk: the journal keeps the record
                self._fail(str(error))
                continue
            self.get_logger().info(f'wrote {record.writer.path} '
                                   f'({record.writer.messages} messages)')
        self._closing = self._record = None

    def _fail(self, reason, status=1):
        self.failed, self._failure_status = reason, status
        self._all_done = True
        self.get_logger().error(reason)

    # Measurements -------------------------------------------------------------------------

    def _stamp(self, topic, data):
        try:
            return serialized_stamp_ns(data)
        except ValueError as error:
            self.get_logger().warning(f'ignoring an unreadable {topic}: {error}',
                                      throttle_duration_sec=1.0)
            return None

    def _on_state(self, data):
        stamp = self._stamp(topics.MUSCLE_STATE, data)
        if stamp is None:
            return
        if self._state == 'waiting':
            self._next_condition()
            return
        if self._all_done or self._state == 'configuring':
            return
        if self._state == 'settling':
            self._command_pub.publish(self._command.pack(self._experiment.low_v))
            self._count += 1
            if self._count >= self._experiment.settle_samples:
                self._start_recording()
            return
        command = self._command.pack(float(self._sequence[self._count]))
        self._write(self._record.measurement, stamp, data, command)
        if self._record is None:            # it could not be written: stopped
            return
        self._command_pub.publish(command)
        self._count += 1
        if self._count % max(1, self._experiment.samples // 10) == 0:
            self.get_logger().info(f'experiment {self._index + 1}/{len(self._conditions)}: '
                                   f'{100 * self._count // self._experiment.samples} %')
        if self._count >= self._experiment.samples:
            self._end_recording()
            self._next_condition()

    def _on_pressure(self, data):
        stamp = self._stamp(topics.MUSCLE_PRESSURE, data)
        if stamp is None:
            return
        if self._closing is not None and self._write(self._closing.pressure, stamp, data):
            if self._closing.complete:
                self._close_bag()
        elif self._record is not None:
            self._write(self._record.pressure, stamp, data)

    def _write(self, write, *args):
        """Return ``write(*args)``; on a write error stop, keeping the journal, and say so."""
        try:
            return write(*args)
        except BagWriteError as error:
            # The failed writer's journal is closed and kept; any other bag is closed.
            if self._record is not None and self._record.writer.path == error.path:
                self._record = None
            if self._closing is not None and self._closing.writer.path == error.path:
                self._closing = None
            self._fail(str(error))
            self._close_bag()
            return None

    def destroy_node(self) -> None:
        """Close the bag being written (a clean stop on SIGINT or SIGTERM), then destroy.

        A bag claimed but not yet recorded is given up: its path is free again.
        """
        self._close_bag()
        if self._claimed is not None:
            self._claimed.abort()
            self._claimed = None
        return super().destroy_node()


class _Record:
    """One bag being recorded: measurements as they come, each period's pressure at its stamp.

    The pressure of a period is published just after its measurement, on a topic of its own,
    so it may arrive before or after it: one that comes first waits here for its measurement;
    one of a period before the record's first (the settling's last) is left out.
    """

    def __init__(self, writer):
        self.writer = writer
        self.first = self.last = None
        self._pressure_last = None
        self._early = {}

    @property
    def complete(self) -> bool:
        """Whether the last recorded measurement has its pressure."""
        return self.last is not None and self._pressure_last == self.last

    def measurement(self, stamp: int, state: bytes, command: bytes) -> None:
        """Record a measurement and the command answering it (serialized), at ``stamp``."""
        if self.first is None:
            self.first = stamp
        self.last = stamp
        self.writer.write(topics.MUSCLE_STATE, stamp, state)
        # Stamped with the measurement it answers (records.identification_data).
        self.writer.write(topics.VALVE_VOLTAGE, stamp, command)
        early = self._early.pop(stamp, None)
        if early is not None:
            self._write_pressure(stamp, early)
        for old in [t for t in self._early if t < stamp]:
            del self._early[old]

    def pressure(self, stamp: int, message: bytes) -> bool:
        """Record ``message`` (bytes) if a recorded measurement has ``stamp``; say if it did.

        One of a later stamp is kept until its measurement comes.
        """
        if self.first is not None and self.first <= stamp <= self.last:
            self._write_pressure(stamp, message)
            return True
        if self.last is None or stamp > self.last:
            if len(self._early) < MAX_EARLY_PRESSURES:
                self._early[stamp] = message
        return False

    def _write_pressure(self, stamp, message):
        self.writer.write(topics.MUSCLE_PRESSURE, stamp, message)
        self._pressure_last = max(stamp, self._pressure_last or stamp)


def main(args: Optional[list[str]] = None) -> int:
    """Run the experiments; return the exit status (0 when every bag was written)."""
    return run_node(RecorderNode, NODE_NAME, args, events=True,
                    exit_status=lambda node: node.exit_status)


if __name__ == '__main__':
    sys.exit(main())
