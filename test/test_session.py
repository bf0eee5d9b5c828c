"""The nodes composed into one process run the same loop as the nodes in processes of their own.

The closed-loop runs and the identification campaign compose the simulator, the controller and
the ident recorder into the run's process by default (faster: no start-up, no hop to another
process per message).  Both loops are in lockstep, so the bags must hold the same messages
either way; composing checks the parameters as a params file would, and the composed nodes'
output goes to the run's log, not to the console.
"""

import os
import pathlib

import numpy as np
import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores

from pm_muscle_control.ros import controller_node
from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name, PrbsExperiment
from pm_muscle_ident.experiments.campaign import run_campaign
from pm_muscle_ident.experiments.closed_loop_run import run_closed_loop
from pm_muscle_ident.files.case_file import load_case
from pm_muscle_ident.files.records import identification_data
from pm_muscle_ident.session.ros_session import RosSession
from pm_muscle_sim.model import units
from pm_muscle_sim.model.plant import PlantParameters

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def bag_messages(bag):
    """Return {topic: [(stamp, CDR)]}, re-serialized so that padding bytes do not count."""
    messages = {}
    with Reader(bag) as reader:
        for connection, stamp, data in reader.messages():
            message = TYPESTORE.deserialize_cdr(data, connection.msgtype)
            messages.setdefault(connection.topic, []).append(
                (stamp, bytes(TYPESTORE.serialize_cdr(message, connection.msgtype))))
    return messages


def test_a_composed_closed_loop_run_records_what_processes_record(tmp_path, ros_domain):
    case = load_case('case2').shortened(400, 1)
    run = case.runs[0]
    bags = {}
    for processes in (True, False):
        bag = tmp_path / f'processes_{processes}'
        run_closed_loop(case, run, 'pid', 'pid', bag, tmp_path / 'logs', processes=processes)
        bags[processes] = bag_messages(bag)
    assert sorted(bags[True]) == ['/muscle_pressure', '/muscle_state', '/tracked_reference',
                                  '/valve_voltage']
    for topic, messages in bags[True].items():
        assert len(messages) == 400
        assert bags[False][topic] == messages, topic
    # The composed nodes wrote their log where the processes write theirs.
    log = (tmp_path / 'logs' / 'processes_False.log').read_text()
    assert 'pm_muscle_controller' in log and 'pm_muscle_sim' in log


def test_a_campaign_is_the_cores_experiment_however_its_nodes_run(tmp_path, ros_domain,
                                                                  monkeypatch):
    # Each condition on a simulator of its own: its bag depends on the condition alone, not on
    # the layout, the order or the machine's load; and it is the core's replay of the
    # experiment sample by sample (the noise keyed from the condition's start).
    experiment = PrbsExperiment(duration_s=1.5, settle_s=0.5)
    folders = {}
    for processes, workers in ((True, 1), (False, 2)):
        if workers > 1:     # side by side, each condition claims a domain of its own
            monkeypatch.delenv('ROS_DOMAIN_ID')
        folder = tmp_path / f'processes_{processes}'
        run_campaign(folder, experiment, tmp_path / 'logs', log=lambda text: None,
                     processes=processes, workers=workers)
        folders[processes] = folder
    names = [campaign_bag_name(*condition) for condition in CAMPAIGN]
    assert sorted(path.name for path in folders[True].iterdir()) == sorted(names)
    for condition, name in zip(CAMPAIGN, names):
        expected = bag_messages(folders[True] / name)
        assert bag_messages(folders[False] / name) == expected, name
        data = identification_data(folders[False] / name)
        u, y = calibration.simulate_experiment(PlantParameters(
            load_kg=condition[0], supply_pressure=units.bar_to_pa(condition[1])), experiment)
        assert np.array_equal(data.u, u) and np.array_equal(data.y, y), name


def test_composed_parameters_are_checked_as_a_params_file_is(tmp_path, ros_domain):
    with RosSession(tmp_path, claim=ros_domain) as session:
        with pytest.raises(ValueError, match="no parameter 'rate_hx'"):
            session.compose('controller', {'rate_hx': 50.0})
        with pytest.raises(ValueError, match="'law' takes a str"):
            session.compose('controller', {'law': 3})
        # A node that refuses its configuration is the session's error, with the reason.
        with pytest.raises(RuntimeError, match='controller node refused its configuration.*'
                           'no-such-law'):
            session.compose('controller', {'law': str(tmp_path / 'no-such-law.yaml')})
        with pytest.raises(RuntimeError, match='simulator node refused'):
            session.compose('simulator', {'load_kg': 500.0})      # outside its range
        # An integer is a floating-point parameter's value, as in a params file.
        node = session.compose('controller', {'rate_hz': 50, 'use_sim_time': True})
        assert node.get_parameter('rate_hz').value == 50.0
        assert node.get_name() == controller_node.NODE_NAME


def test_the_composed_nodes_log_to_the_file_and_the_console_comes_back(tmp_path, ros_domain):
    # Writes to descriptor 2 (where rcutils logs) go to the log while the session is open,
    # and to the original standard error after.
    console = tmp_path / 'console'
    with open(console, 'wb') as stream:
        saved = os.dup(2)
        os.dup2(stream.fileno(), 2)
        try:
            with RosSession(tmp_path / 'logs', claim=ros_domain) as session:
                session.compose('simulator', {'load_kg': 3}, name='run')
                os.write(2, b'inside\n')
            os.write(2, b'outside\n')
        finally:
            os.dup2(saved, 2)
            os.close(saved)
    log = pathlib.Path(tmp_path / 'logs' / 'run.log').read_text()
    assert 'simulating the realistic model, 3 kg' in log and 'inside' in log
    assert 'outside' not in log
    assert console.read_text() == 'outside\n'


def test_disturbances_through_node_processes_are_recorded_to_the_period(tmp_path, ros_domain):
    # In processes of their own the force and the load change reach the simulator over the
    # network: the bag says from which period each acted, and the core's loop with those
    # changes is the nodes' loop, sample by sample.
    from pm_muscle_control.core.closed_loop import simulate_loop
    from pm_muscle_control.core.laws import make_law
    from pm_muscle_ident.files.records import closed_loop_data
    from pm_muscle_sim.model import disturbances
    from pm_muscle_sim.model.sensor import PotentiometerParameters
    case = load_case('case4').shortened(900, 1)
    run = case.runs[0]
    bag = tmp_path / 'disturbed'
    run_closed_loop(case, run, 'pid', 'pid', bag, tmp_path / 'logs', processes=True)
    data = closed_loop_data(bag, case.samples)
    scheduled = disturbances.changes(run.disturbances, case.sample_time_s)
    assert [c.label for c in data.changes] == [c.label for c in scheduled]
    assert all(r.period >= s.period for r, s in zip(data.changes, scheduled))
    params = PlantParameters(load_kg=run.load_kg,
                             supply_pressure=units.bar_to_pa(run.supply_pressure_bar))
    core = simulate_loop(make_law('pid', case.sample_time_s), run.reference_generator(),
                         case.samples, params, case.sample_time_s,
                         sensor=PotentiometerParameters(), changes=data.changes)
    assert np.allclose(data.contraction, core.contraction, atol=1e-9)
    assert data.condition['disturbances'] == [item.to_document() for item in run.disturbances]
