"""The controller node over real topics, in its own process, with the simulator or a test node."""

import itertools
import math
import subprocess
import time

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import numpy as np
import pytest
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from pm_muscle_control.core.step_response import step_metrics
from pm_muscle_ident.runtime import processes
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.ros import diagnostics, serialized, topics

LOCKSTEP_SIM = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.2}


class LoopObserver(Node):
    """Records the plant's measurements, the valve commands and the diagnostics.

    Every one of them, as a recorder does (reliable, keeping all): a lockstep loop runs many
    times faster than real time while the test is busy elsewhere, and a reader that kept the
    last 100 lost commands then, which made a switch look like a jump of the valve.
    """

    def __init__(self, qos=topics.RECORDER_QOS, **kwargs):
        super().__init__('loop_observer', **kwargs)
        self.states, self.commands, self.diagnostics = [], [], {}
        self.create_subscription(JointState, 'muscle_state', self._on_state, qos)
        self.create_subscription(Float64, 'valve_voltage', self._on_command, qos)
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)

    def _on_state(self, msg):
        self.states.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9,
                            msg.position[0]))

    def _on_command(self, msg):
        self.commands.append(msg.data)

    def _on_diagnostics(self, msg):
        for status in msg.status:
            self.diagnostics[status.name] = status

    def value(self, name, key):
        return {kv.key: kv.value for kv in self.diagnostics[name].values}[key]


def sensor_state(position, period):
    """Return the JointState a 100 Hz sensor publishes in its ``period``-th period."""
    state = JointState(name=['pm_muscle'], position=[position])
    state.header.stamp.sec, state.header.stamp.nanosec = divmod(period * 10_000_000, 10 ** 9)
    return state


def controller_parameters(**extra):
    values = {'use_sim_time': True, 'reference.mode': 'step', 'reference.amplitude_m': 0.01,
              'reference.start_s': 0.5}
    values.update(extra)
    return values


def run_loop(ros, seconds, controller, simulator=None):
    observer = ros.node(LoopObserver)
    # The first measurement waits for the controller's and the observer's subscriptions, so
    # that the observer sees the loop from its start (it runs far faster than real time).
    ros.start('simulator', dict(LOCKSTEP_SIM, lockstep_subscribers=2, **(simulator or {})))
    ros.start('controller', controller)
    ros.spin_until(lambda: observer.states and observer.states[-1][0] >= seconds,
                   timeout=120.0, message=f'{seconds} s of closed loop')
    return observer


class DiagnosticsProbe(Node):
    """Records the diagnostics only: it is no subscriber of muscle_state."""

    def __init__(self, **kwargs):
        super().__init__('diagnostics_probe', **kwargs)
        self.diagnostics = {}
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)

    _on_diagnostics = LoopObserver._on_diagnostics
    value = LoopObserver.value


@pytest.mark.parametrize('trigger', ['measurement', 'timer'])
def test_a_controller_answers_a_lockstep_simulators_first_measurement(ros, trigger):
    # Reliably subscribed: a best-effort reader lost the lockstep simulator's first
    # measurement whenever it went out before the reader had matched the writer, and the
    # loop started only after the simulator's lockstep timeout (a start-up timeout).  On the
    # timer, the first /clock runs a period: before, its first tick waited for a /clock
    # that the simulator would publish only after a command, a start-up timeout too.
    probe = ros.node(DiagnosticsProbe)
    ros.start('controller', controller_parameters(trigger=trigger))
    ros.start('simulator', dict(LOCKSTEP_SIM, lockstep_subscribers=1, lockstep_timeout_s=1.0))
    status = 'pm_muscle_sim: plant'
    ros.spin_until(lambda: status in probe.diagnostics
                   and float(probe.value(status, 'sim_time_s')) > 5.0,
                   timeout=60.0, message='the loop running')
    assert probe.value(status, 'startup_timeouts') == '0'
    assert probe.value(status, 'lockstep_timeouts') == '0'

    def controller_reader():
        return [info for info in probe.get_subscriptions_info_by_topic('/muscle_state')
                if info.node_name == 'pm_muscle_controller']
    ros.spin_until(controller_reader, timeout=30.0, message="the controller's reader in the graph")
    # (on the timer, a measurement is sensor data: the latest one counts)
    assert controller_reader()[0].qos_profile.reliability == (
        ReliabilityPolicy.RELIABLE if trigger == 'measurement' else ReliabilityPolicy.BEST_EFFORT)


