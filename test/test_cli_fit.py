"""``pm-muscle fit`` and ``pm-muscle recover``: bags in, models files out, bad bags refused."""

import math
import os
import shutil
import subprocess
import sys

import control
import numpy as np
import pytest
import scipy.signal

from helpers import (float64, joint_state, lab_bag, PERIOD_NS, PM_MUSCLE, pm_muscle,
                     read_only_folder, REPO, write_bag)
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.files.models_file import load_models_file


def test_the_cli_fits_a_lab_bag_and_needs_its_condition(tmp_path, lab_record, ros_domain):
    u, y, clean = lab_record
    bag = lab_bag(tmp_path / 'bags' / 'lab', u, y, namespace='/rig1', extra=True)
    models = tmp_path / 'models' / 'm.yaml'
    (tmp_path / 'models').mkdir()

    def cli(*args):
        return pm_muscle('fit', *args, env=ros_domain.environment(), timeout=120)
    refused = cli(bag, '--output', models)
    assert refused.returncode == 2 and '--load-kg and --supply-bar' in refused.stderr
    assert not models.exists()
    missing = cli(bag, '--output', tmp_path / 'nowhere' / 'm.yaml')
    assert missing.returncode == 2 and 'does not exist' in missing.stderr
    assert len(missing.stderr.strip().splitlines()) == 1
    done = cli(bag, '--load-kg', 4, '--supply-bar', 5, '--output', models)
    assert done.returncode == 0, done.stderr
    assert 'jitter p99' in done.stdout
    (model,), unit, document = load_models_file(models)
    assert (model.load_kg, model.supply_pressure_bar) == (4.0, 5.0)
    assert document['source'] == 'pm-muscle fit of ../bags/lab'
    b = model.system.numerator[-1] / 100.0
    assert (b, model.system.denominator[-1]) == pytest.approx(clean, rel=1e-9)


def test_a_fit_with_its_checks_imports_no_scipy(tmp_path, lab_record, ros_domain):
    # scipy's import (its array-API layer) was a third of a lab bag's fit (issue 33): the
    # χ² values are chi2.py's and the residual test's eigh numpy's.
    u, y, _ = lab_record
    bag = lab_bag(tmp_path / 'lab', u, y)
    script = ('import sys\nfrom pm_muscle_ident.tool import cli\n'
              'status = cli.main(sys.argv[1:])\n'
              'print(sorted(m for m in sys.modules if m.split(".")[0] == "scipy"))\n'
              'sys.exit(status)')
    done = subprocess.run([sys.executable, '-c', script, 'fit', str(bag), '--load-kg', '4',
                           '--supply-bar', '5', '--output', str(tmp_path / 'm.yaml')],
                          capture_output=True, text=True, timeout=120,
                          env=ros_domain.environment())
    assert done.returncode == 0, done.stderr
    assert 'residuals (' in done.stdout and 'spa:' in done.stdout
    assert done.stdout.strip().splitlines()[-1] == '[]'


def synthetic_bag(path, voltages, positions, with_state=True):
    records = []
    for k, (u, y) in enumerate(zip(voltages, positions)):
        if with_state:
            records.append(('muscle_state', k * PERIOD_NS, joint_state(k * PERIOD_NS, y)))
        records.append(('valve_voltage', k * PERIOD_NS, float64(u)))
    return write_bag(path, records, {'load_kg': 4.0, 'supply_pressure_bar': 5.0})


def test_fit_of_order_3_recovers_a_known_third_order_plant(tmp_path):
    # A linear plant of order 3 (m/V) under a PRBS, with a little measurement noise, in a bag.
    s = control.tf('s')
    plant = 0.004 / ((2.0 * s + 1) * (0.3 * s + 1) * (0.08 * s + 1))
    u = prbs(6000, clock_period=20, levels=(0.0, 10.0), seed=3)
    y = control.forced_response(control.c2d(control.ss(plant), 0.01, 'zoh'), U=u).outputs
    y = np.ravel(y) + np.random.default_rng(0).normal(0.0, 1e-6, u.size)
    synthetic_bag(tmp_path / 'third', u, y)
    models = tmp_path / 'third.yaml'
    result = pm_muscle('fit', tmp_path / 'third', '--order', 3, '--output', models)
    assert result.returncode == 0, result.stderr
    model = load_models_file(models)[0][0]                   # in cm/V
    assert len(model.system.denominator) == 4
    poles = control.poles(model.system.lti())
    assert sorted(poles.real) == pytest.approx([-12.5, -10 / 3, -0.5], rel=0.02)
    assert control.dcgain(model.system.lti()) == pytest.approx(0.4, rel=0.01)
    assert model.fit_percent > 99.0


