"""Messages published as patched bytes are the messages rclpy serializes for the same values."""

import math
import random
import struct

import numpy as np

import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import get_typestore, Stores
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

from pm_muscle_sim.interface import cdr
from pm_muscle_sim.ros.serialized import (JointStateReader, PatchedMessage, read_float64,
                                          read_joint_state)

STATE_FIELDS = ('header.stamp.sec', 'header.stamp.nanosec', 'position[0]', 'velocity[0]',
                'effort[0]')


def joint_state(frame_id='pm_muscle', name='pm_muscle'):
    message = JointState(name=[name], position=[0.0], velocity=[0.0], effort=[0.0])
    message.header.frame_id = frame_id
    return message


@pytest.mark.parametrize('frame_id', ['', 'a', 'pm_muscle', 'rig1/pm_muscle_frame'])
def test_a_patched_joint_state_is_what_rclpy_serializes(frame_id):
    # Frame ids of every length mod 4: the doubles' alignment padding moves with them.
    message = joint_state(frame_id)
    patched = PatchedMessage(message, STATE_FIELDS)
    chooser = random.Random(frame_id)
    for _ in range(200):
        values = (chooser.randint(-2 ** 31, 2 ** 31 - 1), chooser.randint(0, 2 ** 32 - 1),
                  chooser.uniform(-1.0, 1.0), chooser.gauss(0.0, 1e3), chooser.uniform(0, 1e4))
        message.header.stamp.sec, message.header.stamp.nanosec = values[:2]
        message.position[0], message.velocity[0], message.effort[0] = values[2:]
        data = patched.pack(*values)
        # Equal but for the alignment padding, which rclpy leaves uninitialized.
        assert len(data) == len(serialize_message(message))
        back = deserialize_message(data, JointState)
        assert back == message
        assert (back.header.stamp.sec, back.header.stamp.nanosec, back.position[0],
                back.velocity[0], back.effort[0]) == values
        assert back.header.frame_id == frame_id and back.name == ['pm_muscle']


def padding(data, message_type):
    """Return the byte positions of ``data`` that its deserialization does not read."""
    reference = deserialize_message(data, message_type)
    unread = []
    for position in range(4, len(data)):
        changed = bytearray(data)
        changed[position] ^= 0xA5
        try:
            if deserialize_message(bytes(changed), message_type) == reference:
                unread.append(position)
        except Exception:       # a length or a string broken: read, not padding
            pass
    return unread


def test_uninitialized_padding_does_not_mislead_the_probes(monkeypatch):
    # As rclpy may: every serialization with other bytes in the padding (seen in CI).
    message = joint_state('rig1/pm_muscle_frame')
    unread = padding(serialize_message(message), JointState)
    assert unread      # this frame id and name leave padding before the sequences
    chooser = random.Random(1)

    def noisy_serialize(msg):
        data = bytearray(serialize_message(msg))
        for position in unread:
            data[position] = chooser.randrange(256)
        return bytes(data)
    monkeypatch.setattr('pm_muscle_sim.ros.serialized.serialize_message', noisy_serialize)
    patched = PatchedMessage(message, STATE_FIELDS)
    back = deserialize_message(patched.pack(5, 6, 0.25, -1.5, 300.0), JointState)
    assert (back.header.stamp.sec, back.header.stamp.nanosec, back.position[0],
            back.velocity[0], back.effort[0]) == (5, 6, 0.25, -1.5, 300.0)
    assert back.header.frame_id == 'rig1/pm_muscle_frame'


def test_pressure_and_clock():
    pressure = FluidPressure(fluid_pressure=1.0, variance=0.5)
    pressure.header.frame_id = 'f'
    patched = PatchedMessage(pressure, ('header.stamp.sec', 'header.stamp.nanosec',
                                        'fluid_pressure'))
    back = deserialize_message(patched.pack(7, 8, 4.5e5), FluidPressure)
    assert (back.header.stamp.sec, back.header.stamp.nanosec, back.fluid_pressure,
            back.variance) == (7, 8, 4.5e5, 0.5)
    clock = PatchedMessage(Clock(), ('clock.sec', 'clock.nanosec'))
    back = deserialize_message(clock.pack(3, 999_999_999), Clock)
    assert (back.clock.sec, back.clock.nanosec) == (3, 999_999_999)
    # Making it leaves the message as it was.
    assert pressure.header.stamp.sec == 0 and pressure.fluid_pressure == 1.0


@pytest.mark.parametrize('fields, message', [
    (('header.frame_id',), 'not a numeric field'),
    (('header.stamp.seconds',), 'has no field seconds'),
    (('position[1]',), 'the sequence has 1 elements'),
    (('position[x]',), 'not a field path'),
])
def test_fields_that_cannot_be_patched_are_refused(fields, message):
    with pytest.raises(ValueError, match=message):
        PatchedMessage(joint_state(), fields)


def test_a_value_the_field_cannot_hold_is_an_error():
    patched = PatchedMessage(joint_state(), STATE_FIELDS)
    with pytest.raises(struct.error):
        patched.pack(2 ** 31, 0, 0.0, 0.0, 0.0)
    with pytest.raises(TypeError, match='5 values expected, got 4'):
        patched.pack(1, 0, 0.0, 0.0)


