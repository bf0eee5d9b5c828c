"""The ``controller`` executable: node ``pm_muscle_controller``, the H∞ or PID law on a timer.

Subscribes ``muscle_state`` (sensor-data QoS; reliably with ``trigger:=measurement``) and
``reference`` (std_msgs/Float64, m, used when ``reference.mode`` is ``topic``); publishes
``valve_voltage`` every 1/``rate_hz`` on the node clock (so it follows ``/clock`` with
``use_sim_time:=true``, and the simulator's lockstep) and ``/diagnostics`` at 1 Hz.  With each
command it publishes ``tracked_reference`` (sensor_msgs/JointState, position = the reference
of that period [m]), stamped with the measurement the command answers, or with the node clock
in timer mode, so that a recorded experiment pairs every reference with its measurement
exactly (the RMS of eq. 15).

With ``trigger:=measurement`` the law runs on each measurement instead, which removes up to a
period of latency against a free-running sensor; the timer (on simulated time, the periods
that /clock passes) then only runs the watchdog, and the reference generator runs on the
measurements' stamps, so that the reference of a period is r(stamp) on whatever clock the node
runs (a lockstep experiment need not follow ``/clock``).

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
from typing import Optional

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rcl_interfaces.msg import SetParametersResult
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, State, TransitionCallbackReturn
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64, Header
from std_srvs.srv import Trigger

from pm_muscle_control.core.periods import StampedPeriods
from pm_muscle_control.core.watchdog import Watchdog
from pm_muscle_control.ros import realtime
from pm_muscle_control.ros.controller_parameters import (build_law, build_reference,
                                                         LAW_PARAMETERS, PARAMETERS,
                                                         REFERENCE_PARAMETERS)
from pm_muscle_sim.interface.stamps import NS_PER_S, serialized_stamp_ns
from pm_muscle_sim.ros import diagnostics, topics
from pm_muscle_sim.ros.node_runner import ConfigurationError, run_node
from pm_muscle_sim.ros.parameters import check_finite, declare_parameters
from pm_muscle_sim.ros.serialized import JointStateReader, PatchedMessage

NODE_NAME = 'pm_muscle_controller'
MAX_MEASUREMENT_M = 1.0
"""A contraction beyond a metre either way is a sensor fault, not a measurement."""


class ControllerNode(LifecycleNode):
    """Wires a :mod:`pm_muscle_control.core.laws` law to topics, parameters and the node clock.

    A managed (lifecycle) node: configuring builds the law, activating starts commanding the
    valve, deactivating vents it (0 V) and stops; with ``autostart`` (default) it configures
    and activates itself, as a plain node would run.
    """

    def __init__(self, **kwargs):
        """Declare the parameters, start the timers and, with ``autostart``, the loop."""
        super().__init__(NODE_NAME, **kwargs)
        values = declare_parameters(self, PARAMETERS)
        rate = values['rate_hz']
        self._period = 1.0 / rate
        self._watchdog = Watchdog(values['watchdog_periods'])
        trigger = values['trigger']
        if trigger not in ('timer', 'measurement'):
            raise ConfigurationError(f"trigger must be 'timer' or 'measurement', got {trigger!r}")
        self._measurement_triggered = trigger == 'measurement'
        # On simulated time the periods are counted off /clock (below), as a timer would end
        # them, so that the EventsExecutor can spin the node (run_node): its timers on
        # simulated time fire out of turn across processes (docs/controller.md).
        self.periods_from_clock = bool(self.get_parameter('use_sim_time').value)
        self._period_ns = int(round(1e9 / rate))
        self._next_period_ns = None
        self._clock_ns = None           # the /clock that ended the present period
        self._law = self._reference_generator = None
        self._reference_range = (values['reference.min_m'], values['reference.max_m'])
        self._active = False
        self._configure_error = None
        self._faults_in_period = 0
        self._measurement = None
        self._measurement_stamp = None
        self._reference_from_topic = 0.0
        self._venting = False
        self._start_ns = None
        self._output = 0.0
        self._reference = math.nan
        # Triggered by measurements, the law still runs once per period of their stamps.
        # Stamps back by less than the watchdog's span are late, not a restart.
        self._periods = StampedPeriods(self._period_ns, self._watchdog.periods)
        self._counts = {'ticks': 0, 'invalid_measurements': 0, 'invalid_references': 0,
                        'dropped_measurements': 0, 'late_measurements': 0,
                        'skipped_periods': 0, 'time_jumps': 0,
                        'unstamped_measurements': 0,
                        diagnostics.WATCHDOG_TRIPS: 0, 'saturated_ticks': 0, 'law_faults': 0}
        self._compute_times = []
        self._tick_periods = []
        self._last_tick_wall = None
        # A loaded machine can trip the watchdog many times a second: one line a second each.
        self._trip_lines = diagnostics.EventThrottle()
        self._resume_lines = diagnostics.EventThrottle()
        self._realtime = 'off'
        if values['realtime']:
            status = realtime.enable_realtime(values['realtime_priority'])
            self._realtime = str(status)
            if status.problems:
                self.get_logger().warning(f'real time requested, not obtained: {status}')
            else:
                self.get_logger().info(f'real time: {status}')
        self._connect()
        if values['autostart']:
            if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
                raise ConfigurationError(self._configure_error)
            self.trigger_activate()
        self.get_logger().info(f'law {values["law"]} at {rate:g} Hz, '
                               f'reference {values["reference.mode"]}, '
                               + ('active' if self._active else 'unconfigured'))

    # Lifecycle ----------------------------------------------------------------------------

    def on_configure(self, state: State) -> TransitionCallbackReturn:
        """Build the law and the reference from the parameters."""
        try:
            self._law = build_law(self._current_values(LAW_PARAMETERS), self._period,
                                  warn=self.get_logger().warning)
            self._reference_generator, self._reference_range = build_reference(
                self._current_values(REFERENCE_PARAMETERS))
        except ValueError as error:
            self._configure_error = str(error)
            self.get_logger().error(f'cannot configure: {error}')
            return TransitionCallbackReturn.FAILURE
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state: State) -> TransitionCallbackReturn:
        """Start commanding: a fresh law from its zero state, a used one from 0 V bumplessly."""
        # Measurements already seen: the law ran before (or its state is stale), so it
        # continues from the vented valve's 0 V; else it starts from its zero state.
        self._venting, self._output, self._start_ns = self._measurement is not None, 0.0, None
        self._periods.restart()
        self._active = True
        self.get_logger().info('active: commanding the valve')
        return super().on_activate(state)

    def on_deactivate(self, state: State) -> TransitionCallbackReturn:
        """Vent the valve (0 V) and stop commanding."""
        self._publish(0.0)
        self._active = False
        self.get_logger().info('inactive: valve vented, not commanding')
        return super().on_deactivate(state)

    def on_cleanup(self, state: State) -> TransitionCallbackReturn:
        """Drop the law."""
        self._law = self._reference_generator = None
        return TransitionCallbackReturn.SUCCESS

    def destroy_node(self) -> None:
        """Vent the valve if commanding (a stop by signal leaves it at 0 V), then destroy."""
        if self._active:
            self._publish(0.0)
            self._active = False
        return super().destroy_node()

    def on_shutdown(self, state: State) -> TransitionCallbackReturn:
        """Vent the valve if commanding, then stop."""
        if self._active:
            self.on_deactivate(state)
        return TransitionCallbackReturn.SUCCESS

    def _connect(self):
        """Create the publishers, subscriptions, service, parameter callbacks and timers."""
        # Deep histories: a recorder listening to a fast lockstep loop must lose nothing.
        self._command_pub = self.create_publisher(Float64, topics.VALVE_VOLTAGE,
                                                  topics.RECORDED_PUBLISHER_QOS)
        self._tracked_pub = self.create_publisher(JointState, topics.TRACKED_REFERENCE,
                                                  topics.RECORDED_PUBLISHER_QOS)
        # Published every period: serialized once, their numbers patched (serialized.py).
        self._command = PatchedMessage(Float64(), ('data',))
        self._read_state = JointStateReader()
        self._tracked = PatchedMessage(
            JointState(header=Header(frame_id=topics.JOINT_NAME), name=[topics.JOINT_NAME],
                       position=[0.0], velocity=[0.0], effort=[0.0]),
            ('header.stamp.sec', 'header.stamp.nanosec', 'position[0]'))
        self._diagnostics_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS,
                                                      topics.DIAGNOSTICS_QOS)
        # Taken as bytes, its stamp and position read from them (serialized.py): rclpy's
        # conversion of a JointState costs more than the law.  On the timer the freshest
        # measurement is what counts (sensor-data QoS); triggered by them, every one must
        # be answered: reliably, or a simulator in lockstep whose first measurement goes out
        # before this reader has matched its writer waits out its lockstep timeout.
        qos = (topics.MEASUREMENT_PUBLISHER_QOS if self._measurement_triggered
               else topics.MEASUREMENT_SUBSCRIBER_QOS)
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state, qos,
                                 raw=True)
        self.create_subscription(Float64, topics.REFERENCE, self._on_reference,
                                 topics.COMMAND_QOS)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.add_on_set_parameters_callback(self._validate_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        if self.periods_from_clock:
            self.create_subscription(ClockMsg, topics.CLOCK, self._on_clock, topics.CLOCK_QOS,
                                     raw=True)
        else:
            self.create_timer(self._period, self._tick)
        self.create_timer(diagnostics.PERIOD_S, self._publish_diagnostics,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))

    def _current_values(self, names, proposed=None):
        proposed = proposed or {}
        return {name: proposed.get(name, self.get_parameter(name).value) for name in names}

    # Parameters ---------------------------------------------------------------------------

    def _validate_parameters(self, params):
        reason = check_finite(params)
        if reason:
            return SetParametersResult(successful=False, reason=reason)
        proposed = {p.name: p.value for p in params}
        try:
            if proposed.keys() & set(LAW_PARAMETERS):
                values = self._current_values(LAW_PARAMETERS, proposed)
                build_law(values, self._period)
                # The PID's settings must be valid even while another law runs.
                build_law(dict(values, law='pid'), self._period)
            if proposed.keys() & set(REFERENCE_PARAMETERS):
                build_reference(self._current_values(REFERENCE_PARAMETERS, proposed))
        except ValueError as error:
            return SetParametersResult(successful=False, reason=str(error))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, params):
        names = {p.name for p in params}
        if self._law is None:
            return                       # unconfigured: configuring reads them
        if names & set(LAW_PARAMETERS):
            law = build_law(self._current_values(LAW_PARAMETERS), self._period,
                            warn=self.get_logger().warning)
            if self._measurement is not None:
                law.initialize(self._output, self._current_reference(), self._measurement)
            self._law = law
            self.get_logger().info('law now ' + ', '.join(f'{p.name}={p.value}'
                                                          for p in params))
        if names & set(REFERENCE_PARAMETERS):
            self._reference_generator, self._reference_range = build_reference(
                self._current_values(REFERENCE_PARAMETERS))

    @property
    def watchdog_trips(self) -> int:
        """How many times the watchdog vented the valve for want of measurements."""
        return self._counts[diagnostics.WATCHDOG_TRIPS]

    # Inputs -------------------------------------------------------------------------------

    def _on_state(self, data):
        try:
            reading = self._read_state(data)
            problem = None
        except ValueError as error:
            problem = str(error)
        if problem is None and (len(reading.position) != 1
                                or not abs(reading.position[0]) <= MAX_MEASUREMENT_M):
            problem = f'need one finite position within ±{MAX_MEASUREMENT_M:g} m'
        if problem is not None:
            self._counts['invalid_measurements'] += 1
            self.get_logger().warning(f'ignoring an invalid muscle_state ({problem})',
                                      throttle_duration_sec=1.0)
            return
        held = self._measurement
        self._measurement = reading.position[0]
        stamp_ns = reading.sec * NS_PER_S + reading.nanosec
        if not stamp_ns and self._measurement_triggered and \
                self.get_clock().now().nanoseconds > self._period_ns:
            # An unstamped measurement (a DAQ that leaves the header empty) cannot time a
            # period: it is timed on arrival.  (A timer's periods are the node clock's; a
            # stamp of 0 while the clock is in its first period, a simulation's start, is
            # a stamp.)
            stamp_ns = self.get_clock().now().nanoseconds
            if not self._counts['unstamped_measurements']:
                self.get_logger().warning('muscle_state has no header stamp: its periods are '
                                          'timed by when it arrives')
            self._counts['unstamped_measurements'] += 1
        self._measurement_stamp = divmod(stamp_ns, NS_PER_S)
        if not (self._measurement_triggered and self._active):
            self._watchdog.feed()
        else:
            self._admit(stamp_ns, held)

    def _admit(self, stamp_ns, held):
        """Run the law on a measurement if it is the first of its period (by its stamp).

        Only such a measurement feeds the watchdog: a source whose stamps stop advancing
        (a frozen clock) vents the valve as a silent one does.
        """
        admission = self._periods.admit(stamp_ns)
        if admission.jumped_back_ns:
            self._time_jumped_back(admission.jumped_back_ns)
        if not admission.run:
            self._counts['late_measurements' if admission.late else 'dropped_measurements'] += 1
            return
        self._watchdog.feed()
        if admission.skipped:
            self._counts['skipped_periods'] += admission.skipped
            if admission.skipped >= self._watchdog.periods:
                # As long a gap as the watchdog's: the law's state is stale, so it starts
                # again from the present output, bumplessly, as after a vent.
                self._venting = True
            elif held is not None and not self._venting:
                # The law's input held over the periods without a measurement.
                for k in range(admission.skipped, 0, -1):
                    self._law.update(self._reference_at(stamp_ns - k * self._period_ns), held)
        self._control()

    def _time_jumped_back(self, jump_ns):
        self._counts['time_jumps'] += 1
        self._start_ns = None
        self.get_logger().warning(f'time jumped back by {jump_ns / NS_PER_S:.3f} s: the '
                                  'reference restarts')

    def _on_clock(self, data):
        # The periods of the node's timer, in the order the messages come: the first /clock
        # (or one back in time) starts a period, and each multiple of the period since then
        # that /clock passes is the next one.  On the timer the law runs in the first one: a
        # lockstep simulator waits for a command before it publishes the next /clock.
        # Triggered by measurements, the first measurement runs it, and the watchdog counts
        # from the next /clock.  (/clock's Time sits where a header's stamp does.)
        try:
            now = serialized_stamp_ns(data)
        except ValueError:
            return
        if self._next_period_ns is None or now < self._next_period_ns - self._period_ns:
            self._next_period_ns = now + self._period_ns      # the first, or a jump back
            self._clock_ns = now
            if not self._measurement_triggered:
                self._tick()
            return
        if now < self._next_period_ns:
            return
        passed = (now - self._next_period_ns) // self._period_ns + 1
        self._next_period_ns += passed * self._period_ns
        self._clock_ns = now
        # A jump ahead trips the watchdog, but does not burst one vent per period skipped.
        for _ in range(min(passed, self._watchdog.periods + 1)):
            self._tick()

    def _on_reference(self, msg):
        low, high = self._reference_range
        if not (math.isfinite(msg.data) and low <= msg.data <= high):
            self._counts['invalid_references'] += 1
            self.get_logger().warning(
                f'ignoring the reference {msg.data!r} m (outside {low:g} to {high:g} m); '
                f'holding {self._reference_from_topic:g} m', throttle_duration_sec=1.0)
            return
        self._reference_from_topic = msg.data

    def _current_reference(self):
        now = self._period_time_ns()
        if self._start_ns is not None and now < self._start_ns - self._period_ns:
            self._time_jumped_back(self._start_ns - now)      # /clock back at 0, say
            self._start_ns = now
        return self._reference_at(now)

    def _reference_at(self, now):
        if self._reference_generator is None:
            return self._reference_from_topic
        elapsed = (now - self._start_ns) * 1e-9 if self._start_ns is not None else 0.0
        return self._reference_generator(elapsed)

    def _period_time_ns(self):
        # A measurement-triggered period is the measurement's: its reference is r(stamp),
        # whatever clock the node runs on; a timer period is the node clock's (on simulated
        # time the /clock that ended it, as a timer's callback would read the clock).
        if self._measurement_triggered and self._measurement_stamp is not None:
            sec, nanosec = self._measurement_stamp
            return sec * NS_PER_S + nanosec
        if self.periods_from_clock and self._clock_ns is not None:
            return self._clock_ns
        return self.get_clock().now().nanoseconds

    def _on_reset(self, request, response):
        if self._law is None:
            response.success, response.message = False, 'not configured: no law to reset'
            return response
        self._law.reset()
        self._start_ns = None      # the reference generator restarts at the next period
        self._output = 0.0
        seconds, nanoseconds = divmod(self.get_clock().now().nanoseconds, 1_000_000_000)
        response.success = True
        # The time says from when the law ran from its reset state (its clock: /clock in
        # simulated time).
        response.message = (f'law state zeroed, reference restarted at time '
                            f'{seconds}.{nanoseconds:09d}')
        self.get_logger().info(response.message)
        return response

    # Control ------------------------------------------------------------------------------

    def _tick(self):
        """Run the watchdog every period, and the law too unless measurements trigger it."""
        tripped = self._watchdog.tick()
        if not self._active:
            return
        if self._measurement is None or tripped:
            self._trip()
        elif not self._measurement_triggered:
            self._control()

    def _trip(self):
        """Vent the valve for want of measurements (counted once per outage)."""
        if not self._venting and self._measurement is not None:
            self._counts[diagnostics.WATCHDOG_TRIPS] += 1
            line = self._trip_lines(f'no muscle_state for {self._watchdog.periods} periods: '
                                    'venting the valve')
            if line:
                self.get_logger().error(line)
        self._venting = True
        self._publish(0.0)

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
            line = self._resume_lines('muscle_state back: control resumed')
            if line:
                self.get_logger().info(line)
        self._reference = reference
        computing = time.perf_counter()
        output = self._law.update(reference, self._measurement)
        self._compute_times.append(time.perf_counter() - computing)
        if not self._law.finite:
            self._law_fault(reference)
            return
        if self._law.saturated:
            self._counts['saturated_ticks'] += 1
        sec, nanosec = (self._measurement_stamp if self._measurement_triggered
                        else divmod(self._period_time_ns(), NS_PER_S))
        self._publish(output)    # the valve first: the loop waits for it, not for the record
        self._tracked_pub.publish(self._tracked.pack(sec, nanosec, reference))

    def _law_fault(self, reference):
        # Never a NaN on the valve: vent, and start the law afresh from 0 V.
        self._counts['law_faults'] += 1
        self._faults_in_period += 1
        self.get_logger().error(
            f'the law went non-finite (reference {reference!r} m, measurement '
            f'{self._measurement!r} m): valve vented, law reset', throttle_duration_sec=1.0)
        self._law.reset()
        self._publish(0.0)

    def _publish(self, voltage):
        self._output = voltage
        self._command_pub.publish(self._command.pack(voltage))

    # Diagnostics --------------------------------------------------------------------------

    def _status(self):
        if not self._active:
            return DiagnosticStatus.OK, ('inactive: not commanding' if self._law is not None
                                         else 'unconfigured: not commanding')
        if self._faults_in_period:
            return DiagnosticStatus.ERROR, 'the law went non-finite: vented and reset'
        if self._venting:
            return DiagnosticStatus.ERROR, ('no muscle_state yet: valve vented'
                                            if self._measurement is None
                                            else 'no muscle_state: valve vented')
        if self._counts['invalid_measurements'] or self._counts['invalid_references']:
            return DiagnosticStatus.WARN, 'non-finite inputs ignored'
        return DiagnosticStatus.OK, 'controlling'

    def _publish_diagnostics(self):
        periods, computes = self._tick_periods, self._compute_times
        self._tick_periods, self._compute_times = [], []
        error = (self._reference - self._measurement
                 if self._measurement is not None and math.isfinite(self._reference)
                 else math.nan)
        values = {
            'law': str(self.get_parameter('law').value),
            'reference_m': f'{self._reference:.6f}',
            'error_m': f'{error:.6f}',
            'valve_voltage_v': f'{self._output:.4f}',
            'saturated': str(self._law is not None and self._law.saturated),
            'loop_period_mean_s': _statistic_text(periods, lambda v: sum(v) / len(v)),
            'loop_period_max_s': _statistic_text(periods, max),
            diagnostics.LOOP_JITTER_P99: _statistic_text(
                [abs(period - self._period) for period in periods], _p99),
            diagnostics.COMPUTE_TIME_P99: _statistic_text(computes, _p99),
            'compute_time_mean_s': _statistic_text(computes, lambda v: sum(v) / len(v)),
            'compute_time_max_s': _statistic_text(computes, max),
        }
        values.update({key: str(value) for key, value in self._counts.items()})
        values['active'] = str(self._active)
        values['realtime'] = self._realtime
        level, message = self._status()
        self._faults_in_period = 0
        self._diagnostics_pub.publish(diagnostics.status_array(
            self, diagnostics.CONTROL, level, message, values,
            self.get_clock().now().to_msg()))


def _statistic_text(values, statistic):
    return f'{statistic(values):.6f}' if values else 'nan'


def _p99(values):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, math.ceil(0.99 * len(ordered)) - 1)]


def main(args: Optional[list[str]] = None) -> int:
    """Run the node until SIGINT or SIGTERM; return the exit status."""
    return run_node(ControllerNode, NODE_NAME, args,
                    events=lambda node: node.periods_from_clock)


if __name__ == '__main__':
    sys.exit(main())
