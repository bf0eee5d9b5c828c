"""``pm-muscle reproduce`` end to end (quick profile) through the real nodes, and its resume."""

import signal

import numpy as np
import pytest
import yaml

from helpers import start_pm_muscle
from pm_muscle_control.files.controller_file import load_controller_file
from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name as bag_name
from pm_muscle_ident.files.models_file import load_models_file
from pm_muscle_ident.files.records import closed_loop_data, identification_data
from pm_muscle_ident.reproduction import sweep as sweep_core
from pm_muscle_ident.reproduction.reproduce import LAWS, Reproduction, STAGES
from pm_muscle_sim.model import paper, units

PNG = b'\x89PNG\r\n\x1a\n'


def reproduce(folder, ros_domain, **popen):
    # Without ROS_DOMAIN_ID, as make reproduce runs: every run claims a domain of its own,
    # and the closed-loop runs go side by side, one per core.
    env = ros_domain.environment()
    del env['ROS_DOMAIN_ID']
    return start_pm_muscle('reproduce', '--output', folder, '--profile', 'quick', env=env,
                           **popen)


def test_reproduce_runs_every_stage_resumes_and_checks_its_artefacts(tmp_path, ros_domain):
    folder = tmp_path / 'report'
    # An interrupted first run: SIGTERM (which unwinds as SIGINT does) during the experiments.
    first = reproduce(folder, ros_domain)
    lines = []
    for line in first.stdout:
        lines.append(line)
        if f'[5/{len(STAGES)} experiments] 2/9' in line:
            first.send_signal(signal.SIGTERM)
            break
    output = ''.join(lines) + first.communicate(timeout=120)[0]
    assert first.returncode == 130, output
    state = yaml.safe_load((folder / 'state.yaml').read_text())
    assert all(state['stages'][s]['done'] for s in STAGES[:4]), state
    assert not state['stages']['experiments']['done']
    assert not list(folder.glob('bags/*/*.recording')), 'an interrupted bag was left'

    second = reproduce(folder, ros_domain)
    output = second.communicate(timeout=600)[0]
    assert second.returncode == 0, output
    for stage in STAGES[:4]:
        assert f'{stage}] done earlier' in output
    assert 'recorded earlier' in output          # the first run's finished bags were kept
    assert (folder / 'report.md').is_file()

    reproduction = Reproduction(folder, 'quick')
    # bags readable, every message there
    for condition in CAMPAIGN:
        data = identification_data(reproduction.identification_folder / bag_name(*condition))
        assert len(data.u) == len(data.y) == 2000 and data.timing.bridged == 0
        recorded = data.condition
        assert (recorded['load_kg'], recorded['supply_pressure_bar']) == condition
    rms = yaml.safe_load((folder / 'rms.yaml').read_text())
    report = (folder / 'report.md').read_text()
    for case in reproduction.cases():
        for law in LAWS:
            for run in case.runs:
                data = closed_loop_data(reproduction.closed_loop_bag(case, law, run),
                                        case.samples)
                assert data.condition['law'] == law and data.condition['case'] == case.name
                # the RMS of the report is the RMS of the bag
                whole = rms[case.name][law][run.label]['whole_mm']
                settled = rms[case.name][law][run.label]['settled_mm']
                assert whole == pytest.approx(units.m_to_mm(data.rms()), abs=1e-4)
                assert settled == pytest.approx(units.m_to_mm(data.rms(case.settle_s)), abs=1e-4)
                assert f'{whole:.3f}' in report
    # tables complete
    models, unit, _ = load_models_file(reproduction.models_path)
    assert unit == 'cm' and [m.name for m in models] == [f'G{i}' for i in range(1, 10)]
    gaps = yaml.safe_load((folder / 'gaps.yaml').read_text())
    assert np.array(gaps['gap']).shape == (9, 9) and gaps['nominal'] in gaps['names']
    design = yaml.safe_load((folder / 'design.yaml').read_text())
    # The paper's conclusions, even on the quick profile's short records: b_max near the
    # paper's, every plant inside the ball, and the H∞ laws below the PID once settled in
    # the step and square cases (the quick sine run, 4 s of a 20 s period, never settles).
    assert design['b_max'] == pytest.approx(paper.B_MAX, rel=0.03) and design['robust']
    assert len(design['checks']) == 9
    for case in ('case1', 'case2'):
        for label, pid in rms[case]['pid'].items():
            for law in ('hinf', 'designed'):
                assert rms[case][law][label]['settled_mm'] < pid['settled_mm'], (case, law)
    load_controller_file(str(reproduction.designed_controller_path))
    sweep = yaml.safe_load((folder / 'sweep.yaml').read_text())
    assert set(sweep['controllers']) == set(LAWS) and sweep['model'] == 'realistic'
    assert np.array(sweep['nugap']).shape == (2, 2)
    # Each law's gain multiplied at the nominal plant's condition: how far its own edge is.
    probe = sweep['gain_probe']
    assert set(probe['laws']) == set(LAWS) and probe['load_kg'] > 0.0
    for points in probe['laws'].values():
        assert [factor for factor, _, _ in points] == list(sweep_core.GAIN_FACTORS)
        assert all(status in sweep_core.STATUSES and hunting > 0.0
                   for _, status, hunting in points)
    for law, entry in sweep['controllers'].items():
        status = np.array(entry['status'], dtype=object)
        assert status.shape == (2, 2) and 0.0 < entry['margin'] < 1.0
        # The gap-metric guarantee: every point inside the ball that is unstable on the
        # realistic rig is listed, and stable on the ideal model (the theorem's linear plant).
        broken = np.array(entry['guaranteed']) & (status == 'unstable')
        assert len(entry['guarantee_broken']) == int(broken.sum()), law
        assert all(ideal == 'stable' for _, _, ideal, _ in entry['guarantee_broken']), law
        # Every point's hunting is kept, and the criterion's verdict follows from it.
        hunting = np.array(entry['hunting_m'], dtype=float)
        assert hunting.shape == (2, 2) and np.all(hunting > 0.0), law
        assert np.all(status[hunting >= 1.5e-3] == 'unstable'), law
    ideal = yaml.safe_load((folder / 'ideal.yaml').read_text())
    assert ideal['model'] == 'ideal' and len(ideal['table_1']) == 9
    assert set(ideal['rms_mm']['case1']) == set(LAWS)
    weights = yaml.safe_load((folder / 'weights.yaml').read_text())
    b_max = {name: v['b_max'] for name, v in weights['variants'].items()}
    assert b_max['paper'] == pytest.approx(design['b_max'], rel=1e-6)
    assert b_max['faster'] < b_max['paper'] < b_max['slower']   # a faster loop, less margin
    for name in weights['variants']:
        load_controller_file(str(folder / f'controller_w1_{name}.yaml'))
    check_the_tally_and_the_targets(reproduction, report)
    check_the_uncertainty_table(reproduction, report)
    for heading in ('## Identification (Table 1)', '## Gap metric', '## Loop-shaping design',
                    '## Closed-loop experiments', '## Robustness beyond the paper',
                    '## Stages', '## The simulated rig', '## The weight W1',
                    '## External disturbances (Case 4, beyond the paper)'):
        assert heading in report
    for name in (m.name for m in models):
        assert f'| {name} |' in report
    # figures written
    check_the_disturbance_section(reproduction, report)
    for figure in ('bode', 'gaps', 'case1', 'case2', 'case3', 'sweep', 'guarantee', 'case4'):
        path = folder / 'figures' / f'{figure}.png'
        assert path.read_bytes()[:8] == PNG, figure
        assert f'figures/{figure}.png' in report

    # A finished folder: a third run keeps everything and only rebuilds the report.
    third = reproduce(folder, ros_domain)
    output = third.communicate(timeout=300)[0]
    assert third.returncode == 0, output
    assert output.count('done earlier') == len(STAGES) - 1