def test_pid_preset_settles_a_10_mm_step_over_topics(ros):
    observer = run_loop(ros, 15.0, controller_parameters(law='pid'))
    t, y = map(np.array, zip(*observer.states))
    start = t[0]   # the reference starts 0.5 s after the controller's first tick
    metrics = step_metrics(t - start, y, 0.5, band=units.mm_to_m(0.5))
    assert metrics.final == pytest.approx(0.01, abs=units.mm_to_m(0.2))
    assert all(0.0 <= u <= 10.0 for u in observer.commands)


def test_hinf_preset_settles_a_10_mm_step_within_half_a_millimetre_in_3_s(ros):
    # On the paper's model (the ideal plant); the realistic rig's friction slows the last
    # half millimetre (docs/calibration.md).
    observer = run_loop(ros, 8.0, controller_parameters(law='hinf'), {'model': 'ideal'})
    t, y = map(np.array, zip(*observer.states))
    metrics = step_metrics(t - t[0], y, 0.5, band=units.mm_to_m(0.5))
    assert metrics.final == pytest.approx(0.01, abs=units.mm_to_m(0.1))
    assert metrics.settling_time < 3.0


@pytest.mark.parametrize('law', ['hinf', 'pid'])
def test_presets_track_a_square_wave_at_4_kg(ros, law):
    observer = run_loop(ros, 20.0, controller_parameters(
        law=law, **{'reference.mode': 'square', 'reference.offset_m': 0.02,
                    'reference.amplitude_m': 0.005, 'reference.period_s': 20.0,
                    'reference.start_s': 0.0}))
    t, y = map(np.array, zip(*observer.states))
    tail = y[(t - t[0] > 8.5) & (t - t[0] < 10.0)]     # settled on the high level
    assert np.max(np.abs(tail - 0.025)) < units.mm_to_m(1.0)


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
    trips = int(observer.value('pm_muscle_controller: control', 'watchdog_trips'))
    if trigger == 'measurement':
        # Its periods are the sensor's /clock: only the outage made is one.
        assert trips == 1
    else:
        # On the wall clock a loaded machine may delay the sensor past three periods more
        # than once; the exact count per outage is the in-process test's.
        assert trips >= 1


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


def switch_law(ros, observer, law):
    """Set ``law`` on the running controller; return the command count before the request."""
    before = len(observer.commands)
    results = ros.set_parameters('pm_muscle_controller', [Parameter('law', value=law)])
    assert results[0].successful, results[0].reason
    answered = len(observer.commands)
    ros.spin_until(lambda: len(observer.commands) > answered + 100,
                   message=f'commands after switching to {law}')
    return before


def test_switching_the_law_at_run_time_is_bumpless_both_ways(ros):
    # On the paper's model: on the realistic rig the friction's limit cycle moves the
    # settled command by more than the 0.5 V below over the thousands of lockstep periods
    # that a loaded machine lets pass during a parameter call (it failed so, once in a
    # while); the bumps this test is about are the law's, not the friction's.
    observer = run_loop(ros, 6.0, controller_parameters(law='hinf'), {'model': 'ideal'})
    # The observer may discover the controller's publisher later than the simulator does.
    ros.spin_until(lambda: len(observer.commands) > 100, message='commands observed')
    to_pid = switch_law(ros, observer, 'pid')
    to_hinf = switch_law(ros, observer, 'hinf')
    assert ros.get_parameters('pm_muscle_controller', ['law']) == ['hinf']
    # Settled on the 10 mm step both laws command about 3.1 V, and the potentiometer's noise
    # moves the PID's command by up to about 0.9 V a period (on the core loop); a law that
    # started from a zero state instead would jump by about 3 V.  Each window runs from
    # before the request to well after its answer, so it holds the switch.
    for start, end in ((to_pid, to_hinf), (to_hinf, len(observer.commands))):
        window = np.array(observer.commands[start - 1:end])
        assert np.max(np.abs(np.diff(window))) < 2.0, (start, end)
        assert abs(window[-50:].mean() - window[:5].mean()) < 0.5


