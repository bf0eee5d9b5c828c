"""The robustness sweep: its criterion, its grid in parallel, scaled laws and the gain probe."""

import math

import control
import numpy as np
import pytest

from pm_muscle_control.core.closed_loop import LoopRecord
from pm_muscle_control.core.laws import (make_law, paper_hinf_controller, paper_pid,
                                         paper_pid_gains, Pid)
from pm_muscle_ident.reproduction import guarantee, robustness_map, sweep
from pm_muscle_sim.model import paper

TS = sweep.SAMPLE_TIME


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
        return sweep.judge_record(LoopRecord(t, reference, y, u), test).status
    assert status(reference + 1e-5) == sweep.STABLE
    # The amplitude the criterion judges: the steady windows' largest peak to peak, the
    # start-up's half-period left out.
    hunt = reference + np.where(t < 10.0, 3e-3, 0.7e-3) * np.sin(5 * t)
    hunting = sweep.judge_record(LoopRecord(t, reference, hunt, mid), test).hunting_m
    assert hunting == pytest.approx(1.4e-3, rel=0.02)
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


def _record(y, test):
    t = np.arange(test.samples) * TS
    return LoopRecord(t, np.full(test.samples, 0.02), y, np.full(test.samples, 5.0))


def test_the_criterions_amplitude_is_judged_at_its_value_detrended_and_stays_unstable():
    test = sweep.SweepTest(samples=4000, period_s=20.0)
    t = np.arange(test.samples) * TS
    # Peak to peak 1 in every steady window (the last 3 s of each 10 s half-period), and
    # symmetric in it, so that its linear trend is nothing and the detrended swing is exact.
    phase = np.arange(test.samples) % 1000
    alternate = np.where((phase >= 775) & (phase < 925), 0.5, -0.5)

    def with_hunting(peak_to_peak):
        return _record(0.02 + peak_to_peak * alternate, test)
    limit = 1.5e-3                       # the module docstring's criterion
    below = sweep.judge_record(with_hunting(0.999 * limit), test)
    assert below.status == sweep.STABLE
    assert below.hunting_m == pytest.approx(0.999 * limit, rel=1e-9)
    assert sweep.judge_record(with_hunting(1.001 * limit), test).status == sweep.UNSTABLE
    # A loop creeping 3 mm over every window hunts by nothing once the trend is taken out.
    creeping = _record(0.02 + 1e-3 * (np.mod(t, 10.0) - 8.5), test)
    status, amplitude = sweep.judge_record(creeping, test)
    assert status == sweep.STABLE and amplitude < 1e-9
    # One window over the limit makes the point unstable, whatever the windows after it do.
    once = 0.02 + np.where((t >= 17.0) & (t < 20.0), 2 * limit, 0.0) * alternate
    verdict = sweep.judge_record(_record(once, test), test)
    assert verdict.status == sweep.UNSTABLE
    # The hunting reported is the largest window's, not the last one's.
    assert verdict.hunting_m == pytest.approx(2 * limit, rel=1e-9)
    offset = 0.02 + np.where((t >= 17.0) & (t < 20.0), 2 * sweep.OFFSET_LIMIT_M, 0.0)
    assert sweep.judge_record(_record(offset, test), test).status == sweep.UNSTABLE


def _offset_window(test, offset, saturated_fraction, hunting_first=False):
    # A steady record ``offset`` off in a steady window, its valve at the limit for
    # ``saturated_fraction`` of it: the first window (17–20 s), or the second (27–30 s)
    # after a first that hunts 3 mm.
    t = np.arange(test.samples) * TS
    window = (t >= 27.0) & (t < 30.0) if hunting_first else (t >= 17.0) & (t < 20.0)
    y = 0.02 + np.where(window, offset, 0.0)
    voltage = np.full(test.samples, 5.0)
    voltage[np.flatnonzero(window)[:int(round(saturated_fraction * window.sum()))]] = 10.0
    if hunting_first:
        phase = np.arange(test.samples) % 1000
        hunting = np.where((phase >= 775) & (phase < 925), 0.5, -0.5)
        y = y + np.where((t >= 17.0) & (t < 20.0), 3e-3 * hunting, 0.0)
    return LoopRecord(t, np.full(test.samples, 0.02), y, voltage)


def test_the_offset_limit_is_3_mm_and_a_saturated_valve_makes_it_out_of_reach():
    test = sweep.SweepTest(samples=4000, period_s=20.0)

    def status(offset, saturated):
        return sweep.judge_record(_offset_window(test, offset, saturated), test).status
    assert status(0.999 * 3e-3, 0.0) == sweep.STABLE
    assert status(1.001 * 3e-3, 0.0) == sweep.UNSTABLE
    # Out of reach only when the valve sat at a limit for 90 % of the window or more.
    assert status(5e-3, 0.91) == sweep.OUT_OF_REACH
    assert status(5e-3, 0.89) == sweep.UNSTABLE


