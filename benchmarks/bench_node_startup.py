"""Benchmark: each node executable from its start to its first published message (issue 33).

Each executable's ``main`` runs in a fresh interpreter, as its console script runs it, timed
from the start to the moment it hands its first message on its output topic to rclpy
(``muscle_state`` for the simulator, ``valve_voltage`` for the controller and the recorder):
the interpreter, the imports, the node's set-up and its first period.  Its peers, round-robin
in the same rounds: ``python -c pass``, a bare rclpy node that publishes one Float64, one that
publishes one JointState (what the simulator publishes: its message package loads numpy), and
one that answers the simulator's first measurement with a Float64 (what the recorder does,
discovery included).  A simulator runs beside the controller and the recorder.  The
controller's first command is its first timer period's (it vents the valve while no
measurement has come); the recorder's answers the simulator's first measurement after it has
set the simulator's condition and reset it through their services, or at once with
``set_simulator:=false`` (as against a rig).  Each process then ends as Ctrl-C ends it, leaving
the domain: one that vanishes without leaving it (``os._exit``, SIGKILL) makes the next
participant on its port wait about 3 s to be discovered by the running simulator.  The nodes
that join the running simulator take turns at joining first.  Discovery by a subscriber comes
on top for any node (with the package's discovery profile, ``session/fastdds_discovery.xml``,
typically 0.1-0.3 s and, when the first announcements are missed, seconds); the lockstep
benchmark's start-up rows measure a loop's start through it.
"""

import os
import statistics
import subprocess
import sys
import tempfile
import time


from pm_muscle_ident.session import processes
from pm_muscle_ident.session.ros_session import RosSession
from pm_muscle_sim.ros import topics

REPEATS = 8
"""Two rounds for each of the four orders of the nodes that join a running simulator."""
BARE_NODE = """
import os, sys, time, rclpy
from rclpy.node import Node
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
{imports}
rclpy.init()
node = Node('bench_bare_node')
publisher = node.create_publisher({message_type}, '{topic}', QoSProfile(
    depth=10, reliability=ReliabilityPolicy.RELIABLE))


class Published(Exception):
    pass


def publish(_=None):
    publisher.publish({message})
    with open(sys.argv[1], 'w') as file:
        file.write(repr(time.monotonic()))
    raise Published


try:
    {start}
except Published:
    pass
node.destroy_node()
rclpy.shutdown()
"""
"""A bare rclpy node that publishes one message, at once or in answer to a measurement."""
BARE_PUBLISHER = BARE_NODE.format(
    imports='from std_msgs.msg import Float64', message_type='Float64', topic='bare',
    message='Float64(data=1.0)', start='publish()')
BARE_JOINT_STATE = BARE_NODE.format(
    imports='from sensor_msgs.msg import JointState', message_type='JointState', topic='bare',
    message="JointState(name=['pm_muscle'], position=[0.0])", start='publish()')
BARE_ANSWERER = BARE_NODE.format(
    imports='from sensor_msgs.msg import JointState\nfrom std_msgs.msg import Float64',
    message_type='Float64', topic='valve_voltage', message='Float64(data=0.0)',
    start="node.create_subscription(JointState, 'muscle_state', publish, "
          'qos_profile_sensor_data)\n    rclpy.spin(node)')
FIRST_PUBLISH = """
import os, signal, sys, time
import rclpy.publisher
publish = rclpy.publisher.Publisher.publish
first = []


def first_publish(self, message):
    publish(self, message)
    if self.topic_name.endswith(sys.argv[2]) and not first:
        first.append(time.monotonic())
        with open(sys.argv[1], 'w') as file:
            file.write(repr(first[0]))
        os.kill(os.getpid(), signal.SIGINT)


rclpy.publisher.Publisher.publish = first_publish
module, function = sys.argv[3].split(':')
main = getattr(__import__(module, fromlist=[function]), function)
main(sys.argv[4:])
"""
ENTRY_POINTS = {'simulator': 'pm_muscle_sim.ros.simulator_node:main',
                'controller': 'pm_muscle_control.ros.controller_node:main',
                'ident_recorder': 'pm_muscle_ident.ros.recorder_node:main'}