def check_the_disturbance_section(reproduction, report):
    """Case 4: through the nodes, every change recorded, its responses in the report."""
    from pm_muscle_ident.reproduction.disturbance_sections import DisturbanceStudy
    case = reproduction.disturbance_case()
    study = DisturbanceStudy.from_document(
        yaml.safe_load((reproduction.folder / 'disturbances.yaml').read_text()))
    assert {law for law, _ in study.ideal} == set(LAWS)
    assert {item.law for item in study.peaks} == set(LAWS) and len(study.peaks) == 27
    for law in LAWS:
        for run in case.runs:
            data = closed_loop_data(reproduction.closed_loop_bag(case, law, run), case.samples)
            assert [c.label for c in data.changes] == [
                'force 20 N', 'force released', f'load {run.load_kg + 2:g} kg']
            assert len(study.ideal[(law, run.label)]) == 3
    assert 'Ms = ‖S‖∞' in report


def check_the_tally_and_the_targets(reproduction, report):
    """Check the report's H∞-against-PID tally and its targets table against their data."""
    from pm_muscle_ident.reproduction import paper_sections, report as report_module
    rms, data = report_module.collect_rms(reproduction)
    wins = comparisons = 0
    for laws in rms.runs.values():
        for label, pid in laws['pid'].items():
            for law in ('hinf', 'designed'):
                for value, pid_value in zip(laws[law][label], pid):     # whole, settled
                    comparisons += 1
                    wins += value < pid_value
    assert f'has the lower RMS in {wins} of {comparisons} comparisons' in report
    assert (', as in Tables 3–5.' in report) == (wins == comparisons)
    models = load_models_file(reproduction.models_path)[0]
    targets = paper_sections.rig_evaluation(models, reproduction.cases(), rms, data).targets()
    table = report.split("## The realistic rig's targets, from this run", 1)[1]
    rows = [line for line in table.split('\n## ', 1)[0].splitlines()
            if line.startswith('| ') and not line.startswith('| target')]
    assert rows == [f'| {t.target} | {t.value} |' for t in targets]


