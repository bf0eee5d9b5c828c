"""rosbag2 bags of the experiments (identification, closed loop), via rosbags (no ROS).

**Crash safety.** The rosbags writers make a bag readable only when they close (MCAP writes its
index and rosbag2 its ``metadata.yaml`` then), so a bag written in one piece would be lost
whole to SIGKILL.  :class:`JournalBagWriter` therefore records into ``<bag>.partial/``: a
journal of the serialized messages, appended as they come and handed to the operating system
every second of recorded time, and the topics and condition beside it.  A clean close
(including on SIGINT or SIGTERM) writes the journal as ``<bag>.merging`` and renames that to the
standard rosbag2 bag ``<bag>``, then removes the folder, so a kill at any moment leaves either
the finished bag or the journal.  After SIGKILL :func:`recover_bag` (``pm-muscle recover BAG``)
writes the journal's complete records as the bag, so at most the last second of the record is
lost, in real time and in lockstep alike.

**As rosbag2 writes them.** Topics are stored fully qualified (``/valve_voltage``,
``/rig1/valve_voltage``) and ``metadata.yaml`` names the distribution (``jazzy``); readers
find a topic under any namespace (:func:`resolve_topic`), so bags from ``ros2 bag record`` and
the package's older bags (relative names) read alike.

The experiment condition (load, supply pressure, PRBS settings, seed) is stored in the bag's
``custom_data`` under ``pm_muscle/condition`` (YAML), so a fit needs nothing else.
"""

import contextlib
import functools
import math
import os
import pathlib
import shutil
import sqlite3
import struct
from typing import Any, Iterable, Mapping, NoReturn, Optional, Sequence

import numpy as np
import yaml

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.files import mcap_scan
from pm_muscle_ident.files.mcap_scan import Serialized
from pm_muscle_sim.interface.names import (  # noqa: F401  (the bags' topics, here too)
    EXTERNAL_FORCE, JOINT_NAME, LOAD_MASS, MUSCLE_PRESSURE, MUSCLE_STATE, TRACKED_REFERENCE,
    VALVE_VOLTAGE)
from pm_muscle_sim.interface.stamps import Bytes, NS_PER_S


# rosbags is imported where a bag is read or written, not with this module: the recorder
# journals its records (JournalBagWriter) and needs rosbags only when it writes the bag.


@functools.cache
def typestore() -> Any:
    """Build rosbags' Jazzy type store on first use (it takes a fifth of a second)."""
    from rosbags.typesys import get_typestore, Stores
    return get_typestore(Stores.ROS2_JAZZY)


def __getattr__(name: str) -> Any:
    """``TYPESTORE``, the Jazzy type store, built when it is first asked for."""
    if name == 'TYPESTORE':
        return typestore()
    raise AttributeError(f'module {__name__!r} has no attribute {name!r}')


TOPICS: dict[str, str] = {
    VALVE_VOLTAGE: 'std_msgs/msg/Float64',
    MUSCLE_STATE: 'sensor_msgs/msg/JointState',
    MUSCLE_PRESSURE: 'sensor_msgs/msg/FluidPressure',
    TRACKED_REFERENCE: 'sensor_msgs/msg/JointState',
}
"""The package's topics and their types, as its nodes publish and its bags record them."""
DISTURBANCE_TOPICS: dict[str, str] = {
    EXTERNAL_FORCE: 'std_msgs/msg/Float64',
    LOAD_MASS: 'std_msgs/msg/Float64',
}
"""What a closed-loop run with disturbances records beside :data:`TOPICS`: the external force
[N] and the load [kg], each stamped with the period it acts from."""
ALL_TOPICS = {**TOPICS, **DISTURBANCE_TOPICS}
CONDITION_KEY = 'pm_muscle/condition'
STORAGES = ('mcap', 'sqlite3')
"""The storages a bag can be written in: rosbags' StoragePlugin of each name."""
FLUSH_SECONDS = 1.0
JOURNAL_BUFFER_BYTES = 1 << 20
_PARTIAL = '.partial'


class BagError(ValueError):
    """A bag that cannot be used, with the reason."""


