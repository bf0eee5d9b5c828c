"""Bags read back on the sample grid: closed-loop records, and bags as a lab records them.

A lab's bags (``ros2 bag record``, a DAQ node) are written by rosbags alone: rosbag2 stores
fully-qualified topic names, may hold any other topic, uses MCAP or sqlite3 and records
whatever timing the rig had.  Their record is the plant core's identification experiment
(4 kg, 5 bar), so the fit of a clean record is known; each bag below spoils it one way.
"""

import struct

import numpy as np
import pytest
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from helpers import float64, fluid_pressure, joint_state, lab_bag, PERIOD_NS, write_bag
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.files import bags, mcap_scan
from pm_muscle_ident.files.bags import BagError, JournalBagWriter, read_serialized
from pm_muscle_ident.files.records import (align_on_grid, check_stamps_in_order,
                                           closed_loop_data, identification_data)
from pm_muscle_ident.reproduction.fitting import fit_bags


def fitted(path, **options):
    item = fit_bags([path], load_kg=4.0, supply_bar=5.0, **options)[0]
    return item.first_order[0] / 100.0, item.first_order[1], item


@pytest.mark.parametrize('namespace, storage, extra', [
    ('', 'mcap', False), ('/rig1', 'sqlite3', True), ('/lab/rig2', 'mcap', True)])
def test_fully_qualified_and_namespaced_topics_in_either_storage(tmp_path, lab_record, namespace,
                                                                 storage, extra):
    u, y, clean = lab_record
    bag = lab_bag(tmp_path / 'bag', u, y, namespace, storage, extra=extra)
    b, a, item = fitted(bag)
    assert (b, a) == pytest.approx(clean, rel=1e-9)
    assert item.timing.bridged == 0 and item.timing.duplicates == 0


def test_jittered_stamps_and_dropped_measurements_fit_within_1_percent(tmp_path, lab_record):
    u, y, clean = lab_record
    drop = np.random.default_rng(1).choice(np.arange(10, u.size - 10), 60, replace=False)
    bag = lab_bag(tmp_path / 'rig', u, y, jitter_ns=1_000_000, drop=drop)
    b, a, item = fitted(bag)
    assert (b, a) == pytest.approx(clean, rel=0.01)
    assert item.timing.bridged == 60
    assert 1e-3 < item.timing.jitter_p99_s < 4e-3


def test_a_position_as_float64_and_named_topics(tmp_path, lab_record):
    u, y, clean = lab_record
    bag = lab_bag(tmp_path / 'length', u, y, position='muscle_length')
    assert fitted(bag)[:2] == pytest.approx(clean, rel=1e-9)
    other = lab_bag(tmp_path / 'daq', u, y, namespace='/daq', position='position',
                    command='u_cmd')
    with pytest.raises(BagError, match=r'no valve_voltage messages.*/daq/position'):
        fitted(other)
    named = fitted(other, command_topic='/daq/u_cmd', measurement_topic='daq/position')
    assert named[:2] == pytest.approx(clean, rel=1e-9)


def test_receive_times_instead_of_header_stamps(tmp_path, lab_record):
    # Header stamps from a clock at half the rate: by them the record is one of 20 ms, by the
    # receive times the clean one.
    u, y, clean = lab_record
    bag = lab_bag(tmp_path / 'recv', u, y, header_shift_ns=np.arange(u.size) * PERIOD_NS)
    assert fitted(bag, time='receive')[:2] == pytest.approx(clean, rel=1e-9)
    with pytest.raises(BagError, match=r'measurements come every 0\.02 s, not every 0\.01 s'):
        fitted(bag, time='header')


