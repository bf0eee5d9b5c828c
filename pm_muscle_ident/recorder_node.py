"""The ``ident_recorder`` executable: node ``pm_muscle_ident``, PRBS experiments into bags.

For each operating condition it sets ``load_kg`` and ``supply_pressure_bar`` on the simulator
through the ROS parameter service (skipped with ``set_simulator:=false``, against real
hardware), resets it, holds the valve at the PRBS's low level for ``settle_s`` so the muscle
settles, then drives ``valve_voltage`` with the PRBS for ``prbs.duration_s`` and records
``valve_voltage``, ``muscle_state`` and ``muscle_pressure`` into a rosbag2 bag
(:mod:`pm_muscle_ident.bags`: version 9, MCAP or sqlite3, the Jazzy type store, the offered QoS,
the condition in the bag).  The valve is answered measurement by measurement and every time
stamp comes from the node clock, so with ``use_sim_time:=true`` and the simulator in lockstep an
experiment runs deterministically and faster than real time.

With ``campaign:=true`` it runs the paper's nine conditions (2, 4, 8 kg × 4.5, 5.0, 5.5 bar)
into ``output`` as a folder of bags, showing progress; otherwise one experiment into the bag
``output``.  It never overwrites a bag; SIGINT and SIGTERM close the bag being written.
"""

import pathlib
import sys

from rcl_interfaces.srv import SetParameters
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64
from std_srvs.srv import Trigger

from pm_muscle_ident.bags import partial_path, SegmentedBagWriter, stamp_ns, STORAGES
from pm_muscle_ident.prbs import prbs
from pm_muscle_sim import topics
from pm_muscle_sim.node_runner import ConfigurationError, run_node
from pm_muscle_sim.ros_params import declare_parameter

NODE_NAME = 'pm_muscle_ident'
CAMPAIGN = [(load, supply) for supply in (4.5, 5.0, 5.5) for load in (2.0, 4.0, 8.0)]


def bag_name(load_kg, supply_bar):
    """Return the campaign's bag name of a condition."""
    return f'prbs_{load_kg:g}kg_{supply_bar:g}bar'.replace('.', 'p')