@pytest.mark.parametrize('voltages, positions, with_state, message', [
    ([1.0] * 3000, [0.01] * 3000, False, 'no muscle_state'),
    ([1.0] * 3000, [0.01] * 3000, True, 'constant'),
    ([0.0, 10.0] * 1500, [0.01, float('nan')] * 1500, True, 'NaN'),
    ([0.0, 10.0] * 50, [0.01, 0.02] * 50, True, 'too short'),
])
def test_fit_rejects_unusable_bags(tmp_path, voltages, positions, with_state, message):
    bag = tmp_path / 'bad'
    synthetic_bag(bag, voltages, positions, with_state)
    result = pm_muscle('fit', bag, '--output', tmp_path / 'models.yaml')
    assert result.returncode == 2
    assert message in result.stderr and str(bag) in result.stderr
    assert not (tmp_path / 'models.yaml').exists()


def test_fit_names_a_missing_bag_and_recover_names_nothing_to_recover(tmp_path):
    result = pm_muscle('fit', tmp_path / 'nope')
    assert result.returncode == 2 and 'not a rosbag2 bag' in result.stderr
    result = pm_muscle('recover', tmp_path / 'nope')
    assert result.returncode == 2 and 'no interrupted recording' in result.stderr


def test_two_bags_of_one_name_get_distinct_models_that_gap_accepts(tmp_path, lab_record):
    u, y, _ = lab_record
    bags = [lab_bag(tmp_path / rig / 'bag', u, y) for rig in ('rig1', 'rig2')]
    models = tmp_path / 'models.yaml'
    result = pm_muscle('fit', *bags, '--load-kg', 4, '--supply-bar', 5, '--output', models)
    assert result.returncode == 0, result.stderr
    assert [m.name for m in load_models_file(models)[0]] == ['rig1_bag', 'rig2_bag']
    assert pm_muscle('gap', models).returncode == 0
    twice = pm_muscle('fit', bags[0], bags[0], '--load-kg', 4, '--supply-bar', 5)
    assert twice.returncode == 2 and 'the same bag twice' in twice.stderr


@pytest.mark.parametrize('load, supply, message', [
    (math.nan, 5.0, 'load_kg must be a number in'), (-4.0, 5.0, 'load_kg must be a number in'),
    (4.0, 1e308, 'supply_pressure_bar must be a number in'),
    ('heavy', 5.0, 'load_kg must be a number in')])
def test_a_bags_recorded_condition_is_checked_as_the_options_are(tmp_path, load, supply,
                                                                 message):
    bag = tmp_path / 'bag'
    write_bag(bag, [('muscle_state', k * PERIOD_NS, joint_state(k * PERIOD_NS, 0.01 * (k % 7)))
                    for k in range(3000)]
              + [('valve_voltage', k * PERIOD_NS, float64(10.0 * (k % 7 > 3)))
                 for k in range(3000)], {'load_kg': load, 'supply_pressure_bar': supply})
    result = pm_muscle('fit', bag, '--output', tmp_path / 'models.yaml')
    assert result.returncode == 2 and message in result.stderr and "bag's condition" in \
        result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / 'models.yaml').exists()


