"""The robustness sweep: its criterion, its grid in parallel, scaled laws and the gain probe."""

import math

import numpy as np
import pytest

from pm_muscle_control.core.closed_loop import LoopRecord
from pm_muscle_control.core.laws import (make_law, paper_hinf_controller, paper_pid,
                                         paper_pid_gains, Pid)
from pm_muscle_ident.reproduction import sweep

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