class RecorderNode(Node):
    """Drives PRBS experiments on the valve and records them (a state machine per condition)."""

    def __init__(self, **kwargs):
        """Declare the parameters and start the first experiment."""
        super().__init__(NODE_NAME, **kwargs)
        declare_parameter(self, 'output', '', 'bag to write, or the folder of a campaign',
                          read_only=True)
        declare_parameter(self, 'campaign', False, "run the paper's nine conditions",
                          read_only=True)
        declare_parameter(self, 'resume', False, 'in a campaign, skip the conditions whose bag '
                          'exists (to finish an interrupted campaign)', read_only=True)
        declare_parameter(self, 'storage', 'mcap', "bag storage: 'mcap' or 'sqlite3'",
                          read_only=True)
        declare_parameter(self, 'load_kg', 4.0, 'load of a single experiment', low=0.1,
                          high=50.0, read_only=True, unit='kg')
        declare_parameter(self, 'supply_pressure_bar', 5.0, 'supply of a single experiment',
                          low=1.0, high=7.0, read_only=True, unit='bar')
        declare_parameter(self, 'set_simulator', True, 'set the condition on the simulator '
                          'through its parameter service (false against real hardware)',
                          read_only=True)
        declare_parameter(self, 'simulator', 'pm_muscle_sim', 'name of the simulator node',
                          read_only=True)
        declare_parameter(self, 'settle_s', 10.0, 'time at the low level before recording',
                          low=0.0, high=600.0, read_only=True, unit='s')
        declare_parameter(self, 'prbs.low_v', 0.0, 'PRBS low level', low=0.0, high=10.0,
                          read_only=True, unit='V')
        declare_parameter(self, 'prbs.high_v', 10.0, 'PRBS high level', low=0.0, high=10.0,
                          read_only=True, unit='V')
        declare_parameter(self, 'prbs.clock_period_s', 1.0, 'PRBS clock period', low=0.01,
                          high=100.0, read_only=True, unit='s')
        declare_parameter(self, 'prbs.duration_s', 120.0, 'recorded time per experiment',
                          low=1.0, high=36000.0, read_only=True, unit='s')
        declare_parameter(self, 'prbs.seed', 1, 'PRBS register seed', low=1, high=2 ** 20 - 1,
                          read_only=True)
        declare_parameter(self, 'sample_time_s', 0.01, 'period of the measurements',
                          low=0.001, high=1.0, read_only=True, unit='s')
        value = {name: self.get_parameter(name).value for name in (
            'output', 'campaign', 'resume', 'storage', 'load_kg', 'supply_pressure_bar',
            'set_simulator', 'simulator', 'settle_s', 'prbs.low_v', 'prbs.high_v',
            'prbs.clock_period_s', 'prbs.duration_s', 'prbs.seed', 'sample_time_s')}
        if not value['output']:
            raise ConfigurationError('output:=<bag or folder> is required')
        if value['storage'] not in STORAGES:
            raise ConfigurationError(f'storage must be one of {sorted(STORAGES)}')
        if value['prbs.low_v'] >= value['prbs.high_v']:
            raise ConfigurationError('prbs.low_v must be below prbs.high_v')
        self._config = value
        output = pathlib.Path(value['output'])
        if value['campaign']:
            conditions = list(CAMPAIGN)
            if value['resume']:
                conditions = [c for c in conditions if not (output / bag_name(*c)).exists()]
            self._bags = [output / bag_name(*c) for c in conditions]
        else:
            conditions = [(value['load_kg'], value['supply_pressure_bar'])]
            self._bags = [output]
        for bag in self._bags:
            if bag.exists() or partial_path(bag).exists():
                raise ConfigurationError(f'{bag} exists: a bag is never overwritten (an '
                                         f'interrupted one: pm-muscle recover {bag})')
        self._conditions = conditions
        ts = value['sample_time_s']
        clock = max(1, int(round(value['prbs.clock_period_s'] / ts)))
        self._samples = int(round(value['prbs.duration_s'] / ts))
        self._sequence = prbs(self._samples, clock_period=clock,
                              levels=(value['prbs.low_v'], value['prbs.high_v']),
                              seed=value['prbs.seed'])
        self._settle_samples = int(round(value['settle_s'] / ts))
        self._command_pub = self.create_publisher(Float64, topics.VALVE_VOLTAGE,
                                                  topics.COMMAND_QOS)
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state,
                                 topics.MEASUREMENT_PUBLISHER_QOS)
        self.create_subscription(FluidPressure, topics.MUSCLE_PRESSURE, self._on_pressure,
                                 topics.MEASUREMENT_PUBLISHER_QOS)
        simulator = value['simulator']
        self._set_client = self.create_client(SetParameters, f'/{simulator}/set_parameters')
        self._reset_client = self.create_client(Trigger, f'/{simulator}/reset')
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._pending = None
        self.create_timer(1.0, self._retry_condition, clock=self._steady)
        self._index = -1
        self._writer = None
        self.finished = False
        self.failed = None
        self._next_condition()

    # Experiments --------------------------------------------------------------------------

    def _next_condition(self):
        self._close_bag()
        self._index += 1
        if self._index >= len(self._conditions):
            self.finished = True
            self.get_logger().info(f'done: {len(self._bags)} bag(s) in '
                                   f'{self._config["output"]}')
            return
        self._state = 'configuring'
        self._count = 0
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
        self._state = 'settling'
        self._count = 0
        load, supply = self._conditions[self._index]
        self.get_logger().info(f'experiment {self._index + 1}/{len(self._conditions)}: '
                               f'{load:g} kg, {supply:g} bar: settling')
        # Answer the measurement a lockstep simulator is waiting on since the condition changed.
        self._command_pub.publish(Float64(data=self._config['prbs.low_v']))

    def _start_recording(self):
        load, supply = self._conditions[self._index]
        condition = {'load_kg': load, 'supply_pressure_bar': supply,
                     'sample_time_s': self._config['sample_time_s'],
                     'prbs': {k.split('.', 1)[1]: self._config[k] for k in self._config
                              if k.startswith('prbs.')}}
        bag = self._bags[self._index]
        bag.parent.mkdir(parents=True, exist_ok=True)
        self._writer = SegmentedBagWriter(bag, condition, storage=self._config['storage'])
        self._state = 'recording'
        self._count = 0

    def _close_bag(self):
        if self._writer is not None:
            self._writer.close()
            self.get_logger().info(f'wrote {self._writer.path} '
                                   f'({self._writer.messages} messages)')
            self._writer = None

    def _fail(self, reason):
        self.failed = reason
        self.finished = True
        self.get_logger().error(reason)

    # Measurements -------------------------------------------------------------------------

    def _on_state(self, msg):
        if self.finished or self._state == 'configuring':
            return
        if self._state == 'settling':
            self._command_pub.publish(Float64(data=self._config['prbs.low_v']))
            self._count += 1
            if self._count >= self._settle_samples:
                self._start_recording()
            return
        stamp = stamp_ns(msg)
        voltage = float(self._sequence[self._count])
        command = Float64(data=voltage)
        self._writer.write(topics.MUSCLE_STATE, stamp, serialize_message(msg))
        # Stamped with the measurement it answers (pm_muscle_ident.bags.identification_data).
        self._writer.write(topics.VALVE_VOLTAGE, stamp, serialize_message(command))
        self._command_pub.publish(command)
        self._count += 1
        if self._count % max(1, self._samples // 10) == 0:
            self.get_logger().info(f'experiment {self._index + 1}/{len(self._conditions)}: '
                                   f'{100 * self._count // self._samples} %')
        if self._count >= self._samples:
            self._next_condition()

    def _on_pressure(self, msg):
        if self._writer is not None and self._state == 'recording':
            self._writer.write(topics.MUSCLE_PRESSURE, stamp_ns(msg), serialize_message(msg))

    def destroy_node(self):
        """Close the bag being written (a clean stop on SIGINT or SIGTERM), then destroy."""
        self._close_bag()
        return super().destroy_node()


class _Runner(RecorderNode):
    """Stops spinning when the experiments are done."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        # Wall time: in lockstep the simulated clock stops once nobody answers the simulator.
        self.create_timer(0.2, self._check_done, clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _check_done(self):
        if self.finished:
            raise SystemExit(1 if self.failed else 0)


def main(args=None):
    """Run the experiments; return the exit status (0 when every bag was written)."""
    try:
        return run_node(_Runner, NODE_NAME, args)
    except SystemExit as done:
        return done.code


if __name__ == '__main__':
    sys.exit(main())
