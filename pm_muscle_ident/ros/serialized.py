"""A message published as its serialized bytes, the fields that change patched in place.

rclpy converts a message to C and serializes it on every publish.  A message that a node
publishes every period with the same strings and sequence lengths differs from one period to
the next only in a few numbers at fixed places of its CDR bytes, so :class:`PatchedMessage`
serializes it once, finds where each named field lies (by serializing it with two probe
values and comparing) and then writes the new numbers there; ``Publisher.publish`` takes the
bytes as they are.  Subscribers receive exactly what rclpy would have serialized (tested
against ``serialize_message``).
"""

import re
import struct

from rclpy.serialization import serialize_message

_FORMATS = {'int8': 'b', 'uint8': 'B', 'int16': 'h', 'uint16': 'H', 'int32': 'i',
            'uint32': 'I', 'int64': 'q', 'uint64': 'Q', 'float': 'f', 'double': 'd'}
_PATH = re.compile(r'^([a-z_][a-z0-9_]*)(?:\[(\d+)\])?$')


class PatchedMessage:
    """Serialized bytes of ``message`` with the numeric ``fields`` settable by :meth:`pack`.

    ``fields`` are paths into the message, such as ``'header.stamp.sec'`` or
    ``'position[0]'`` (a numeric field, or an element of a numeric sequence).  Everything else
    in the message is published as it was when this object was made.
    """

    def __init__(self, message, fields):
        """Serialize ``message`` and locate ``fields`` in its bytes (ValueError if one is not)."""
        self.message_type = type(message)
        self._bytes = bytearray(serialize_message(message))
        byte_order = {b'\x00\x01': '<', b'\x00\x00': '>'}.get(bytes(self._bytes[:2]))
        if byte_order is None:
            raise ValueError(f'unknown CDR encapsulation {bytes(self._bytes[:2])!r}')
        self._fields = []
        for path in fields:
            parent, name, index, kind = _resolve(message, path)
            packer = struct.Struct(byte_order + _FORMATS[kind])
            original = _get(parent, name, index)
            self._fields.append((self._locate(message, parent, name, index, packer, path),
                                 packer))
            _set(parent, name, index, original)

    def _locate(self, message, parent, name, index, packer, path):
        probes = (1, 2) if packer.format[-1] not in 'fd' else (1.0 / 3.0, -2.0 / 7.0)
        images = []
        for probe in probes:
            _set(parent, name, index, type(probes[0])(probe))
            images.append(serialize_message(message))
        first, second = images
        if len(first) != len(self._bytes) or len(second) != len(self._bytes):
            raise ValueError(f'{path}: changing it changes the message size')
        differing = [i for i, (a, b) in enumerate(zip(first, second)) if a != b]
        if not differing:
            raise ValueError(f'{path}: not found in the serialized message')
        for offset in range(max(0, differing[-1] - packer.size + 1), differing[0] + 1):
            trial = bytearray(second)
            packer.pack_into(trial, offset, probes[0])
            if trial == first:
                return offset
        raise ValueError(f'{path}: not found in the serialized message')

    def pack(self, *values):
        """Return the message's bytes with the fields set to ``values``, in their order.

        Raises struct.error for a value that the field's type cannot hold.
        """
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
