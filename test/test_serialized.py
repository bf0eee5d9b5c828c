"""Messages published as patched bytes are the messages rclpy serializes for the same values."""

import random
import struct

import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import FluidPressure, JointState

from pm_muscle_ident.ros.serialized import PatchedMessage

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
    monkeypatch.setattr('pm_muscle_ident.ros.serialized.serialize_message', noisy_serialize)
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
