"""The discrete control laws, alone and in a loop with the plant core (no ROS)."""

import math

import control
import numpy as np
import pytest

from pm_muscle_control.core.closed_loop import simulate_loop
from pm_muscle_control.core.laws import (LtiLaw, paper_hinf, paper_hinf_controller, paper_pid,
                                         paper_pid_gains, Pid)
from pm_muscle_control.core.step_response import step_metrics
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.model.effects import IDEAL, REALISTIC
from pm_muscle_sim.model.plant import PlantParameters

TS = 0.01
s = control.tf('s')


def closed_loop(law, reference_m, seconds, load_kg=4.0, supply_bar=5.0, effects=REALISTIC):
    """Run ``law`` on the plant core; return (time, contraction, voltage) arrays."""
    params = PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(supply_bar),
                             effects=effects)
    record = simulate_loop(law, reference_m, int(round(seconds / TS)), params)
    return record.time, record.contraction, record.voltage


def test_presets_are_the_paper_laws_in_si():
    tf = paper_hinf_controller()
    assert np.allclose(tf.num[0][0], [11080.0, 14400.0])
    assert np.allclose(tf.den[0][0], [1.0, 6.383, 0.0])
    pid = paper_pid(TS)
    assert (pid.kp, pid.ki, pid.kd) == pytest.approx((2173.0, 732.6, 21.6))


def test_lti_law_is_the_discretized_controller_when_unsaturated():
    K = (2 * s + 3) / (s ** 2 + 4 * s + 1)
    law = LtiLaw(K, TS, limits=(-1e9, 1e9))
    errors = np.sin(np.arange(300) * 0.05)
    outputs = [law.update(e, 0.0) for e in errors]
    expected = control.forced_response(control.c2d(K, TS, 'tustin'), U=errors).outputs
    assert np.allclose(outputs, expected, atol=1e-9)


def test_lti_law_zoh_and_discrete_controllers():
    K = 1 / (s + 1)
    zoh = LtiLaw(K, TS, method='zoh', limits=(-10, 10))
    given = LtiLaw(control.c2d(K, TS, 'zoh'), TS, limits=(-10, 10))
    assert [zoh.update(1.0, 0.0) for _ in range(5)] == pytest.approx(
        [given.update(1.0, 0.0) for _ in range(5)])
    with pytest.raises(ValueError, match='not at the sample time'):
        LtiLaw(control.c2d(K, 0.02), TS)


@pytest.mark.parametrize('step_m', [0.01])
def test_paper_hinf_settles_within_half_a_millimetre_in_3_s(step_m):
    t, y, _ = closed_loop(paper_hinf(TS), lambda t: step_m if t >= 0.5 else 0.0, 10.0)
    metrics = step_metrics(t, y, 0.5, band=units.mm_to_m(0.5))
    assert metrics.final == pytest.approx(step_m, abs=units.mm_to_m(0.1))
    assert metrics.settling_time < 3.0


@pytest.mark.parametrize('load_kg, supply_bar', paper.CONDITIONS)
@pytest.mark.parametrize('name', ['hinf', 'pid'])
def test_paper_laws_are_stable_at_all_table_1_conditions(name, load_kg, supply_bar):
    def tail(effects):
        law = paper_hinf(TS) if name == 'hinf' else paper_pid(TS)
        t, y, _ = closed_loop(law, lambda t: 0.02 if t >= 0.5 else 0.0, 40.0, load_kg,
                              supply_bar, effects)
        return y[t >= 35.0] - 0.02
    # On the paper's model: converged, with no sustained oscillation, within 0.2 mm over the
    # last 5 s.  On the realistic rig the friction makes the integrators hunt: a bounded
    # hunting under the sweep's 1 mm peak to peak, centred on the reference.
    assert np.max(np.abs(tail(IDEAL))) < units.mm_to_m(0.2)
    hunting = tail(REALISTIC)
    assert np.ptp(hunting) < units.mm_to_m(1.0)
    assert abs(np.mean(hunting)) < units.mm_to_m(0.3)


