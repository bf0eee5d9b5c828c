"""The ``ident_recorder`` node against the simulator in lockstep: bags, signals, a kill."""

import contextlib
import re
import shutil
import signal

import pytest

from helpers import pm_muscle, read_only_folder
from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name as bag_name, PrbsExperiment
from pm_muscle_ident.core.fit import first_order_coefficients, fit_pem
from pm_muscle_ident.files.bags import bag_topics, partial_path, read_bag
from pm_muscle_ident.files.models_file import load_models_file
from pm_muscle_ident.files.records import identification_data
from pm_muscle_sim.interface.stamps import stamp_ns
from pm_muscle_sim.model import units
from pm_muscle_sim.model.plant import PlantParameters

SIM = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.5}


def journal_bytes(bag):
    journal = partial_path(bag) / 'journal.bin'
    return journal.stat().st_size if journal.exists() else 0


def recorder_parameters(output, **extra):
    values = {'output': str(output), 'use_sim_time': True, 'settle_s': 2.0,
              'prbs.duration_s': 6.0, 'prbs.clock_period_s': 0.5}
    values.update(extra)
    return values


def test_campaign_writes_nine_complete_bags(ros, tmp_path):
    ros.start('simulator', SIM)
    recorder = ros.start('ident_recorder', recorder_parameters(tmp_path / 'campaign',
                                                               campaign=True))
    assert recorder.wait(timeout=300) == 0, recorder.log_path.read_text()
    for load, supply in CAMPAIGN:
        bag = tmp_path / 'campaign' / bag_name(load, supply)
        condition, topics = read_bag(bag)
        assert condition['load_kg'] == load and condition['supply_pressure_bar'] == supply
        assert len(topics['muscle_state']) == len(topics['valve_voltage']) == 600
        # Every recorded period's pressure, and only those: the same stamps as the states.
        assert ([stamp_ns(m) for _, m in topics['muscle_pressure']]
                == [stamp_ns(m) for _, m in topics['muscle_state']])
        data = identification_data(bag)
        u, y = data.u, data.y
        assert len(u) == len(y) == 600
        assert set(u) == {0.0, 10.0}
    assert not list((tmp_path / 'campaign').glob('*.partial'))
    text = recorder.log_path.read_text()
    assert 'experiment 9/9' in text and '100 %' in text
    assert 'FATAL' not in text and 'Exception' not in text     # a clean end, said cleanly

    # An interrupted campaign: two bags missing.  Without resume the recorder refuses to
    # touch the folder; with resume it records only the missing two.
    missing = [bag_name(*CAMPAIGN[1]), bag_name(*CAMPAIGN[7])]
    for name in missing:
        shutil.rmtree(tmp_path / 'campaign' / name)
    kept = {p.name: p.stat().st_mtime_ns for p in (tmp_path / 'campaign').iterdir()}
    refused = ros.start('ident_recorder', recorder_parameters(tmp_path / 'campaign',
                                                              campaign=True), name='refused')
    assert refused.wait(timeout=60) == 2
    resumed = ros.start('ident_recorder', recorder_parameters(tmp_path / 'campaign',
                                                              campaign=True, resume=True),
                        name='resumed')
    assert resumed.wait(timeout=300) == 0, resumed.log_path.read_text()
    assert 'experiment 2/2' in resumed.log_path.read_text()
    for name in missing:
        assert len(read_bag(tmp_path / 'campaign' / name)[1]['muscle_state']) == 600
    assert {p.name: p.stat().st_mtime_ns for p in (tmp_path / 'campaign').iterdir()
            if p.name in kept} == kept


def test_recorded_experiment_fits_a_first_order_model(ros, tmp_path):
    ros.start('simulator', SIM)
    bag = tmp_path / 'one'
    recorder = ros.start('ident_recorder', recorder_parameters(
        bag, **{'prbs.duration_s': 120.0, 'prbs.clock_period_s': 1.0, 'storage': 'sqlite3'}))
    assert recorder.wait(timeout=300) == 0, recorder.log_path.read_text()
    data = identification_data(bag)
    u, y = data.u, data.y
    b, a = first_order_coefficients(fit_pem(u, y, 0.01).continuous)
    # The calibrated target: the same experiment replayed on the plant core (docs/calibration.md).
    target_b, target_a = calibration.identify(
        PlantParameters(load_kg=4.0, supply_pressure=units.bar_to_pa(5.0)),
        PrbsExperiment(settle_s=2.0))
    assert units.plant_gain_si_to_paper(b) == pytest.approx(target_b, rel=0.10)
    assert a == pytest.approx(target_a, rel=0.10)
    # and Table 1's G5 (4 kg, 5 bar), which the calibration brought within 5 %.
    assert units.plant_gain_si_to_paper(b) == pytest.approx(0.1439, rel=0.10)
    assert a == pytest.approx(0.3260, rel=0.10)


def test_never_overwrites_a_bag(ros, tmp_path):
    (tmp_path / 'taken').mkdir()
    recorder = ros.start('ident_recorder', recorder_parameters(tmp_path / 'taken'))
    assert recorder.wait(timeout=60) == 2
    assert 'never overwritten' in recorder.log_path.read_text()


