"""``pm-muscle experiment``: a case through the real nodes, recorded, with its RMS."""

import subprocess
import sys

import numpy as np
import pytest

from pm_muscle_control.closed_loop import simulate
from pm_muscle_control.laws import paper_hinf
from pm_muscle_ident.experiments import closed_loop_data, load_case
from pm_muscle_sim import units
from pm_muscle_sim.plant import PlantParameters
from pm_muscle_sim.sensor import PotentiometerParameters


def cli(ros_domain, *args):
    return subprocess.run([sys.executable, '-m', 'pm_muscle_ident.cli', 'experiment',
                           *map(str, args)], env=ros_domain.environment(),
                          capture_output=True, text=True, timeout=300)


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
    core = simulate(paper_hinf(0.01), run.reference_generator(), 300,
                    PlantParameters(load_kg=4.0, supply_pressure=units.bar_to_pa(5.0)),
                    sensor=PotentiometerParameters())
    assert np.allclose(data.contraction, core.contraction, atol=1e-9)
    assert np.allclose(data.voltage[:-1], core.voltage[:-1], atol=1e-9)
    assert data.rms() == pytest.approx(
        np.sqrt(np.mean((core.contraction[1:] - core.reference[:-1]) ** 2)))


@pytest.mark.parametrize('args, message', [
    (('no_such_case',), 'no such case file'),
    (('case1', '--law', '/no/such/controller.yaml'), 'cannot read'),
    (('case1', '--samples', 'many'), 'not a number'),
])
def test_bad_input_exits_2_and_runs_nothing(tmp_path, ros_domain, args, message):
    result = cli(ros_domain, *args, '--output', tmp_path / 'out')
    assert result.returncode == 2
    assert message in result.stderr
    assert not (tmp_path / 'out').exists()


def test_an_existing_bag_is_never_overwritten(tmp_path, ros_domain):
    (tmp_path / 'case1' / 'pid_20mm').mkdir(parents=True)
    result = cli(ros_domain, 'case1', '--law', 'pid', '--samples', 100, '--output', tmp_path)
    assert result.returncode == 2 and 'never overwritten' in result.stderr
