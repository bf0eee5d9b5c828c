"""Messages as their serialized bytes: published with numbers patched in, read without rclpy.

rclpy converts a message to C and serializes it on every publish.  A message that a node
publishes every period with the same strings and sequence lengths differs from one period to
the next only in a few numbers at fixed places of its CDR bytes, so :class:`PatchedMessage`
serializes it once, finds where each named field lies (by serializing it with two probe
values and comparing) and then writes the new numbers there; ``Publisher.publish`` takes the
bytes as they are.  Subscribers receive the message that rclpy would have serialized, byte
for byte but for the alignment padding, which rclpy leaves uninitialized too (tested against
``serialize_message``).

The other way, taking a message into Python costs rclpy more than the rest of a control
period's work: a node that needs a few numbers of each
measurement subscribes with ``raw=True`` and reads them from the bytes
(:class:`JointStateReader`, :func:`read_float64`, on :mod:`pm_muscle_sim.interface.cdr`).
Bytes in an encapsulation other than XCDR1's plain CDR are handed to rclpy's
deserialization, so nothing an rmw sends is refused that rclpy would take.
"""

import collections
import re
import struct

from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from pm_muscle_sim.interface import cdr
from pm_muscle_sim.interface.stamps import cdr_byte_order

_FORMATS = {'int8': 'b', 'uint8': 'B', 'int16': 'h', 'uint16': 'H', 'int32': 'i',
            'uint32': 'I', 'int64': 'q', 'uint64': 'Q', 'float': 'f', 'double': 'd'}
# Two values per field kind that no padding or neighbouring field is likely to hold.
_PROBES = {'b': (0x5A, 0x3C), 'B': (0x5A, 0x3C), 'h': (0x5A3C, 0x3C5A), 'H': (0x5A3C, 0x3C5A),
           'i': (0x5A3C1B2D, 0x3C5A2D1B), 'I': (0x5A3C1B2D, 0x3C5A2D1B),
           'q': (0x5A3C1B2D4E6F7081, 0x3C5A2D1B6F4E8170),
           'Q': (0x5A3C1B2D4E6F7081, 0x3C5A2D1B6F4E8170),
           'f': (1.0 / 3.0, -2.0 / 7.0), 'd': (1.0 / 3.0, -2.0 / 7.0)}
_PATH = re.compile(r'^([a-z_][a-z0-9_]*)(?:\[(\d+)\])?$')


class PatchedMessage:
    """Serialized bytes of ``message`` with the numeric ``fields`` settable by :meth:`pack`.

    ``fields`` are paths into the message, such as ``'header.stamp.sec'`` or
    ``'position[0]'`` (a numeric field, or an element of a numeric sequence).  Everything else
    in the message is published as it was when this object was made.
    """

    def __init__(self, message, fields):
        """Serialize ``message`` and locate ``fields`` in its bytes (ValueError if one is not)."""
        self._bytes = bytearray(serialize_message(message))
        byte_order = cdr_byte_order(self._bytes)
        if byte_order is None:
            raise ValueError(f'unknown CDR encapsulation {bytes(self._bytes[:2])!r}')
        self._fields = []
        for path in fields:
            parent, name, index, kind = _resolve(message, path)
            packer = struct.Struct(byte_order + _FORMATS[kind])
            original = _get(parent, name, index)
            try:
                offset = self._locate(message, parent, name, index, packer, path, original)
            finally:
                _set(parent, name, index, original)
            self._fields.append((offset, packer))

    def _locate(self, message, parent, name, index, packer, path, original):
        # rclpy leaves the CDR's alignment padding uninitialized, so two serializations may
        # differ there too: the field is where both probes, and the original value in the
        # template, are found at the same offset, and nowhere else.
        probes = _PROBES[packer.format[-1]]
        images = []
        for probe in probes:
            _set(parent, name, index, probe)
            images.append(serialize_message(message))
        if any(len(image) != len(self._bytes) for image in images):
            raise ValueError(f'{path}: changing it changes the message size')
        wanted = [(image, packer.pack(value)) for image, value
                  in zip((*images, bytes(self._bytes)), (*probes, original))]
        found = [offset for offset in range(4, len(self._bytes) - packer.size + 1)
                 if all(image[offset:offset + packer.size] == packed
                        for image, packed in wanted)]
        if len(found) != 1:
            raise ValueError(f'{path}: not found in the serialized message')
        return found[0]

    def pack(self, *values: float) -> bytes:
        """Return the message's bytes with the fields set to ``values``, in their order.

        Raises struct.error for a value that the field's type cannot hold, TypeError for a
        number of values other than the fields'.
        """
        if len(values) != len(self._fields):
            raise TypeError(f'{len(self._fields)} values expected, got {len(values)}')
        buffer = self._bytes
        for (offset, packer), value in zip(self._fields, values):
            packer.pack_into(buffer, offset, value)
        return bytes(buffer)