def test_two_recorders_on_one_bag_path_one_records_the_other_exits_2(ros, tmp_path):
    # The path is claimed before anything is commanded: the recorder that comes second stops
    # at once, and the first one's lockstep record has no gap and no missing pressure.
    from rclpy.node import Node
    from std_msgs.msg import Float64
    ros.start('simulator', SIM)
    bag = tmp_path / 'contested'
    first = ros.start('ident_recorder', recorder_parameters(bag), name='first')
    ros.spin_until(lambda: partial_path(bag).is_dir(), message='the first claim')
    commands = []
    listener = ros.node(Node, 'listener')
    listener.create_subscription(Float64, 'valve_voltage', commands.append, 100)
    ros.spin_until(lambda: listener.count_publishers('valve_voltage') >= 1,
                   message='the first recorder')
    publishers = listener.count_publishers('valve_voltage')
    second = ros.start('ident_recorder', recorder_parameters(bag), name='second')
    assert second.wait(timeout=60) == 2
    assert listener.count_publishers('valve_voltage') <= publishers
    assert first.wait(timeout=120) == 0, first.log_path.read_text()
    logs = first.log_path.read_text() + second.log_path.read_text()
    assert 'a bag is never overwritten' in second.log_path.read_text()
    assert 'Traceback' not in logs and 'FATAL' not in logs
    data = identification_data(bag)
    assert data.u.size == 600 and data.timing.bridged == data.timing.duplicates == 0
    _, topics = read_bag(bag)
    assert len(topics['muscle_pressure']) == len(topics['muscle_state']) == 600


def test_two_recorders_started_together_leave_one_bag_and_one_exit_2(ros, tmp_path):
    bag = tmp_path / 'together'
    first = ros.start('ident_recorder', recorder_parameters(bag), name='first')
    second = ros.start('ident_recorder', recorder_parameters(bag), name='second')
    ros.spin_for(2.0)
    ros.start('simulator', {'publish_clock': True})
    statuses = sorted((first.wait(timeout=120), second.wait(timeout=120)))
    logs = first.log_path.read_text() + second.log_path.read_text()
    assert statuses == [0, 2], logs
    assert 'a bag is never overwritten' in logs and 'Traceback' not in logs
    assert len(read_bag(bag)[1]['muscle_state']) == 600


@pytest.mark.parametrize('where', ['under_a_file', 'read_only'])
def test_an_output_that_cannot_be_written_is_one_line_exit_2(ros, tmp_path, where):
    with contextlib.ExitStack() as stack:
        if where == 'under_a_file':
            (tmp_path / 'file').write_text('')
            output = tmp_path / 'file' / 'bag'
        else:
            output = stack.enter_context(read_only_folder(tmp_path / 'ro')) / 'bag'
        recorder = ros.start('ident_recorder', recorder_parameters(output))
        assert recorder.wait(timeout=60) == 2
        text = recorder.log_path.read_text()
        assert f'cannot write {output}' in text, text
        assert 'Traceback' not in text and 'FATAL' not in text
        assert len(text.strip().splitlines()) == 1, text


def test_a_seed_the_records_register_cannot_take_is_one_line(ros, tmp_path):
    recorder = ros.start('ident_recorder', recorder_parameters(
        tmp_path / 'bag', **{'prbs.seed': 77, 'prbs.duration_s': 20.0,
                             'prbs.clock_period_s': 1.0}))
    assert recorder.wait(timeout=60) == 2
    text = recorder.log_path.read_text()
    assert 'seed must be an integer in [1, 31] for this experiment, got 77' in text
    assert 'Traceback' not in text and len(text.strip().splitlines()) == 1


def test_a_namespaced_recorder_finds_its_simulator_in_its_namespace(ros, tmp_path):
    from rclpy.node import Node
    ros.node(Node, 'probe')
    namespace = ('-r', '__ns:=/rig1')
    ros.start('simulator', SIM, ros_args=namespace)
    bag = tmp_path / 'rig1'
    recorder = ros.start('ident_recorder', recorder_parameters(bag, load_kg=2.0),
                         ros_args=namespace)
    assert recorder.wait(timeout=120) == 0, recorder.log_path.read_text()
    available, condition = bag_topics(bag)
    assert condition['load_kg'] == 2.0
    assert '/rig1/muscle_state' in available
    assert ros.get_parameters('/rig1/pm_muscle_sim', ['load_kg']) == [2.0]


@pytest.mark.parametrize('sig', [signal.SIGTERM, signal.SIGINT])
def test_a_signal_mid_recording_leaves_a_complete_bag(ros, tmp_path, sig):
    ros.start('simulator', SIM)
    bag = tmp_path / 'interrupted'
    recorder = ros.start('ident_recorder', recorder_parameters(
        bag, **{'prbs.duration_s': 600.0, 'settle_s': 0.5}))
    # Mid-recording: seconds of the record are in the journal and more are coming.
    ros.spin_until(lambda: journal_bytes(bag) > 40_000, timeout=120.0, message='the journal')
    recorder.send_signal(sig)
    assert recorder.wait(timeout=60) == 0
    _, topics = read_bag(bag)
    assert len(topics['muscle_state']) > 100
    assert not partial_path(bag).exists()