class BagWriteError(RuntimeError):
    """A bag that could not be written (a full disk, say): what was kept, and how to recover it.

    The journal is kept whole: what the writer had written to it stays, and no half bag is
    left.  ``kept`` is the number of messages it holds.
    """

    def __init__(self, path: FilePath, error: OSError, kept: int,
                 recording: Optional[FilePath] = None) -> None:
        """Say why ``path`` was not written (an OSError) and what the journal keeps.

        ``recording`` is the bag path the journal belongs to (``path`` unless a recovery
        wrote elsewhere).
        """
        recording = pathlib.Path(recording or path)
        self.path, self.kept = pathlib.Path(path), kept
        self.reason = reason = error.strerror or str(error)
        super().__init__(
            f'cannot write {path}: {reason}; the journal {partial_path(recording)} keeps '
            f'{kept} messages: pm-muscle recover {recording} --output DIR writes them as '
            'the bag in DIR')


def _qos(reliable: bool, depth: int) -> Any:
    from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                    QosReliability, QosTime)
    infinite = QosTime(sec=0, nsec=0)
    return Qos(history=QosHistory.KEEP_LAST, depth=depth,
               reliability=QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               durability=QosDurability.VOLATILE, deadline=infinite, lifespan=infinite,
               liveliness=QosLiveliness.AUTOMATIC, liveliness_lease_duration=infinite,
               avoid_ros_namespace_conventions=False)


@functools.cache
def offered_qos() -> dict[str, Any]:
    """Return the QoS the package's publishers offer (pm_muscle_sim.ros.topics), by topic.

    rosbags' Qos each, as metadata.yaml records them.
    """
    return {VALVE_VOLTAGE: _qos(True, 10), MUSCLE_STATE: _qos(True, 5),
            MUSCLE_PRESSURE: _qos(True, 5), TRACKED_REFERENCE: _qos(True, 10),
            EXTERNAL_FORCE: _qos(True, 10), LOAD_MASS: _qos(True, 10)}


def partial_path(path: FilePath) -> pathlib.Path:
    """Return the folder of the journal of a bag being recorded at ``path``."""
    bag = pathlib.Path(path)
    return bag.with_name(bag.name + _PARTIAL)


ROS_DISTRO = 'jazzy'
"""The distribution named in the bags' metadata, as rosbag2 of ROS 2 Jazzy names it."""
_MERGING = '.merging'


def qualified(namespace: str, name: str) -> str:
    """Return the fully-qualified topic name of ``name`` in ``namespace``, as rosbag2 stores it."""
    return '/' + '/'.join(part for part in (namespace.strip('/'), name) if part)


_JOURNAL = 'journal.bin'
_JOURNAL_INDEX = 'topics.yaml'
_RECORD = struct.Struct('<HqI')     # topic number, stamp [ns], payload length; then payload


