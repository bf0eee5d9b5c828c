"""A node that answers every measurement with a valve command: an open-loop or test driver.

It subscribes ``muscle_state`` (reliably: in lockstep every measurement must be answered) and
publishes ``valve_voltage`` computed by a function of the measurement's time stamp and
contraction.  With the simulator in lockstep this closes the loop one period at a time.
"""

from typing import Optional

from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from pm_muscle_sim.interface.stamps import NS_PER_S
from pm_muscle_sim.ros import topics
from pm_muscle_sim.ros.serialized import JointStateReader, PatchedMessage


class ValveDriver(Node):
    """Publish ``command(t, y)`` on ``valve_voltage`` for every ``muscle_state`` (t, y).

    ``t`` is the measurement's stamp in seconds, ``y`` its contraction [m].  Every answered
    sample is kept in :attr:`samples` as (t, y, command).
    """

    def __init__(self, command, node_name='pm_muscle_valve_driver', **kwargs):
        """Create the driver; ``command`` maps (t [s], y [m]) to a voltage [V]."""
        # An internal node: no parameter services to wait on in every spin.
        super().__init__(node_name, start_parameter_services=False, **kwargs)
        self._command = command
        self.samples = []
        self._publisher = self.create_publisher(Float64, topics.VALVE_VOLTAGE,
                                                topics.COMMAND_QOS)
        # Both ways as bytes (serialized.py): rclpy's conversions cost more than the answer.
        self._message = PatchedMessage(Float64(), ('data',))
        self._read_state = JointStateReader()
        self.create_subscription(JointState, topics.MUSCLE_STATE, self._on_state,
                                 topics.MEASUREMENT_PUBLISHER_QOS, raw=True)

    @property
    def last_time(self) -> Optional[float]:
        """Stamp [s] of the last answered measurement, or None."""
        return self.samples[-1][0] if self.samples else None

    def _on_state(self, data):
        reading = self._read_state(data)
        t = (reading.sec * NS_PER_S + reading.nanosec) / NS_PER_S
        y = reading.position[0]
        voltage = float(self._command(t, y))
        self.samples.append((t, y, voltage))
        self._publisher.publish(self._message.pack(voltage))