def _resolve(message, path):
    parts = path.split('.')
    parent = message
    for part in parts[:-1]:
        parent = getattr(parent, part)
    match = _PATH.match(parts[-1])
    if match is None:
        raise ValueError(f'{path}: not a field path')
    name, index = match.group(1), match.group(2)
    types = parent.get_fields_and_field_types()
    if name not in types:
        raise ValueError(f'{path}: {type(parent).__name__} has no field {name}')
    kind = types[name]
    if index is not None:
        kind = re.sub(r'^sequence<([a-z0-9]+)(?:, \d+)?>$|^([a-z0-9]+)\[\d+\]$',
                      lambda m: m.group(1) or m.group(2), kind)
        index = int(index)
        if index >= len(getattr(parent, name)):
            raise ValueError(f'{path}: the sequence has {len(getattr(parent, name))} elements')
    if kind not in _FORMATS:
        raise ValueError(f'{path}: not a numeric field ({types[name]})')
    return parent, name, index, kind


def _get(parent, name, index):
    value = getattr(parent, name)
    return value if index is None else value[index]


def _set(parent, name, index, value):
    if index is None:
        setattr(parent, name, value)
    else:
        getattr(parent, name)[index] = value


JointStateReading = collections.namedtuple('JointStateReading', 'sec nanosec position')
"""What a controller needs of a sensor_msgs/JointState: its header stamp and positions."""


class JointStateReader:
    """Read serialized sensor_msgs/JointState messages of one publisher, as a subscriber does.

    The bytes are read as :class:`pm_muscle_sim.interface.cdr.JointStateReader` reads them
    (the layout of the last message kept), or deserialized by rclpy if they are not plain CDR.
    """

    def __init__(self):
        """Start with no layout."""
        self._read = cdr.JointStateReader()

    def __call__(self, data):
        """Return the :data:`JointStateReading` of ``data``.

        Raises ValueError if ``data`` is not a JointState whose strings and sequences up to its
        positions fit in it (the velocities and efforts after them are not read).
        """
        reading = self._read(data)
        if reading is None:
            message = _deserialize(data, JointState)
            stamp = message.header.stamp
            return JointStateReading(stamp.sec, stamp.nanosec, tuple(message.position))
        return JointStateReading(*reading)


def read_joint_state(data: bytes) -> JointStateReading:
    """Return the :data:`JointStateReading` of one serialized sensor_msgs/JointState.

    ValueError as :class:`JointStateReader`; a subscriber reads with one of those instead.
    """
    return JointStateReader()(data)


def read_float64(data: bytes) -> float:
    """Return the value of a serialized std_msgs/Float64 (ValueError if it is not one)."""
    value = cdr.float64(data)
    return _deserialize(data, Float64).data if value is None else value


def _deserialize(data, message_type):
    try:
        return deserialize_message(bytes(data), message_type)
    except Exception as error:      # rclpy raises its own error types for bad bytes
        raise ValueError(f'not a serialized {message_type.__name__}: {error}') from None