def test_stamps_that_go_back_are_refused_saying_where_and_by_how_much(tmp_path, lab_record):
    u, y, clean = lab_record
    stepped = np.where(np.arange(u.size) >= 3000, -500_000_000, 0)     # back 0.5 s at 30 s
    bag = lab_bag(tmp_path / 'stepped', u, y, header_shift_ns=stepped)
    # 29.99 s, then 29.50 s: back 0.49 s, and the 49 stamps after it earlier than 29.99 s.
    with pytest.raises(BagError, match=r'stamps go back by 0\.490 s at 29\.99 s into the record '
                                       r'\(measurement 3001 of 12000; 49 go back in all\).*'
                                       '--time receive'):
        identification_data(bag)
    assert fitted(bag, time='receive')[:2] == pytest.approx(clean, rel=1e-9)
    # Reversed throughout: the first step back is the second measurement.
    reversed_stamps = -2 * np.arange(u.size) * PERIOD_NS
    with pytest.raises(BagError, match=r'back by 0\.010 s .*measurement 2 of 12000; 11999 go'):
        identification_data(lab_bag(tmp_path / 'reversed', u, y,
                                    header_shift_ns=reversed_stamps))
    # Stamps back by up to the jitter a fit accepts (0.35 periods): not a step back.
    stamps = np.arange(100) * PERIOD_NS
    stamps[1::2] -= int(1.35 * PERIOD_NS)            # each odd one 0.35 periods before
    check_stamps_in_order('bag', stamps, 0.01)
    stamps[51] -= 1_000
    with pytest.raises(BagError, match='measurement 52 of 100; 1 go back'):
        check_stamps_in_order('bag', stamps, 0.01)


def test_a_record_too_broken_is_refused_with_the_reason(tmp_path, lab_record):
    u, y, _ = lab_record
    many = np.arange(100, 100 + 800, 1)              # 8 s without measurements
    with pytest.raises(BagError, match='too broken to fit.*longest gap 8010 ms'):
        identification_data(lab_bag(tmp_path / 'gap', u, y, drop=many))
    with pytest.raises(BagError, match=r'the stamps jitter by \d+\.\d+ ms \(p99\), more than '
                                       r'0\.35 of the 0\.01 s period'):
        identification_data(lab_bag(tmp_path / 'spread', u, y, jitter_ns=4_000_000))


GRID = 10_000_000
RECORD = 2000


def grid_stamps():
    return 1_700_000_000_000_000_000 + np.arange(RECORD, dtype=np.int64) * GRID


def test_the_longest_gap_is_bridged_up_to_a_tenth_of_a_second_and_no_more():
    values = np.arange(RECORD, dtype=float)
    for missing, accepted in ((9, True), (10, False)):      # a gap of 100 ms, then of 110 ms
        keep = np.ones(RECORD, dtype=bool)
        keep[500:500 + missing] = False
        if accepted:
            _, filled, timing = align_on_grid('bag', grid_stamps()[keep], values[keep], 0.01)
            assert timing.longest_gap_s == pytest.approx(0.1)
            assert timing.bridged == missing and np.allclose(filled, values)   # linear
        else:
            with pytest.raises(BagError, match=r'1 samples? of|longest gap 110 ms') as refused:
                align_on_grid('bag', grid_stamps()[keep], values[keep], 0.01)
            assert 'longest gap 110 ms (at most 5% and 100 ms are bridged)' in str(refused.value)


def test_up_to_five_percent_missing_is_bridged_and_no_more():
    for missing, accepted in ((100, True), (101, False)):   # of 2000 grid instants
        keep = np.ones(RECORD, dtype=bool)
        keep[np.arange(10, 10 + 3 * missing, 3)] = False    # isolated: no gap over 30 ms
        stamps, values = grid_stamps()[keep], np.zeros(keep.sum())
        if accepted:
            assert align_on_grid('bag', stamps, values, 0.01)[2].bridged == 100
        else:
            with pytest.raises(BagError, match='101 of 2000 measurements missing'):
                align_on_grid('bag', stamps, values, 0.01)


@pytest.mark.parametrize('sample_time', [0.01, 0.02])
def test_a_jitter_of_up_to_035_periods_is_accepted_and_no_more(sample_time):
    # 5 % of the stamps off their grid instant: their offset is the p99, in periods.
    period = int(sample_time * 1e9)
    stamps = 1_000_000_000 + np.arange(RECORD, dtype=np.int64) * period
    off = np.arange(0, RECORD, 20)
    for fraction, accepted in ((0.35, True), (0.351, False)):
        jittered = stamps.copy()
        jittered[off] += int(round(fraction * period))
        if accepted:
            timing = align_on_grid('bag', jittered, np.zeros(RECORD), sample_time)[2]
            assert timing.jitter_p99_s == pytest.approx(0.35 * sample_time)
        else:
            with pytest.raises(BagError, match='more than 0.35 of the'):
                align_on_grid('bag', jittered, np.zeros(RECORD), sample_time)