class JournalBagWriter:
    """Write a rosbag2 bag (version 9) through a crash-safe journal; see the module's docstring.

    Topics are stored fully qualified in ``namespace`` (``/valve_voltage``, or
    ``/rig1/valve_voltage`` under ``/rig1``), as ``ros2 bag record`` stores them; callers name
    them by their relative names.  The journal is handed to the operating system every
    ``flush_seconds`` of recorded (message) time, so that a kill loses at most that much of
    the record on any clock.  Refuses to overwrite: ``path`` and its journal folder must not
    exist.
    """

    def __init__(self, path: FilePath, condition: Mapping[str, Any], storage: str = 'mcap',
                 namespace: str = '/', flush_seconds: float = FLUSH_SECONDS,
                 disturbances: bool = False, storage_name: Optional[str] = None) -> None:
        """Prepare ``path``; ``condition`` is a mapping stored in the bag's custom data.

        ``disturbances`` adds the :data:`DISTURBANCE_TOPICS` to the bag's topics;
        ``storage_name`` names the bag's storage file (``<name>.mcap``; default: the bag's
        own name), for a bag that is renamed when it is complete.
        """
        self.path = pathlib.Path(path)
        self.storage_name = storage_name or self.path.name
        if storage not in STORAGES:
            raise ValueError(f'storage must be one of {sorted(STORAGES)}, got {storage!r}')
        for existing in (self.path, partial_path(self.path)):
            if existing.exists():
                raise FileExistsError(f'{existing} exists: a bag is never overwritten')
        self.storage = storage
        names = ALL_TOPICS if disturbances else TOPICS
        self.topics = {name: qualified(namespace, name) for name in names}
        self._numbers = {name: number for number, name in enumerate(names)}
        self._flush_ns = int(flush_seconds * NS_PER_S)
        self._folder = partial_path(self.path)
        self._folder.mkdir(parents=True)
        index = {'storage': storage, 'condition': yaml.safe_dump(dict(condition), sort_keys=True),
                 'topics': [self.topics[name] for name in names]}
        (self._folder / _JOURNAL_INDEX).write_text(yaml.safe_dump(index, sort_keys=False))
        # A buffer far larger than a second of record: what reaches the disk, and so what a
        # kill leaves, is what the flushes below hand over, every recorded second.
        self._journal = open(self._folder / _JOURNAL, 'wb', buffering=JOURNAL_BUFFER_BYTES)
        self._flushed_at: Optional[int] = None
        self.messages = 0

    def write(self, topic: str, timestamp_ns: int, data: Bytes) -> None:
        """Write a serialized (CDR) message of ``topic`` (a relative name) at ``timestamp_ns``.

        Raises :class:`BagWriteError` if the journal cannot be written (the disk is full):
        the writer is then closed, its journal holding what reached it.
        """
        stamp = int(timestamp_ns)
        try:
            self._journal.write(_RECORD.pack(self._numbers[topic], stamp, len(data)))
            self._journal.write(data)
            self.messages += 1
            if self._flushed_at is None:
                self._flushed_at = stamp
            elif stamp - self._flushed_at >= self._flush_ns:
                self._journal.flush()
                self._flushed_at = stamp
        except OSError as error:
            self._give_up(error)

    def abort(self) -> None:
        """Close the journal and discard it: the recording is not wanted."""
        if not self._journal.closed:
            try:
                self._journal.close()
            except OSError:         # what it still buffered cannot be written: not wanted
                pass
        shutil.rmtree(self._folder, ignore_errors=True)

    def close(self) -> None:
        """Close the journal and turn it into the final bag.

        Raises :class:`BagWriteError` if the bag cannot be written: the journal stays.
        """
        if self._journal.closed:
            return
        try:
            self._journal.close()
        except OSError as error:
            self._give_up(error)
        try:
            journal_to_bag(self._folder, self.path, self.storage_name)
        except OSError as error:
            raise BagWriteError(self.path, error, len(_journal_records(self._folder))) \
                from error
        shutil.rmtree(self._folder)

    def _give_up(self, error: OSError) -> NoReturn:
        # What the file object still buffers cannot be written either: drop it, keep the
        # journal's complete records on disk, and say so.
        try:
            self._journal.close()
        except OSError:
            pass
        raise BagWriteError(self.path, error, len(_journal_records(self._folder))) from error


def _journal_records(folder: FilePath) -> list[tuple[int, int, bytes]]:
    """Return [(topic number, stamp, payload)] of the complete records of a journal."""
    data = (pathlib.Path(folder) / _JOURNAL).read_bytes()
    records: list[tuple[int, int, bytes]] = []
    offset = 0
    while offset + _RECORD.size <= len(data):
        number, stamp, length = _RECORD.unpack_from(data, offset)
        end = offset + _RECORD.size + length
        if end > len(data):
            break                  # the record a kill cut short
        records.append((number, stamp, data[offset + _RECORD.size:end]))
        offset = end
    return records


def journal_to_bag(folder: FilePath, path: FilePath, storage_name: Optional[str] = None) -> int:
    """Write the journal in ``folder`` as the bag ``path``; return the number of messages.

    The bag is written beside ``path`` and renamed into place when complete, so that a kill
    during the conversion leaves the journal and no half bag; a conversion that fails (an
    OSError: a full disk) removes its half bag and raises.  Its storage file is
    ``<storage_name>.mcap`` (or ``.db3``; default: the bag's name), as rosbag2 names it
    after the bag, not after the folder it was written in.
    """
    journal, bag = pathlib.Path(folder), pathlib.Path(path)
    try:
        index = yaml.safe_load((journal / _JOURNAL_INDEX).read_text())
        records = _journal_records(journal)
    except (OSError, yaml.YAMLError) as error:
        raise BagError(f'{journal}: not a recording journal ({error})') from error
    merging = bag.with_name(bag.name + _MERGING)
    shutil.rmtree(merging, ignore_errors=True)
    try:
        _write_bag(merging, index, records)
        _as_rosbag2_names_it(merging, storage_name or bag.name)
        os.replace(merging, bag)
    except BaseException:
        shutil.rmtree(merging, ignore_errors=True)
        raise
    return len(records)


