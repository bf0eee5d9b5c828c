"""``pm-muscle twin`` on bags, its file in the simulator, its refusals; ``design --verify-on``."""

import numpy as np
import pytest
from rclpy.node import Node
import yaml

from helpers import disturbed_bag, float64, joint_state, lab_bag, pm_muscle, REPO, write_bag
from pm_muscle_ident.core.calibration import simulate_experiment
from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name, PrbsExperiment
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.files.twin_file import read_rig
from pm_muscle_sim.model import effects as effects_model, muscle as muscle_model, units
from pm_muscle_sim.model.plant import Rig

SIM = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.5}
REALISTIC = effects_model.REALISTIC


def recorder_bag(path, u, y, condition, sample_time=0.01, namespace='/rig1'):
    """Write a bag as ident_recorder does: the condition in the metadata, qualified topics."""
    period = int(round(sample_time * 1e9))
    records = []
    for k, (voltage, contraction) in enumerate(zip(u, y)):
        records.append(('muscle_state', k * period, joint_state(k * period, contraction)))
        records.append(('valve_voltage', k * period + 1000, float64(voltage)))
    return write_bag(path, records, {**condition, 'sample_time_s': sample_time},
                     namespace=namespace)


def test_a_twin_of_a_campaign_on_a_simulator_of_random_parameters(ros, tmp_path):
    # A simulator whose parameters the test draws with a seed, recorded through the nodes; the
    # twin fitted from eight bags and held against the ninth, loaded into a simulator again.
    rng = np.random.default_rng(31)
    truth = {f'effects.{name}': float(getattr(REALISTIC, name) * rng.uniform(0.5, 2.0))
             for name in ('friction_force', 'friction_per_pressure', 'valve_dead_band',
                          'supply_droop')}
    stiffness = float(rng.uniform(0.8, 1.3))
    truth['muscle.k_constant'] = muscle_model.PAPER.k_constant * stiffness
    truth['muscle.k_slope'] = muscle_model.PAPER.k_slope * stiffness
    ros.start('simulator', {**SIM, **truth})
    folder = tmp_path / 'campaign'
    recorder = ros.start('ident_recorder', {
        'output': str(folder), 'use_sim_time': True, 'settle_s': 2.0, 'campaign': True,
        'prbs.duration_s': 40.0})
    assert recorder.wait(timeout=600) == 0, recorder.log_path.read_text()
    bags = [folder / campaign_bag_name(*condition) for condition in CAMPAIGN]
    rig_file = tmp_path / 'rig.yaml'
    result = pm_muscle('twin', *bags[:8], '--validate', bags[8], '--output', rig_file,
                       '--plot', tmp_path / 'plots', '--starts', '2', timeout=900)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / 'plots' / 'twin_prbs_8kg_5p5bar.png').stat().st_size > 10_000
    twin = read_rig(rig_file)
    assert twin.muscle.k_constant == pytest.approx(truth['muscle.k_constant'], rel=0.1)
    assert twin.effects.valve_dead_band == pytest.approx(truth['effects.valve_dead_band'],
                                                         rel=0.1)
    assert twin.effects.friction_force == pytest.approx(truth['effects.friction_force'],
                                                        rel=0.2)
    # The ninth condition has no estimation bag: the linear model is its own fit.
    rows = [line.split() for line in result.stdout.splitlines()
            if line.lstrip('…').split('/')[-1].startswith('prbs_8kg_5p5bar ')]
    assert len(rows) == 1 and rows[0][3] == 'held-out', result.stdout
    assert "the linear model is the record's own fit" in result.stdout
    twin_percent, linear_percent = float(rows[0][4]), float(rows[0][5])
    assert twin_percent > 95.0 and twin_percent > linear_percent + 10.0, result.stdout
    text = rig_file.read_text()
    assert text.startswith('# pm-muscle twin of the rig that recorded campaign/prbs_2kg_4p5bar')
    # The simulator takes the file unchanged, and holds the twin's values.
    ros.node(Node, 'param_probe')
    ros.start('simulator', name='twin', ros_args=['--params-file', str(rig_file),
                                                  '-r', '__ns:=/twin'])
    names = ['muscle.k_constant', 'effects.valve_dead_band', 'valve.fill_conductance']
    values = ros.get_parameters('/twin/pm_muscle_sim', names)
    assert values == pytest.approx(
        [twin.muscle.k_constant, twin.effects.valve_dead_band, twin.valve.fill_conductance])