def test_the_reference_topic_is_tracked(ros):
    node = ros.node(Node, 'reference_source')
    reference_pub = node.create_publisher(Float64, 'reference', 10)
    # The periods' references as the controller used them: the loop runs far faster than
    # real time, so the step's simulated time is when the controller took it, not when sent.
    tracked = []
    node.create_subscription(JointState, 'tracked_reference', lambda m: tracked.append(
        (m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, m.position[0])), 1000)
    observer = run_loop(ros, 0.5, {'use_sim_time': True, 'reference.mode': 'topic'})
    ros.spin_until(lambda: node.count_subscribers('reference') > 0, message='discovery')
    reference_pub.publish(Float64(data=0.015))
    ros.spin_until(lambda: any(r == 0.015 for _, r in tracked), message='the reference taken')
    start = next(t for t, r in tracked if r == 0.015)
    ros.spin_until(lambda: observer.states[-1][0] >= start + 8.0, timeout=120.0,
                   message='8 s on the topic reference')
    tail = [y for t, y in observer.states if t >= start + 6.0]
    assert max(abs(y - 0.015) for y in tail) < units.mm_to_m(0.5)
    # Huge but finite references are out of range: held, counted, and the loop goes on.
    for huge in (1e300, 1.7e308, -0.5):
        reference_pub.publish(Float64(data=huge))
    start = observer.states[-1][0]
    ros.spin_until(lambda: observer.states[-1][0] >= start + 3.0, timeout=120.0,
                   message='3 s after the bad references')
    assert all(math.isfinite(u) for u in observer.commands)
    tail = [y for t, y in observer.states if t >= start + 1.0]
    assert max(abs(y - 0.015) for y in tail) < units.mm_to_m(0.5)
    status = 'pm_muscle_controller: control'
    ros.spin_until(lambda: status in observer.diagnostics
                   and observer.value(status, 'invalid_references') == '3',
                   message='three references refused')


def test_reset_restarts_the_reference_and_gains_change_at_run_time(ros):
    observer = run_loop(ros, 3.0, controller_parameters(law='pid'))
    ros.spin_until(lambda: len(observer.commands) > 100, message='commands observed')
    # Reset: the step reference restarts at its offset (0 m) for reference.start_s, during
    # which the measured 10 mm contraction drives the PID to the valve's 0 V.
    assert min(observer.commands[-50:]) > 0.0
    # The loop runs on in lockstep while the service answers, so the reset lands somewhere
    # after the commands seen before the call: look for its 0 V from there.
    before = len(observer.commands)
    answer = ros.call_trigger('pm_muscle_controller/reset')
    assert answer.success and 'reference restarted' in answer.message
    ros.spin_until(lambda: 0.0 in observer.commands[before:], message="the reset's 0 V")
    # Far past the restarted reference's 0.5 s at 0 m, wherever the reset landed.
    reset_at = before + observer.commands[before:].index(0.0)
    ros.spin_until(lambda: len(observer.commands) > reset_at + 300, message='after the reset')
    # Zero gains at run time: the law, switched bumplessly, holds its last output and no
    # longer answers the potentiometer's noise, to which the PID reacted every period.
    assert len(set(observer.commands[-30:])) > 10
    results = ros.set_parameters('pm_muscle_controller', [
        Parameter('pid.kp', value=0.0), Parameter('pid.ki', value=0.0),
        Parameter('pid.kd', value=0.0)])
    assert all(r.successful for r in results), [r.reason for r in results]
    # The observer may still be taking commands from before the change (the loop runs far
    # ahead of real time): the output must come to hold, and stay held.
    changed_at = len(observer.commands)
    ros.spin_until(lambda: len(observer.commands) > changed_at + 50
                   and len(set(observer.commands[-40:])) == 1, message='the output held')
    held_at = len(observer.commands)
    ros.spin_until(lambda: len(observer.commands) > held_at + 50, message='more commands')
    assert len(set(observer.commands[held_at - 40:])) == 1
    assert ros.get_parameters('pm_muscle_controller', ['pid.kp', 'pid.ki']) == [0.0, 0.0]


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