def test_stamps_that_jump_back_and_an_unreadable_bag_are_one_line(tmp_path, lab_record):
    u, y, _ = lab_record
    stepped = lab_bag(tmp_path / 'stepped', u, y,
                      header_shift_ns=np.where(np.arange(u.size) >= 3000, -500_000_000, 0))
    result = pm_muscle('fit', stepped, '--load-kg', 4, '--supply-bar', 5)
    assert result.returncode == 2 and 'stamps go back by 0.490 s' in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert pm_muscle('fit', stepped, '--load-kg', 4, '--supply-bar', 5, '--time',
                     'receive').returncode == 0
    # A bag this user may not read: as root, with the capabilities that bypass that dropped.
    locked = lab_bag(tmp_path / 'locked', u, y)
    locked.chmod(0)
    as_user = ([] if os.geteuid() else
               ['setpriv', '--bounding-set=-dac_override,-dac_read_search',
                '--inh-caps=-dac_override,-dac_read_search'])
    if as_user and not shutil.which('setpriv'):
        pytest.skip('running as root, and no setpriv to drop the capability to read anything')
    try:
        denied = subprocess.run([*as_user, *PM_MUSCLE, 'fit', str(locked), '--load-kg', '4',
                                 '--supply-bar', '5'], capture_output=True, text=True,
                                timeout=120)
    finally:
        locked.chmod(0o755)
    assert denied.returncode == 2 and 'cannot read the bag: Permission denied' in denied.stderr
    assert len(denied.stderr.strip().splitlines()) == 1, denied.stderr


def delayed_plant(samples=12000, delay=4, seed=0):
    """Return (u [V], y [m]) of a first-order plant with ``delay`` samples and ARMAX noise."""
    u = prbs(samples, clock_period=50, levels=(0.0, 10.0), seed=3)
    x = scipy.signal.lfilter([0.0] * delay + [1.5e-5], [1.0, -0.9966], u)
    e = np.random.default_rng(seed).normal(0.0, 2e-5, samples)
    return u, x + scipy.signal.lfilter([1.0, -0.5], [1.0, -0.9966], e)


def test_fit_chooses_delay_and_order_and_reports_its_uncertainty(tmp_path):
    u, y = delayed_plant()
    bag = lab_bag(tmp_path / 'delayed', u, y, namespace='/rig1')
    models, figures = tmp_path / 'm.yaml', tmp_path / 'figures'
    result = pm_muscle('fit', bag, '--order', 'auto', '--delay', 'auto', '--plot', figures,
                       '--load-kg', 4, '--supply-bar', 5, '--output', models)
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert 'delay search (ARMAX(1), nk = 1–20): nk = 4 (0.03 s); the data cannot rule out ' \
        'nk = 4 ' in out
    assert 'order search (AIC chooses order 1):' in out
    rows = [line.split() for line in out.splitlines() if line.startswith('      ')]
    assert [row[:2] for row in rows[:3]] == [['1', '4'], ['2', '4'], ['3', '4']] or \
        [row[0] for row in rows[:3]] == ['1', '2', '3']
    assert 'ARMAX(1), input delay nk = 4 samples (transport delay 0.03 s)' in out
    assert 'residuals (3600 held-out samples, lags 1–25, 1 % tests): white' in out
    (model,), unit, _ = load_models_file(models)
    assert (model.delay_samples, model.delay_s, model.structure) == (4, 0.03, 'armax')
    # The continuous b and a in cm, each beside its σ, and the truth within 2.58 σ.
    b, a = model.system.numerator[-1], model.system.denominator[-1]
    b_std, a_std = model.numerator_std[-1], model.denominator_std[-1]
    pole = -math.log(0.9966) / 0.01
    assert abs(a - pole) < 2.58 * a_std and abs(b - 100 * 1.5e-5 * pole / 0.0034) < 2.58 * b_std
    assert f'b = {b:.4g} (±{b_std:.2g}) cm/(V·s), a = {a:.4g} (±{a_std:.2g}) 1/s' in out
    assert model.residuals.whiteness_passed and model.residuals.cross_correlation_passed
    assert 0.01 < model.residuals.whiteness_p <= 1.0
    # The noise model C = 1 − 0.5 q⁻¹ with its σ, as MATLAB's present lists it.
    (c,), (c_std,) = model.noise.c, model.noise.c_std
    assert 0.0 < c_std < 0.05 and abs(c + 0.5) < 2.58 * c_std
    assert f'C(z) = 1 − {-c:.4g} (±{c_std:.2g}) z^-1' in out
    figure = figures / 'delayed_fit.png'
    assert f'wrote {figure}' in out and figure.read_bytes()[:4] == b'\x89PNG'


