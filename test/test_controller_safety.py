"""The controller node when things go wrong: watchdog, non-finite input, bad settings, signals."""

import itertools
import math
import subprocess
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus
import pytest
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from helpers import (controller_parameters, in_process_controller, INTEGRATOR, LOCKSTEP_SIM,
                     LoopObserver, sensor_state)
from pm_muscle_ident.session import processes
from pm_muscle_sim.model import paper
from pm_muscle_sim.ros import diagnostics


class FakeSensor(Node):
    """Publishes a constant measurement on a timer until told to stop.

    With ``clock`` it also publishes /clock, 10 ms a tick, and stamps the measurements with it:
    a simulator whose time runs on when its measurements stop.
    """

    def __init__(self, clock=False, **kwargs):
        super().__init__('fake_sensor', **kwargs)
        self.publisher = self.create_publisher(JointState, 'muscle_state', 10)
        self.clock = self.create_publisher(Clock, '/clock', 10) if clock else None
        self.active, self.sent, self.value, self.ticks = True, 0, 0.005, 0
        self.create_timer(0.01, self._tick)

    def _tick(self):
        self.ticks += 1
        stamp = Time(sec=self.ticks // 100, nanosec=(self.ticks % 100) * 10_000_000)
        if self.active:
            message = JointState(name=['pm_muscle'], position=[self.value], velocity=[0.0])
            if self.clock is not None:
                message.header.stamp = stamp
            self.publisher.publish(message)
            self.sent += 1
        if self.clock is not None:
            self.clock.publish(Clock(clock=stamp))


@pytest.mark.parametrize('trigger', ['timer', 'measurement'])
def test_watchdog_vents_and_resumes_bumplessly(ros, trigger):
    observer = ros.node(LoopObserver)
    # Triggered by measurements on simulated time, the controller counts its periods off
    # /clock: the watchdog must trip while /clock runs on without measurements.
    sensor = ros.node(FakeSensor, clock=trigger == 'measurement')
    parameters = {'reference.mode': 'step', 'reference.amplitude_m': 0.02}
    if trigger == 'measurement':
        parameters.update(trigger='measurement', use_sim_time=True)
    ros.start('controller', parameters)
    ros.spin_until(lambda: len([u for u in observer.commands if u > 0]) > 50,
                   message='control commands')
    sensor.active = False
    stopped_at = len(observer.commands)
    ros.spin_until(lambda: len(observer.commands) > stopped_at + 20, message='more commands')
    # Vented, and held at 0 V (how many periods it takes is the Watchdog core's test: here
    # the real-time sensor's last messages may still be in flight).
    after = observer.commands[stopped_at:]
    first_vent = after.index(0.0)
    assert all(u == 0.0 for u in after[first_vent:])
    ros.spin_until(lambda: 'pm_muscle_controller: control' in observer.diagnostics
                   and observer.diagnostics['pm_muscle_controller: control'].level == b'\x02',
                   message='ERROR in the diagnostics')
    resumed_at = len(observer.commands)
    sensor.active = True
    ros.spin_until(lambda: len(observer.commands) > resumed_at + 30, message='resumed')
    resumed = [u for u in observer.commands[resumed_at:] if u > 0]
    assert resumed, 'control did not resume'
    # Bumpless: the first commands rise from the vented 0 V instead of jumping to 10 V.
    assert resumed[0] < 2.0
    # At least the outage made. A loaded machine can make more: on the wall clock it may delay
    # the sensor past the watchdog's periods, and on /clock (measurement-triggered) a
    # controller it stalls for that long finds /clock jumped ahead when it runs again, which
    # is an outage of the loop too and trips, rightly (seen once in a clean-clone CI run: 2).
    # The exact count per outage is test_a_watchdog_trip_is_counted_once_per_outage's.
    assert int(observer.value('pm_muscle_controller: control', 'watchdog_trips')) >= 1


def test_non_finite_measurements_and_references_are_ignored(ros):
    observer = ros.node(LoopObserver)
    node = ros.node(Node, 'bad_inputs')
    tracked = []
    node.create_subscription(JointState, 'tracked_reference',
                             lambda msg: tracked.append(msg.position[0]), 100)
    state_pub = node.create_publisher(JointState, 'muscle_state', 10)
    reference_pub = node.create_publisher(Float64, 'reference', 10)
    # The law answers each valid measurement; the watchdog stays out of the way.
    ros.start('controller', {'law': 'pid', 'trigger': 'measurement', 'watchdog_periods': 1000})

    periods = itertools.count(1)

    def answer(position):
        answered = len(observer.commands)
        state_pub.publish(sensor_state(position, next(periods)))
        ros.spin_until(lambda: len(observer.commands) > answered, message='an answer')

    # Until the controller uses our reference, its readers may not know our writers yet.
    ros.spin_until(lambda: node.count_subscribers('muscle_state') > 0
                   and node.count_subscribers('reference') > 0
                   and node.count_publishers('tracked_reference') > 0
                   and observer.count_publishers('valve_voltage') > 0, message='discovery')
    # Bounded: a controller that never takes the reference must fail here, not loop forever.
    deadline = time.monotonic() + 30.0
    while not tracked or tracked[-1] != 0.012:
        assert time.monotonic() < deadline, f'the reference was never tracked: {tracked[-5:]}'
        reference_pub.publish(Float64(data=0.012))
        answer(0.01)
    for k in range(100):
        reference_pub.publish(Float64(data=math.inf if k % 3 == 0 else 0.01))
        state_pub.publish(sensor_state(math.nan, next(periods)))
        answer(0.01)
    assert all(math.isfinite(u) for u in observer.commands)
    assert all(math.isfinite(r) for r in tracked) and tracked[-1] == 0.01
    status = 'pm_muscle_controller: control'

    def counted():
        return (status in observer.diagnostics
                and int(observer.value(status, 'invalid_references')) == 34)
    ros.spin_until(counted, message='34 non-finite references counted', timeout=20)
    # Best effort, as sensor data are: a measurement may be dropped (out of order across
    # transports), never used; those that arrived were counted.
    assert 0 < int(observer.value(status, 'invalid_measurements')) <= 100
    assert observer.diagnostics[status].level == b'\x01'     # WARN


@pytest.mark.parametrize('name, value', [
    ('law', 'fuzzy'), ('law', '/nonexistent/controller.yaml'), ('pid.kp', math.nan),
    ('pid.kp', -1.0), ('pid.anti_windup', 'clamp'), ('reference.mode', 'triangle'),
    ('output_min_v', 12.0), ('rate_hz', 50.0), ('lti.method', 'foh')])
def test_bad_parameters_are_rejected(ros, name, value):
    ros.node(Node, 'param_probe')
    ros.start('controller')
    before = ros.get_parameters('pm_muscle_controller', [name])
    results = ros.set_parameters('pm_muscle_controller', [Parameter(name, value=value)])
    assert not results[0].successful and results[0].reason
    assert ros.get_parameters('pm_muscle_controller', [name]) == before


def test_a_non_finite_law_vents_reports_and_starts_again(ros, tmp_path):
    # An unstable controller without anti-windup: its state overflows within ~700 periods.
    from pm_muscle_control.files.controller_file import save_controller_file
    import control
    unstable = tmp_path / 'unstable.yaml'
    save_controller_file(unstable, control.tf([1.0], [1.0, -100.0]), 'diverges')
    observer = ros.node(LoopObserver)
    node = ros.node(Node, 'sensor')
    state_pub = node.create_publisher(JointState, 'muscle_state', 10)
    ros.start('controller', {'law': str(unstable), 'lti.anti_windup': 'none',
                             'trigger': 'measurement', 'watchdog_periods': 1000,
                             'reference.mode': 'step', 'reference.amplitude_m': 0.01})
    ros.spin_until(lambda: node.count_subscribers('muscle_state') > 0
                   and observer.count_publishers('valve_voltage') > 0, message='discovery')
    status = 'pm_muscle_controller: control'
    for period in range(1, 1501):
        answered = len(observer.commands)
        state_pub.publish(sensor_state(0.002, period))
        ros.spin_until(lambda: len(observer.commands) > answered, message='an answer')
    assert all(math.isfinite(u) for u in observer.commands)
    assert 0.0 in observer.commands[100:] and max(observer.commands) == 10.0
    ros.spin_until(lambda: status in observer.diagnostics
                   and int(observer.value(status, 'law_faults')) >= 1,
                   message='the fault counted')
    # It starts again after each fault: commands after the first vent move off 0 V.
    first_vent = observer.commands.index(0.0, 100)
    assert any(u > 0.0 for u in observer.commands[first_vent:])
    # An absurd measurement is refused at the door, as a non-finite one is.  (Until its first
    # measurement the controller vents on its timer, so an answer of the loop above may still
    # be on its way: let it arrive before counting.)
    ros.spin_for(1.0)
    before = len(observer.commands)
    state_pub.publish(sensor_state(1e300, 1501))
    ros.spin_until(lambda: status in observer.diagnostics
                   and observer.value(status, 'invalid_measurements') == '1',
                   message='the absurd measurement counted')
    assert len(observer.commands) == before


def test_a_managed_controller_starts_disarmed_and_vents_when_deactivated(ros):
    from lifecycle_msgs.msg import Transition
    from lifecycle_msgs.srv import ChangeState
    observer = ros.node(LoopObserver)
    ros.start('simulator', LOCKSTEP_SIM)
    ros.start('controller', controller_parameters(autostart=False))
    client = observer.create_client(ChangeState, 'pm_muscle_controller/change_state')
    assert client.wait_for_service(timeout_sec=30.0)

    def change(transition):
        future = client.call_async(ChangeState.Request(transition=Transition(id=transition)))
        ros.spin_until(future.done, message=f'transition {transition}')
        assert future.result().success, transition
    ros.spin_for(1.0)
    assert observer.commands == []                      # unconfigured: no command at all
    change(Transition.TRANSITION_CONFIGURE)
    ros.spin_for(1.0)
    assert observer.commands == []                      # configured, inactive: disarmed
    change(Transition.TRANSITION_ACTIVATE)
    ros.spin_until(lambda: len(observer.commands) > 200, message='commands once active')
    assert max(observer.commands) > 0.0
    change(Transition.TRANSITION_DEACTIVATE)
    ros.spin_until(lambda: observer.commands[-1] == 0.0, message='the vent command')
    vented = len(observer.commands)
    ros.spin_for(1.0)
    assert len(observer.commands) == vented             # and nothing after it


@pytest.mark.parametrize('parameters, message', [
    ({'law': 'nonsense'}, "law must be 'hinf', 'pid' or a controller file"),
    # Options of the law not chosen: refused at start-up as at run time.
    ({'law': 'hinf', 'pid.anti_windup': 'clamp'}, 'anti_windup must be one of'),
    ({'law': 'pid', 'lti.anti_windup': 'magic'}, "anti_windup must be 'observer' or 'none'"),
    ({'law': 'pid', 'lti.method': 'foh'}, "method must be 'tustin' or 'zoh'"),
])
def test_bad_start_up_law_exits_with_a_clear_error(ros_domain, parameters, message):
    command = processes.node_command('controller', parameters)
    result = subprocess.run(command, env=ros_domain.environment(), capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr and 'Traceback' not in result.stderr


@pytest.mark.parametrize('signal_name', ['SIGINT', 'SIGTERM'])
def test_signals_stop_the_controller_cleanly(ros, signal_name):
    import signal
    observer = ros.node(LoopObserver)
    controller = ros.start('controller')
    ros.spin_until(lambda: len(observer.commands) > 5, message='vent commands')
    controller.send_signal(getattr(signal, signal_name))
    assert controller.wait(timeout=30) == 0


def test_an_unstable_or_ill_conditioned_controller_file_is_warned_about(ros, tmp_path):
    import control
    from pm_muscle_control.files.controller_file import save_controller_file
    unstable, wide = tmp_path / 'unstable.yaml', tmp_path / 'wide.yaml'
    save_controller_file(unstable, control.tf([1.0], [1.0, -3.0]), 'unstable')
    save_controller_file(wide, control.tf([1e300, 1.0], [1.0, 1.0]), 'wide')
    ros.node(Node, 'probe')
    controller = ros.start('controller', {'law': str(unstable)})
    ros.spin_until(lambda: 'unstable: poles' in controller.log_path.read_text(),
                   message='the warning')
    results = ros.set_parameters('pm_muscle_controller', [Parameter('law', value=str(wide))])
    assert results[0].successful                       # it runs, said doubtful
    ros.spin_until(lambda: 'ill-conditioned' in controller.log_path.read_text(),
                   message='the second warning')
    lines = [line for line in controller.log_path.read_text().splitlines()
             if 'unstable: poles' in line or 'ill-conditioned' in line]
    assert len(lines) == 2 and all(line.startswith('[WARN]') for line in lines)
    assert 'in the right half-plane at 3' in lines[0] and 'from 1 to 1e+300' in lines[1]
    from pm_muscle_control.files.controller_file import controller_warnings
    from pm_muscle_control.core import siso
    assert controller_warnings(siso.transfer_function(*paper.HINF_CONTROLLER, 0.0, 'eq. 14')) \
        == []                                         # the paper's law is no cause for either


def test_the_measurement_limit_is_a_metre_either_way_and_counted_exactly(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    for period, position in enumerate((1.0, -1.0, 1.0 + 1e-9, -1.0 - 1e-9, math.inf, 0.5)):
        node._on_state(joint_state(period * 10_000_000, position))
    assert node._counts['invalid_measurements'] == 3
    assert node._counts['ticks'] == 3 and node._measurement == 0.5
    # Not one position (two joints, or none): which one is the muscle's is unknown.
    for period, positions in enumerate(([0.01, 0.02], []), start=6):
        message = JointState(name=['a', 'b'][:len(positions)], position=positions)
        message.header.stamp.sec, message.header.stamp.nanosec = 0, period * 10_000_000
        node._on_state(serialize_message(message))
    assert node._counts['invalid_measurements'] == 5 and node._measurement == 0.5


class StubLaw:
    """A law whose next outputs are given; it records what was asked of it."""

    def __init__(self, outputs):
        self.outputs, self.calls = list(outputs), []
        self.finite, self.saturated = True, False

    def update(self, reference, measurement):
        self.calls.append('update')
        output = self.outputs.pop(0)
        self.finite = math.isfinite(output)
        return output

    def reset(self):
        self.calls.append('reset')
        self.finite = True

    def initialize(self, output, reference, measurement):
        self.calls.append(('initialize', output))


def test_a_law_that_goes_non_finite_vents_is_reset_once_and_starts_again(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    published = []
    node._command_pub.publish = lambda data: published.append(node._output)
    node._law = StubLaw([1.0, math.nan, 2.0, 3.0])
    for period in range(4):
        node._on_state(joint_state(period * 10_000_000, 0.0))
    assert published == [1.0, 0.0, 2.0, 3.0]           # the NaN vented, then it went on
    assert node._law.calls == ['update', 'update', 'reset', 'update', 'update']
    assert node._counts['law_faults'] == 1 and node._faults_in_period == 1
    assert node._status()[0] == DiagnosticStatus.ERROR
    node._faults_in_period = 0                           # the next diagnostics period: fine
    assert node._status()[0] == DiagnosticStatus.OK


def test_a_watchdog_trip_is_counted_once_per_outage(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **{'reference.mode': 'step', 'watchdog_periods': 3})
    published = []
    node._command_pub.publish = lambda data: published.append(node._output)
    for outage in range(2):
        node._on_state(joint_state(0, 0.0))
        node._tick()                                     # controls
        for _ in range(10):                              # ten periods without a measurement
            node._tick()
        assert node._counts[diagnostics.WATCHDOG_TRIPS] == outage + 1
        assert published[-8:] == [0.0] * 8               # vented from the third on
    assert node._counts[diagnostics.WATCHDOG_TRIPS] == 2


def test_reactivation_continues_from_the_vented_valve_without_a_jump(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **dict(INTEGRATOR, **{'pid.kp': 200.0}))
    for period in range(50):
        node._on_state(joint_state(period * 10_000_000, 0.0))
    assert node._output > 2.0                            # 200 V/m x 10 mm and the integral
    node.trigger_deactivate()
    assert node._output == 0.0                           # vented
    node.trigger_activate()
    node._on_state(joint_state(50 * 10_000_000, 0.0))
    assert node._output == pytest.approx(0.0, abs=1e-12)     # bumpless: from the vented 0 V
    node._on_state(joint_state(51 * 10_000_000, 0.0))
    assert 0.0 < node._output < 0.01                     # and on from there by one period