def test_the_grid_is_phased_by_the_median_offset_not_the_first_stamp():
    stamps = grid_stamps() + 3_000_000                     # every stamp 3 ms after the grid
    stamps[0] += 2_000_000                                 # the first 5 ms: its own jitter
    grid, _, timing = align_on_grid('bag', stamps, np.zeros(RECORD), 0.01)
    assert grid[0] == pytest.approx((grid_stamps()[0] + 3_000_000) / 1e9, abs=1e-6)
    assert np.allclose(np.diff(grid), 0.01, atol=1e-6) and timing.jitter_p99_s < 1e-6


def test_a_second_sample_at_one_grid_instant_is_dropped_and_counted():
    stamps = np.concatenate([grid_stamps(), grid_stamps()[[7, 8, 400]] + 1_000_000])
    values = np.concatenate([np.arange(RECORD, dtype=float), [-1.0, -2.0, -3.0]])
    order = np.argsort(stamps, kind='stable')
    _, filled, timing = align_on_grid('bag', stamps[order], values[order], 0.01)
    assert timing.duplicates == 3 and timing.bridged == 0
    assert np.array_equal(filled, np.arange(RECORD, dtype=float))    # the first one kept


def write_loop_bag(path, samples=50, skip=None, drop_commands=False):
    """Write a loop with y_{k+1} = r_k - 1 mm, whose eq. (15) is exactly 1 mm."""
    records = []
    for k in range(samples):
        stamp = 5 * PERIOD_NS + k * PERIOD_NS
        if k != skip:
            records.append(('muscle_state', stamp, joint_state(stamp, 0.009 if k else 0.0)))
        records.append(('muscle_pressure', stamp, fluid_pressure(stamp, 2e5)))
        if k < samples - 1:
            records.append(('tracked_reference', stamp, joint_state(stamp, 0.010)))
            if not drop_commands:
                records.append(('valve_voltage', stamp, float64(3.0)))
    write_bag(path, records, {'case': 'test'})


def test_closed_loop_data_pairs_references_and_measurements(tmp_path):
    write_loop_bag(tmp_path / 'loop')
    data = closed_loop_data(tmp_path / 'loop', 50)
    assert data.time[0] == 0.0 and data.time[-1] == pytest.approx(0.49)
    assert data.rms() == pytest.approx(0.001)
    assert np.isnan(data.reference[-1]) and np.all(data.voltage[:-1] == 3.0)
    assert np.all(data.pressure == 2e5)
    assert data.condition == {'case': 'test'}
    with pytest.raises(BagError, match='50 measurements'):
        closed_loop_data(tmp_path / 'loop', 60)


def test_closed_loop_data_refuses_gaps_and_missing_commands(tmp_path):
    write_loop_bag(tmp_path / 'gap', skip=20)
    with pytest.raises(BagError, match='regular grid'):
        closed_loop_data(tmp_path / 'gap')
    write_loop_bag(tmp_path / 'nocommand', drop_commands=True)
    with pytest.raises(BagError, match='no valve_voltage'):
        closed_loop_data(tmp_path / 'nocommand')
    write_loop_bag(tmp_path / 'late', skip=0)
    with pytest.raises(BagError, match='starts the run is missing'):
        closed_loop_data(tmp_path / 'late')


def read_by_rosbags(path, topics, monkeypatch):
    """Return :func:`read_serialized` of ``path`` as rosbags' reader gives it."""
    with monkeypatch.context() as patch:
        patch.setattr(mcap_scan, 'scan', lambda *args: None)
        patch.setattr(bags, '_sqlite_rows', lambda *args: None)
        return read_serialized(path, topics)


@pytest.mark.parametrize('storage, compressed', [
    ('mcap', False), ('mcap', True), ('sqlite3', False)])