def _write_bag(path: pathlib.Path, index: Mapping[str, Any],
               records: Sequence[tuple[int, int, bytes]]) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer
    plugin = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}[index['storage']]
    writer = Writer(path, version=9, storage_plugin=plugin)
    writer.set_custom_data(CONDITION_KEY, index['condition'])
    writer.open()
    try:
        connections = [
            writer.add_connection(topic, msgtype, typestore=typestore(),
                                  offered_qos_profiles=[offered_qos()[name]])
            # The journal names the first of ALL_TOPICS it records, in their order.
            for topic, (name, msgtype) in zip(index['topics'], ALL_TOPICS.items())]
        # In the journal's order, the order they came: a stamp source that stepped back
        # stays visible in the bag (a reader sorting by stamp would hide it).
        for number, stamp, payload in records:
            writer.write(connections[number], stamp, payload)
    finally:
        writer.close()


def _as_rosbag2_names_it(bag: pathlib.Path, name: str) -> None:
    # rosbags writes its own name where rosbag2 writes the ROS distribution, and names the
    # storage file after the folder it writes (here the temporary one), not the bag ``name``.
    metadata = bag / 'metadata.yaml'
    text = metadata.read_text().replace('ros_distro: rosbags', f'ros_distro: {ROS_DISTRO}')
    files = yaml.safe_load(text)['rosbag2_bagfile_information']['relative_file_paths']
    if len(files) == 1:
        written, = files
        wanted = name + pathlib.Path(written).suffix
        if written != wanted:
            os.replace(bag / written, bag / wanted)
            text = text.replace(written, wanted)
    temporary = metadata.with_name('metadata.yaml.tmp')
    temporary.write_text(text)
    os.replace(temporary, metadata)


def recover_bag(path: FilePath, output: Optional[FilePath] = None) -> int:
    """Make the bag of an interrupted recording at ``path`` readable; return its messages.

    Turns the journal of ``<path>.partial`` into ``<path>``, or into a bag of the same name in
    the folder ``output`` (another disk, when this one is full), and removes the journal; a
    bag that a kill left half-written (no ``metadata.yaml``) is written again.  Raises
    :class:`BagWriteError` if the bag cannot be written: the journal stays, no half bag.
    """
    bag = pathlib.Path(path)
    folder = partial_path(bag)
    target = bag if output is None else pathlib.Path(output) / bag.name
    if (target / 'metadata.yaml').is_file():
        raise BagError(f'{target} exists already: nothing to recover')
    if not folder.is_dir():
        raise BagError(f'{folder} not found: no interrupted recording of {path}')
    if output is None:
        if target.exists():
            shutil.rmtree(target)       # half-written: the journal holds all of it
    elif target.exists() or partial_path(target).exists():
        raise BagError(f'{target} exists: a bag is never overwritten')
    try:
        count = journal_to_bag(folder, target)
    except OSError as error:
        raise BagWriteError(target, error, len(_journal_records(folder)), bag) from error
    shutil.rmtree(folder)
    return count


def bag_topics(path: FilePath) -> tuple[dict[str, str], dict[str, Any]]:
    """Return ({topic: message type} of every topic in the bag, the condition mapping).

    Raises :class:`BagError` for a missing or unreadable bag.
    """
    with _reader(path) as reader:
        custom = reader.storage.metadata.custom or {}
        text = custom.get(CONDITION_KEY) or '{}'
        topics = {c.topic: c.msgtype for c in reader.connections}
    try:
        condition = yaml.safe_load(text) or {}
    except yaml.YAMLError:
        condition = None
    if not isinstance(condition, dict):
        raise BagError(f"{path}: its condition ({CONDITION_KEY} in metadata.yaml's "
                       f'custom_data) is not a mapping of load_kg and supply_pressure_bar: '
                       f'{" ".join(str(text).split())[:80]!r}')
    return topics, condition


