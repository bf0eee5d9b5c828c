"""The serialized messages of some topics of a rosbag2 MCAP bag, in one pass (no ROS).

``rosbags`` hands out a bag's messages one at a time through generators, sorted across
chunks, which on a long record (a 30-minute bag at 100 Hz holds 360,000 messages) was most
of the time ``pm-muscle fit`` spent (benchmarks/RESULTS.md).  A fit needs only the bytes and the
receive time of the messages of two topics, so this module scans the MCAP files of the bag
itself: channel records name the topics, chunk records (uncompressed, lz4 or zstd) hold the
message records, and the message index records after each chunk give the offsets of its
messages by channel, so that a chunk's messages of a topic are cut out at once (numpy)
instead of walked one record at a time.  A file without a summary, or a chunk without its
indexes, is walked record by record.  Bags it does not read (other storage, rosbag2's own
file or message compression) are left to ``rosbags``; :func:`scan` returns None for them.
"""

import pathlib
import struct
from typing import Iterable, Iterator, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt
import yaml

from pm_muscle_control.files.yaml_file import FilePath

MAGIC = b'\x89MCAP0\r\n'
Collected = tuple[list[int], list[bytes]]
"""A topic's messages as they are collected: (log times [ns], message bytes)."""
Serialized = dict[str, tuple[npt.NDArray[np.int64], list[bytes]]]
"""{topic: (log times [ns], [message bytes])}: the serialized messages of a bag."""
Buffer = Union[bytes, memoryview]
Found = dict[str, Collected]
"""The topics wanted, by name, and what is collected of each."""
Channels = dict[int, Collected]
"""The wanted topics' channels, by id, and what is collected of each."""

_OPCODE_SIZE = struct.Struct('<BQ')
_CHANNEL = struct.Struct('<HHI')               # id, schema id, topic length
_MESSAGE = struct.Struct('<HIQQ')              # channel, sequence, log time, publish time
_CHUNK = struct.Struct('<QQQI')                # start, end, uncompressed size, crc
_LENGTH = struct.Struct('<I')
_SIZE = struct.Struct('<Q')
_CHANNEL_RECORD, _MESSAGE_RECORD, _CHUNK_RECORD, _DATA_END = 0x04, 0x05, 0x06, 0x0F
_FOOTER, _MESSAGE_INDEX = 0x02, 0x07
_FOOTER_SIZE = 9 + 20                          # opcode, length; summary start and offset, crc
_MESSAGE_HEADER = 22                           # channel, sequence, log time, publish time


class McapError(ValueError):
    """An MCAP file that cannot be read, with the reason."""


def mcap_files(path: FilePath) -> Optional[list[pathlib.Path]]:
    """Return the MCAP files of the bag folder ``path``, or None if it is not such a bag.

    None for another storage plugin or for rosbag2's own compression of files or messages.
    """
    return storage_files(path, 'mcap')


def storage_files(path: FilePath, storage: str) -> Optional[list[pathlib.Path]]:
    """Return the files of the bag folder ``path`` if its storage is ``storage``, else None.

    None too for rosbag2's own compression of files or messages, which only ``rosbags`` reads.
    """
    try:
        document = yaml.safe_load((pathlib.Path(path) / 'metadata.yaml').read_text())
        information = document['rosbag2_bagfile_information']
        mode = str(information.get('compression_mode', '') or '').lower()
        names = information['relative_file_paths']
    except (OSError, yaml.YAMLError, KeyError, TypeError, AttributeError):
        return None
    if (information.get('storage_identifier') != storage or mode not in ('', 'none')
            or not isinstance(names, list)):
        return None
    return [pathlib.Path(path) / pathlib.PurePath(str(name)).name for name in names]


def scan(path: FilePath, topics: Iterable[str]) -> Optional[Serialized]:
    """Return {topic: (log times [ns], [message bytes])} of ``topics`` in the bag ``path``.

    Each topic's messages in the order they were written (the files' record order): a reader
    that sorted them by log time would hide a stamp source that stepped back in a bag logged
    at its stamps.  Returns None for a bag this module does not read (see the module's
    docstring); raises :class:`McapError` for a damaged file.
    """
    files = mcap_files(path)
    if files is None:
        return None
    found: Found = {topic: ([], []) for topic in topics}
    for file in files:
        _scan_file(file, found)
    return {topic: (np.array(times, dtype=np.int64), messages)
            for topic, (times, messages) in found.items()}


def _scan_file(file: pathlib.Path, found: Found) -> None:
    try:
        data = file.read_bytes()
    except OSError as error:
        raise McapError(f'{file}: {error.strerror}') from error
    if data[:8] != MAGIC or data[-8:] != MAGIC or len(data) < 16 + _FOOTER_SIZE:
        raise McapError(f'{file}: not an MCAP file (its magic bytes are missing)')
    view = memoryview(data)
    channels: Channels = {}
    footer = len(data) - 8 - _FOOTER_SIZE
    summary = _summary_start(view, footer)
    if summary:
        _scan_records(view, summary, footer, found, channels, file)
    _scan_data(view, 8, summary or footer, found, channels, file, indexed=bool(summary))


def _summary_start(view: memoryview, footer: int) -> int:
    """Return where the summary section starts (its channels), or 0 if the file has none."""
    opcode, size = _OPCODE_SIZE.unpack_from(view, footer)
    if opcode != _FOOTER or size != _FOOTER_SIZE - 9:
        return 0
    start, = _SIZE.unpack_from(view, footer + 9)
    return int(start) if 8 < start < footer else 0


