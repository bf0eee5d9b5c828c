"""Bags read back on the sample grid: closed-loop records, and bags as a lab records them.

A lab's bags (``ros2 bag record``, a DAQ node) are written by rosbags alone: rosbag2 stores
fully-qualified topic names, may hold any other topic, uses MCAP or sqlite3 and records
whatever timing the rig had.  Their record is the plant core's identification experiment
(4 kg, 5 bar), so the fit of a clean record is known; each bag below spoils it one way.
"""

import numpy as np
import pytest

from helpers import float64, fluid_pressure, joint_state, lab_bag, PERIOD_NS, write_bag
from pm_muscle_ident.files.bags import BagError
from pm_muscle_ident.files.records import (check_stamps_in_order, closed_loop_data,
                                           identification_data)
from pm_muscle_ident.reproduction.pipeline import fit_bags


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
    # Header stamps from a clock at twice the rate: by them half the grid is missing, by the
    # receive times the record is the clean one.
    u, y, clean = lab_record
    bag = lab_bag(tmp_path / 'recv', u, y, header_shift_ns=np.arange(u.size) * PERIOD_NS)
    assert fitted(bag, time='receive')[:2] == pytest.approx(clean, rel=1e-9)
    with pytest.raises(BagError, match='too broken to fit: 11999 of 23999'):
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
    with pytest.raises(BagError, match='jitter'):
        identification_data(lab_bag(tmp_path / 'jitter', u, y, jitter_ns=4_000_000))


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