def test_fit_and_gap_from_a_recorded_campaign(ros, tmp_path):
    ros.start('simulator', SIM)
    recorder = ros.start('ident_recorder', recorder_parameters(
        tmp_path / 'c', campaign=True, **{'prbs.duration_s': 30.0}))
    assert recorder.wait(timeout=300) == 0, recorder.log_path.read_text()
    bags = [tmp_path / 'c' / bag_name(*condition) for condition in CAMPAIGN]
    models = tmp_path / 'models.yaml'
    result = pm_muscle('fit', *bags, '--output', models)
    assert result.returncode == 0, result.stderr
    # The models file holds each bag's plant: the same experiment fitted on the plant core.
    fitted, unit, _ = load_models_file(models)
    assert unit == 'cm' and [(m.load_kg, m.supply_pressure_bar) for m in fitted] == list(CAMPAIGN)
    experiment = PrbsExperiment(duration_s=30.0, settle_s=2.0, clock_period_s=0.5)
    for model, (load, supply) in zip(fitted, CAMPAIGN):
        target = calibration.identify(
            PlantParameters(load_kg=load, supply_pressure=units.bar_to_pa(supply)), experiment)
        assert first_order_coefficients(model.system) == pytest.approx(target, rel=0.05)
    assert pm_muscle('gap', models).returncode == 0
    again = pm_muscle('fit', bags[0], '--output', models)
    assert again.returncode == 2 and 'not overwriting' in again.stderr


def test_sigkill_mid_recording_then_recover_restores_the_journal(ros, tmp_path):
    from rclpy.node import Node
    from sensor_msgs.msg import JointState
    # What the simulator published last, which is at most what the recorder took.
    published = []
    watcher = ros.node(Node, 'watcher')
    watching = watcher.create_subscription(JointState, 'muscle_state',
                                           lambda msg: published.append(stamp_ns(msg)), 100)
    ros.start('simulator', dict(SIM, lockstep_subscribers=2))   # the recorder and the watcher
    # The simulator starts when its writer has matched both readers; the watcher's own side
    # of the match may come later (seconds on a loaded machine, longer than the whole record
    # here took once in CI): wait for it before the recording starts.
    ros.spin_until(lambda: watching.get_publisher_count() >= 1, timeout=60.0,
                   message="the watcher's match with the simulator")
    bag = tmp_path / 'killed'
    recorder = ros.start('ident_recorder', recorder_parameters(
        bag, **{'prbs.duration_s': 600.0, 'settle_s': 0.5}))
    ros.spin_until(lambda: journal_bytes(bag) > 40_000, timeout=120.0, message='the journal')
    recorder.kill()
    assert recorder.wait(timeout=30) == -signal.SIGKILL
    ros.spin_for(0.5)
    last_published = max(published)
    result = pm_muscle('recover', bag)
    assert result.returncode == 0, result.stderr
    assert 'recovered' in result.stdout
    _, topics = read_bag(bag)
    # A kill may fall between a measurement and the command written after it.
    states, commands = len(topics['muscle_state']), len(topics['valve_voltage'])
    assert states > 100 and 0 <= states - commands <= 1
    assert not partial_path(bag).exists()
    # In lockstep, far faster than real time: at most a second of the record is lost.
    last_recorded = max(stamp for stamp, _ in topics['muscle_state'])
    assert last_published - last_recorded <= 1_050_000_000


def test_a_full_disk_stops_the_recorder_in_one_line_and_loses_nothing_recorded(
        ros, tmp_path, small_disk):
    ros.start('simulator', SIM)
    bag = small_disk / 'bag'
    recorder = ros.start('ident_recorder', recorder_parameters(
        bag, **{'prbs.duration_s': 600.0, 'settle_s': 0.5}))
    assert recorder.wait(timeout=120) == 1
    log = recorder.log_path.read_text()
    errors = [line for line in log.splitlines() if '[ERROR]' in line or 'FATAL' in line]
    assert len(errors) == 1 and 'No space left on device' in errors[0], log
    assert f'pm-muscle recover {bag} --output DIR' in errors[0]
    assert 'Traceback' not in log
    kept = int(re.search(r'keeps (\d+) messages', errors[0]).group(1))
    assert kept > 1000
    elsewhere = tmp_path / 'other_disk'
    elsewhere.mkdir()
    result = pm_muscle('recover', bag, '--output', elsewhere)
    assert result.returncode == 0, result.stderr
    _, topics = read_bag(elsewhere / 'bag')
    assert sum(len(messages) for messages in topics.values()) == kept
    states, commands = len(topics['muscle_state']), len(topics['valve_voltage'])
    assert 0 <= states - commands <= 1
    assert not partial_path(bag).exists()
