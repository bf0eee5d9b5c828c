"""The few numbers of a serialized JointState or Float64, read from its CDR bytes (no ROS).

Taking a message into Python costs more than reading the numbers a node or a fit needs from
its bytes: a controller reads each measurement this way (:mod:`pm_muscle_sim.ros.serialized`
falls back to rclpy for encapsulations other than plain CDR), and ``pm-muscle fit`` reads
the messages of a bag (rosbag2 stores them serialized).  The functions return None for bytes
that are not XCDR1 plain CDR, which the caller deserializes instead.
"""

import struct
from typing import Literal, Optional, overload, Union

from pm_muscle_sim.interface.stamps import Bytes, cdr_byte_order

JointStateNumbers = tuple[int, int, tuple[float, ...]]
"""(sec, nanosec, positions) of a JointState."""
NamedJointState = tuple[int, int, tuple[float, ...], tuple[str, ...]]
"""(sec, nanosec, positions, joint names) of a JointState."""
Layout = tuple[str, int, int, tuple[str, ...]]
"""(byte order, offset of the positions, their count, joint names) of a JointState."""

_LENGTH = {order: struct.Struct(order + 'I') for order in '<>'}
_STAMP = {order: struct.Struct(order + 'iI') for order in '<>'}
_DOUBLE = {order: struct.Struct(order + 'd') for order in '<>'}


@overload
def joint_state(data: Bytes, names: Literal[False] = False) -> Optional[JointStateNumbers]:
    ...


@overload
def joint_state(data: Bytes, names: Literal[True]) -> Optional[NamedJointState]:
    ...


def joint_state(data: Bytes, names: bool = False) -> Optional[
        Union[JointStateNumbers, NamedJointState]]:
    """Return (sec, nanosec, positions[, names]) of a serialized sensor_msgs/JointState.

    With ``names`` the joint names come last, as a tuple of str.  Returns None for bytes
    other than plain CDR; raises ValueError if ``data`` is not a JointState whose strings
    and sequences up to its positions fit in it (the velocities and efforts are not read).
    """
    found = joint_state_layout(data, names)
    if found is None:
        return None
    order, start, count, joints = found
    sec, nanosec = _STAMP[order].unpack_from(data, 4)
    position = struct.unpack_from(f'{order}{count}d', data, start)
    return (sec, nanosec, position, joints) if names else (sec, nanosec, position)


class JointStateReader:
    """:func:`joint_state` for the messages of one publisher, read at a fraction of its cost.

    A publisher's messages share their layout: the bytes from the header's frame id to the
    positions are the same in each.  The reader keeps the last message's layout and reads a
    message whose bytes there are the same without parsing its strings again; any other
    message is parsed, and its layout kept.
    """

    def __init__(self) -> None:
        """Start with no layout."""
        self._layout: Optional[tuple[bytes, bytes, int, struct.Struct, struct.Struct]] = None

    def __call__(self, data: Bytes) -> Optional[JointStateNumbers]:
        """Return (sec, nanosec, positions) of ``data``, or None; as :func:`joint_state`."""
        layout = self._layout
        if layout is not None:
            head, middle, start, stamp, positions = layout
            if (data[:4] == head and data[12:start] == middle
                    and len(data) >= start + positions.size):
                return (*stamp.unpack_from(data, 4), positions.unpack_from(data, start))
        found = joint_state_layout(data, names=False)
        if found is None:
            return None
        order, start, count, _ = found
        positions = struct.Struct(f'{order}{count}d')
        self._layout = (bytes(data[:4]), bytes(data[12:start]), start, _STAMP[order],
                        positions)
        return (*_STAMP[order].unpack_from(data, 4), positions.unpack_from(data, start))


def joint_state_layout(data: Bytes, names: bool = True) -> Optional[Layout]:
    """Return (byte order, offset of the positions, their count, joint names) of a JointState.

    The header stamp is at offset 4 (int32 sec, uint32 nanosec).  Messages with the same
    frame id and joints share this layout, so a column of many can be read at once.
    Returns None for bytes other than plain CDR; ValueError as :func:`joint_state`.
    """
    order = cdr_byte_order(data)
    if order is None:
        return None
    try:
        length = _LENGTH[order]
        # Every length and count is a 4-byte integer: aligned to 4 after each string.
        offset = _aligned(_skip_string(data, 12, length)[0], 4)          # past frame_id
        count, = length.unpack_from(data, offset)
        if count > len(data) // 4:
            raise ValueError(f'{count} names cannot fit in {len(data)} bytes')
        offset += 4
        joints: list[str] = []
        for _ in range(count):
            end, text = _skip_string(data, offset, length)
            if names:
                joints.append(bytes(text).decode('utf-8', 'replace'))
            offset = _aligned(end, 4)
        count, = length.unpack_from(data, offset)
        start = _aligned(offset + 4, 8)
        if start + 8 * count > len(data):
            raise ValueError(f'{count} positions do not fit in {len(data)} bytes')
    except struct.error as error:
        raise ValueError(f'not a serialized JointState: {error}') from None
    return order, start, count, tuple(joints)


def header_frame_id(data: Bytes) -> Optional[str]:
    """Return the frame id of a serialized message that starts with a std_msgs/Header.

    None for bytes other than plain CDR; raises ValueError if the string does not fit.
    """
    order = cdr_byte_order(data)
    if order is None:
        return None
    try:
        return bytes(_skip_string(data, 12, _LENGTH[order])[1]).decode('utf-8', 'replace')
    except struct.error as error:
        raise ValueError(f'not a serialized message with a header: {error}') from None


def float64(data: Bytes) -> Optional[float]:
    """Return the value of a serialized std_msgs/Float64, None for bytes other than plain CDR.

    Raises ValueError if ``data`` is too short to hold one.
    """
    order = cdr_byte_order(data)
    if order is None:
        return None
    try:
        return float(_DOUBLE[order].unpack_from(data, 4)[0])
    except struct.error as error:
        raise ValueError(f'not a serialized Float64: {error}') from None


def _aligned(offset: int, size: int) -> int:
    # CDR aligns every primitive to its size, counted from the end of the 4-byte
    # encapsulation header.
    return offset + (-(offset - 4) % size)


def _skip_string(data: Bytes, offset: int, length: struct.Struct) -> tuple[int, memoryview]:
    """Return the end of the CDR string at ``offset`` and its bytes (without the NUL)."""
    size, = length.unpack_from(data, offset)
    end = offset + 4 + size
    if end > len(data):
        raise ValueError(f'a string of {size} bytes does not fit in {len(data)} bytes')
    return end, memoryview(data)[offset + 4:max(offset + 4, end - 1)]
