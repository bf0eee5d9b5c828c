"""The calibration core: the identification experiment replayed on the plant, and the search."""

import dataclasses

import numpy as np
import pytest

from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.experiment import PrbsExperiment
from pm_muscle_ident.core.fit import first_order_coefficients, fit_pem
from pm_muscle_ident.files.case_file import load_case
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.model.effects import IDEAL
from pm_muscle_sim.model.plant import PlantParameters
from pm_muscle_sim.model.valve import ValveParameters

SHORT = PrbsExperiment(duration_s=40.0, settle_s=2.0)


def test_the_seed_must_fit_the_register_the_experiment_uses():
    # 120 s at a 1 s clock: 120 bits, a 7-bit register, seeds 1 to 127.
    assert PrbsExperiment(seed=127).seed == 127
    for seed in (0, 128):
        with pytest.raises(ValueError, match=r'seed must be an integer in \[1, 127\]'):
            PrbsExperiment(seed=seed)


def test_experiment_is_the_recorders_prbs_and_is_deterministic():
    experiment = PrbsExperiment()
    u, y = calibration.simulate_experiment(PlantParameters(), experiment)
    assert u.size == y.size == 12000
    assert set(np.unique(u)) == {0.0, 10.0}
    assert np.all(np.diff(np.flatnonzero(np.diff(u))) % 100 == 0)   # 1 s clock
    assert 0.0 <= y.min() and 0.03 < y.max() < 0.045                 # most of the stroke
    again = calibration.simulate_experiment(PlantParameters(), experiment)
    assert np.array_equal(y, again[1])


def test_identify_is_the_fit_of_the_experiment_in_paper_units():
    params = PlantParameters(load_kg=2.0)
    u, y = calibration.simulate_experiment(params, SHORT)
    b, a = first_order_coefficients(fit_pem(u, y, 0.01).continuous)
    assert calibration.identify(params, SHORT) == pytest.approx(
        (units.plant_gain_si_to_paper(b), a))


def test_calibrated_valve_reproduces_table_1_on_the_ideal_model():
    identified = calibration.identify_conditions(ValveParameters(), effects=IDEAL)
    errors = calibration.relative_errors(identified)
    assert set(errors) == set(paper.TABLE_1)
    # The valve's calibration: within 7 % everywhere but G1's b (2 kg, 4.5 bar), 15 % low.
    for condition, (b_error, a_error) in errors.items():
        assert abs(a_error) < 0.07, condition
        assert abs(b_error) < (0.16 if condition == (2.0, 4.5) else 0.07), condition


def test_search_recovers_a_perturbed_parameter():
    calibrated = ValveParameters()
    start = dataclasses.replace(calibrated,
                                fill_conductance=1.4 * calibrated.fill_conductance)
    before = calibration.relative_errors(calibration.identify_conditions(start, effects=IDEAL))
    result = calibration.calibrate(start, ['fill_conductance'], max_evaluations=16,
                                   effects=IDEAL)
    worst_before = calibration.worst_error(before)
    assert result.worst_error < 0.7 * worst_before
    assert result.valve.fill_conductance == pytest.approx(calibrated.fill_conductance, rel=0.1)
    assert result.evaluations <= 18


def test_calibrate_rejects_bad_arguments():
    with pytest.raises(ValueError, match='power'):
        calibration.calibrate(ValveParameters(), ['fill_conductance'], power=1)
    with pytest.raises(ValueError, match='not tuned'):
        calibration.calibrate(ValveParameters(), ['fill_conductance'],
                              bounds={'dead_volume': (1e-5, 1e-3)})
    with pytest.raises(ValueError, match='outside the bounds'):
        calibration.calibrate(ValveParameters(), ['proportional_band'],
                              bounds={'proportional_band': (1e6, 2e6)})


