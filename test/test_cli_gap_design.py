"""``pm-muscle gap`` and ``pm-muscle design`` on the paper's Table 1, and the models file."""

import pathlib

import control
import numpy as np
import pytest

from helpers import pm_muscle as run_pm_muscle
from pm_muscle_control.core.laws import paper_hinf_controller
from pm_muscle_control.core.rational import Rational
from pm_muscle_control.core.robust import gap_matrices, ncfmargin, ncfsyn, nominal_of
from pm_muscle_control.files.controller_file import load_controller_file
from pm_muscle_ident.files.models_file import (load_models_file, Model, ModelsFileError,
                                               save_models_file)
from pm_muscle_sim.model import paper, units

REPO = pathlib.Path(__file__).resolve().parent.parent
TABLE_1 = REPO / 'config' / 'paper_table1_models.yaml'


def pm_muscle(*args):
    return run_pm_muscle(*args, cwd=REPO)


def printed_matrices(stdout):
    """Return the gap and ν-gap matrices that ``pm-muscle gap`` printed."""
    rows = [line.split() for line in stdout.splitlines() if line.startswith('G')]
    values = np.array([[float(v) for v in row[1:]] for row in rows])
    return values[:9], values[9:]


@pytest.mark.parametrize('metric', ['gap', 'nugap'])
def test_gap_prints_table_2_and_the_nominal_plant(metric):
    result = pm_muscle('gap', TABLE_1, '--metric', metric)
    assert result.returncode == 0, result.stderr
    printed = printed_matrices(result.stdout)
    systems = [m.system.lti() for m in load_models_file(TABLE_1)[0]]
    expected = gap_matrices(systems)
    for matrix, reference in zip(printed, expected):
        assert matrix == pytest.approx(reference, abs=5e-5)   # printed to 4 decimals
    index, worst = nominal_of(expected[0] if metric == 'gap' else expected[1])
    assert (f'nominal plant (eq. 11, {metric}): G{index + 1}, largest {metric} to the '
            f'others {worst:.4f}') in result.stdout
    if metric == 'gap':      # section 3.2: G2, with 0.0327 here against the paper's 0.0332
        assert index == 1 and worst == pytest.approx(0.0327, abs=5e-5)


def test_design_reproduces_eq_14_and_writes_a_loadable_controller(tmp_path):
    output = tmp_path / 'hinf.yaml'
    result = pm_muscle('design', TABLE_1, '--output', output)
    assert result.returncode == 0, result.stdout + result.stderr
    controller, document = load_controller_file(output)
    assert document['feedback'] == 'positive' and document['input_unit'] == 'cm'
    assert document['margins']['b_max'] == pytest.approx(paper.B_MAX, abs=5e-4)
    assert control.ss(controller).nstates == 2          # reduced from W1·K∞'s 3 states
    # The loaded (error-driven, V/m) law, back in V/cm, stabilizes every plant of Table 1.
    per_cm = controller * units.M_PER_CM
    for model in load_models_file(TABLE_1)[0]:
        assert ncfmargin(model.system.lti(), per_cm, -1)[0] > 0.0, model.name
    # Loaded, it is the error-driven SI law of eq. (14) (up to the reduction's feedthrough).
    w = np.logspace(-1, 1, 9)
    ours = control.frequency_response(controller, w).complex.ravel()
    eq_14 = control.frequency_response(paper_hinf_controller(), w).complex.ravel()
    assert np.max(np.abs(ours - eq_14) / np.abs(eq_14)) < 0.02
    again = pm_muscle('design', TABLE_1, '--output', output)
    assert again.returncode == 2 and 'not overwriting' in again.stderr


def test_design_with_a_given_nominal_and_order(tmp_path):
    result = pm_muscle('design', TABLE_1, '--nominal', 'G5', '--order', '3', '--output',
                       tmp_path / 'k.yaml')
    assert result.returncode == 0, result.stderr
    controller, document = load_controller_file(tmp_path / 'k.yaml')
    assert control.ss(controller).nstates == 3 and 'G5' in document['name']
    systems = {m.name: m.system.lti() for m in load_models_file(TABLE_1)[0]}
    weight = control.tf(*paper.W1)
    shaped = ncfsyn(systems['G5'], weight)[3]
    assert document['margins']['b_max'] == pytest.approx(shaped.emax, rel=1e-6)


@pytest.mark.parametrize('text, message', [
    ('format: other', 'not a models file'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: inch\nmodels: []', 'output_unit'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels: []', 'non-empty'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
     '  - {name: A, load_kg: 1, supply_pressure_bar: 5, sample_time_s: 0, numerator: [1, 2, 3],'
     ' denominator: [1, 1]}', 'proper'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
     '  - {name: A, load_kg: .nan, supply_pressure_bar: 5, sample_time_s: 0, numerator: [1],'
     ' denominator: [1, 1]}', 'load_kg'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
     '  - {name: A, load_kg: 4, supply_pressure_bar: 5, sample_time_s: 0, numerator: [0.0],'
     ' denominator: [1, 1]}', 'numerator is zero'),
    # A coefficient the gap computations overflow on (was an OverflowError's traceback).
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
     '  - {name: A, load_kg: 4, supply_pressure_bar: 5, sample_time_s: 0, numerator: [1e300],'
     ' denominator: [1, 1]}', 'coefficient beyond'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
     '  - {name: A, load_kg: -4, supply_pressure_bar: 5, sample_time_s: 0, numerator: [1],'
     ' denominator: [1, 1]}', 'load_kg must be a number in'),
    ('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
     '  - {name: ../G1, load_kg: 4, supply_pressure_bar: 5, sample_time_s: 0, numerator: [1],'
     ' denominator: [1, 1]}', 'cannot name a file'),
])
def test_bad_models_files_name_the_problem(tmp_path, text, message):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ModelsFileError, match=message):
        load_models_file(path)
    for command in (('gap', path), ('design', path, '--output', tmp_path / 'k.yaml')):
        result = pm_muscle(*command)
        assert result.returncode == 2 and message in result.stderr, command
        assert len(result.stderr.strip().splitlines()) == 1, result.stderr