def resolve_topic(path: FilePath, available: Mapping[str, str], name: Optional[str],
                  msgtypes: Sequence[str], given: Optional[str] = None,
                  option: Optional[str] = None) -> Optional[str]:
    """Return the bag topic that carries the contract topic ``name``, or None if none does.

    rosbag2 stores fully-qualified names (``/valve_voltage``, ``/rig1/valve_voltage``): a topic
    matches ``name`` under any namespace, if its type is one of ``msgtypes``.  ``given`` (a
    user's ``--command-topic``, say) names the topic instead, with or without the leading
    ``/``.  Raises :class:`BagError` listing the bag's topics for a named topic that is not
    there or of another type, and for several candidates (``option`` says how to choose).
    """
    listing = ', '.join(f'{topic} ({msgtype})' for topic, msgtype in sorted(available.items()))
    if given is not None:
        topic = given if given in available else '/' + given.lstrip('/')
        if topic not in available:
            raise BagError(f'{path}: no topic {given}; the bag has {listing}')
        if available[topic] not in msgtypes:
            raise BagError(f'{path}: {topic} has type {available[topic]}, expected '
                           f'{" or ".join(msgtypes)}')
        return topic
    named = [t for t in available
             if name is not None and (t.lstrip('/') == name or t.endswith('/' + name))]
    matches = [t for t in named if available[t] in msgtypes]
    if len(matches) > 1:
        raise BagError(f'{path}: several topics could be {name}: {", ".join(sorted(matches))}'
                       + (f'; choose one with {option}' if option else ''))
    if not matches and named:
        raise BagError(f'{path}: {named[0]} has type {available[named[0]]}, expected '
                       f'{" or ".join(msgtypes)}')
    return matches[0] if matches else None


def read_topics(path: FilePath, topics: Iterable[Optional[str]],
                ) -> dict[str, list[tuple[int, Any]]]:
    """Return {bag topic: [(timestamp_ns, message)]} for the bag topics ``topics``."""
    wanted: dict[str, list[tuple[int, Any]]] = {
        topic: [] for topic in topics if topic is not None}
    if not wanted:          # rosbags reads every connection when given none
        return wanted
    with _reader(path) as reader:
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, timestamp, data in reader.messages(connections=connections):
            wanted[connection.topic].append(
                (timestamp, typestore().deserialize_cdr(data, connection.msgtype)))
    return wanted


def read_serialized(path: FilePath, topics: Iterable[Optional[str]]) -> Serialized:
    """Return {bag topic: (receive stamps [ns], [serialized message])} for ``topics``.

    The messages are left as the bag stores them (CDR bytes): reading a few numbers of each
    (:mod:`pm_muscle_sim.interface.cdr`) costs far less than deserializing it.  They come in
    the order the bag was written, which is the order a recorder received them: MCAP bags
    are scanned directly (:mod:`~pm_muscle_ident.files.mcap_scan`), sqlite3 bags read by
    row, so that a stamp that went back is seen where it went back even in a bag logged at
    its stamps.  Bags of rosbag2's own compression are read through rosbags, in the order of
    their log times.
    """
    wanted: dict[str, tuple[list[int], list[bytes]]] = {
        topic: ([], []) for topic in topics if topic is not None}
    with _reader(path):        # the checks and messages of a bag that rosbags cannot open
        pass
    try:
        scanned = mcap_scan.scan(path, wanted)
    except mcap_scan.McapError as error:
        raise BagError(f'{path}: cannot read the bag: {error}') from None
    if scanned is None:
        scanned = _sqlite_rows(path, wanted)
    if scanned is not None:
        return scanned
    with _reader(path) as reader:
        connections = [c for c in reader.connections if c.topic in wanted]
        for connection, timestamp, data in reader.messages(connections=connections):
            stamps, messages = wanted[connection.topic]
            stamps.append(timestamp)
            messages.append(data)
    return {topic: (np.array(stamps, dtype=np.int64), messages)
            for topic, (stamps, messages) in wanted.items()}