def test_joint_states_of_any_shape_are_read_as_rclpy_reads_them():
    # Another driver's muscle_state: any frame id, joint names and number of positions.
    chooser = random.Random(4)
    for _ in range(300):
        message = JointState(
            name=[''.join(chooser.choices('abc_/', k=chooser.randrange(12)))
                  for _ in range(chooser.randrange(4))],
            position=[chooser.uniform(-1, 1) for _ in range(chooser.randrange(4))],
            velocity=[chooser.uniform(-1, 1) for _ in range(chooser.randrange(3))])
        message.header.frame_id = 'x' * chooser.randrange(20)
        message.header.stamp.sec = chooser.randint(-2 ** 31, 2 ** 31 - 1)
        message.header.stamp.nanosec = chooser.randint(0, 999_999_999)
        reading = read_joint_state(serialize_message(message))
        assert reading == (message.header.stamp.sec, message.header.stamp.nanosec,
                           tuple(message.position))


def test_one_reader_reads_a_stream_whose_layout_changes_as_rclpy_reads_it():
    # A subscriber's reader keeps the last layout: messages of one publisher, then of others
    # (another frame id, more joints, more positions), a truncated one, and the first again.
    chooser = random.Random(5)
    read = JointStateReader()
    published = PatchedMessage(joint_state(), STATE_FIELDS)
    for _ in range(200):
        if chooser.random() < 0.6:
            data = published.pack(chooser.randint(0, 99), chooser.randint(0, 999_999_999),
                                  chooser.uniform(0.0, 0.03), 0.0, 0.0)
        else:
            data = serialize_message(JointState(
                name=['j'] * chooser.randrange(1, 3),
                position=[chooser.uniform(-1, 1) for _ in range(chooser.randrange(1, 3))]))
        if chooser.random() < 0.1:
            _, start, count, _ = cdr.joint_state_layout(data)
            with pytest.raises(ValueError):     # cut before its positions end
                read(data[:chooser.randrange(4, start + 8 * count)])
            continue
        message = deserialize_message(data, JointState)
        assert read(data) == (message.header.stamp.sec, message.header.stamp.nanosec,
                              tuple(message.position))


def test_big_endian_bytes_are_read_too():
    # rclpy writes little endian here; another machine's rmw may not.
    store = get_typestore(Stores.ROS2_JAZZY)
    joint_type = store.types['sensor_msgs/msg/JointState']
    header = store.types['std_msgs/msg/Header'](
        stamp=store.types['builtin_interfaces/msg/Time'](sec=12, nanosec=345), frame_id='rig')
    message = joint_type(header=header, name=['a', 'bc'], position=np.array([0.25, -0.5]),
                         velocity=np.array([], dtype=float), effort=np.array([], dtype=float))
    data = store.serialize_cdr(message, 'sensor_msgs/msg/JointState', little_endian=False)
    assert data[:2] == b'\x00\x00'
    assert read_joint_state(data) == (12, 345, (0.25, -0.5))
    value = store.serialize_cdr(store.types['std_msgs/msg/Float64'](data=7.5),
                                'std_msgs/msg/Float64', little_endian=False)
    assert read_float64(value) == 7.5


def test_floats_are_read_as_rclpy_reads_them():
    for value in (0.0, -3.25, 1e300, math.inf):
        assert read_float64(serialize_message(Float64(data=value))) == value
    assert math.isnan(read_float64(serialize_message(Float64(data=math.nan))))


@pytest.mark.parametrize('cut', [3, 8, 14, 30, 44, 51])   # the positions end at 52
def test_truncated_bytes_are_a_value_error(cut):
    data = serialize_message(JointState(name=['pm_muscle'], position=[0.1]))
    with pytest.raises(ValueError):
        read_joint_state(data[:cut])
    with pytest.raises(ValueError):
        read_float64(serialize_message(Float64(data=1.0))[:min(cut, 10)])


def test_a_length_beyond_the_bytes_is_a_value_error():
    data = bytearray(serialize_message(JointState(name=['pm_muscle'], position=[0.1])))
    struct.pack_into('<I', data, 12, 1_000_000)          # the frame id's length
    with pytest.raises(ValueError, match='does not fit'):
        read_joint_state(bytes(data))
    data = bytearray(serialize_message(JointState(position=[0.1])))
    struct.pack_into('<I', data, 24, 2 ** 31)            # the number of positions
    with pytest.raises(ValueError, match='do not fit'):
        read_joint_state(bytes(data))


def test_other_encapsulations_go_to_rclpy():
    data = bytearray(serialize_message(JointState(position=[0.1])))
    data[1] = 0x07            # XCDR2 little endian: not ours to parse, rclpy's
    data = bytes(data)
    message = deserialize_message(data, JointState)
    assert read_joint_state(data) == (message.header.stamp.sec, message.header.stamp.nanosec,
                                      tuple(message.position))
    assert read_float64(b'\x00\x07\x00\x00' + struct.pack('<d', 2.5)) == deserialize_message(
        b'\x00\x07\x00\x00' + struct.pack('<d', 2.5), Float64).data