def test_a_zero_weight_and_a_missing_output_folder_are_refused_before_any_work(tmp_path):
    zero = pm_muscle('design', TABLE_1, '--w1-num', '0', '--output', tmp_path / 'k.yaml')
    assert zero.returncode == 2 and 'W1' in zero.stderr
    assert len(zero.stderr.strip().splitlines()) == 1
    nowhere = pm_muscle('design', TABLE_1, '--output', tmp_path / 'no' / 'k.yaml')
    assert nowhere.returncode == 2 and 'does not exist' in nowhere.stderr


def test_numbers_in_exponent_notation(tmp_path):
    path = tmp_path / 'g.yaml'
    path.write_text('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
                    '  - {name: G2, load_kg: 4, supply_pressure_bar: 4.5, sample_time_s: 0,'
                    ' numerator: [1464e-4], denominator: [1, 3376e-4]}')
    (model,), _, _ = load_models_file(path)
    assert model.system.numerator[-1] == pytest.approx(0.1464)


def test_models_file_round_trip(tmp_path):
    models, unit, _ = load_models_file(TABLE_1)
    path = tmp_path / 'copy.yaml'
    save_models_file(path, models + [Model('extra', 1.0, 3.0, Rational((1.0,), (1.0, 2.0)),
                                           fit_percent=88.0)], unit, 'test')
    again, again_unit, document = load_models_file(path)
    assert again_unit == 'cm' and len(again) == 10 and again[-1].fit_percent == 88.0
    assert np.allclose(again[1].system.numerator, [0.1464])


def test_the_table_1_models_file_is_the_paper_s_table_1():
    models, unit, _ = load_models_file(TABLE_1)
    assert unit == 'cm'
    table = {(m.load_kg, m.supply_pressure_bar): (m.system.numerator[-1],
                                                  m.system.denominator[-1]) for m in models}
    assert table == paper.TABLE_1


def test_design_exits_1_when_a_fits_region_reaches_outside_the_ball(tmp_path):
    # The same plant twice, its discrete gain known to 1e-6 and to 4e-4: every estimate is
    # inside the ball, the second's 99 % region is not.
    import math

    from pm_muscle_ident.files.models_file import DiscreteEstimate, Model, save_models_file

    def model(name, gain_variance, b=0.1439, a=0.326, ts=0.01):
        pole = -math.exp(-a * ts)
        estimate = DiscreteEstimate(ts, (pole,), (b / a * (1.0 + pole),),
                                    ((1e-12, 0.0), (0.0, gain_variance)))
        return Model(name, 4.0, 5.0, Rational((b,), (1.0, a)), estimate=estimate)
    path = tmp_path / 'm.yaml'
    save_models_file(path, [model('sure', 1e-12), model('unsure', 1.6e-7)], 'cm', 'a test')
    result = pm_muscle('design', path, '--nominal', 'sure', '--output', tmp_path / 'k.yaml')
    assert result.returncode == 1, result.stdout + result.stderr
    assert "not robust to the data: a plant of a fit's 99 % region is outside the ball" in \
        result.stdout
    rows = [line.split() for line in result.stdout.splitlines()
            if line.startswith(('sure ', 'unsure '))]
    assert [row[3] for row in rows[:2]] == ['yes', 'yes']     # the estimates: inside
    assert [row[2] for row in rows[2:]] == ['yes', 'NO']      # their regions
    assert (tmp_path / 'k.yaml').exists()
    save_models_file(tmp_path / 'sure.yaml', [model('sure', 1e-12), model('also', 1e-12)],
                     'cm', 'a test')
    sure = pm_muscle('design', tmp_path / 'sure.yaml', '--output', tmp_path / 'k2.yaml')
    assert sure.returncode == 0 and 'not robust' not in sure.stdout, sure.stdout


@pytest.mark.parametrize('command', ['gap', 'design'])
def test_a_numerator_zero_to_round_off_is_one_line(tmp_path, command):
    path = tmp_path / 'm.yaml'
    path.write_text('format: pm_muscle_models/1\ninput_unit: V\noutput_unit: cm\nmodels:\n'
                    '  - {name: A, load_kg: 4, supply_pressure_bar: 5, sample_time_s: 0, '
                    'numerator: [1e-30], denominator: [1, 0.34]}\n'
                    '  - {name: B, load_kg: 4, supply_pressure_bar: 5, sample_time_s: 0, '
                    'numerator: [0.15], denominator: [1, 0.34]}\n')
    result = pm_muscle(command, path, *(('--output', tmp_path / 'k.yaml')
                                        if command == 'design' else ()))
    assert result.returncode == 2, result.stderr
    (line,) = result.stderr.splitlines()
    assert line.endswith(f"{path}: model 'A': the numerator is zero to round-off (at most "
                         '1e-30 against a denominator coefficient of 1): not a model the '
                         'computations can take (rescale its units)')
