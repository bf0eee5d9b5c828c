"""The controller node closing the loop with the simulator over real topics: the presets."""

import time

import numpy as np
import pytest
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from helpers import controller_parameters, DiagnosticsProbe, LOCKSTEP_SIM, run_loop
from pm_muscle_control.core.step_response import step_metrics
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.ros import serialized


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
