"""The crash-safe bag writer and its recovery (no nodes: bags are written here)."""


import pytest

from pm_muscle_ident.files.bags import (bag_topics, BagError, JournalBagWriter, partial_path,
                                        read_bag, recover_bag, TOPICS)


def test_sigkill_loses_at_most_a_second_and_recover_restores_the_rest(tmp_path):
    bag = tmp_path / 'killed'
    writer = JournalBagWriter(bag, {'load_kg': 4.0}, namespace='/rig1')
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64
    for k in range(350):                       # 3.5 s of recorded time at 100 messages per second
        writer.write('valve_voltage', k * 10_000_000, serialize_message(Float64(data=float(k))))
    # SIGKILL now: the writer never closes.  What reached the journal is recovered.
    with pytest.raises(BagError, match='recover'):
        read_bag(bag)
    recovered = recover_bag(bag)
    condition, topics = read_bag(bag)
    assert condition == {'load_kg': 4.0}
    kept = [m.data for _, m in topics['valve_voltage']]
    assert kept == list(range(recovered)) and recovered >= 301   # flushed at 3.0 s at least
    # As rosbag2 stores them: the fully-qualified topic, and the distribution.
    available, _ = bag_topics(bag)
    assert set(available) == {f'/rig1/{name}' for name in TOPICS}
    assert 'ros_distro: jazzy' in (bag / 'metadata.yaml').read_text()


def test_a_kill_during_the_merge_leaves_what_recover_completes(tmp_path):
    from rclpy.serialization import serialize_message
    from std_msgs.msg import Float64
    bag = tmp_path / 'merging'
    writer = JournalBagWriter(bag, {'load_kg': 4.0})
    for k in range(250):
        writer.write('valve_voltage', k * 10_000_000, serialize_message(Float64(data=float(k))))
    writer._journal.close()                    # the journal complete, then killed mid-merge
    (bag / 'half.mcap').parent.mkdir()
    (bag / 'half.mcap').write_bytes(b'\x89MCAP0\r\n')   # a half-written bag
    (tmp_path / 'merging.merging').mkdir()     # and the aside copy
    assert recover_bag(bag) == 250
    assert [m.data for _, m in read_bag(bag)[1]['valve_voltage']] == list(range(250))
    assert not (tmp_path / 'merging.merging').exists() and not partial_path(bag).exists()