MAX_SPEED = 20.0
"""The presets test's lockstep_max_speed."""


class StateRecorder(Node):
    """Records the measurements' stamps and positions, read from their bytes.

    A lockstep loop runs many times faster than real time, and the test shares the machine
    with it: a deserializing subscriber fell behind on a busy machine (two test workers
    beside the loop) until the samples it was to judge were gone from the simulator's
    history.  Read in place (:class:`~pm_muscle_sim.ros.serialized.JointStateReader`), a
    measurement costs a fraction of that; the queue holds 300 s of the loop.
    """

    DEPTH = 30_000

    def __init__(self, **kwargs):
        super().__init__('state_recorder', **kwargs)
        self.states = []
        self._read = serialized.JointStateReader()
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=self.DEPTH,
                         reliability=ReliabilityPolicy.RELIABLE)
        self.create_subscription(JointState, 'muscle_state', self._on_state, qos, raw=True)

    def _on_state(self, data):
        sec, nanosec, position = self._read(data)
        self.states.append((sec + nanosec * 1e-9, position[0]))


@pytest.mark.parametrize('law', ['hinf', 'pid'])
def test_presets_are_stable_at_all_nine_table_1_conditions(ros, law):
    # On the paper's model (the ideal plant): converged within 0.3 mm; on the realistic rig
    # the friction makes the laws hunt (test_laws.py bounds that on the core).  The plant
    # waits for every command however busy the machine (a lockstep timeout would advance it
    # on a stale command, a delay the law was not designed for).  At most 20 times real time
    # (lockstep_max_speed): the simulator's history of 2000 samples is then a second of the
    # recorder's lag, which it needs on a machine busy with two more loops.
    recorder = ros.node(StateRecorder)
    observer = ros.node(DiagnosticsProbe)
    ros.start('simulator', dict(LOCKSTEP_SIM, lockstep_subscribers=2, model='ideal',
                                lockstep_timeout_s=30.0, lockstep_max_speed=MAX_SPEED))
    ros.start('controller', controller_parameters(law=law, **{'reference.amplitude_m': 0.02}))
    ros.spin_until(lambda: recorder.states and recorder.states[-1][0] >= 1.0,
                   timeout=120.0, message='1 s of closed loop')
    first_stamp, started = recorder.states[-1][0], time.monotonic()
    for load_kg, supply_bar in paper.CONDITIONS:
        results = ros.set_parameters('pm_muscle_sim', [
            Parameter('load_kg', value=load_kg),
            Parameter('supply_pressure_bar', value=supply_bar)])
        assert all(r.successful for r in results)
        plant_reset = ros.call_trigger('pm_muscle_sim/reset')
        law_reset = ros.call_trigger('pm_muscle_controller/reset')
        assert plant_reset.success and law_reset.success
        # The condition starts at the later of the two resets, whatever the recorder still
        # had queued from the last one (the loop runs on between the two calls).
        start = max(float(plant_reset.message.rsplit('at stamp ', 1)[1]),
                    float(law_reset.message.rsplit('at time ', 1)[1]))
        ros.spin_until(lambda: recorder.states[-1][0] >= start + 30.0,
                       timeout=120.0, message=f'30 s at {load_kg} kg, {supply_bar} bar')
        tail = [y for t, y in recorder.states if start + 25.0 <= t <= start + 30.0]
        # Converged to the 20 mm step, no sustained oscillation: the 500 samples of the last
        # 5 s (nine in ten at least, should the transport drop a few), within 0.3 mm.
        assert len(tail) >= 450 and max(abs(y - 0.02) for y in tail) < units.mm_to_m(0.3), (
            load_kg, supply_bar, len(tail))
        del recorder.states[:-1]
    # Paced: never faster than MAX_SPEED times real time.
    assert time.monotonic() - started >= (recorder.states[-1][0] - first_stamp) / MAX_SPEED
    ros.spin_until(lambda: 'pm_muscle_sim: plant' in observer.diagnostics, timeout=30.0,
                   message="the simulator's diagnostics")
    assert observer.value('pm_muscle_sim: plant', 'lockstep_timeouts') == '0'


