"""The ``controller`` executable: node ``pm_muscle_controller``, the H∞ or PID law on a timer.

Subscribes ``muscle_state`` (sensor-data QoS) and ``reference`` (std_msgs/Float64, m, used when
``reference.mode`` is ``topic``); publishes ``valve_voltage`` every 1/``rate_hz`` on the node
clock (so it follows ``/clock`` with ``use_sim_time:=true``, and the simulator's lockstep) and
``/diagnostics`` at 1 Hz.  With each command it publishes ``tracked_reference``
(sensor_msgs/JointState, position = the reference of that period [m]), stamped with the
measurement the command answers, or with the node clock in timer mode, so that a recorded
experiment pairs every reference with its measurement exactly (the RMS of eq. 15).

With ``trigger:=measurement`` the law runs on each measurement instead, which removes up to a
period of latency against a free-running sensor; the timer then only runs the watchdog, and
the reference generator runs on the measurements' stamps, so that the reference of a period is
r(stamp) on whatever clock the node runs (a lockstep experiment need not follow ``/clock``).

Safety: when no ``muscle_state`` has arrived for ``watchdog_periods`` control periods in a row
the valve is vented (0 V) and the diagnostics report ERROR; when measurements return the law
resumes bumplessly from 0 V.  A non-finite measurement or reference is never used: the last
valid value holds and it is counted.  Changing ``law`` or the gains at run time rebuilds the law
and initializes it to continue from the present output (bumpless transfer).  The service
``~/reset`` (std_srvs/Trigger) zeroes the law's state and restarts the reference generator.
"""

import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.time import Time
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Header
from std_srvs.srv import Trigger

from pm_muscle_control import laws
from pm_muscle_control.controller_file import ControllerFileError, load_controller_file
from pm_muscle_control.reference import MODES, ReferenceGenerator
from pm_muscle_sim import topics
from pm_muscle_sim.node_runner import ConfigurationError, run_node
from pm_muscle_sim.ros_params import check_finite, declare_parameter

NODE_NAME = 'pm_muscle_controller'
DIAGNOSTICS_PERIOD_S = 1.0
_KP, _KI, _KD = laws.paper_pid_gains()

_LAW_PARAMETERS = ('law', 'output_min_v', 'output_max_v', 'lti.method', 'lti.anti_windup',
                   'pid.kp', 'pid.ki', 'pid.kd', 'pid.derivative_filter_s',
                   'pid.derivative_on_measurement', 'pid.feedforward_v', 'pid.anti_windup')
_REFERENCE_PARAMETERS = ('reference.mode', 'reference.amplitude_m', 'reference.offset_m',
                         'reference.period_s', 'reference.start_s')


def build_law(values, sample_time):
    """Return the control law that the parameter ``values`` (a name → value mapping) select.

    ``law`` is ``hinf`` (the paper's eq. 14), ``pid`` (the PID with ``pid.*``, by default the
    paper's Ziegler–Nichols gains) or the path of a controller file.  Raises ValueError with the
    reason if they do not make a valid law.
    """
    limits = (values['output_min_v'], values['output_max_v'])
    law = values['law']
    if law == 'pid':
        return laws.Pid(values['pid.kp'], values['pid.ki'], values['pid.kd'], sample_time,
                        derivative_filter_s=values['pid.derivative_filter_s'],
                        derivative_on_measurement=values['pid.derivative_on_measurement'],
                        feedforward=values['pid.feedforward_v'], limits=limits,
                        anti_windup=values['pid.anti_windup'])
    if law == 'hinf':
        controller = laws.paper_hinf_controller()
    elif law.endswith(('.yaml', '.yml')):
        controller, _ = load_controller_file(law)
    else:
        raise ValueError(f"law must be 'hinf', 'pid' or a controller file (.yaml), got {law!r}")
    return laws.LtiLaw(controller, sample_time, method=values['lti.method'], limits=limits,
                       anti_windup=values['lti.anti_windup'])


def build_reference(values):
    """Return the reference generator of ``values``, or None for the ``reference`` topic."""
    mode = values['reference.mode']
    if mode not in MODES:
        raise ValueError(f'reference.mode must be one of {MODES}, got {mode!r}')
    if mode == 'topic':
        return None
    return ReferenceGenerator(mode, values['reference.amplitude_m'],
                              values['reference.offset_m'], values['reference.period_s'],
                              values['reference.start_s'])


