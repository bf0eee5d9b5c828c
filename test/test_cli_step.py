"""``pm-muscle step`` (``make demo``): a valve step on the simulator node over topics."""

import csv

import numpy as np

from helpers import pm_muscle
from pm_muscle_sim.model.plant import MusclePlant, PlantParameters
from pm_muscle_sim.model.sensor import Potentiometer, PotentiometerParameters


def test_the_step_run_is_the_plant_core_sample_by_sample(tmp_path, ros_domain):
    trajectory = tmp_path / 'step.csv'
    result = pm_muscle('step', '--voltage', '6', '--step-time', '1', '--duration', '4',
                       '--load-kg', '2', '--seed', '5', '--csv', trajectory,
                       env=ros_domain.environment())
    assert result.returncode == 0, result.stdout + result.stderr
    with open(trajectory, newline='') as handle:
        rows = list(csv.reader(handle))
    assert rows[0] == ['time_s', 'contraction_m', 'valve_voltage_v']
    t, y, u = (np.array(column, dtype=float) for column in zip(*rows[1:]))
    assert t[0] == 0.0 and t[-1] >= 4.0 and np.allclose(np.diff(t), 0.01)
    assert np.array_equal(u, np.where(t >= 1.0, 6.0, 0.0))
    # Lockstep: the node's measurements are the core plant's, noise keyed by the sample index.
    plant = MusclePlant(PlantParameters(load_kg=2.0))
    sensor = Potentiometer(PotentiometerParameters(seed=5))
    expected = []
    for k, voltage in enumerate(u):
        expected.append(sensor.measure(plant.state.contraction, k))
        plant.advance(voltage, 0.01)
    assert np.allclose(y, expected, atol=1e-12)
    assert 'real-time factor of the run' in result.stdout


def test_a_step_after_the_end_of_the_run_is_refused(ros_domain):
    result = pm_muscle('step', '--step-time', '5', '--duration', '4',
                       env=ros_domain.environment(), timeout=60)
    assert result.returncode == 2 and '--step-time' in result.stderr


def test_a_csv_into_a_missing_folder_is_refused_before_the_run(tmp_path, ros_domain):
    result = pm_muscle('step', '--csv', tmp_path / 'missing' / 'step.csv',
                       env=ros_domain.environment(), timeout=60)
    assert result.returncode == 2 and 'does not exist' in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert 'lockstep' not in result.stdout                  # nothing ran