@pytest.mark.parametrize('signal_name', ['SIGINT', 'SIGTERM'])
def test_signals_stop_the_controller_cleanly(ros, signal_name):
    import signal
    observer = ros.node(LoopObserver)
    controller = ros.start('controller')
    ros.spin_until(lambda: len(observer.commands) > 5, message='vent commands')
    controller.send_signal(getattr(signal, signal_name))
    assert controller.wait(timeout=30) == 0


def in_process_controller(ros, **parameters):
    """Return a controller node in this process (not spun: the test feeds its callbacks)."""
    from pm_muscle_control.ros.controller_node import ControllerNode
    return ros.node(ControllerNode, parameter_overrides=[
        Parameter(name, value=value) for name, value in parameters.items()])


def integrated(node, updates):
    """Return the output of the node's law built afresh after ``updates`` on a 10 mm error."""
    from pm_muscle_control.ros.controller_parameters import build_law, LAW_PARAMETERS
    law = build_law(node._values(LAW_PARAMETERS), node._period)
    for _ in range(updates):
        output = law.update(0.01, 0.0)
    return output


INTEGRATOR = {'use_sim_time': True, 'trigger': 'measurement', 'law': 'pid', 'pid.kp': 0.0,
              'pid.kd': 0.0, 'pid.ki': 10.0, 'reference.mode': 'step',
              'reference.amplitude_m': 0.01}
"""A pure integrator on a 10 mm error: 10 V/(m·s) × 0.01 m = 0.1 V/s."""


def test_a_burst_of_measurements_advances_the_law_once_a_period(ros):
    # 10 kHz for 0.1 s: the law runs on the first measurement of each of its 11 periods, as
    # many as 0.1 s of a 100 Hz sensor, so the integrator adds 0.1 V/s × 0.1 s; not 1000 runs.
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    for k in range(1000):
        node._on_state(joint_state(5_000_000_000 + k * 100_000, 0.0))
    assert node._counts['ticks'] == 11
    assert node._counts['dropped_measurements'] == 989
    assert node._counts['skipped_periods'] == 0
    assert node._output == pytest.approx(integrated(node, 11), rel=1e-12)
    assert integrated(node, 11) < 0.0115 < 0.5 < integrated(node, 1000)