@pytest.mark.parametrize('structure, name', [('oe', 'OE'), ('bj', 'BJ'), ('arx', 'ARX')])
def test_fit_takes_each_structure_and_says_what_its_residuals_miss(tmp_path, structure, name):
    u, y = delayed_plant(6000, delay=2)
    bag = lab_bag(tmp_path / 'rig', u, y)
    result = pm_muscle('fit', bag, '--structure', structure, '--delay', 2, '--load-kg', 4,
                       '--supply-bar', 5)
    assert result.returncode == 0, result.stderr
    assert f'{name}(1), input delay nk = 2 samples (transport delay 0.01 s)' in result.stdout
    white = 'white (p' in result.stdout and 'NOT white' not in result.stdout
    # ARMAX noise C/A: only a noise model that can take it whitens the residuals.
    assert white == (structure == 'bj'), result.stdout
    assert ('the residuals are not white' in result.stdout) == (not white)


@pytest.mark.parametrize('arguments, message', [
    (('--order', '4'), "--order: must be 1 to 3 or 'auto', got '4'"),
    (('--delay', '0'), "--delay: must be 1 to 1000000 or 'auto', got '0'"),
    (('--delay', '2.5'), "--delay: must be 1 to 1000000 or 'auto', got '2.5'"),
    (('--structure', 'ssest'), "--structure: invalid choice: 'ssest'"),
    (('--criterion', 'fpe'), "--criterion: invalid choice: 'fpe'"),
    (('--w1-num', 'nan'), '--w1-num'),
])
def test_bad_fit_options_are_one_line_errors(tmp_path, arguments, message):
    # The reason and where the options are, not the usage before it.
    result = pm_muscle('fit', tmp_path / 'unread', *arguments)
    assert result.returncode == 2 and message in result.stderr, result.stderr
    (line,) = result.stderr.splitlines()
    assert line.startswith('pm-muscle fit: argument ') and \
        line.endswith('(see pm-muscle fit --help)'), line


def test_one_bag_given_twice_is_refused_through_a_link_or_another_name(tmp_path, lab_record):
    # Merged as two records, one bag would halve its σ by √2.
    u, y, _ = lab_record
    bag = lab_bag(tmp_path / 'bag', u[:3000], y[:3000])
    (tmp_path / 'link').symlink_to(bag)
    for other in (tmp_path / 'link', tmp_path / '.' / 'bag', f'{bag}/'):
        result = pm_muscle('fit', '--merge', bag, other, '--load-kg', 4, '--supply-bar', 5)
        assert result.returncode == 2, result.stderr
        assert result.stderr.strip() == (f'pm-muscle fit: {other} and {bag}: the same bag '
                                         f'twice ({bag}): give each record once')


@pytest.mark.parametrize('arguments', [('--w1-den', '0', '1'), ('--w1-num', '1', '0', '0'),
                                       ('--w1-num', '0')])
def test_a_weight_that_is_not_a_proper_transfer_function_is_refused(tmp_path, arguments):
    result = pm_muscle('fit', tmp_path / 'unread', *arguments)
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip() == ('pm-muscle fit: W1 = --w1-num/--w1-den must be a proper, '
                                     'non-zero transfer function with a non-zero leading '
                                     'denominator coefficient')


@pytest.mark.parametrize('samples, arguments, message', [
    (240, ('--delay', '20'), 'too short: 240 samples, at least 243 needed for order 1 and '
                             'a delay of 20 samples'),
    (400, ('--order', '3'), 'too short: 400 samples, at least 645 needed for order 3'),
    (200, ('--order', 'auto', '--delay', 'auto'), 'too short: 200 samples, at least 216 '
                                                  'needed for order 1'),
])
def test_a_record_too_short_for_the_fit_asked_for_is_one_line(tmp_path, samples,
                                                              arguments, message):
    u, y = delayed_plant(samples)
    bag = lab_bag(tmp_path / 'short', u, y)
    result = pm_muscle('fit', bag, *arguments, '--load-kg', 4, '--supply-bar', 5,
                       '--output', tmp_path / 'm.yaml')
    assert result.returncode == 2 and message in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not (tmp_path / 'm.yaml').exists()


