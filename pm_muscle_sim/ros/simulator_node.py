"""The ``simulator`` executable: node ``pm_muscle_sim``, the nonlinear plant on ROS topics.

Subscribes ``valve_voltage`` (std_msgs/Float64, V) and ``external_force`` (std_msgs/Float64,
N along the muscle's axis, positive extending it: it adds to the load's weight); publishes
``muscle_state`` (sensor_msgs/JointState, m and m/s), ``muscle_pressure``
(sensor_msgs/FluidPressure, absolute Pa), ``/diagnostics`` at 1 Hz and, with
``publish_clock:=true``, ``/clock``; the pressure and the clock only while something
subscribes them (in lockstep every period counts).

Time runs in one of three modes:

* real time (default): the plant advances with the wall clock (real-time factor 1), one
  control period of ``1/publish_rate_hz`` per measurement;
* ``publish_clock:=true``: as above, and the simulator is the time source, publishing the
  simulated time on ``/clock`` every control period (nodes with ``use_sim_time:=true``
  follow it);
* ``lockstep:=true`` (needs ``publish_clock:=true``): after publishing the measurement of a
  period the plant waits for the next ``valve_voltage`` command, then advances one period.
  A closed loop runs deterministically and as fast as its nodes allow.  If no command comes
  within ``lockstep_timeout_s`` of wall time the plant advances anyway with the last command;
  those timeouts are counted in the diagnostics (before the first command they are only the
  wait for a controller and are counted apart).  The first measurement waits until
  ``lockstep_subscribers`` subscriptions of ``muscle_state`` have matched, so that a
  controller and a recorder started with the simulator both receive the run from its start.
  ``lockstep_max_speed`` caps the loop's speed, as a multiple of real time (0: none), for
  whatever listens from a process of its own and must keep up: each period then takes at
  least its period over that factor of wall time; the loop stays as deterministic.

An external force, a load or any other plant parameter that changes acts from the start of
the next period the plant advances: in lockstep, what arrives before period k's command acts
from period k on (the period that starts at the last measurement's stamp).  Each change is
announced at once on ``/diagnostics``, stamped with the start of the period it acts from, so
that a recorder knows it to the period.
"""

import math
import sys
import time
from typing import Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64
from std_srvs.srv import Trigger

from pm_muscle_sim.model import muscle, plant, units, valve
from pm_muscle_sim.model.sensor import Potentiometer
from pm_muscle_sim.ros import diagnostics, topics
from pm_muscle_sim.ros.node_runner import ConfigurationError, run_node
from pm_muscle_sim.ros.parameters import check_finite, declare_parameters
from pm_muscle_sim.ros.serialized import PatchedMessage, read_float64
from pm_muscle_sim.ros.simulator_parameters import (core_parameters, max_speed_problem, PARAMETERS,
                                                    PLANT_PARAMETERS)

NODE_NAME = 'pm_muscle_sim'
MAX_CATCH_UP_PERIODS = 100
"""In real time, the most periods one timer tick advances before the plant falls behind."""


