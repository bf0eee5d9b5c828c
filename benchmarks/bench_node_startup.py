"""Benchmark: each node executable from its start to its first published message (issue 33).

The benchmark's own process subscribes first; each executable is then started as
``ros2 run`` starts it (its console script, a process of its own) and timed from the start
to the first message this process receives from it: the interpreter, the imports, the node's
set-up and the discovery of its publisher by the subscriber.  The peers, in the same rounds:
``python -c pass`` (the interpreter alone) and a bare rclpy node that publishes one Float64
as soon as it exists (the same path with none of the package).  The controller and the
recorder answer measurements: a simulator runs beside them, started before.
"""

import os
import statistics
import subprocess
import sys
import time

from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64

from pm_muscle_ident.runtime import processes
from pm_muscle_ident.runtime.session import RosSession
from pm_muscle_sim.ros import topics

REPEATS = 7
BARE_PUBLISHER = """
import time, rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64
rclpy.init()
node = Node('bench_bare_publisher')
publisher = node.create_publisher(Float64, 'bare', QoSProfile(
    depth=10, reliability=ReliabilityPolicy.RELIABLE))
deadline = time.monotonic() + 30.0
while time.monotonic() < deadline:
    publisher.publish(Float64(data=1.0))
    time.sleep(0.01)
"""


class _FirstMessages(Node):
    """Notes the wall time of the first message on each watched topic since :meth:`arm`."""

    def __init__(self, **kwargs):
        super().__init__('bench_first_messages', start_parameter_services=False, **kwargs)
        self.first = {}
        self._armed = set()
        for topic, message_type in ((topics.MUSCLE_STATE, JointState),
                                    (topics.VALVE_VOLTAGE, Float64), ('bare', Float64)):
            self.create_subscription(message_type, topic, self._on(topic),
                                     topics.RECORDER_QOS, raw=True)

    def arm(self, topic):
        self.first.pop(topic, None)
        self._armed.add(topic)

    def _on(self, topic):
        def note(_):
            if topic in self._armed and topic not in self.first:
                self.first[topic] = time.monotonic()
        return note


def _first_message(session, watcher, topic, command):
    """Start ``command``; return the seconds to the first message on ``topic``, then stop it."""
    watcher.arm(topic)
    start = time.monotonic()
    process = subprocess.Popen(command, env=dict(os.environ), stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        session.spin_until(lambda: topic in watcher.first, 60.0, f'the first {topic}')
        return watcher.first[topic] - start
    finally:
        processes.stop_process(process)


def _interpreter():
    start = time.monotonic()
    subprocess.run([sys.executable, '-c', 'pass'], check=True)
    return time.monotonic() - start


def run():
    bin_dir = os.path.dirname(sys.executable)
    times = {'python -c pass (the peer)': [], 'bare rclpy node, first message (the peer)': [],
             'simulator: first muscle_state': [],
             'controller: first valve_voltage (a simulator running)': [],
             'ident_recorder: first valve_voltage (a simulator running)': []}
    with RosSession(events=True) as session:
        watcher = session.add_node(_FirstMessages)
        for _ in range(REPEATS):
            times['python -c pass (the peer)'].append(_interpreter())
            times['bare rclpy node, first message (the peer)'].append(_first_message(
                session, watcher, 'bare', [sys.executable, '-c', BARE_PUBLISHER]))
            times['simulator: first muscle_state'].append(_first_message(
                session, watcher, topics.MUSCLE_STATE, [os.path.join(bin_dir, 'simulator')]))
            simulator = subprocess.Popen([os.path.join(bin_dir, 'simulator')],
                                         env=dict(os.environ), stdout=subprocess.DEVNULL,
                                         stderr=subprocess.DEVNULL)
            try:
                session.spin_until(lambda: topics.MUSCLE_STATE in watcher.first, 60.0,
                                   'the simulator')
                for executable in ('controller', 'ident_recorder'):
                    label = f'{executable}: first valve_voltage (a simulator running)'
                    times[label].append(_first_message(
                        session, watcher, topics.VALVE_VOLTAGE,
                        [os.path.join(bin_dir, executable)]))
            finally:
                processes.stop_process(simulator)
    peer = statistics.median(times['python -c pass (the peer)'])
    rows = [(name, f'{statistics.median(values):.3f}', f'{min(values):.3f}–{max(values):.3f}',
             f'{statistics.median(values) / peer:.1f}×') for name, values in times.items()]
    return (f'Node executables, start to first published message: medians of {REPEATS} '
            'round-robin runs', ('executable', 'median [s]', 'range [s]',
                                 'beside python -c pass'), rows)


if __name__ == '__main__':
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    sys.path.insert(0, os.path.dirname(__file__))
    from run_all import print_table
    print_table(*run())
