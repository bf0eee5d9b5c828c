"""The recorder node against the simulator in lockstep: bags, signals, recovery, the fit."""

import signal
import time

import pytest

from pm_muscle_ident.bags import (BagError, identification_data, partial_path, read_bag,
                                  recover_bag, SegmentedBagWriter)
from pm_muscle_ident.fit import first_order_parameters, fit_pem
from pm_muscle_ident.recorder_node import bag_name, CAMPAIGN

SIM = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.5}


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
        assert len(topics['muscle_pressure']) >= 590
        u, y, _ = identification_data(bag)
        assert len(u) == len(y) == 600
        assert set(u) == {0.0, 10.0}
    assert not list((tmp_path / 'campaign').glob('*.partial'))
    text = recorder.log_path.read_text()
    assert 'experiment 9/9' in text and '100 %' in text


def test_recorded_experiment_fits_a_first_order_model(ros, tmp_path):
    ros.start('simulator', SIM)
    bag = tmp_path / 'one'
    recorder = ros.start('ident_recorder', recorder_parameters(
        bag, **{'prbs.duration_s': 120.0, 'prbs.clock_period_s': 1.0, 'storage': 'sqlite3'}))
    assert recorder.wait(timeout=300) == 0, recorder.log_path.read_text()
    u, y, condition = identification_data(bag)
    b, a = first_order_parameters(fit_pem(u, y, 0.01))
    # Table 1's G5 (4 kg, 5 bar) in SI: b = 0.1439 cm/V, a = 0.326 1/s.  The simulator's valve
    # is not calibrated yet: within 25 % (the calibration's target is 10 %).
    assert b == pytest.approx(0.001439, rel=0.25)
    assert a == pytest.approx(0.326, rel=0.25)


def test_never_overwrites_a_bag(ros, tmp_path):
    (tmp_path / 'taken').mkdir()
    recorder = ros.start('ident_recorder', recorder_parameters(tmp_path / 'taken'))
    assert recorder.wait(timeout=60) == 2
    assert 'never overwritten' in recorder.log_path.read_text()


@pytest.mark.parametrize('sig', [signal.SIGTERM, signal.SIGINT])
def test_a_signal_mid_recording_leaves_a_complete_bag(ros, tmp_path, sig):
    ros.start('simulator', SIM)
    bag = tmp_path / 'interrupted'
    recorder = ros.start('ident_recorder', recorder_parameters(
        bag, **{'prbs.duration_s': 600.0, 'settle_s': 0.5}))
    deadline = time.monotonic() + 60
    while not list(partial_path(bag).glob('segment_*/metadata.yaml')):
        assert time.monotonic() < deadline and recorder.poll() is None
        time.sleep(0.1)
    time.sleep(1.5)
    recorder.send_signal(sig)
    assert recorder.wait(timeout=60) == 0
    _, topics = read_bag(bag)
    assert len(topics['muscle_state']) > 100
    assert not partial_path(bag).exists()


def test_sigkill_loses_at_most_a_second_and_recover_restores_the_rest(tmp_path):
    clock = [0.0]
    bag = tmp_path / 'killed'
    writer = SegmentedBagWriter(bag, {'load_kg': 4.0}, clock=lambda: clock[0])
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64
    for k in range(350):                       # 3.5 s of wall time at 100 messages per second
        clock[0] = k * 0.01
        writer.write('valve_voltage', k * 10_000_000, serialize_message(Float64(data=float(k))))
    # SIGKILL now: the writer never closes.  The closed segments are recovered.
    with pytest.raises(BagError, match='recover'):
        read_bag(bag)
    assert recover_bag(bag) == 3
    condition, topics = read_bag(bag)
    assert condition == {'load_kg': 4.0}
    kept = [m.data for _, m in topics['valve_voltage']]
    assert kept == list(range(len(kept))) and 350 - len(kept) <= 100
