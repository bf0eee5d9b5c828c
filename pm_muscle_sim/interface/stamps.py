"""Header stamps of messages, as integer nanoseconds or seconds (no ROS).

One place for the arithmetic, for rclpy messages, rosbags messages and serialized (CDR) bytes
alike: the recorders take messages serialized, as rosbag2 does, and never deserialize them.
"""

import struct
from typing import Any, Optional, Union

Bytes = Union[bytes, bytearray, memoryview]
"""What a serialized message arrives as."""

NS_PER_S = 1_000_000_000


def time_ns(stamp: Any) -> int:
    """Return a builtin_interfaces/Time (a rosbags or rclpy message) in integer ns."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def stamp_ns(message: Any) -> int:
    """Return the header stamp of ``message`` (a rosbags or rclpy message) in integer ns."""
    return time_ns(message.header.stamp)


def stamp_seconds(message: Any) -> float:
    """Return the header stamp of ``message`` in seconds."""
    return stamp_ns(message) / NS_PER_S


_CDR_BYTE_ORDERS: dict[bytes, str] = {b'\x00\x01': '<', b'\x00\x00': '>'}


def cdr_byte_order(data: Bytes) -> Optional[str]:
    """Return the struct byte order ('<' or '>') of XCDR1 plain CDR bytes, or None.

    The first two bytes of a serialized message are its encapsulation: 0x0001 little endian,
    0x0000 big endian; anything else (XCDR2, a parameter list) is not plain CDR.
    """
    return _CDR_BYTE_ORDERS.get(bytes(data[:2]))


def serialized_stamp_ns(data: Bytes) -> int:
    """Return the header stamp [ns] of a serialized (CDR) message that starts with a Header."""
    order = cdr_byte_order(data)
    if len(data) < 12 or order is None:
        raise ValueError('not a CDR-serialized message with a header')
    sec, nanosec = struct.unpack_from(order + 'iI', data, 4)
    return int(sec) * NS_PER_S + int(nanosec)