def _sqlite_rows(path: FilePath, topics: Iterable[str]) -> Optional[Serialized]:
    """Return :func:`read_serialized`'s answer for a sqlite3 bag, by row; None for another."""
    files = mcap_scan.storage_files(path, 'sqlite3')
    if files is None:
        return None
    found: dict[str, tuple[list[int], list[bytes]]] = {topic: ([], []) for topic in topics}
    names = list(found)
    query = ('SELECT topics.name, messages.timestamp, messages.data FROM messages JOIN topics '
             'ON messages.topic_id = topics.id WHERE topics.name IN '
             f'({",".join("?" * len(names))}) ORDER BY messages.id')
    for file in files:
        try:
            with contextlib.closing(sqlite3.connect(f'file:{file}?mode=ro', uri=True)) as db:
                for topic, stamp, data in db.execute(query, names):
                    if not isinstance(stamp, int) or not isinstance(data, bytes):
                        raise BagError(f'{path}: cannot read the bag: {file.name}: a {topic} '
                                       'row without its time or its message (a damaged file)')
                    found[topic][0].append(stamp)
                    found[topic][1].append(data)
        except sqlite3.Error as error:
            raise BagError(f'{path}: cannot read the bag: {file.name}: {error}') from None
    return {topic: (np.array(stamps, dtype=np.int64), messages)
            for topic, (stamps, messages) in found.items()}


def read_bag(path: FilePath) -> tuple[dict[str, Any], dict[str, list[tuple[int, Any]]]]:
    """Return (condition mapping, {topic: [(timestamp_ns, message)]}) of an experiment bag.

    The topics are the package's (:data:`ALL_TOPICS`, by their relative names), found under any
    namespace; one that the bag lacks has no messages.  Raises :class:`BagError` for a missing
    or unreadable bag, or a topic of another type.
    """
    available, condition = bag_topics(path)
    found = {name: resolve_topic(path, available, name, (msgtype,))
             for name, msgtype in ALL_TOPICS.items()}
    messages = read_topics(path, found.values())
    return condition, {name: messages.get(topic, []) if topic is not None else []
                       for name, topic in found.items()}


class _reader:
    """A rosbags Reader whose failures are :class:`BagError` naming the bag."""

    def __init__(self, path: FilePath) -> None:
        self.path = pathlib.Path(path)
        try:
            is_bag = (self.path / 'metadata.yaml').is_file()
        except OSError as error:          # a folder this user may not read, say
            raise BagError(f'{self.path}: cannot read the bag: {error.strerror}') from error
        if not is_bag:
            hint = (f' (an interrupted recording: run pm-muscle recover {self.path})'
                    if partial_path(self.path).is_dir() else '')
            raise BagError(f'{self.path}: not a rosbag2 bag{hint}')
        from rosbags.rosbag2 import Reader
        try:
            self._reader = Reader(self.path)
            self._reader.open()
        except Exception as error:   # rosbags raises its own types for corrupt storage
            raise BagError(f'{self.path}: cannot read the bag: {error}') from error

    def __enter__(self) -> Any:
        return self._reader

    def __exit__(self, kind: object, error: Optional[BaseException], trace: object) -> None:
        self._reader.close()
        if error is not None and not isinstance(error, BagError):
            raise BagError(f'{self.path}: cannot read the bag: {error}') from error


def describe(path: FilePath) -> str:
    """Return a one-line summary of a bag (messages per topic, duration)."""
    _, topics = read_bag(path)
    counts = ', '.join(f'{t}: {len(v)}' for t, v in topics.items())
    stamps = [t for v in topics.values() for t, _ in v]
    span = (max(stamps) - min(stamps)) / NS_PER_S if stamps else math.nan
    return f'{os.fspath(path)}: {counts}; {span:.2f} s'


def message_count(path: FilePath, topic: str) -> int:
    """Return the number of ``topic`` messages in the bag at ``path`` (-1 if unreadable)."""
    from rosbags.rosbag2 import Reader
    try:
        with Reader(pathlib.Path(path)) as reader:
            return int(sum(c.msgcount for c in reader.connections if c.topic == topic))
    except Exception:   # rosbags raises its own types for corrupt storage
        return -1