def test_an_unstable_window_is_not_undone_by_an_out_of_reach_one_after_it():
    test = sweep.SweepTest(samples=4000, period_s=20.0)
    record = _offset_window(test, 5e-3, 1.0, hunting_first=True)
    assert sweep.judge_record(record, test).status == sweep.UNSTABLE


@pytest.mark.parametrize('identified, expected', [
    ((0.14, 0.31), (0.14, 0.31)), ((-0.01, 0.31), None), ((0.0, 0.31), None),
    ((0.14, math.nan), None), (ValueError('the muscle does not move'), None)])
def test_a_point_whose_fit_is_not_a_plant_has_no_local_model(monkeypatch, identified, expected):
    # A gain that is not positive (a load the muscle cannot lift), a NaN or a failed fit: no
    # model, so the point gets the largest ν-gap, never a made-up one.
    def identify(params):
        if isinstance(identified, Exception):
            raise identified
        return identified
    monkeypatch.setattr(sweep.calibration, 'identify', identify)
    assert sweep.local_model(4.0, 5.0) == expected


def test_the_sweep_holds_each_local_models_region_against_the_margins():
    nominal = ((0.1464,), (1.0, 0.3376))
    # at 40 kg and 1.5 bar the muscle does not lift the load: no local model
    result = sweep.sweep({'hinf': 'hinf'}, loads_kg=(4.0, 40.0), supplies_bar=(5.0, 1.5),
                         test=sweep.SweepTest(samples=2100), processes=2, refine=False,
                         nominal=nominal)
    (near, _), (_, far) = result.worst_gaps
    model, estimate = sweep.local_estimate(4.0, 5.0)
    assert model == pytest.approx(result.models[0][0])
    assert near == pytest.approx(guarantee.worst_local_gaps(estimate, nominal, paper.W1))
    # the worst of a region is further than its estimate, and 1 where there is no model
    gaps = guarantee.nu_gaps([[result.models[0][0]]], control.tf(*nominal))
    assert near[0] > gaps[0, 0]
    assert result.models[1][1] is None and far is None
    controllers = {'hinf': (control.tf(*paper.HINF_CONTROLLER), +1)}
    mapped = robustness_map.robustness_map(
        {'hinf': 'hinf'}, result, (4.0, 5.0, {}), ('G2', control.tf(*nominal)), controllers,
        sweep.SweepTest(samples=2100))
    entry = mapped.laws['hinf']
    assert mapped.worst_nugap[1, 1] == 1.0 and not entry.guaranteed_worst[1, 1]
    assert mapped.worst_nugap[0, 0] == pytest.approx(near[0])
    # every point guaranteed for its whole region is guaranteed for its estimate, by either
    # of the theorem's two conditions on the worst plant of the region
    assert np.all(entry.guaranteed[entry.guaranteed_worst])
    assert np.array_equal(entry.guaranteed_worst,
                          (mapped.worst_nugap < entry.margin)
                          | (mapped.worst_shaped_nugap < entry.shaped_margin))
    again = robustness_map.RobustnessMap.from_document(mapped.to_document())
    assert np.array_equal(again.laws['hinf'].guaranteed_worst, entry.guaranteed_worst)
    np.testing.assert_allclose(again.worst_shaped_nugap, mapped.worst_shaped_nugap, rtol=1e-5)
    # a sweep.yaml written before the regions reads back without them
    document = mapped.to_document()
    del document['worst_nugap'], document['worst_shaped_nugap']
    del document['controllers']['hinf']['guaranteed_worst']
    old = robustness_map.RobustnessMap.from_document(document)
    assert old.worst_nugap is None and old.laws['hinf'].guaranteed_worst is None


def test_a_point_is_guaranteed_for_its_region_only_if_its_worst_plant_is_inside():
    # a synthetic sweep: two local models, the nominal plant itself, one known well and one
    # whose region reaches beyond both margins
    shape = (1, 2)
    status = {'hinf': np.full(shape, sweep.STABLE, dtype=object)}
    nan = {'hinf': np.full(shape, np.nan)}
    nominal = control.tf([0.1464], [1.0, 0.3376])
    model = (0.1464, 0.3376)
    result = sweep.SweepResult((4.0,), (4.5, 5.0), status, nan, nan, nan, [[model, model]],
                               {'hinf': []}, [[(0.01, 0.01), (0.05, 0.5)]])
    controllers = {'hinf': (control.tf(*paper.HINF_CONTROLLER), +1)}
    mapped = robustness_map.robustness_map({'hinf': 'hinf'}, result, (4.0, 4.5, {}),
                                           ('G2', nominal), controllers,
                                           sweep.SweepTest(samples=2100))
    entry = mapped.laws['hinf']
    assert entry.margin < 0.05 < entry.shaped_margin < 0.5
    assert entry.guaranteed.tolist() == [[True, True]]
    assert entry.guaranteed_worst.tolist() == [[True, False]]
    assert entry.guarantee_classes(worst=True).tolist() == [[0, 1]]