class ControllerNode(Node):
    """Wires a :mod:`pm_muscle_control.laws` law to topics, parameters and the node clock."""

    def __init__(self, **kwargs):
        """Declare the parameters, build the law and start the control timer."""
        super().__init__(NODE_NAME, **kwargs)
        self._declare_parameters()
        rate = self.get_parameter('rate_hz').value
        self._period = 1.0 / rate
        self._watchdog_periods = self.get_parameter('watchdog_periods').value
        trigger = self.get_parameter('trigger').value
        if trigger not in ('timer', 'measurement'):
            raise ConfigurationError(f"trigger must be 'timer' or 'measurement', got {trigger!r}")
        self._measurement_triggered = trigger == 'measurement'
        try:
            self._law = build_law(self._values(_LAW_PARAMETERS), self._period)
            self._reference_generator = build_reference(self._values(_REFERENCE_PARAMETERS))
        except ValueError as error:
            raise ConfigurationError(str(error)) from error
        self._measurement = None
        self._measurement_stamp = None
        self._reference_from_topic = 0.0
        self._fresh_measurement = False
        self._periods_without_measurement = 0
        self._venting = False
        self._start_ns = None
        self._output = 0.0
        self._reference = math.nan
        self._counts = {'ticks': 0, 'invalid_measurements': 0, 'invalid_references': 0,
                        'watchdog_trips': 0, 'saturated_ticks': 0}
        self._compute_times = []
        self._tick_periods = []
        self._last_tick_wall = None

        self._command_pub = self.create_publisher(Float64, topics.VALVE_VOLTAGE,
                                                  topics.COMMAND_QOS)
        self._tracked_pub = self.create_publisher(JointState, topics.TRACKED_REFERENCE,
                                                  topics.COMMAND_QOS)
        self._diagnostics_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                                      topics.DIAGNOSTICS_QOS)
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state,
                                 topics.MEASUREMENT_SUBSCRIBER_QOS)
        self.create_subscription(Float64, topics.REFERENCE, self._on_reference,
                                 topics.COMMAND_QOS)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self.create_timer(self._period, self._tick)
        self.create_timer(DIAGNOSTICS_PERIOD_S, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'law {self.get_parameter("law").value} at {rate:g} Hz, '
                               f'reference {self.get_parameter("reference.mode").value}')

    def _declare_parameters(self):
        declare_parameter(self, 'law', 'hinf',
                          "control law: 'hinf' (paper eq. 14), 'pid' or a controller file")
        declare_parameter(self, 'rate_hz', 100.0, 'control rate on the node clock', low=1.0,
                          high=1000.0, read_only=True, unit='Hz')
        declare_parameter(self, 'trigger', 'timer',
                          "run the law on the 'timer' (rate_hz, node clock) or on each "
                          "'measurement' (the timer then only watches for missing ones)",
                          read_only=True)
        declare_parameter(self, 'watchdog_periods', 3, 'periods without muscle_state before '
                          'venting', low=1, high=1000, read_only=True)
        declare_parameter(self, 'output_min_v', 0.0, 'lowest valve command', low=0.0,
                          high=10.0, unit='V')
        declare_parameter(self, 'output_max_v', 10.0, 'highest valve command', low=0.0,
                          high=10.0, unit='V')
        declare_parameter(self, 'lti.method', 'tustin',
                          "discretization of an LTI law: 'tustin' or 'zoh'")
        declare_parameter(self, 'lti.anti_windup', 'observer',
                          "anti-windup of an LTI law: 'observer' or 'none'")
        declare_parameter(self, 'pid.kp', _KP, 'PID proportional gain', low=0.0, high=1e6,
                          unit='V/m')
        declare_parameter(self, 'pid.ki', _KI, 'PID integral gain', low=0.0, high=1e6,
                          unit='V/(m*s)')
        declare_parameter(self, 'pid.kd', _KD, 'PID derivative gain', low=0.0, high=1e6,
                          unit='V*s/m')
        declare_parameter(self, 'pid.derivative_filter_s', 0.01,
                          'PID derivative filter time constant (0: none)', low=0.0, high=10.0,
                          unit='s')
        declare_parameter(self, 'pid.derivative_on_measurement', False,
                          'PID derivative of -measurement instead of the error')
        declare_parameter(self, 'pid.feedforward_v', 0.0, 'PID constant feedforward',
                          low=0.0, high=10.0, unit='V')
        declare_parameter(self, 'pid.anti_windup', 'back_calculation',
                          "PID anti-windup: 'none', 'back_calculation' or "
                          "'conditional_integration'")
        declare_parameter(self, 'reference.mode', 'topic',
                          "reference: 'topic', 'step', 'square' or 'sine'")
        declare_parameter(self, 'reference.amplitude_m', 0.01,
                          'step size, or half the peak-to-peak of a wave', low=-0.1,
                          high=0.1, unit='m')
        declare_parameter(self, 'reference.offset_m', 0.0, 'reference before the start, or '
                          'centre of a wave', low=0.0, high=0.1, unit='m')
        declare_parameter(self, 'reference.period_s', 10.0, 'period of a wave', low=0.01,
                          high=3600.0, unit='s')
        declare_parameter(self, 'reference.start_s', 0.0, 'start of the step or wave, after '
                          'the first control period', low=0.0, high=1e6, unit='s')

    def _values(self, names, proposed=None):
        proposed = proposed or {}
        return {name: proposed.get(name, self.get_parameter(name).value) for name in names}

    # Parameters ---------------------------------------------------------------------------

    def _validate_parameters(self, params):
        reason = check_finite(params)
        if reason:
            return SetParametersResult(successful=False, reason=reason)
        proposed = {p.name: p.value for p in params}
        try:
            if proposed.keys() & set(_LAW_PARAMETERS):
                values = self._values(_LAW_PARAMETERS, proposed)
                build_law(values, self._period)
                # The PID's settings must be valid even while another law runs.
                build_law(dict(values, law='pid'), self._period)
            if proposed.keys() & set(_REFERENCE_PARAMETERS):
                build_reference(self._values(_REFERENCE_PARAMETERS, proposed))
        except (ValueError, ControllerFileError) as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params):
        names = {p.name for p in params}
        if names & set(_LAW_PARAMETERS):
            law = build_law(self._values(_LAW_PARAMETERS), self._period)
            if self._measurement is not None:
                law.initialize(self._output, self._current_reference(), self._measurement)
            self._law = law
            self.get_logger().info('law now ' + ', '.join(f'{p.name}={p.value}'
                                                          for p in params))
        if names & set(_REFERENCE_PARAMETERS):
            self._reference_generator = build_reference(self._values(_REFERENCE_PARAMETERS))

    # Inputs -------------------------------------------------------------------------------

    def _on_state(self, msg):
        if len(msg.position) != 1 or not math.isfinite(msg.position[0]):
            self._counts['invalid_measurements'] += 1
            self.get_logger().warning('ignoring an invalid muscle_state (need one finite '
                                      'position)', throttle_duration_sec=1.0)
            return
        self._measurement = msg.position[0]
        self._measurement_stamp = msg.header.stamp
        self._fresh_measurement = True
        if self._measurement_triggered:
            self._periods_without_measurement = 0
            self._control()

    def _on_reference(self, msg):
        if not math.isfinite(msg.data):
            self._counts['invalid_references'] += 1
            self.get_logger().warning('ignoring a non-finite reference', throttle_duration_sec=1.0)
            return
        self._reference_from_topic = msg.data

    def _current_reference(self):
        if self._reference_generator is None:
            return self._reference_from_topic
        now = self._period_time_ns()
        elapsed = (now - self._start_ns) * 1e-9 if self._start_ns is not None else 0.0
        return self._reference_generator(elapsed)

    def _period_time_ns(self):
        # A measurement-triggered period is the measurement's: its reference is r(stamp),
        # whatever clock the node runs on; a timer period is the node clock's.
        if self._measurement_triggered and self._measurement_stamp is not None:
            return Time.from_msg(self._measurement_stamp).nanoseconds
        return self.get_clock().now().nanoseconds

    def _on_reset(self, request, response):
        self._law.reset()
        self._start_ns = None      # the reference generator restarts at the next period
        self._output = 0.0
        response.success = True
        response.message = 'law state zeroed, reference restarted'
        self.get_logger().info(response.message)
        return response

    # Control ------------------------------------------------------------------------------

    def _tick(self):
        """Run the watchdog every period, and the law too unless measurements trigger it."""
        if self._fresh_measurement:
            self._periods_without_measurement = 0
        else:
            self._periods_without_measurement += 1
        self._fresh_measurement = False
        if self._measurement is None or \
                self._periods_without_measurement >= self._watchdog_periods:
            if not self._venting and self._measurement is not None:
                self._counts['watchdog_trips'] += 1
                self.get_logger().error(f'no muscle_state for {self._watchdog_periods} '
                                        'periods: venting the valve')
            self._venting = True
            self._publish(0.0)
        elif not self._measurement_triggered:
            self._control()

    def _control(self):
        wall = time.perf_counter()
        if self._last_tick_wall is not None:
            self._tick_periods.append(wall - self._last_tick_wall)
        self._last_tick_wall = wall
        if self._start_ns is None:
            self._start_ns = self._period_time_ns()
        self._counts['ticks'] += 1
        reference = self._current_reference()
        if self._venting:
            # Measurements are back: continue from the vented 0 V without a jump.
            self._law.initialize(self._output, reference, self._measurement)
            self._venting = False
            self.get_logger().info('muscle_state back: control resumed')
        self._reference = reference
        computing = time.perf_counter()
        output = self._law.update(reference, self._measurement)
        self._compute_times.append(time.perf_counter() - computing)
        if self._law.saturated:
            self._counts['saturated_ticks'] += 1
        stamp = (self._measurement_stamp if self._measurement_triggered
                 else self.get_clock().now().to_msg())
        self._tracked_pub.publish(JointState(
            header=Header(stamp=stamp, frame_id=topics.JOINT_NAME), name=[topics.JOINT_NAME],
            position=[reference], velocity=[0.0], effort=[0.0]))
        self._publish(output)

    def _publish(self, voltage):
        self._output = voltage
        self._command_pub.publish(Float64(data=voltage))

    # Diagnostics --------------------------------------------------------------------------

    def _publish_diagnostics(self):
        status = DiagnosticStatus(name=f'{self.get_name()}: control', hardware_id='pm_muscle')
        if self._venting:
            status.level = DiagnosticStatus.ERROR
            status.message = ('no muscle_state yet: valve vented' if self._measurement is None
                              else 'no muscle_state: valve vented')
        elif self._counts['invalid_measurements'] or self._counts['invalid_references']:
            status.level = DiagnosticStatus.WARN
            status.message = 'non-finite inputs ignored'
        else:
            status.level = DiagnosticStatus.OK
            status.message = 'controlling'
        periods, computes = self._tick_periods, self._compute_times
        error = (self._reference - self._measurement
                 if self._measurement is not None and math.isfinite(self._reference)
                 else math.nan)
        values = {
            'law': str(self.get_parameter('law').value),
            'reference_m': f'{self._reference:.6f}',
            'error_m': f'{error:.6f}',
            'valve_voltage_v': f'{self._output:.4f}',
            'saturated': str(self._law.saturated),
            'loop_period_mean_s': f'{sum(periods) / len(periods):.6f}' if periods else 'nan',
            'loop_period_max_s': f'{max(periods):.6f}' if periods else 'nan',
            'loop_jitter_p99_s': (f'{_p99([abs(p - self._period) for p in periods]):.6f}'
                                  if periods else 'nan'),
            'compute_time_p99_s': f'{_p99(computes):.6f}' if computes else 'nan',
            'compute_time_mean_s': f'{sum(computes) / len(computes):.6f}' if computes else 'nan',
            'compute_time_max_s': f'{max(computes):.6f}' if computes else 'nan',
        }
        values.update({key: str(value) for key, value in self._counts.items()})
        self._tick_periods, self._compute_times = [], []
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics_pub.publish(array)


def _p99(values):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, math.ceil(0.99 * len(ordered)) - 1)]


def main(args=None):
    """Run the node until SIGINT or SIGTERM; return the exit status."""
    return run_node(ControllerNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
