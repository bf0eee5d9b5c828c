"""The crash-safe bag writer and its recovery (no nodes: bags are written here)."""

import errno
import io

import pytest

from helpers import float64, PERIOD_NS
from pm_muscle_ident.files import bags
from pm_muscle_ident.files.bags import (bag_topics, BagError, BagWriteError, JournalBagWriter,
                                        partial_path, read_bag, recover_bag, TOPICS)


def test_the_journal_reaches_the_disk_every_recorded_second_and_only_then(tmp_path):
    # What another process (a recovery after SIGKILL) sees of the journal: every message up
    # to the last whole second of recorded time, nothing of what came after it.
    bag = tmp_path / 'bag'
    writer = JournalBagWriter(bag, {})
    journal = partial_path(bag) / 'journal.bin'
    record = bags._RECORD.size + len(float64(0.0))
    on_disk = []
    for k in range(451):                     # 4.5 s of recorded time, 100 messages a second
        writer.write('valve_voltage', k * PERIOD_NS, float64(k))
        on_disk.append(journal.stat().st_size // record)
    flushed_at = [k for k in range(1, 451) if on_disk[k] != on_disk[k - 1]]
    assert flushed_at == [100, 200, 300, 400]            # at 1 s, 2 s, 3 s and 4 s
    assert [on_disk[k] for k in flushed_at] == [101, 201, 301, 401]
    assert journal.stat().st_size == 401 * record         # no half record, nothing later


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
    assert kept == list(range(recovered)) and recovered == 301   # flushed at 3.0 s, not since
    # As rosbag2 stores them: the fully-qualified topic, and the distribution.
    available, _ = bag_topics(bag)
    assert set(available) == {f'/rig1/{name}' for name in TOPICS}
    assert 'ros_distro: jazzy' in (bag / 'metadata.yaml').read_text()


@pytest.mark.parametrize('cut', [1, 8, 12, 13])
def test_a_record_the_kill_cut_short_is_left_out_whole(tmp_path, cut):
    # The kill lands inside the last record's payload (a Float64's 12 bytes), ``cut`` bytes
    # before its end: recovery keeps the records before it, and none of its bytes.
    bag = tmp_path / 'cut'
    writer = JournalBagWriter(bag, {}, flush_seconds=0.0)
    for k in range(5):
        writer.write('valve_voltage', k * PERIOD_NS, float64(float(k)))
    journal = partial_path(bag) / 'journal.bin'
    whole = journal.read_bytes()
    journal.write_bytes(whole[:len(whole) - cut])
    assert recover_bag(bag) == 4
    condition, topics = read_bag(bag)
    assert [m.data for _, m in topics['valve_voltage']] == [0.0, 1.0, 2.0, 3.0]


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


class FullDisk:
    """A journal file on a disk that fills after ``room`` more bytes: ENOSPC from then on."""

    def __init__(self, journal, room):
        self._journal, self._room = journal, room
        self.closed = False

    def write(self, data):
        if len(data) > self._room:
            raise OSError(errno.ENOSPC, 'No space left on device')
        self._room -= len(data)
        return self._journal.write(data)

    def flush(self):
        self._journal.flush()

    def close(self):
        self.closed = True
        self._journal.close()


def test_a_full_disk_while_recording_keeps_the_journal_and_says_how_to_recover(tmp_path):
    bag = tmp_path / 'full'
    writer = JournalBagWriter(bag, {'load_kg': 4.0})
    record = bags._RECORD.size + len(float64(0.0))
    writer._journal = FullDisk(writer._journal, room=500 * record + 7)
    with pytest.raises(BagWriteError) as raised:
        for k in range(1000):
            writer.write('valve_voltage', k * PERIOD_NS, float64(k))
    message = str(raised.value)
    assert message.startswith(f'cannot write {bag}: No space left on device; the journal '
                              f'{partial_path(bag)} keeps 500 messages: pm-muscle recover '
                              f'{bag} --output DIR')
    assert raised.value.kept == 500 and '\n' not in message
    elsewhere = tmp_path / 'other_disk'
    elsewhere.mkdir()
    assert recover_bag(bag, elsewhere) == 500
    assert [m.data for _, m in read_bag(elsewhere / 'full')[1]['valve_voltage']] == \
        list(range(500))
    assert not partial_path(bag).exists() and not bag.exists()


class FullRawDisk(io.RawIOBase):
    """An unbuffered file on a disk that takes ``room`` more bytes, then ENOSPC."""

    def __init__(self, path, room):
        self._file = open(path, 'wb', buffering=0)
        self._room = room

    def writable(self):
        return True

    def write(self, data):
        if not self._room:
            raise OSError(errno.ENOSPC, 'No space left on device')
        written = self._file.write(bytes(data[:self._room]))
        self._room -= written
        return written

    def close(self):
        self._file.close()
        super().close()


def test_a_disk_that_fills_while_the_journal_flushes_counts_only_what_reached_it(tmp_path):
    # The messages of the second before a flush sit in the journal's buffer: a disk that
    # fills in the middle of that flush keeps fewer than were written, and the error says
    # how many it keeps, which is what a recovery gives back.
    bag = tmp_path / 'full'
    writer = JournalBagWriter(bag, {})
    record = bags._RECORD.size + len(float64(0.0))
    writer._journal.close()
    writer._journal = io.BufferedWriter(FullRawDisk(partial_path(bag) / 'journal.bin',
                                                    250 * record + 7),
                                        buffer_size=bags.JOURNAL_BUFFER_BYTES)
    with pytest.raises(BagWriteError) as raised:
        for k in range(1000):
            writer.write('valve_voltage', k * PERIOD_NS, float64(k))
    assert writer.messages > 250 and raised.value.kept == 250
    assert 'keeps 250 messages' in str(raised.value)
    elsewhere = tmp_path / 'other_disk'
    elsewhere.mkdir()
    assert recover_bag(bag, elsewhere) == 250


def test_a_full_disk_while_merging_leaves_no_half_bag_and_the_whole_journal(
        tmp_path, monkeypatch):
    bag = tmp_path / 'merge'
    writer = JournalBagWriter(bag, {'load_kg': 4.0})
    for k in range(300):
        writer.write('valve_voltage', k * PERIOD_NS, float64(k))

    def no_space(path, index, records):
        (path / 'half.mcap').parent.mkdir(parents=True, exist_ok=True)
        (path / 'half.mcap').write_bytes(b'\x89MCAP0\r\n')
        raise OSError(errno.ENOSPC, 'No space left on device')
    monkeypatch.setattr(bags, '_write_bag', no_space)
    with pytest.raises(BagWriteError, match='keeps 300 messages'):
        writer.close()
    assert not bag.exists() and not list(tmp_path.glob('*.merging'))
    with pytest.raises(BagWriteError, match='keeps 300 messages'):
        recover_bag(bag)                       # the same disk, still full
    assert not bag.exists() and not list(tmp_path.glob('*.merging'))
    monkeypatch.undo()
    elsewhere = tmp_path / 'other_disk'
    elsewhere.mkdir()
    assert recover_bag(bag, elsewhere) == 300
    with pytest.raises(BagError, match='nothing to recover'):
        recover_bag(bag, elsewhere)


def test_recover_elsewhere_never_overwrites(tmp_path):
    bag = tmp_path / 'bag'
    writer = JournalBagWriter(bag, {})
    writer.write('valve_voltage', 0, float64(1.0))
    elsewhere = tmp_path / 'other'
    (elsewhere / 'bag').mkdir(parents=True)
    with pytest.raises(BagError, match='never overwritten'):
        recover_bag(bag, elsewhere)
    assert partial_path(bag).is_dir()


@pytest.mark.parametrize('storage, extension', [('mcap', '.mcap'), ('sqlite3', '.db3')])
def test_the_storage_file_is_named_after_the_bag_as_rosbag2_names_it(tmp_path, storage,
                                                                     extension):
    # rosbags names the file after the folder it writes, the temporary ``.merging`` one; a
    # bag renamed when complete (a closed-loop run's ``.recording``) names it after its
    # final name.
    for name, storage_name, expected in (('bag', None, 'bag'),
                                         ('run.recording', 'run', 'run')):
        writer = JournalBagWriter(tmp_path / name, {}, storage=storage,
                                  storage_name=storage_name)
        writer.write('valve_voltage', PERIOD_NS, float64(1.0))
        writer.close()
        files = sorted(p.name for p in (tmp_path / name).iterdir())
        assert files == sorted([expected + extension, 'metadata.yaml'])
        assert '.merging' not in (tmp_path / name / 'metadata.yaml').read_text()
        _, topics = read_bag(tmp_path / name)
        assert [value.data for _, value in topics['valve_voltage']] == [1.0]