def test_the_rig_evaluation_names_every_missed_target():
    # Table 1 exactly, but G1's b 20 % low; one H∞ run twice the paper's RMS; the design
    # made from the fits (no paper RMS of its own) worse than the PID at that run too; at one
    # step run the PID never settles (slower), at the other it settles first.
    identified = dict(paper.TABLE_1)
    identified[2.0, 4.5] = (paper.TABLE_1[2.0, 4.5][0] * 0.8, paper.TABLE_1[2.0, 4.5][1])
    settled = {('case1', '10 mm', 'hinf'): 0.4, ('case1', '10 mm', 'pid'): 0.3,
               ('case1', '10 mm', calibration.DESIGNED): 0.35,
               ('case2', '4 kg', 'hinf'): 0.1, ('case2', '4 kg', 'pid'): 0.3,
               ('case2', '4 kg', calibration.DESIGNED): 0.05}
    paper_rms = {('case1', '10 mm', 'hinf'): 0.2, ('case1', '10 mm', 'pid'): 0.3,
                 ('case2', '4 kg', 'hinf'): 0.1, ('case2', '4 kg', 'pid'): 0.3}
    settling = {('case1', '10 mm', 'hinf'): 2.0, ('case1', '10 mm', 'pid'): float('nan'),
                ('case2', '4 kg', 'hinf'): 3.0, ('case2', '4 kg', 'pid'): 2.5}
    rig = calibration.RigEvaluation(None, identified, settled, paper_rms, settling)
    assert rig.table_1_errors[2.0, 4.5] == pytest.approx((-0.2, 0.0))
    assert set(rig.rms_ratios) == set(paper_rms)
    assert rig.rms_ratios['case1', '10 mm', 'hinf'] == pytest.approx(2.0)
    assert rig.better_than_pid() == {('case1', '10 mm'): False, ('case2', '4 kg'): True}
    assert rig.better_than_pid(calibration.DESIGNED) == {('case1', '10 mm'): False,
                                                         ('case2', '4 kg'): True}
    assert rig.pid_slower() == {('case1', '10 mm'): True, ('case2', '4 kg'): False}
    targets = {target.name: target for target in rig.targets()}
    assert tuple(targets) == calibration.TARGETS
    assert [(m.where, m.text) for m in targets['table_1'].misses] == [
        (((2.0, 4.5), 'b'), 'Table 1 G1 b -20.0%')]
    assert targets['table_1'].value == 'missed: G1 b -20.0%'
    assert [(m.where, m.text) for m in targets['rms_hinf'].misses] == [
        (('case1', '10 mm', 'hinf'), "case1 10 mm hinf settled RMS ×2.00 the paper's")]
    assert targets['rms_hinf'].value == '1 of 2; missed: case1 10 mm ×2.00'
    assert targets['rms_pid'].met and targets['rms_pid'].value == '2 of 2'
    assert [m.where for m in targets['below_pid_hinf'].misses] == [('case1', '10 mm', 'hinf')]
    assert targets['below_pid_hinf'].value == 'missed: case1 10 mm'
    assert [m.text for m in targets[f'below_pid_{calibration.DESIGNED}'].misses] == [
        'case1 10 mm: the designed H∞ not below the PID']
    assert [m.where for m in targets['pid_slower'].misses] == [('case2', '4 kg')]
    assert targets['pid_slower'].value == '1 of 2 runs (H∞ / PID: case1 10 mm 2.0 s / never)'
    nominal, worst = rig.nominal()
    assert targets['nominal'].met == (nominal == paper.NOMINAL and abs(
        worst / paper.MAX_GAP_OF_NOMINAL - 1) <= calibration.NOMINAL_GAP_TOLERANCE)
    assert targets['nominal'].value.endswith(f'{nominal}, {worst:.4f}')
    assert rig.misses() == [m for t in targets.values() for m in t.misses]
    assert all(m.target == name for name, t in targets.items() for m in t.misses)


def test_every_target_is_met_on_the_tolerances_and_missed_just_beyond():
    # At the tolerance a target holds; a hair beyond it, it is missed with that reason.
    def table_1_with(error):
        identified = dict(paper.TABLE_1)
        identified[4.0, 5.0] = (paper.TABLE_1[4.0, 5.0][0] * (1 + error),
                                paper.TABLE_1[4.0, 5.0][1])
        return calibration.RigEvaluation(None, identified, {}, {}, {}).targets()[0]
    # The targets as the report states them: 10 %, ×1.5 and 20 %.
    assert table_1_with(0.10 * 0.999).met and table_1_with(-0.10 * 0.999).met
    assert not table_1_with(-0.10 * 1.001).met and not table_1_with(0.10 * 1.001).met

    def rms_with(ratio):
        key = ('case2', '4 kg', 'hinf')
        settled = {key: 0.2 * ratio, ('case2', '4 kg', 'pid'): 1.0}
        rig = calibration.RigEvaluation(None, dict(paper.TABLE_1), settled, {key: 0.2}, {})
        return {t.name: t for t in rig.targets()}['rms_hinf']
    for ratio in (1.5 * 0.999, 1 / 1.5 * 1.001):
        assert rms_with(ratio).met
    for ratio in (1.5 * 1.001, 1 / 1.5 * 0.999):
        assert [m.where for m in rms_with(ratio).misses] == [('case2', '4 kg', 'hinf')]

    class WithNominal(calibration.RigEvaluation):
        worst = None

        def nominal(self):
            return paper.NOMINAL, self.worst

    def nominal_with(ratio, name=paper.NOMINAL):
        rig = WithNominal(None, dict(paper.TABLE_1), {}, {}, {})
        rig.worst = paper.MAX_GAP_OF_NOMINAL * ratio
        return {t.name: t for t in rig.targets()}['nominal']
    for ratio in (1.2 * 0.999, 0.8 * 1.001):
        assert nominal_with(ratio).met
    for ratio in (1.2 * 1.001, 0.8 * 0.999):
        assert [m.where for m in nominal_with(ratio).misses] == [('largest gap',)]


def test_the_rig_evaluation_runs_the_design_made_from_its_own_fits():
    # The designer sees the evaluation's fits and its law runs beside the paper's; here it
    # returns the paper's H∞ law, so its figures are the H∞ law's, and no paper RMS is its.
    seen = []

    def designer(identified):
        seen.append(dict(identified))
        return 'hinf'
    case = load_case('case1').shortened(400, runs=2)
    rig = calibration.evaluate_rig(IDEAL, [case], experiment=SHORT, designer=designer)
    assert seen == [rig.identified] and len(rig.identified) == 9
    designed = {key[:2]: value for key, value in rig.settled.items()
                if key[2] == calibration.DESIGNED}
    assert designed == {key[:2]: value for key, value in rig.settled.items() if key[2] == 'hinf'}
    assert len(designed) == 2 and all(key[2] != calibration.DESIGNED for key in rig.paper)
    assert set(rig.better_than_pid(calibration.DESIGNED)) == set(designed)
