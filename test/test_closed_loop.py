"""The closed-loop core: the loop on the plant, eq. (15), settled windows, the sweep."""

import math

import control
import numpy as np
import pytest

from pm_muscle_control.core.closed_loop import LoopRecord, rms_error, settled_mask, simulate_loop
from pm_muscle_control.core.laws import (make_law, paper_hinf, paper_hinf_controller, paper_pid,
                                         paper_pid_gains, Pid)
from pm_muscle_control.core.reference import ReferenceGenerator
from pm_muscle_control.core.robust import gapmetric
from pm_muscle_ident.reproduction import guarantee, sweep
from pm_muscle_sim.model import effects, paper
from pm_muscle_sim.model.plant import MusclePlant, PlantParameters

TS = 0.01


def test_rms_is_equation_15():
    r = np.array([1.0, 2.0, 3.0, 4.0])
    y = np.array([0.0, 1.5, 2.0, 5.0])
    # pairs (y_{i+1} - r_i): 0.5, 0.0, 2.0 over N - 1 = 3
    assert rms_error(r, y) == pytest.approx(math.sqrt((0.25 + 0.0 + 4.0) / 3))
    assert rms_error(r, y, [False, True, True]) == pytest.approx(math.sqrt(2.0))


def test_rms_rejects_bad_input():
    with pytest.raises(ValueError, match='same length'):
        rms_error([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match='keeps no sample'):
        rms_error([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [False, False])
    with pytest.raises(ValueError, match='non-finite'):
        rms_error([1.0, math.nan, 3.0], [1.0, 2.0, 3.0])


def test_settled_mask_skips_the_time_after_each_jump():
    square = ReferenceGenerator('square', 0.005, 0.02, 2.0, 0.0)
    r = np.array([square(k * TS) for k in range(400)])
    mask = settled_mask(r, TS, 0.5)
    assert mask.size == 399
    # jumps at 0 (the start), 1, 2 and 3 s: each opens 50 unsettled pairs
    assert (~mask).sum() == 4 * 50
    assert not mask[:50].any() and mask[50:100].all() and not mask[100:150].any()


def test_settled_mask_of_a_sine_starts_after_the_settling_time():
    sine = ReferenceGenerator('sine', 0.005, 0.02, 10.0, 0.0)
    r = np.array([sine(k * TS) for k in range(2000)] + [math.nan])
    mask = settled_mask(r, TS, 3.0)
    assert not mask[:300].any() and mask[300:].all()


def test_simulate_is_the_lockstep_loop_on_the_plant():
    law = paper_hinf(TS)
    record = simulate_loop(law, lambda t: 0.01, 300, PlantParameters())
    plant = MusclePlant(PlantParameters())
    other = paper_hinf(TS)
    for k in range(300):
        assert record.contraction[k] == plant.state.contraction
        u = other.update(0.01, plant.state.contraction)
        assert record.voltage[k] == u
        plant.advance(u, TS)


def test_sweep_point_of_the_paper_hinf_is_steady_and_accurate():
    point = sweep.run_point('hinf', 4.0, 5.0)
    assert point.status == sweep.STABLE
    assert point.rms_settled < 0.3e-3 < point.rms_whole
    assert 0.0 < point.hunting < sweep.OSCILLATION_LIMIT_M


def test_stability_criterion_tells_hunting_a_limit_cycle_an_offset_and_saturation():
    test = sweep.SweepTest(samples=2000, period_s=20.0)
    t = np.arange(2000) * TS
    reference = np.full(2000, 0.02)
    mid = np.full(2000, 5.0)

    def status(y, u=mid):
        return sweep.classify(LoopRecord(t, reference, y, u), test)
    assert status(reference + 1e-5) == sweep.STABLE
    # The amplitude the criterion judges: the steady windows' largest peak to peak, the
    # start-up's half-period left out.
    hunt = reference + np.where(t < 10.0, 3e-3, 0.7e-3) * np.sin(5 * t)
    assert sweep.hunting(LoopRecord(t, reference, hunt, mid), test) == pytest.approx(
        1.4e-3, rel=0.02)
    # A slow loop still creeping towards the reference, and a hunting under 1 mm p-p.
    assert status(reference - 2e-3 * np.exp(-t / 5.0)) == sweep.STABLE
    assert status(reference + 0.7e-3 * np.sin(5 * t)) == sweep.STABLE
    assert status(reference + 0.8e-3 * np.sin(5 * t)) == sweep.UNSTABLE
    # The first half-period is the start-up from the deflated muscle: not judged.
    start_up = reference + np.where(t < 10.0, 3e-3 * np.sin(5 * t), 0.0)
    assert status(start_up) == sweep.STABLE
    nan = reference.copy()
    nan[1500] = np.nan
    assert status(nan) == sweep.UNSTABLE
    # Far from the reference: out of reach with the valve at full scale, else unstable.
    assert status(np.zeros(2000), np.full(2000, 10.0)) == sweep.OUT_OF_REACH
    assert status(np.zeros(2000)) == sweep.UNSTABLE


def test_sweep_runs_every_point_in_parallel():
    result = sweep.sweep({'hinf': 'hinf', 'pid': 'pid'}, loads_kg=(2.0, 8.0),
                         supplies_bar=(4.0,), test=sweep.SweepTest(samples=2100),
                         processes=2)
    for law in ('hinf', 'pid'):
        assert result.stable[law].shape == (2, 1)
        assert np.all(np.isfinite(result.rms_whole[law]))
    assert result.models[0][0] is not None and result.models[1][0] is not None
    single = sweep.run_point('hinf', 8.0, 4.0, sweep.SweepTest(samples=2100))
    assert result.rms_whole['hinf'][1, 0] == pytest.approx(single.rms_whole)
    assert math.isfinite(single.hunting)        # one steady window in 21 s
    assert result.hunting['hinf'][1, 0] == pytest.approx(single.hunting)


@pytest.mark.parametrize('first, second', [
    ((0.1464, 0.3376), (0.1691, 0.3641)), ((0.1464, 0.3376), (0.05, 1.2)),
    ((0.1464, 0.3376), (0.4, 0.05)), ((0.1, 0.0), (0.2, 0.5)),
    ((0.1464, 0.3376), (-0.1, 0.3)), ((0.1464, 0.3376), (0.1464, 0.3376))])
def test_shaped_first_order_nu_gap_is_the_general_algorithms(first, second):
    weight = control.tf([49.86], [1.0, 0.0])

    def shaped(model):
        return control.minreal(control.tf([model[0]], [1.0, model[1]]) * weight, verbose=False)
    general = gapmetric(shaped(first), shaped(second))[1]
    assert guarantee.shaped_first_order_nu_gap(first, second, 49.86) == pytest.approx(
        general, abs=1e-9)


def _paper_hinf_guarantee(conditions):
    """Return (conditions inside the guaranteed ball, the rest) for the paper's H∞ on G2."""
    nominal = control.tf([paper.TABLE_1[4.0, 4.5][0]], [1.0, paper.TABLE_1[4.0, 4.5][1]])
    controller = control.tf(*paper.HINF_CONTROLLER)
    weight = control.tf(*paper.W1)
    margin = guarantee.controller_margin(nominal, controller, +1)
    shaped_plant = control.minreal(nominal * weight, verbose=False)
    inner = control.minreal(controller / weight, verbose=False)
    shaped_margin = guarantee.controller_margin(shaped_plant, inner, +1)
    assert shaped_margin == pytest.approx(paper.B_MAX, abs=2e-3)   # the paper's 0.4112
    models = [[sweep.local_model(load, bar)] for load, bar in conditions]
    _, _, inside = guarantee.guarantee(models, nominal, {'hinf': margin}, paper.W1,
                                       {'hinf': shaped_margin})
    promised = [c for c, yes in zip(conditions, inside['hinf'][:, 0]) if yes]
    return promised, [c for c in conditions if c not in promised]


def test_every_point_inside_the_guaranteed_ball_is_stable_where_the_rig_was_calibrated():
    # The paper's H∞ law on the paper's nominal plant G2: the local models of the realistic
    # rig, their ν-gaps against b(G0, K) (unweighted and on the shaped plants), and the loop
    # run wherever the theorem promises stability, at the paper's loads and pressures.
    conditions = [(2.0, 4.5), (4.0, 5.0), (8.0, 5.5), (4.0, 3.0), (2.0, 3.0), (8.0, 3.0),
                  (30.0, 2.0)]
    promised, refused = _paper_hinf_guarantee(conditions)
    assert len(promised) >= 5 and (30.0, 2.0) in refused     # the test is not vacuous
    for load, bar in promised:
        point = sweep.run_point('hinf', load, bar, sweep.SweepTest(samples=4000))
        assert point.status == sweep.STABLE, (load, bar)


def test_friction_breaks_the_linear_guarantee_at_heavy_load_and_high_pressure():
    # At 15 kg and 6.5 bar the local model lies inside the ball and the linear loop (the ideal
    # model) is stable, but the rig's friction, growing with the pressure, drives a stick-slip
    # limit cycle above the criterion's 1.5 mm: what the report's black cells show.
    promised, _ = _paper_hinf_guarantee([(15.0, 6.5)])
    assert promised == [(15.0, 6.5)]
    test = sweep.SweepTest(samples=4000)
    rig = sweep.run_point('hinf', 15.0, 6.5, test)
    ideal = sweep.run_point('hinf', 15.0, 6.5, test, effects.IDEAL)
    assert rig.status == sweep.UNSTABLE and rig.hunting >= sweep.OSCILLATION_LIMIT_M
    assert ideal.status == sweep.STABLE and ideal.hunting < 0.5 * rig.hunting


def test_a_scaled_law_is_the_law_with_its_gain_multiplied():
    # Through the output limits and the anti-windup too: the commands run into both ends.
    rng = np.random.default_rng(3)
    reference = rng.uniform(0.0, 0.04, 400)
    measurement = reference + rng.normal(0.0, 0.01, 400)
    kp, ki, kd = paper_pid_gains()
    pairs = [(sweep.ScaledLaw(paper_pid(0.01), 3.0),
              Pid(3.0 * kp, 3.0 * ki, 3.0 * kd, 0.01, derivative_filter_s=0.01)),
             (sweep.ScaledLaw(make_law('hinf', 0.01), 3.0),
              make_law(paper_hinf_controller() * 3.0, 0.01))]
    for scaled, multiplied in pairs:
        ours = [scaled.update(r, y) for r, y in zip(reference, measurement)]
        theirs = [multiplied.update(r, y) for r, y in zip(reference, measurement)]
        assert min(ours) == 0.0 and max(ours) == 10.0
        assert ours == pytest.approx(theirs, abs=1e-9)
    with pytest.raises(ValueError, match='gain factor'):
        sweep.ScaledLaw(paper_pid(0.01), 0.0)


def test_the_gain_probe_runs_every_law_at_every_factor():
    test = sweep.SweepTest(samples=2500)
    probe = sweep.gain_probe({'pid': 'pid', 'hinf': 'hinf'}, 4.0, 4.5, (1.0, 4.0), test)
    assert [factor for factor, _ in probe['pid']] == [1.0, 4.0] == [f for f, _ in probe['hinf']]
    assert probe['hinf'][0][1] == sweep.run_point('hinf', 4.0, 4.5, test)
    # A higher gain makes the H∞ law hunt harder, by more than the noise's spread.
    assert probe['hinf'][1][1].hunting > 1.3 * probe['hinf'][0][1].hunting
