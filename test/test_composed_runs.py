"""The nodes composed into one process run the same loop as the nodes in processes of their own.

The closed-loop runs and the identification campaign compose the simulator, the controller and
the ident recorder into the run's process by default (faster: no start-up, no hop to another
process per message).  Both loops are in lockstep, so the bags must hold the same messages
either way; composing checks the parameters as a params file would, and the composed nodes'
output goes to the run's log, not to the console.
"""

import os
import pathlib

import pytest
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores

from pm_muscle_ident.core.experiment import PrbsExperiment
from pm_muscle_ident.files.case_file import load_case
from pm_muscle_ident.ros import controller_node
from pm_muscle_ident.runs.campaign import run_campaign
from pm_muscle_ident.runs.closed_loop_run import run_closed_loop
from pm_muscle_ident.runtime.session import RosSession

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


def test_a_composed_campaign_records_what_processes_record(tmp_path, ros_domain):
    experiment = PrbsExperiment(duration_s=1.5, settle_s=0.5)
    folders = {}
    for processes in (True, False):
        folder = tmp_path / f'processes_{processes}'
        run_campaign(folder, experiment, tmp_path / 'logs', log=lambda text: None,
                     processes=processes)
        folders[processes] = folder
    names = sorted(path.name for path in folders[True].iterdir())
    assert len(names) == 9
    assert sorted(path.name for path in folders[False].iterdir()) == names
    for name in names:
        expected = bag_messages(folders[True] / name)
        assert bag_messages(folders[False] / name) == expected, name
        assert len(expected['/muscle_state']) == experiment.samples


def test_composed_parameters_are_checked_as_a_params_file_is(tmp_path, ros_domain):
    with RosSession(tmp_path, claim=ros_domain) as session:
        with pytest.raises(ValueError, match="no parameter 'rate_hx'"):
            session.compose('controller', {'rate_hx': 50.0})
        with pytest.raises(ValueError, match="'law' takes a str"):
            session.compose('controller', {'law': 3})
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
