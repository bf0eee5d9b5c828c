"""Messages published as patched bytes are the bytes rclpy serializes for the same values."""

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
        assert data == serialize_message(message)
        back = deserialize_message(data, JointState)
        assert (back.header.stamp.sec, back.header.stamp.nanosec, back.position[0],
                back.velocity[0], back.effort[0]) == values
        assert back.header.frame_id == frame_id and back.name == ['pm_muscle']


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
