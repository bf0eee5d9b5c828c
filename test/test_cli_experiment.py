"""``pm-muscle experiment``: a case through the real nodes, recorded, with its RMS."""

import pathlib

import control
import numpy as np
import pytest

from helpers import pm_muscle, REPO
from pm_muscle_control.core.closed_loop import simulate_loop
from pm_muscle_control.core.laws import LtiLaw, paper_hinf, paper_hinf_controller
from pm_muscle_control.core.robust import loopsens
from pm_muscle_control.files.controller_file import save_controller_file
from pm_muscle_ident.files.case_file import load_case
from pm_muscle_ident.files.models_file import load_models_file
from pm_muscle_ident.files.records import closed_loop_data
from pm_muscle_sim.model import disturbances, paper, units
from pm_muscle_sim.model.plant import PlantParameters
from pm_muscle_sim.model.sensor import PotentiometerParameters


def cli(ros_domain, *args):
    return pm_muscle('experiment', *args, env=ros_domain.environment())


def test_the_loop_over_topics_is_the_loop_of_the_core(tmp_path, ros_domain):
    result = cli(ros_domain, 'case1', '--samples', 300, '--law', 'hinf', '--output', tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    bag = tmp_path / 'case1' / 'hinf_10mm'
    data = closed_loop_data(bag, 300)
    assert data.condition['run'] == '10 mm' and data.condition['samples'] == 300
    assert 'RMS, eq. (15)' in result.stdout and 'hinf' in result.stdout
    # Lockstep makes the nodes' loop deterministic: it is the core's loop, sample by sample
    # (same law, same plant, same noise keyed by the sample index).
    run = load_case('case1').runs[0]
    core = simulate_loop(paper_hinf(0.01), run.reference_generator(), 300,
                         PlantParameters(load_kg=4.0, supply_pressure=units.bar_to_pa(5.0)),
                         sensor=PotentiometerParameters())
    assert np.allclose(data.contraction, core.contraction, atol=1e-9)
    assert np.allclose(data.voltage[:-1], core.voltage[:-1], atol=1e-9)
    assert data.rms() == pytest.approx(
        np.sqrt(np.mean((core.contraction[1:] - core.reference[:-1]) ** 2)))


def test_a_controller_file_runs_in_the_node_as_its_own_gains(tmp_path, ros_domain):
    # A file as pm-muscle design writes one (V/cm, positive feedback), at 0.6 times eq. (14):
    # the node must apply exactly that law, which the core builds here in SI by hand.
    numerator, denominator = paper.HINF_CONTROLLER
    path = tmp_path / 'slower.yaml'
    save_controller_file(path, control.tf([0.6 * c for c in numerator], denominator),
                         'eq. (14) x 0.6', feedback='positive', input_unit='cm')
    result = cli(ros_domain, 'case1', '--samples', 300, '--law', path, '--output', tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    data = closed_loop_data(tmp_path / 'case1' / 'slower_10mm', 300)
    run = load_case('case1').runs[0]
    core = simulate_loop(LtiLaw(0.6 * paper_hinf_controller(), 0.01),
                         run.reference_generator(), 300,
                         PlantParameters(load_kg=4.0, supply_pressure=units.bar_to_pa(5.0)),
                         sensor=PotentiometerParameters())
    assert np.allclose(data.voltage[:-1], core.voltage[:-1], atol=1e-9)
    assert np.allclose(data.contraction, core.contraction, atol=1e-9)
    preset = simulate_loop(paper_hinf(0.01), run.reference_generator(), 300,
                           PlantParameters(), sensor=PotentiometerParameters())
    assert not np.allclose(data.voltage[:-1], preset.voltage[:-1], atol=1e-3)


@pytest.mark.parametrize('args, message', [
    (('no_such_case',), 'no such case file'),
    (('case1', '--law', '/no/such/controller.yaml'), 'cannot read'),
    (('case1', '--samples', 'many'), 'not a number'),
    (('case1', '--models', '/no/such/models.yaml'), 'models.yaml'),
])
def test_bad_input_exits_2_and_runs_nothing(tmp_path, ros_domain, args, message):
    result = cli(ros_domain, *args, '--output', tmp_path / 'out')
    assert result.returncode == 2
    assert message in result.stderr
    assert not (tmp_path / 'out').exists()


@pytest.mark.parametrize('name', ['../../escname', '/elsewhere/x'])
def test_a_case_file_cannot_write_outside_the_output_folder(tmp_path, ros_domain, name):
    case = tmp_path / 'deep' / 'er' / 'case.yaml'
    case.parent.mkdir(parents=True)
    builtin = pathlib.Path(load_case('case1').path).read_text()
    case.write_text(builtin.replace('name: case1', f'name: {name}'))
    result = cli(ros_domain, case, '--law', 'pid', '--samples', 100,
                 '--output', tmp_path / 'deep' / 'er' / 'out')
    assert result.returncode == 2 and 'cannot name a file' in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.rglob('*')) == ['case.yaml', 'deep', 'er']


def test_an_output_under_a_file_and_a_doubtful_controller_file(tmp_path, ros_domain):
    (tmp_path / 'file').write_text('')
    for command in ('experiment', 'reproduce'):
        extra = ('case1',) if command == 'experiment' else ()
        result = pm_muscle(command, *extra, '--output', tmp_path / 'file' / 'out',
                           env=ros_domain.environment())
        assert result.returncode == 2 and 'is not a folder' in result.stderr, command
        assert len(result.stderr.strip().splitlines()) == 1
    # An unstable controller runs, but the tool says so before it does.
    unstable = tmp_path / 'unstable.yaml'
    save_controller_file(unstable, control.tf([1.0], [1.0, -3.0]), 'unstable')
    result = cli(ros_domain, 'case1', '--law', unstable, '--samples', 20,
                 '--output', tmp_path / 'runs')
    assert 'warning: ' in result.stderr and 'unstable: poles in the right half-plane at 3' \
        in result.stderr


def test_an_existing_bag_is_never_overwritten(tmp_path, ros_domain):
    (tmp_path / 'case1' / 'pid_20mm').mkdir(parents=True)
    result = cli(ros_domain, 'case1', '--law', 'pid', '--samples', 100, '--output', tmp_path)
    assert result.returncode == 2 and 'never overwritten' in result.stderr


def test_a_disk_that_fills_under_an_experiment_removes_the_unfinished_bag(
        small_disk, ros_domain):
    result = cli(ros_domain, 'case1', '--law', 'pid', '--samples', 20000, '--output',
                 small_disk)
    assert result.returncode == 1, result.stderr
    (line,) = [text for text in result.stderr.splitlines() if 'cannot write' in text]
    assert 'No space left on device; the unfinished bag is removed' in line, result.stderr
    assert 'recover' not in result.stderr and 'Traceback' not in result.stderr
    left = [path.name for path in small_disk.rglob('*') if path.is_dir()]
    assert not [name for name in left if name.startswith('pid_')], left


DISTURBED = """format: pm_muscle_case/1
name: disturbed
title: a held muscle, pulled and loaded
samples: 1500
sample_time_s: 0.01
settle_s: 2.0
runs:
  - label: 4 kg 5 bar
    load_kg: 4.0
    supply_pressure_bar: 5.0
    reference: {mode: step, offset_m: 0.0, amplitude_m: 0.02, period_s: 1.0, start_s: 0.0}
    disturbances:
      - {at_s: 5.0, force_n: 30.0, duration_s: 3.0}
      - {at_s: 9.0, load_kg: 6.5}
      - {at_s: 12.0, force_n: -10.0}
"""


def test_a_disturbed_run_through_the_nodes_is_the_cores_loop_sample_by_sample(
        tmp_path, ros_domain):
    case_file = tmp_path / 'disturbed.yaml'
    case_file.write_text(DISTURBED)
    models = REPO / 'config' / 'paper_table1_models.yaml'
    result = cli(ros_domain, case_file, '--law', 'hinf', '--output', tmp_path / 'out',
                 '--models', models)
    assert result.returncode == 0, result.stdout + result.stderr
    data = closed_loop_data(tmp_path / 'out' / 'disturbed' / 'hinf_4kg5bar', 1500)
    # The bag says what acted from which period; never before its scheduled one.
    scheduled = disturbances.changes(load_case(str(case_file)).runs[0].disturbances, 0.01)
    assert [c.label for c in data.changes] == ['force 30 N', 'force released', 'load 6.5 kg',
                                               'force -10 N']
    assert all(r.period >= s.period for r, s in zip(data.changes, scheduled))
    assert data.force[0] == 0.0 and data.load[0] == 4.0 and data.load[-1] == 6.5
    # The core's loop with the recorded changes is the nodes' loop, sample by sample.
    core = simulate_loop(paper_hinf(0.01), load_case(str(case_file)).runs[0]
                         .reference_generator(), 1500,
                         PlantParameters(load_kg=4.0, supply_pressure=units.bar_to_pa(5.0)),
                         sensor=PotentiometerParameters(), changes=data.changes)
    assert np.allclose(data.contraction, core.contraction, atol=1e-9)
    assert np.allclose(data.voltage[:-1], core.voltage[:-1], atol=1e-9)
    undisturbed = simulate_loop(paper_hinf(0.01), lambda t: 0.02, 1500,
                                PlantParameters(load_kg=4.0,
                                                supply_pressure=units.bar_to_pa(5.0)),
                                sensor=PotentiometerParameters())
    assert not np.allclose(data.contraction, undisturbed.contraction, atol=1e-4)
    # What experiment prints is what the bag gives.
    assert 'Disturbances, as the bags record them' in result.stdout
    for response in data.responses():
        assert f'{units.m_to_mm(response.peak_deviation):.3f}' in result.stdout
    # Each law's sensitivity peaks on each model of the file, from the toolkit.
    table, _, _ = load_models_file(models)
    peaks = loopsens(table[0].with_pade_delay, paper_hinf_controller() * units.M_PER_CM)
    assert f'{peaks.peak_sensitivity:.2f} / {peaks.peak_complementary:.2f}' in result.stdout
    assert all(f'{m.name:>16}' in result.stdout for m in table)
    # fit takes the bag, and says that the force is not one of its inputs.
    # (a held reference: only the noise and the disturbances drive the loop, so BJ)
    fitted = pm_muscle('fit', tmp_path / 'out' / 'disturbed' / 'hinf_4kg5bar', '--structure',
                       'bj')
    assert fitted.returncode == 0, fitted.stdout + fitted.stderr
    assert 'external_force' in fitted.stdout and 'not an input of the fit' in fitted.stdout