def test_periods_without_a_measurement_hold_its_input_or_restart_the_law(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    for k in (0, 1, 3):              # period 2 skipped: the law runs it on the held input
        node._on_state(joint_state(k * 10_000_000, 0.0))
    assert node._counts['skipped_periods'] == 1 and node._counts['ticks'] == 3
    assert node._output == pytest.approx(integrated(node, 4), rel=1e-12)
    before = node._output
    node._on_state(joint_state(8 * 10_000_000, 0.0))     # four skipped: the watchdog's three
    assert node._counts['skipped_periods'] == 5 and node._counts['ticks'] == 4
    # The stale law starts again from its output, bumplessly, and integrates on from there.
    assert node._output == pytest.approx(before, rel=1e-12)
    node._on_state(joint_state(9 * 10_000_000, 0.0))
    step = integrated(node, 3) - integrated(node, 2)
    assert node._output == pytest.approx(before + step, rel=1e-9)
    # Exactly the watchdog's three skipped is already as long a gap: a restart, not a hold.
    before = node._output
    node._on_state(joint_state(13 * 10_000_000, 0.0))
    assert node._counts['skipped_periods'] == 8
    assert node._output == pytest.approx(before, rel=1e-12)


def test_time_back_at_zero_restarts_the_reference_with_a_warning(ros):
    from helpers import joint_state
    node = in_process_controller(ros, **dict(INTEGRATOR, **{
        'reference.mode': 'square', 'reference.offset_m': 0.02, 'reference.amplitude_m': 0.005,
        'reference.period_s': 2.0}))
    for k in range(150):             # 1.5 s: the square wave's low half
        node._on_state(joint_state(10_000_000_000 + k * 10_000_000, 0.02))
    assert node._reference == 0.015
    node._on_state(joint_state(0, 0.02))                  # /clock restarted at 0
    assert node._counts['time_jumps'] == 1 and node._reference == 0.025
    # On the timer the node clock is the period's time: back at 0 there too.
    timed = in_process_controller(ros, **{'use_sim_time': True, 'reference.mode': 'step'})
    timed._start_ns = 5_000_000_000
    timed._current_reference()
    assert timed._counts['time_jumps'] == 1 and timed._start_ns == 0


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


def test_unstamped_measurements_are_timed_by_their_arrival(ros):
    # A DAQ that leaves the header empty: the node clock at arrival times the periods.
    from helpers import joint_state

    class Clock:
        ns = 0

        def now(self):
            return type('Now', (), {'nanoseconds': Clock.ns})()
    node = in_process_controller(ros, **INTEGRATOR)
    node.get_clock = Clock
    for arrival in (1000, 1004, 1010, 1011, 1020, 1040):    # ms: 4 and 11 in periods that ran
        Clock.ns = arrival * 1_000_000
        node._on_state(joint_state(0, 0.0))
    assert node._counts['unstamped_measurements'] == 6
    assert node._counts['ticks'] == 4 and node._counts['dropped_measurements'] == 2
    assert node._counts['skipped_periods'] == 1      # nothing arrived at 1030 ms
    # A stamp of 0 while the clock is in its first period (a simulation's start) is a stamp.
    fresh = in_process_controller(ros, **INTEGRATOR)
    fresh.get_clock = Clock
    Clock.ns = 0
    fresh._on_state(joint_state(0, 0.0))
    Clock.ns = 3_000_000                  # the next measurement, stamped 10 ms, comes early
    fresh._on_state(joint_state(10_000_000, 0.0))
    assert fresh._counts['unstamped_measurements'] == 0 and fresh._counts['ticks'] == 2


def test_shuffled_stamps_in_a_burst_are_late_and_never_restart_the_reference(ros):
    # Four periods at a time come out of order: each period runs the law once, the stragglers
    # are counted late, and nothing is a jump back in time.
    from helpers import joint_state
    node = in_process_controller(ros, **INTEGRATOR)
    stamps = np.arange(400) * 10_000_000 + 5_000_000_000
    rng = np.random.default_rng(2)
    for start in range(0, 400, 4):
        rng.shuffle(stamps[start:start + 4])
    for stamp in stamps:
        node._on_state(joint_state(int(stamp), 0.0))
    ticks, late = node._counts['ticks'], node._counts['late_measurements']
    assert node._counts['time_jumps'] == 0 and ticks + late == 400 and late > 100
    assert node._counts['dropped_measurements'] == 0
    # Never more than 4 s of integration in 4 s of stamps (each restart made it 1.65 s a
    # second); a skip as long as the watchdog's restarts the law from its output, so less.
    assert integrated(node, ticks) * (1 - 1e-9) <= node._output
    assert node._output <= integrated(node, 400) * (1 + 1e-9)