def test_a_twin_of_bags_written_as_ros2_bag_record_writes_them(tmp_path):
    # A lab's bags: wall-clock stamps, a namespace, other topics, no recorded condition.
    truth = Rig(effects=REALISTIC)
    bags = []
    for seed in (1, 2):
        u, y = simulate_experiment(truth.at(4.0, units.bar_to_pa(5.0)),
                                   PrbsExperiment(duration_s=40.0, seed=seed))
        bags.append(lab_bag(tmp_path / f'lab{seed}', u, y, namespace='/rig1', extra=True,
                            seed=seed))
    result = pm_muscle('twin', *bags, '--load-kg', 4, '--supply-bar', 5, '--free',
                       'valve_dead_band,friction_force,stiffness_gain', '--starts', 1,
                       '--output', tmp_path / 'rig.yaml', timeout=600)
    assert result.returncode == 0, result.stderr
    twin = read_rig(tmp_path / 'rig.yaml')
    assert twin.effects.valve_dead_band == pytest.approx(REALISTIC.valve_dead_band, rel=0.1)
    assert twin.muscle.k_constant == pytest.approx(muscle_model.PAPER.k_constant, rel=0.05)
    assert 'open loop' in result.stdout and 'held-out' in result.stdout
    assert 'correlate' in result.stdout


@pytest.fixture(scope='module')
def prbs_bags(tmp_path_factory):
    folder = tmp_path_factory.mktemp('bags')
    made = {}
    for load, bar in CAMPAIGN[:2]:
        u, y = simulate_experiment(Rig().at(load, units.bar_to_pa(bar)),
                                   PrbsExperiment(duration_s=20.0))
        made[load] = recorder_bag(folder / f'prbs_{load:g}', u, y,
                                  {'load_kg': load, 'supply_pressure_bar': bar})
        made[f'{load:g}_again'] = recorder_bag(folder / f'copy_{load:g}', u, y,
                                               {'load_kg': load + 1.0,
                                                'supply_pressure_bar': bar})
    made['flat'] = recorder_bag(folder / 'flat', np.full(2000, 5.0), np.full(2000, 0.01),
                                {'load_kg': 4.0, 'supply_pressure_bar': 5.0})
    u = prbs(1000, clock_period=50, levels=(0.0, 10.0), seed=3)
    made['disturbed'] = disturbed_bag(folder / 'disturbed', 0.002)
    made['slow'] = recorder_bag(folder / 'slow', u, np.linspace(0.0, 0.02, 1000),
                                {'load_kg': 2.0, 'supply_pressure_bar': 4.5}, sample_time=0.02)
    return made


@pytest.mark.parametrize('arguments, message', [
    (('flat',), 'no excitation: its valve command spans 0 V'),
    ((2.0, '2_again'), 'one record named with two conditions'),
    ((2.0, '--bounds', 'friction_force=8:9'), 'exclude its start 7.6'),
    ((2.0, '--bounds', 'friction_force=9:8'), 'LOW must be below HIGH'),
    ((2.0, '--validate', 'slow'), '--validate '),
    ((2.0, '--max-iterations', 1, '--starts', 1, '--free', 'friction_force,supply_droop'),
     'did not converge in 1 iterations'),
    ((2.0, '--free', 'friction_force,grip'), "--free: unknown parameter 'grip'"),
    ((2.0, '--fix', 'grip=3'), "--fix: unknown parameter 'grip'"),
    ((2.0, '--fix', 'friction_force=three'), "'three' is not a number"),
    ((2.0, '--fix', 'friction_sliding_ratio=0'), 'the fixed values'),
    ((2.0, 2.0), 'the same bag twice'),
    ((2.0, 'disturbed'), 'records an external force (up to 20 N): a measured disturbance, '
     'which a twin'),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, prbs_bags, arguments,
                                                         message):
    output = tmp_path / 'rig.yaml'
    argv = [prbs_bags.get(a, a) if isinstance(a, (str, float)) and a in prbs_bags else a
            for a in arguments]
    result = pm_muscle('twin', *argv, '--output', output, '--jobs', 1, timeout=300)
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert message in result.stderr, result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert not output.exists()


def test_design_verified_on_a_rig_file_and_a_bad_one_refused(tmp_path):
    models = REPO / 'config' / 'paper_table1_models.yaml'
    controller = tmp_path / 'k.yaml'
    result = pm_muscle('design', models, '--output', controller, '--verify-on',
                       REPO / 'config' / 'simulator.yaml', '--verify-at', '4:5',
                       '--verify-at', '8:5.5', timeout=300)
    assert result.returncode in (0, 1), result.stderr
    table = result.stdout.split("the robustness map's test")[1].splitlines()
    rows = {line.split()[0]: line.split()[1:] for line in table[2:5]}
    assert set(rows) == {'designed', 'hinf', 'pid'}
    assert all(sum(map(int, row[:3])) == 2 for row in rows.values())
    assert controller.exists()
    typo = tmp_path / 'rig.yaml'
    typo.write_text(yaml.safe_dump({'/**/pm_muscle_sim': {'ros__parameters': {
        'effects': {'friction_forc': 3.0}}}}))
    refused = pm_muscle('design', models, '--output', tmp_path / 'k2.yaml', '--verify-on',
                        typo, timeout=120)
    assert refused.returncode == 2 and "unknown effects parameter 'friction_forc'" in \
        refused.stderr
    assert len(refused.stderr.strip().splitlines()) == 1
    assert not (tmp_path / 'k2.yaml').exists()
    alone = pm_muscle('design', models, '--output', tmp_path / 'k3.yaml', '--verify-at', '4:5')
    assert alone.returncode == 2 and 'give it too' in alone.stderr