def test_a_reader_that_goes_away_ends_the_output_quietly(tmp_path, lab_record):
    # pm-muscle fit BAG | head -1: no traceback and no "Broken pipe" error line.
    u, y, _ = lab_record
    bag = lab_bag(tmp_path / 'lab', u, y)
    process = subprocess.Popen([*PM_MUSCLE, 'fit', str(bag), '--load-kg', '4', '--supply-bar',
                                '5'], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()                  # the reader is gone before the first line
    errors = process.stderr.read()
    assert process.wait(timeout=120) == 1 and errors == b''


def closed_loop_bag(path, u, y, r, namespace='', condition=(4.0, 5.0)):
    """Write a controller's run as rosbag2 records it: measurement, tracked reference, command."""
    records = []
    for k, (command, position, reference) in enumerate(zip(u, y, r)):
        stamp = 1_700_000_000 * 10 ** 9 + k * PERIOD_NS
        records.append(('muscle_state', stamp, joint_state(stamp, position)))
        records.append(('tracked_reference', stamp + 200_000, joint_state(stamp, reference)))
        records.append(('valve_voltage', stamp + 300_000, float64(command)))
    return write_bag(path, records, {'load_kg': condition[0],
                                     'supply_pressure_bar': condition[1]},
                     namespace=namespace)


def test_fit_of_a_closed_loop_bag_is_the_direct_method_and_warns_of_oe(tmp_path, ros_domain):
    from helpers import closed_loop_record, CLOSED_LOOP_TRUTH
    u, y, r = closed_loop_record('hinf', 1)
    bag = closed_loop_bag(tmp_path / 'run', u, y, r, namespace='/rig1')
    models = tmp_path / 'models.yaml'
    done = pm_muscle('fit', bag, '--structure', 'bj', '--output', models,
                     env=ros_domain.environment(), timeout=120)
    assert done.returncode == 0, done.stderr
    assert 'u at lags 1–25 (closed loop)' in done.stdout
    assert 'the reference as instrument (closed loop)' in done.stdout
    assert 'biased' not in done.stdout
    (model,), _, _ = load_models_file(models)
    assert model.closed_loop and model.records == 1
    estimate = model.region_estimate
    sigma = np.sqrt(np.diag(estimate.covariance))
    truth_cm = CLOSED_LOOP_TRUTH * np.array([1.0, 100.0])
    assert np.all(np.abs(estimate.parameters - truth_cm) <= 2.58 * sigma)
    oe = pm_muscle('fit', bag, '--structure', 'oe', env=ros_domain.environment(),
                   timeout=120)
    assert oe.returncode == 0, oe.stderr
    assert 'OE is biased on closed-loop records' in oe.stdout


def test_fit_merge_fits_one_model_with_a_smaller_sigma(tmp_path, ros_domain):
    from helpers import closed_loop_record
    bags = [closed_loop_bag(tmp_path / f'run{seed}', *closed_loop_record('pid', seed))
            for seed in range(4)]

    def fit(*args):
        output = tmp_path / f'models{len(list(tmp_path.glob("models*")))}.yaml'
        done = pm_muscle('fit', *args, '--structure', 'bj', '--output', output,
                         env=ros_domain.environment(), timeout=180)
        assert done.returncode == 0, done.stderr
        return done, load_models_file(output)[0]
    alone, (single,) = fit(bags[0])
    merged_output, (merged,) = fit(*bags, '--merge')
    assert merged.name == 'run0_merged4' and merged.records == 4
    assert '4 records merged' in merged_output.stdout
    ratio = (np.sqrt(np.diag(merged.region_estimate.covariance))
             / np.sqrt(np.diag(single.region_estimate.covariance)))
    assert np.all((ratio > 0.35) & (ratio < 0.65)), ratio       # about 1/√4
    one = pm_muscle('fit', bags[0], '--merge', env=ros_domain.environment())
    assert one.returncode == 2 and 'two or more' in one.stderr
    other = closed_loop_bag(tmp_path / 'other', *closed_loop_record('pid', 9),
                            condition=(8.0, 5.0))
    mixed = pm_muscle('fit', bags[0], other, '--merge', env=ros_domain.environment())
    assert mixed.returncode == 2 and 'records of one condition' in mixed.stderr
    assert len(mixed.stderr.strip().splitlines()) == 1
    u, y, _ = closed_loop_record('pid', 5)
    open_loop = synthetic_bag(tmp_path / 'prbs', u, y)          # no reference: open loop
    kinds = pm_muscle('fit', bags[0], open_loop, '--merge', env=ros_domain.environment())
    assert kinds.returncode == 2 and 'some are closed-loop' in kinds.stderr


def test_a_rigs_own_reference_topic_makes_a_closed_loop_record(tmp_path, ros_domain):
    # `ros2 bag record /valve_voltage /muscle_state /reference` on a rig: no tracked
    # reference, the std_msgs/Float64 reference the controller was sent, timed on receipt
    from helpers import closed_loop_record
    u, y, r = closed_loop_record('hinf', 2)
    records = []
    for k, (command, position, reference) in enumerate(zip(u, y, r)):
        stamp = 1_700_000_000 * 10 ** 9 + k * PERIOD_NS
        records.append(('reference', stamp - 1_000_000, float64(reference)))
        records.append(('muscle_state', stamp, joint_state(stamp, position)))
        records.append(('valve_voltage', stamp + 300_000, float64(command)))
    bag = write_bag(tmp_path / 'rig', records, {'load_kg': 4.0, 'supply_pressure_bar': 5.0},
                    namespace='/rig1', types={'reference': 'std_msgs/msg/Float64'})
    done = pm_muscle('fit', bag, '--structure', 'oe', env=ros_domain.environment(),
                     timeout=120)
    assert done.returncode == 0, done.stderr
    assert 'OE is biased on closed-loop records' in done.stdout
    assert 'the reference as instrument (closed loop)' in done.stdout


@pytest.mark.parametrize('command', ['fit', 'design', 'step'])
def test_an_output_folder_that_cannot_be_written_is_refused_before_any_work(tmp_path,
                                                                            command):
    with read_only_folder(tmp_path / 'ro') as folder:
        target = folder / 'out.yaml'
        arguments = {'fit': ('fit', tmp_path / 'no_bag', '--output', target),
                     'design': ('design', REPO / 'config' / 'paper_table1_models.yaml',
                                '--output', target),
                     'step': ('step', '--csv', folder / 'step.csv')}[command]
        result = pm_muscle(*arguments)
        assert result.returncode == 2, result.stderr
        (line,) = result.stderr.splitlines()
        assert f'cannot write in {folder}: Read-only file system' in line or \
            f'cannot write in {folder}: Permission denied' in line, line
        assert result.stdout == ''


@pytest.mark.parametrize('stored', ['[4, 5]', 'load_kg: [4', '7'])
def test_a_stored_condition_that_is_not_a_mapping_is_one_line(tmp_path, lab_record, stored):
    import yaml
    u, y, _ = lab_record
    bag = lab_bag(tmp_path / 'bag', u[:3000], y[:3000])
    metadata = bag / 'metadata.yaml'
    document = yaml.safe_load(metadata.read_text())
    document['rosbag2_bagfile_information']['custom_data'] = {
        'pm_muscle/condition': stored}
    metadata.write_text(yaml.safe_dump(document))
    result = pm_muscle('fit', bag)
    assert result.returncode == 2, result.stderr
    (line,) = result.stderr.splitlines()
    assert line == (f'pm-muscle fit: {bag}: its condition (pm_muscle/condition in '
                    "metadata.yaml's custom_data) is not a mapping of load_kg and "
                    f'supply_pressure_bar: {stored!r}')


def test_a_closed_loop_record_with_a_constant_reference_is_fitted_only_by_bj(tmp_path):
    # Under the paper's PID with the reference held, ARMAX's b came out +198 % (4σ), exit 0.
    from helpers import CLOSED_LOOP_B_CM, closed_loop_record
    u, y, r = closed_loop_record('pid', seed=1, square=False)
    bag = closed_loop_bag(tmp_path / 'held', u, y, r)
    for structure in ('armax', 'oe', 'arx'):
        result = pm_muscle('fit', bag, '--structure', structure)
        assert result.returncode == 2, result.stdout
        (line,) = result.stderr.splitlines()
        assert line == (f'pm-muscle fit: {bag}: a closed-loop record whose reference is '
                        'constant: only the noise drives the loop, and the direct method is '
                        'then consistent only with a noise model of its own: fit it with '
                        f'--structure bj (not {structure}), or record with a moving reference')
    models = tmp_path / 'm.yaml'
    result = pm_muscle('fit', bag, '--structure', 'bj', '--output', models)
    assert result.returncode == 0, result.stderr
    (model,), _, _ = load_models_file(models)
    b, b_std = model.system.numerator[-1], model.numerator_std[-1]
    assert abs(b - CLOSED_LOOP_B_CM) < 2.58 * b_std, (b, b_std)