def check_the_uncertainty_table(reproduction, report):
    """Check Table 1's σ and residual verdicts against the models file they come from."""
    models = load_models_file(reproduction.models_path)[0]
    table = report.split('the residual tests of their held-out data', 1)[1]
    rows = [line for line in table.split('![Bode plots', 1)[0].splitlines()
            if line.startswith('| G')]
    assert len(rows) == len(models) == 9
    for model, row in zip(models, rows):
        cells = [cell.strip() for cell in row.strip('|').split('|')]
        assert (model.structure, model.delay_samples, model.delay_s) == ('armax', 1, 0.0)
        b, b_std = (float(v) for v in cells[1].split(' ± '))
        a, a_std = (float(v) for v in cells[2].split(' ± '))
        assert b == pytest.approx(model.system.numerator[-1], abs=1e-4)
        assert a == pytest.approx(model.system.denominator[-1], abs=1e-4)
        assert (b_std, a_std) == pytest.approx(
            (model.numerator_std[-1], model.denominator_std[-1]), abs=1e-4)
        assert 0.0 < a_std < 0.2 * a and 0.0 < b_std < 0.2 * b     # quick: 30 s records
        white = model.residuals.whiteness_passed
        assert cells[3].startswith('white' if white else 'NOT white')
        independent = model.residuals.cross_correlation_passed
        assert cells[4].startswith('independent' if independent else 'NOT independent')


def test_reproduce_refuses_a_foreign_folder_and_a_profile_change(tmp_path, ros_domain):
    (tmp_path / 'busy').mkdir()
    (tmp_path / 'busy' / 'notes.txt').write_text('mine')
    result = reproduce(tmp_path / 'busy', ros_domain)
    output = result.communicate(timeout=60)[0]
    assert result.returncode == 2 and 'not empty' in output
    Reproduction(tmp_path / 'quick_run', 'quick')._save_state()
    with pytest.raises(ValueError, match="holds a 'quick' run"):
        Reproduction(tmp_path / 'quick_run', 'full')


def test_a_loss_to_the_pid_is_replayed_at_a_gain_one_percent_either_side():
    # Where an H∞ law's settled RMS is above the PID's, the report replays that run on the
    # plant core with the law's gain 1 % lower and higher, and says whether the comparison
    # turns within that: the paper's law at Case 3, 5.5 bar, against PID figures placed
    # inside and outside the range the replays span.
    import dataclasses
    from pm_muscle_control.core.laws import paper_hinf_controller
    from pm_muscle_ident.core import calibration
    from pm_muscle_ident.files.case_file import load_case
    from pm_muscle_ident.reproduction import paper_sections
    case = load_case('case3')
    run = dataclasses.replace(case, runs=(case.runs[-1],))
    label = case.runs[-1].label
    law = paper_hinf_controller()
    moved = [units.m_to_mm(calibration.case_rms(run, law * gain)[label].settled)
             for gain in paper_sections.GAIN_STEPS]
    inside = 0.5 * (moved[0] + moved[1])
    text = paper_sections.gain_sensitivity("the paper's H∞", law, [case], 'case3', label, 1.0,
                                           inside)
    assert 'turns within ±1 %' in text and f"the PID's {inside:.3f} mm" in text
    for value, gain in zip(moved, paper_sections.GAIN_STEPS):
        assert f'{value:.3f} mm with its gain ×{gain:g}' in text
    outside = paper_sections.gain_sensitivity("the paper's H∞", law, [case], 'case3', label,
                                              1.0, 0.5 * min(moved))
    assert 'holds over ±1 %' in outside