def _records(data: Buffer, position: int, end: int,
             file: pathlib.Path) -> Iterator[tuple[int, int, int]]:
    """Yield (opcode, body start, record end) for each record in data[position:end]."""
    while position < end:
        opcode, size = _OPCODE_SIZE.unpack_from(data, position)
        body = position + 9
        position = body + size
        if position > end:
            raise McapError(f'{file}: a record runs past the end of its data')
        yield opcode, body, position


def _scan_data(view: memoryview, position: int, end: int, found: Found, channels: Channels,
               file: pathlib.Path, indexed: bool) -> None:
    """Collect the messages of ``found``'s topics in the data section, chunk by chunk.

    With ``indexed`` (the channels are known from the summary), a chunk followed by its
    message index records is cut by them; otherwise its records are walked.
    """
    chunk: Optional[bytes] = None
    offsets: Optional[dict[int, npt.NDArray[np.uint64]]] = {}

    def finish() -> None:
        if chunk is None:
            return
        if indexed and offsets is not None:
            _cut_chunk(chunk, offsets, found, channels, file)
        else:
            _scan_records(memoryview(chunk), 0, len(chunk), found, channels, file)
    try:
        for opcode, body, position in _records(view, position, end, file):
            if opcode == _MESSAGE_INDEX and chunk is not None:
                channel, = struct.unpack_from('<H', view, body)
                if offsets is None:
                    offsets = {}
                if channel in channels:
                    length, = _LENGTH.unpack_from(view, body + 2)
                    pairs = np.frombuffer(view[body + 6:body + 6 + length], dtype='<u8')
                    offsets[channel] = pairs[1::2]
                continue
            finish()
            chunk, offsets = None, None
            if opcode == _CHUNK_RECORD:
                chunk = _decompressed_chunk(view, body, position, file)
            elif opcode in (_MESSAGE_RECORD, _CHANNEL_RECORD):
                _scan_records(view, body - 9, position, found, channels, file)
            elif opcode == _DATA_END:
                break
        finish()
    except struct.error as error:
        raise McapError(f'{file}: a record is cut short: {error}') from None


def _cut_chunk(chunk: bytes, offsets: Mapping[int, npt.NDArray[np.uint64]], found: Found,
               channels: Channels, file: pathlib.Path) -> None:
    """Cut the messages at ``offsets`` ({channel: record offsets}) out of a chunk's records."""
    records = np.frombuffer(chunk, dtype=np.uint8)
    for channel, listed_at in offsets.items():
        where = np.sort(listed_at.astype(np.int64))       # file order within the chunk
        if where.size == 0:
            continue
        if where[-1] + 9 + _MESSAGE_HEADER > records.size:
            raise McapError(f'{file}: a message index points past its chunk')
        header = records[where[:, None] + np.arange(9 + _MESSAGE_HEADER)]
        sizes = header[:, 1:9].copy().view('<u8').ravel().astype(np.int64)
        listed = header[:, 9:11].copy().view('<u2').ravel()
        if np.any(header[:, 0] != _MESSAGE_RECORD) or np.any(listed != channel) or \
                np.any(where + 9 + sizes > records.size):
            raise McapError(f'{file}: a message index does not match its chunk')
        times, messages = channels[channel]
        times.extend(header[:, 15:23].copy().view('<u8').ravel().tolist())
        starts = (where + 9 + _MESSAGE_HEADER).tolist()
        ends = (where + 9 + sizes).tolist()
        messages.extend(chunk[start:stop] for start, stop in zip(starts, ends))


def _scan_records(data: Buffer, position: int, end: int, found: Found, channels: Channels,
                  file: pathlib.Path) -> None:
    """Collect the messages of ``found``'s topics in the records of data[position:end]."""
    try:
        for opcode, body, position in _records(data, position, end, file):
            if opcode == _MESSAGE_RECORD:
                channel, _, log_time, _ = _MESSAGE.unpack_from(data, body)
                wanted = channels.get(channel)
                if wanted is not None:
                    wanted[0].append(log_time)
                    wanted[1].append(bytes(data[body + _MESSAGE_HEADER:position]))
            elif opcode == _CHANNEL_RECORD:
                channel, _, length = _CHANNEL.unpack_from(data, body)
                topic = bytes(data[body + 8:body + 8 + length]).decode('utf-8', 'replace')
                if topic in found:
                    channels[channel] = found[topic]
            elif opcode == _DATA_END:
                return
    except struct.error as error:
        raise McapError(f'{file}: a record is cut short: {error}') from None


def _decompressed_chunk(data: memoryview, body: int, end: int, file: pathlib.Path) -> bytes:
    """Return the records of the chunk record at data[body:end], decompressed (bytes)."""
    _, _, uncompressed_size, crc = _CHUNK.unpack_from(data, body)
    offset = body + _CHUNK.size
    length, = _LENGTH.unpack_from(data, offset)
    compression = bytes(data[offset + 4:offset + 4 + length]).decode('ascii', 'replace')
    offset += 4 + length
    compressed_size, = _SIZE.unpack_from(data, offset)
    offset += 8
    if offset + compressed_size > end:
        raise McapError(f'{file}: a chunk runs past its record')
    from rosbags.rosbag2.storage_mcap import decompress   # with lz4 and zstd: on first use
    try:
        return bytes(decompress(bytes(data[offset:offset + compressed_size]), compression,
                                uncompressed_size, crc))
    except Exception as error:      # rosbags raises its own type; lz4 and zstd theirs
        raise McapError(f'{file}: a chunk cannot be read: {error}') from None