def _start(command, session):
    # In a process group of its own, as processes.stop_process stops it, with the session's
    # isolation and discovery profile, as the package starts its nodes.
    return subprocess.Popen(command, env=session.claim.environment(), stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)


def _interpreter():
    start = time.monotonic()
    subprocess.run([sys.executable, '-c', 'pass'], check=True)
    return time.monotonic() - start


def _own(session, folder, executable, topic, ros_args=()):
    """Return the seconds from starting ``executable`` to its first message on ``topic``."""
    out = os.path.join(folder, 'first')
    if os.path.exists(out):
        os.remove(out)
    if executable in BARE_PEERS:
        command = [sys.executable, '-c', BARE_PEERS[executable], out]
    else:
        command = [sys.executable, '-c', FIRST_PUBLISH, out, topic, ENTRY_POINTS[executable],
                   '--ros-args', *ros_args]
    start = time.monotonic()
    process = _start(command, session)
    try:
        process.wait(60)
    finally:
        processes.stop_process(process)
    with open(out) as file:
        return float(file.read()) - start


def _joiners(session, folder, round_, recorders):
    """Return (name, measurement) for each node a round starts beside a running simulator."""
    answerer = list(BARE_PEERS)[2]
    joiners = [(answerer, lambda: _own(session, folder, answerer, 'valve_voltage')),
               ('controller', lambda: _own(session, folder, 'controller', 'valve_voltage'))]
    for number, (name, configures) in enumerate(zip(recorders, ('true', 'false'))):
        arguments = ('-p', f'output:={os.path.join(folder, f"bag{round_}_{number}")}',
                     '-p', f'set_simulator:={configures}')
        joiners.append((name, lambda arguments=arguments: _own(
            session, folder, 'ident_recorder', 'valve_voltage', arguments)))
    return joiners


BARE_PEERS = {'bare rclpy node, a Float64 (the peer)': BARE_PUBLISHER,
              'bare rclpy node, a JointState (the peer)': BARE_JOINT_STATE,
              'bare rclpy node answering a measurement (the peer)': BARE_ANSWERER}


def run():
    bin_dir = os.path.dirname(sys.executable)
    recorders = ('ident_recorder', 'ident_recorder, set_simulator:=false')
    own = {name: [] for name in (*BARE_PEERS, 'simulator', 'controller', *recorders)}
    interpreter = []
    with RosSession(events=True) as session, tempfile.TemporaryDirectory() as folder:
        for round_ in range(REPEATS):
            interpreter.append(_interpreter())
            for name in list(BARE_PEERS)[:2]:
                own[name].append(_own(session, folder, name, 'bare'))
            own['simulator'].append(_own(session, folder, 'simulator', topics.MUSCLE_STATE))
            simulator = _start([os.path.join(bin_dir, 'simulator')], session)
            joiners = _joiners(session, folder, round_, recorders)
            try:
                # Rotated, so that no joiner always meets the simulator first, still in its
                # initial announcements.
                for name, measure in joiners[round_ % 4:] + joiners[:round_ % 4]:
                    own[name].append(measure())
            finally:
                processes.stop_process(simulator)
    peer = statistics.median(interpreter)

    def row(label, values):
        return (label, f'{statistics.median(values):.3f}',
                f'{min(values):.3f}–{max(values):.3f}',
                f'{statistics.median(values) / peer:.1f}×')
    rows = [row('python -c pass (the peer)', interpreter)]
    rows += [row(f'{name}: to its first message', values) for name, values in own.items()]
    return (f'Node executables, start to the first published message: medians of {REPEATS} '
            'round-robin runs', ('executable', 'median [s]', 'range [s]',
                                 'beside python -c pass'), rows)


if __name__ == '__main__':
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    sys.path.insert(0, os.path.dirname(__file__))
    from run_all import print_table
    print_table(*run())