def test_observer_anti_windup_limits_the_overshoot_after_saturation():
    overshoot = {}
    for mode in ('observer', 'none'):
        law = paper_hinf(TS, anti_windup=mode)
        t, y, u = closed_loop(law, lambda t: 0.03, 15.0)
        assert np.any(u == 10.0)                       # the valve saturated
        overshoot[mode] = y.max() - 0.03
    assert overshoot['observer'] < 0.5 * overshoot['none']


@pytest.mark.parametrize('make', [paper_hinf, paper_pid])
def test_bumpless_initialization_continues_from_the_previous_output(make):
    law = make(TS)
    law.initialize(6.5, 0.02, 0.0199)
    assert law.update(0.02, 0.0199) == pytest.approx(6.5, abs=1e-6)
    law.reset()
    assert law.output == 0.0
    # At zero error the initialized law holds its output: it starts at an equilibrium.
    held = make(TS)
    held.initialize(6.5, 0.02, 0.02)
    outputs = [held.update(0.02, 0.02) for _ in range(51)]
    assert max(abs(u - 6.5) for u in outputs) < 0.05


def test_pid_initialization_continues_with_its_integral_action():
    kp, ki, kd = paper_pid_gains()
    pid, error = paper_pid(TS), 1e-4
    pid.initialize(6.5, 0.02, 0.02 - error)
    outputs = [pid.update(0.02, 0.02 - error) for _ in range(51)]
    assert outputs == pytest.approx([6.5 + ki * TS * error * k for k in range(51)], abs=1e-9)


def test_pid_features():
    pid = Pid(2.0, 0.0, 0.0, TS, limits=(-100, 100))
    assert pid.update(1.0, 0.25) == pytest.approx(1.5)
    integral = Pid(0.0, 10.0, 0.0, TS, limits=(-100, 100), anti_windup='none')
    for _ in range(10):
        out = integral.update(1.0, 0.0)
    assert out == pytest.approx(10.0 * TS * 9)
    kick = Pid(0.0, 0.0, 1.0, TS, limits=(-1e6, 1e6))
    no_kick = Pid(0.0, 0.0, 1.0, TS, limits=(-1e6, 1e6), derivative_on_measurement=True)
    kick.update(0.0, 0.0)
    no_kick.update(0.0, 0.0)
    assert kick.update(1.0, 0.0) == pytest.approx(100.0)
    assert no_kick.update(1.0, 0.0) == 0.0
    filtered = Pid(0.0, 0.0, 1.0, TS, derivative_filter_s=0.09, limits=(-1e6, 1e6))
    filtered.update(0.0, 0.0)
    assert filtered.update(1.0, 0.0) == pytest.approx(10.0)
    ff = Pid(0.0, 0.0, 0.0, TS, feedforward=3.0)
    assert ff.update(0.0, 0.0) == 3.0
    clamp = Pid(1000.0, 0.0, 0.0, TS)
    assert clamp.update(1.0, 0.0) == 10.0 and clamp.saturated


@pytest.mark.parametrize('strategy', ['back_calculation', 'conditional_integration'])
def test_pid_anti_windup_strategies_beat_none(strategy):
    overshoot = {}
    for mode in (strategy, 'none'):
        law = paper_pid(TS, anti_windup=mode, integral_limits=(-1e3, 1e3))
        t, y, u = closed_loop(law, lambda t: 0.03, 20.0)
        overshoot[mode] = y.max() - 0.03
    assert overshoot[strategy] < overshoot['none']


@pytest.mark.parametrize('call', [
    lambda: LtiLaw((s + 1) ** 2 / (s + 2), TS),
    lambda: LtiLaw(1 / s, 0.0),
    lambda: LtiLaw(1 / s, TS, method='foh'),
    lambda: LtiLaw(1 / s, TS, limits=(5, 1)),
    lambda: LtiLaw(1 / s, TS, anti_windup='magic'),
    lambda: Pid(math.nan, 0, 0, TS),
    lambda: Pid(1, 0, 0, TS, anti_windup='clamp'),
    lambda: Pid(1, 0, 0, TS, derivative_filter_s=-1),
])
def test_laws_reject_bad_parameters(call):
    with pytest.raises(ValueError):
        call()