def test_the_bag_scan_reads_what_rosbags_reads_in_the_order_written(tmp_path, monkeypatch,
                                                                    storage, compressed):
    # Jittered, so that receive times cross between the two topics, and two periods written
    # out of order.
    u = prbs(3000, clock_period=20, levels=(0.0, 10.0), seed=3)
    y = 0.01 + 1e-4 * np.cumsum(u - 5.0) / 100
    records = []
    for k in range(3000):
        stamp = k * PERIOD_NS + (7_000_000 if k % 97 == 0 else 0)
        records.append(('/rig1/muscle_state', stamp, joint_state(stamp, y[k])))
        records.append(('/rig1/valve_voltage', stamp + 1_000_000, float64(u[k])))
        records.append(('/rig1/other', stamp, float64(-1.0)))
    records[300:306] = records[303:306] + records[300:303]
    bag = write_bag(tmp_path / 'bag', records, storage=storage, compressed=compressed,
                    types={'/rig1/other': 'std_msgs/msg/Float64',
                           '/rig1/valve_voltage': 'std_msgs/msg/Float64',
                           '/rig1/muscle_state': 'sensor_msgs/msg/JointState'})
    topics = ('/rig1/muscle_state', '/rig1/valve_voltage')
    scanned = read_serialized(bag, topics)
    expected = read_by_rosbags(bag, topics, monkeypatch)
    assert scanned.keys() == expected.keys()
    for topic in topics:
        written = [(stamp, data) for name, stamp, data in records if name == topic]
        assert scanned[topic][0].tolist() == [stamp for stamp, _ in written]
        assert scanned[topic][1] == [data for _, data in written]
        order = np.argsort(scanned[topic][0], kind='stable')
        assert np.array_equal(scanned[topic][0][order], expected[topic][0])
        assert [scanned[topic][1][i] for i in order] == expected[topic][1]
    # Measurement 101 written after 102: its stamp goes back a period, which sorting by log
    # time (rosbags' order) would hide.
    with pytest.raises(BagError, match=r'go back by 0\.010 s at 1\.00 s .*measurement 102 of'):
        identification_data(bag)