class SimulatorNode(Node):
    """Wires :class:`pm_muscle_sim.model.plant.MusclePlant` to topics, parameters and time."""

    def __init__(self, **kwargs):
        """Declare the parameters, create the plant and start the chosen time mode."""
        super().__init__(NODE_NAME, **kwargs)
        values = declare_parameters(self, PARAMETERS)
        try:
            plant_params, sensor_params = core_parameters(values)
            self._plant = plant.MusclePlant(plant_params,
                                            internal_rate_hz=values['internal_rate_hz'])
        except ValueError as error:
            raise ConfigurationError(str(error)) from error
        self._read_time_mode(values)
        self._sensor = Potentiometer(sensor_params)
        self._voltage = 0.0
        self._step = 0                 # control periods simulated so far
        self._invalid_commands = 0
        self._clamped_commands = 0
        self._max_force = values['max_external_force_n']
        self._forces = 0
        self._invalid_forces = 0
        self._clamped_forces = 0
        self._factor = 0.0             # the real-time factor of the last diagnostics period
        self._commands = 0
        self._lockstep_timeouts = 0
        self._startup_timeouts = 0
        self._awaiting_subscribers = False
        self._behind_periods = 0
        self._late_periods = 0          # real time: periods published after their due tick
        self._late_reported = 0
        self._longest_gap = 0.0         # real time: the longest wall time between two ticks
        self._connect()
        self._start_clock()
        mode = 'lockstep' if self._lockstep else 'real time'
        self.get_logger().info(
            f'simulating the {values["model"]} model, {plant_params.load_kg:g} kg at '
            f'{units.pa_to_bar(plant_params.supply_pressure):g} bar, '
            f'{values["publish_rate_hz"]:g} Hz, {mode}'
            + (', publishing /clock' if self._publish_clock else ''))

    def _read_time_mode(self, values):
        """Take the period and the time mode from the parameters; refuse impossible ones."""
        self._period_ns = int(round(1e9 / values['publish_rate_hz']))
        self._period = self._period_ns * 1e-9
        self._publish_clock = values['publish_clock']
        self._lockstep = values['lockstep']
        self._lockstep_timeout = values['lockstep_timeout_s']
        self._max_speed = values['lockstep_max_speed']
        problem = max_speed_problem(self._max_speed)
        if problem:
            raise ConfigurationError(problem)
        self._lockstep_subscribers = values['lockstep_subscribers']
        self._frame_id = values['frame_id']
        if self._lockstep and not self._publish_clock:
            raise ConfigurationError('lockstep:=true needs publish_clock:=true: in lockstep '
                                     'the simulated time is only known through /clock')
        if self._publish_clock and self.get_parameter('use_sim_time').value:
            raise ConfigurationError('publish_clock:=true and use_sim_time:=true: the '
                                     'simulator cannot follow the clock it publishes')

    def _connect(self):
        """Create the publishers, the subscription, the service and the parameter callbacks."""
        measurement_qos = (topics.RECORDED_PUBLISHER_QOS if self._lockstep
                           else topics.MEASUREMENT_PUBLISHER_QOS)
        self._make_messages()
        # In lockstep the run starts when its subscribers are matched: at once, by the event.
        self._state_pub = self.create_publisher(
            JointState, topics.MUSCLE_STATE, measurement_qos,
            event_callbacks=PublisherEventCallbacks(matched=self._on_state_matched))
        self._pressure_pub = self.create_publisher(FluidPressure, topics.MUSCLE_PRESSURE,
                                                   measurement_qos)
        self._clock_pub = (self.create_publisher(ClockMsg, topics.CLOCK, topics.CLOCK_QOS)
                           if self._publish_clock else None)
        self._diagnostics_pub = self.create_publisher(
            DiagnosticArray, topics.DIAGNOSTICS, topics.DIAGNOSTICS_QOS)
        # Taken as bytes and read without rclpy's conversion (serialized.py): in lockstep the
        # loop waits for every one.
        self.create_subscription(Float64, topics.VALVE_VOLTAGE, self._on_valve_voltage,
                                 topics.COMMAND_QOS, raw=True)
        self.create_subscription(Float64, topics.EXTERNAL_FORCE, self._on_external_force,
                                 topics.COMMAND_QOS, raw=True)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)

    def _start_clock(self):
        """Start the timers of the time mode and, unless waiting for subscribers, the run."""
        # Timers run on the steady wall clock whatever use_sim_time says: the simulator is
        # the source of simulated time, never its follower.
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._wall_start = self._steady_seconds()
        self._ros_start_ns = self.get_clock().now().nanoseconds
        self._last_publish_wall = self._wall_start
        self._diag_wall, self._diag_step = self._wall_start, 0
        if self._lockstep:
            self.create_timer(min(0.25 * self._lockstep_timeout, 0.05),
                              self._check_lockstep_timeout, clock=self._steady)
        else:
            self.create_timer(self._period, self._real_time_tick, clock=self._steady)
        self.create_timer(diagnostics.PERIOD_S, self._publish_diagnostics, clock=self._steady)
        self._awaiting_subscribers = (self._lockstep and self._state_pub.get_subscription_count()
                                      < self._lockstep_subscribers)
        if not self._awaiting_subscribers:
            self._publish_measurement()

    @property
    def lockstep_timeouts(self) -> int:
        """Periods advanced in lockstep without a command (after the first one)."""
        return self._lockstep_timeouts

    # Parameters ---------------------------------------------------------------------------

    def _validate_parameters(self, params):
        reason = check_finite(params)
        if reason:
            return SetParametersResult(successful=False, reason=reason)
        proposed = {p.name: p.value for p in params}
        problem = max_speed_problem(proposed.get('lockstep_max_speed', 0.0))
        if problem:
            return SetParametersResult(successful=False, reason=problem)
        if any(name in proposed for name in PLANT_PARAMETERS):
            values = {name: proposed.get(name, self.get_parameter(name).value)
                      for name in PLANT_PARAMETERS}
            try:
                plant_params, _ = core_parameters(values)
                # The plant's own check: parameters it cannot integrate are refused here.
                plant.integration_rate_hz(plant_params, self._plant.internal_rate_hz)
            except (ValueError, TypeError) as error:
                return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params):
        names = {p.name for p in params}
        if names & set(PLANT_PARAMETERS):
            plant_params, sensor_params = core_parameters(
                {name: self.get_parameter(name).value for name in PLANT_PARAMETERS})
            self._plant.params = plant_params
            self._sensor.params = sensor_params
            self.get_logger().info('parameters changed: ' + ', '.join(
                f'{p.name}={p.value}' for p in params))
            self._announce()
        if 'lockstep_timeout_s' in names:
            self._lockstep_timeout = self.get_parameter('lockstep_timeout_s').value
        if 'lockstep_max_speed' in names:
            self._max_speed = self.get_parameter('lockstep_max_speed').value
        if 'max_external_force_n' in names:
            # The force in effect stays until the next message, which the new limit clamps.
            self._max_force = self.get_parameter('max_external_force_n').value

    # Commands -----------------------------------------------------------------------------

    def _on_valve_voltage(self, data):
        voltage, problem = _finite_float64(data, 'valve voltage', topics.VALVE_VOLTAGE)
        self._commands += 1
        if problem is not None:
            self._invalid_commands += 1
            self.get_logger().warning(
                f'ignoring {problem}; holding {self._voltage:g} V '
                f'({self._invalid_commands} ignored so far)', throttle_duration_sec=1.0)
        else:
            clamped = min(max(voltage, 0.0), valve.MAX_VOLTAGE)
            if clamped != voltage:
                self._clamped_commands += 1
                self.get_logger().warning(
                    f'valve voltage {voltage:g} V outside 0-{valve.MAX_VOLTAGE:g} V, clamped',
                    throttle_duration_sec=1.0)
            self._voltage = clamped
        if self._lockstep and not self._awaiting_subscribers:
            if self._max_speed:
                # Paced: the callback holds the loop, which has nothing else to do meanwhile.
                wait = (self._last_publish_wall + self._period / self._max_speed
                        - self._steady_seconds())
                if wait > 0.0:
                    time.sleep(wait)
            self._advance(1)

    def _on_external_force(self, data):
        force, problem = _finite_float64(data, 'external force', topics.EXTERNAL_FORCE)
        self._forces += 1
        if problem is not None:
            self._invalid_forces += 1
            self.get_logger().warning(
                f'ignoring {problem}; holding {self._plant.external_force:g} N '
                f'({self._invalid_forces} ignored so far)', throttle_duration_sec=1.0)
            return
        clamped = min(max(force, -self._max_force), self._max_force)
        if clamped != force:
            self._clamped_forces += 1
            self.get_logger().warning(
                f'external force {force:g} N beyond ±{self._max_force:g} N '
                '(max_external_force_n), clamped', throttle_duration_sec=1.0)
        if clamped != self._plant.external_force:
            self._plant.external_force = clamped
            self._announce()

    def _on_reset(self, request, response):
        self._plant.reset()
        if self._plant.external_force:
            self._plant.external_force = 0.0
            self._announce()
        seconds, nanoseconds = self._sim_stamp_parts()
        response.success = True
        # The stamp says which measurements came after it: those stamped later.
        response.message = (f'plant reset to deflated and at rest at stamp '
                            f'{seconds}.{nanoseconds:09d}')
        self.get_logger().info(response.message)
        return response

    # Time ---------------------------------------------------------------------------------

    @staticmethod
    def _steady_seconds():
        # The clock of the steady timers (CLOCK_MONOTONIC), read without building a ROS Time:
        # in lockstep this runs every period.
        return time.monotonic()

    def _real_time_tick(self):
        now = self._steady_seconds()
        due = int((now - self._wall_start) / self._period)
        behind = due - self._step
        if behind > 1:
            # A late tick: those periods go out in a burst, each after its due time.
            self._late_periods += behind - 1
            self._longest_gap = max(self._longest_gap, now - self._last_publish_wall)
        if behind > MAX_CATCH_UP_PERIODS:
            # The machine cannot keep up: drop the backlog rather than burst through it.
            self._behind_periods += behind - 1
            self._wall_start += (behind - 1) * self._period
            behind = 1
        if behind > 0:
            self._advance(behind)

    def _check_lockstep_timeout(self):
        if self._awaiting_subscribers:
            self._start_if_subscribed()     # the matched event's fallback
            return
        if self._steady_seconds() - self._last_publish_wall < self._lockstep_timeout:
            return
        if self._commands:
            self._lockstep_timeouts += 1
            self.get_logger().warning(
                f'no valve_voltage within {self._lockstep_timeout:g} s; advancing with '
                f'{self._voltage:g} V ({self._lockstep_timeouts} timeouts)',
                throttle_duration_sec=1.0)
        else:
            self._startup_timeouts += 1
        self._advance(1)

    def _on_state_matched(self, info):
        self._start_if_subscribed()

    def _start_if_subscribed(self):
        if (self._awaiting_subscribers
                and self._state_pub.get_subscription_count() >= self._lockstep_subscribers):
            self._awaiting_subscribers = False
            self._publish_measurement()

    def _advance(self, periods):
        for _ in range(periods):
            self._plant.advance(self._voltage, self._period)
            self._step += 1
            self._publish_measurement()

    def _sim_stamp(self):
        """Return the stamp of the current period, as builtin_interfaces/Time."""
        stamp = ClockMsg().clock
        stamp.sec, stamp.nanosec = self._sim_stamp_parts()
        return stamp

    def _sim_stamp_parts(self):
        nanoseconds = self._step * self._period_ns
        if not self._publish_clock:
            nanoseconds += self._ros_start_ns
        return divmod(nanoseconds, 1_000_000_000)

    def _make_messages(self):
        """Prepare the messages published every period, as bytes with their numbers patched.

        Their strings and sizes never change, so each is serialized once and only its stamp
        and values are written into the bytes per period (:mod:`serialized`): rclpy's
        conversion and serialization of a JointState cost more than publishing it.
        """
        joint = JointState(name=[topics.JOINT_NAME], position=[0.0], velocity=[0.0],
                           effort=[0.0])
        joint.header.frame_id = self._frame_id
        self._joint = PatchedMessage(joint, ('header.stamp.sec', 'header.stamp.nanosec',
                                             'position[0]', 'velocity[0]', 'effort[0]'))
        pressure = FluidPressure()
        pressure.header.frame_id = self._frame_id
        self._pressure = PatchedMessage(pressure, ('header.stamp.sec', 'header.stamp.nanosec',
                                                   'fluid_pressure'))
        self._clock_message = PatchedMessage(ClockMsg(), ('clock.sec', 'clock.nanosec'))

    def _publish_measurement(self):
        seconds, nanoseconds = self._sim_stamp_parts()
        state = self._plant.state
        self._state_pub.publish(self._joint.pack(
            seconds, nanoseconds, self._sensor.measure(state.contraction, self._step),
            state.velocity, muscle.contractile_force(state.pressure, self._plant.params.muscle)))
        # Topics nobody listens to are not published: in lockstep every period counts.
        if self._pressure_pub.get_subscription_count():
            self._pressure_pub.publish(self._pressure.pack(
                seconds, nanoseconds, units.gauge_to_absolute(state.pressure)))
        if self._clock_pub is not None and self._clock_pub.get_subscription_count():
            # After the measurement, so that a node woken by this tick already has it queued.
            self._clock_pub.publish(self._clock_message.pack(seconds, nanoseconds))
        self._last_publish_wall = self._steady_seconds()

    # Diagnostics --------------------------------------------------------------------------

    def _publish_diagnostics(self):
        now = self._steady_seconds()
        wall = now - self._diag_wall
        self._factor = (self._step - self._diag_step) * self._period / wall if wall > 0 else 0.0
        self._diag_wall, self._diag_step = now, self._step
        self._send_diagnostics(wall)
        self._late_reported, self._longest_gap = self._late_periods, 0.0

    def _announce(self):
        """Publish the diagnostics now: a change, stamped with the period it acts from."""
        self._send_diagnostics(self._steady_seconds() - self._diag_wall)

    def _send_diagnostics(self, wall):
        state, params = self._plant.state, self._plant.params
        problems = []
        if self._invalid_commands:
            problems.append(f'{self._invalid_commands} non-finite commands ignored')
        if self._invalid_forces:
            problems.append(f'{self._invalid_forces} non-finite external forces ignored')
        if self._lockstep_timeouts:
            problems.append(f'{self._lockstep_timeouts} lockstep timeouts')
        if self._behind_periods:
            problems.append(f'{self._behind_periods} periods dropped behind real time')
        if self._late_periods > self._late_reported:
            problems.append(f'{self._late_periods - self._late_reported} periods published '
                            f'late in the last {wall:.1f} s (longest gap '
                            f'{self._longest_gap * 1e3:.0f} ms)')
        values = {
            'mode': 'lockstep' if self._lockstep else 'real time',
            'sim_time_s': f'{self._step * self._period:.3f}',
            'real_time_factor': f'{self._factor:.2f}',
            'model': self.get_parameter('model').value,
            'core': self._plant.core,
            'integration_rate_hz': f'{self._plant.integration_rate_hz:g}',
            diagnostics.LOAD_KG: repr(params.load_kg),
            diagnostics.EXTERNAL_FORCE_N: repr(self._plant.external_force),
            'supply_pressure_bar': f'{units.pa_to_bar(params.supply_pressure):g}',
            'valve_voltage_v': f'{self._voltage:.4f}',
            'contraction_m': f'{state.contraction:.6f}',
            'pressure_pa_gauge': f'{state.pressure:.1f}',
            'damping_branch': 'inflation' if state.inflating else 'deflation',
            'commands': str(self._commands),
            'invalid_commands': str(self._invalid_commands),
            'clamped_commands': str(self._clamped_commands),
            'external_forces': str(self._forces),
            'invalid_external_forces': str(self._invalid_forces),
            'clamped_external_forces': str(self._clamped_forces),
            diagnostics.LOCKSTEP_TIMEOUTS: str(self._lockstep_timeouts),
            'startup_timeouts': str(self._startup_timeouts),
            'behind_periods': str(self._behind_periods),
            'late_periods': str(self._late_periods),
            'longest_gap_s': f'{self._longest_gap:.4f}',
        }
        level = DiagnosticStatus.WARN if problems else DiagnosticStatus.OK
        self._diagnostics_pub.publish(diagnostics.status_array(
            self, diagnostics.PLANT, level, '; '.join(problems) or 'simulating', values,
            self._sim_stamp()))


def _finite_float64(data, what, topic):
    """Return (the value of a serialized Float64, None) or (None, what is wrong with it)."""
    try:
        value = read_float64(data)
    except ValueError as error:
        return None, f'an unreadable {topic} ({error})'
    return (value, None) if math.isfinite(value) else (None, f'a non-finite {what} ({value})')


def main(args: Optional[list[str]] = None) -> int:
    """Run the node until SIGINT or SIGTERM; return the exit status."""
    return run_node(SimulatorNode, NODE_NAME, args, events=True)


if __name__ == '__main__':
    sys.exit(main())
