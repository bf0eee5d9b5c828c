"""The controller node at run time: its law, its reference and its gains, over topics."""

import math

import numpy as np
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from helpers import controller_parameters, run_loop
from pm_muscle_sim.model import units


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