def test_a_cut_short_mcap_file_is_a_bag_error(tmp_path, lab_record):
    u, y, _ = lab_record
    bag = lab_bag(tmp_path / 'bag', u[:2000], y[:2000], compressed=True)
    (file,) = mcap_scan.mcap_files(bag)
    data = file.read_bytes()
    file.write_bytes(data[:len(data) // 2] + data[-8:])    # the end magic kept
    with pytest.raises(BagError, match=f'{bag}: cannot read the bag'):
        identification_data(bag)


def test_joint_states_of_several_joints_in_any_order_give_the_muscles(tmp_path):
    # A DAQ that publishes every joint of the rig, the muscle's place moving between them.
    u = prbs(3000, clock_period=20, levels=(0.0, 10.0), seed=3)
    y = 0.01 + 1e-3 * np.sin(np.arange(3000) / 50.0)
    records = []
    for k in range(3000):
        stamp = k * PERIOD_NS
        names = ['elbow', 'pm_muscle'] if k % 3 else ['pm_muscle', 'elbow', 'wrist']
        positions = [0.5, y[k]] if k % 3 else [y[k], 0.5, 0.25]
        message = JointState(name=names, position=positions)
        message.header.stamp.sec, message.header.stamp.nanosec = divmod(stamp, 10 ** 9)
        records.append(('muscle_state', stamp, serialize_message(message)))
        records.append(('valve_voltage', stamp + 1_000_000, float64(u[k])))
    bag = write_bag(tmp_path / 'bag', records)
    data = identification_data(bag)
    assert np.array_equal(data.y, y) and np.array_equal(data.u, u)


def test_an_mcap_file_without_its_summary_is_walked_record_by_record(tmp_path, lab_record):
    # A writer that wrote no summary (summary start 0 in the footer): the channels are found
    # in the chunks, and each chunk is walked instead of cut by its message indexes.
    u, y, _ = lab_record
    bag = lab_bag(tmp_path / 'bag', u[:3000], y[:3000], namespace='/rig1', compressed=True)
    topics = ('/rig1/muscle_state', '/rig1/valve_voltage')
    indexed = read_serialized(bag, topics)
    (file,) = mcap_scan.mcap_files(bag)
    data = bytearray(file.read_bytes())
    struct.pack_into('<QQ', data, len(data) - 8 - 20, 0, 0)
    file.write_bytes(bytes(data))
    walked = mcap_scan.scan(bag, topics)
    for topic in topics:
        assert np.array_equal(walked[topic][0], indexed[topic][0])
        assert walked[topic][1] == indexed[topic][1] and len(walked[topic][1]) == 3000


def recorder_bag(path, y, u, storage='mcap', back_at=None, back_ns=0):
    """Write ``y`` and ``u`` as the recorder does: its journal, each message at its stamp.

    From measurement ``back_at`` on the stamp source is ``back_ns`` behind.
    """
    writer = JournalBagWriter(path, {'load_kg': 4.0, 'supply_pressure_bar': 5.0},
                              storage=storage)
    for k, (contraction, voltage) in enumerate(zip(y, u)):
        stamp = k * PERIOD_NS - (back_ns if back_at is not None and k >= back_at else 0)
        writer.write('muscle_state', stamp, joint_state(stamp, contraction))
        writer.write('valve_voltage', stamp + 1_000_000, float64(voltage))
    writer.close()
    return path


@pytest.mark.parametrize('storage', ['mcap', 'sqlite3'])
@pytest.mark.parametrize('back_ns, size', [(1_000_000_000, r'0\.990'), (20_000_000, r'0\.010')])
def test_a_step_back_in_a_bag_the_recorder_wrote_is_refused(tmp_path, lab_record, storage,
                                                            back_ns, size):
    # The recorder logs each message at its stamp: sorted by log time, the overlap of a step
    # back looked like duplicates and the fit went on.
    u, y, clean = lab_record
    assert fitted(recorder_bag(tmp_path / 'clean', y, u, storage))[:2] == \
        pytest.approx(clean, rel=1e-9)
    bag = recorder_bag(tmp_path / 'stepped', y, u, storage, back_at=6000, back_ns=back_ns)
    with pytest.raises(BagError, match=rf'stamps go back by {size} s at 59\.99 s into the record '
                                       r'\(measurement 6001 of 12000'):
        identification_data(bag)


def two_source_bag(path, u, y, frame_ids, offset_ns=1_000_000, joints=('pm_muscle',) * 2):
    """Write a lab bag whose muscle_state has a second publisher ``offset_ns`` earlier."""
    records = []
    start = 1_700_000_000 * 1_000_000_000
    for k, (voltage, contraction) in enumerate(zip(u, y)):
        stamp = start + k * PERIOD_NS
        records.append(('muscle_state', stamp - offset_ns,
                        joint_state(stamp - offset_ns, 0.0, joints[1], frame_ids[1])))
        records.append(('muscle_state', stamp, joint_state(stamp, contraction, joints[0],
                                                           frame_ids[0])))
        records.append(('valve_voltage', stamp + 1_000_000, float64(voltage)))
    return write_bag(path, records)


def test_two_sources_on_the_measurement_topic_are_refused_unless_one_is_named(
        tmp_path, lab_record):
    u, y, clean = lab_record
    # Indistinguishable publishers: more measurements than periods.
    same = two_source_bag(tmp_path / 'same', u, y, ('', ''))
    with pytest.raises(BagError, match=r'12000 of 24000 measurements share their 0\.01 s '
                                       'period with another .*two sources on one topic'):
        identification_data(same)
    # Publishers of other frame ids: named, and either one can be chosen.
    frames = two_source_bag(tmp_path / 'frames', u, y, ('daq', 'echo'))
    with pytest.raises(BagError, match=r'messages from 2 sources in 12000 of its 12000 '
                                       r"periods \(frame_id 'daq' .*12000 messages; frame_id "
                                       r"'echo'.*--source FRAME_ID"):
        identification_data(frames)
    assert fitted(frames, source='daq')[:2] == pytest.approx(clean, rel=1e-9)
    with pytest.raises(BagError, match="no source is 'rig'"):
        identification_data(frames, source='rig')
    # Publishers of other joints: the joint names the source.
    joints = two_source_bag(tmp_path / 'joints', u, y, ('', ''), joints=('pm_muscle', 'knee'))
    with pytest.raises(BagError, match='from 2 sources'):
        identification_data(joints)
    assert fitted(joints, source='pm_muscle')[:2] == pytest.approx(clean, rel=1e-9)
    # A Float64 position has nothing to name a source by.
    with pytest.raises(BagError, match='has no frame id or joints to name a source by'):
        identification_data(lab_bag(tmp_path / 'length', u, y, position='muscle_length'),
                            source='daq')


def loop_record_bag(path, u, y, reference, namespace='', reference_topic='tracked_reference',
                    reference_type=None, reference_offset_ns=0):
    """Write a lab bag with a reference beside the command, each a period's value.

    The reference of period k is ``reference[k]``, stamped ``reference_offset_ns`` after the
    period's measurement (a JointState as the controller's tracked_reference, or a Float64).
    """
    start = 1_700_000_000 * 10 ** 9
    records = []
    float_reference = (reference_type or 'sensor_msgs/msg/JointState') == 'std_msgs/msg/Float64'
    for k, (voltage, contraction, value) in enumerate(zip(u, y, reference)):
        stamp = start + k * PERIOD_NS
        records.append((f'{namespace}/muscle_state', stamp, joint_state(stamp, contraction)))
        records.append((f'{namespace}/{reference_topic}', stamp + reference_offset_ns,
                        float64(value) if float_reference
                        else joint_state(stamp + reference_offset_ns, value)))
        records.append((f'{namespace}/valve_voltage', stamp + 1_000_000, float64(voltage)))
    types = {f'{namespace}/muscle_state': 'sensor_msgs/msg/JointState',
             f'{namespace}/valve_voltage': 'std_msgs/msg/Float64',
             f'{namespace}/{reference_topic}': reference_type or 'sensor_msgs/msg/JointState'}
    return write_bag(path, records, types=types)


def test_the_reference_beside_the_command_makes_a_closed_loop_record(tmp_path, lab_record):
    u, y, _ = lab_record
    u, y = u[:400], y[:400]
    square = np.where(np.arange(400) % 100 < 50, 0.015, 0.025)
    assert not identification_data(lab_bag(tmp_path / 'open', u, y)).closed_loop
    for namespace in ('', '/rig1'):
        data = identification_data(loop_record_bag(tmp_path / f'loop{namespace[1:]}', u, y,
                                                   square, namespace))
        assert data.closed_loop and np.array_equal(data.reference, square[:data.u.size])
    # A rig's own reference topic, a Float64 [m].
    data = identification_data(loop_record_bag(tmp_path / 'float', u, y, square,
                                               reference_topic='reference',
                                               reference_type='std_msgs/msg/Float64'))
    assert data.closed_loop and np.array_equal(data.reference, square[:data.u.size])
    # A reference in another namespace than the command's is another rig's: open loop.
    records = [(topic, stamp, data) for topic, stamp, data in [
        ('/rig1/muscle_state', 1_700_000_000 * 10 ** 9 + k * PERIOD_NS,
         joint_state(1_700_000_000 * 10 ** 9 + k * PERIOD_NS, y[k])) for k in range(400)]]
    records += [('/rig1/valve_voltage', 1_700_000_000 * 10 ** 9 + k * PERIOD_NS + 1_000_000,
                 float64(u[k])) for k in range(400)]
    records += [('/tracked_reference', 1_700_000_000 * 10 ** 9 + k * PERIOD_NS,
                 joint_state(1_700_000_000 * 10 ** 9 + k * PERIOD_NS, square[k]))
                for k in range(400)]
    records.sort(key=lambda record: record[1])
    other = write_bag(tmp_path / 'other', records, types={
        '/rig1/muscle_state': 'sensor_msgs/msg/JointState',
        '/rig1/valve_voltage': 'std_msgs/msg/Float64',
        '/tracked_reference': 'sensor_msgs/msg/JointState'})
    assert not identification_data(other).closed_loop
    # tracked_reference of another type than the controller's is not its reference.
    wrong = loop_record_bag(tmp_path / 'wrong', u, y, square,
                            reference_type='std_msgs/msg/Float64')
    assert not identification_data(wrong).closed_loop


def test_the_reference_of_a_period_is_the_last_before_its_middle(tmp_path, lab_record):
    # Each reference arrives 3 ms into its period: before the period's middle, so it is the
    # period's; at 7 ms it is the next period's, as the valve's commands are held.
    u, y, _ = lab_record
    u, y = u[:300], y[:300]
    values = 0.01 + 1e-4 * np.arange(300)
    early = identification_data(loop_record_bag(tmp_path / 'early', u, y, values,
                                                reference_topic='reference',
                                                reference_type='std_msgs/msg/Float64',
                                                reference_offset_ns=3_000_000))
    assert np.array_equal(early.reference, values[:early.u.size])
    late = identification_data(loop_record_bag(tmp_path / 'late', u, y, values,
                                               reference_topic='reference',
                                               reference_type='std_msgs/msg/Float64',
                                               reference_offset_ns=7_000_000))
    assert np.isnan(late.reference[0])
    assert np.array_equal(late.reference[1:], values[:late.u.size - 1])
