"""``pm-muscle fit`` and ``pm-muscle recover``: bags in, models files out, bad bags refused."""

import math
import os
import shutil
import subprocess

import control
import numpy as np
import pytest

from helpers import float64, joint_state, lab_bag, PERIOD_NS, PM_MUSCLE, pm_muscle, write_bag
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
    b = model.system.num[0][0][-1] / 100.0
    assert (b, model.system.den[0][0][-1]) == pytest.approx(clean, rel=1e-9)


def synthetic_bag(path, voltages, positions, with_state=True):
    records = []
    for k, (u, y) in enumerate(zip(voltages, positions)):
        if with_state:
            records.append(('muscle_state', k * PERIOD_NS, joint_state(k * PERIOD_NS, y)))
        records.append(('valve_voltage', k * PERIOD_NS, float64(u)))
    write_bag(path, records, {'load_kg': 4.0, 'supply_pressure_bar': 5.0})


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
    assert len(model.system.den[0][0]) == 4
    assert sorted(control.poles(model.system).real) == pytest.approx([-12.5, -10 / 3, -0.5],
                                                                     rel=0.02)
    assert control.dcgain(model.system) == pytest.approx(0.4, rel=0.01)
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
