"""The peer of the lockstep benchmark: a bare rclpy ping-pong, two processes or one.

``pingpong.py pong EXECUTOR SECONDS`` answers every ``ping`` (std_msgs/Float64, reliable) on
``pong`` for SECONDS; ``pingpong.py ping EXECUTOR COUNT`` sends pings until the first answer
(discovery done), then COUNT round trips one after the other, one ping in flight, and prints
the round trips per second.  ``pingpong.py both EXECUTOR COUNT`` is the two nodes composed in
one process, spun by one executor.  EXECUTOR is ``single`` (SingleThreadedExecutor) or
``events`` (rclpy.experimental.EventsExecutor, spun with spin_once: its spin() busy-waits
without answering here).  Nodes without parameter services, as lean as rclpy allows: one round
trip per control period makes this the ceiling of a lockstep loop of the same layout.
"""

import sys
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Float64

QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
EXECUTORS = {'single': SingleThreadedExecutor, 'events': EventsExecutor}


def _node(name, kind, executor=None):
    if executor is None:
        rclpy.init()
        executor = EXECUTORS[kind]()
    node = rclpy.create_node(name, start_parameter_services=False)
    executor.add_node(node)
    return node, executor


STOP = -1.0
"""The ping that ends the pong (a killed process would leave its shared memory behind)."""


def _answer_pings(node):
    """Make ``node`` answer every ping; return the list that a STOP ping appends to."""
    publisher = node.create_publisher(Float64, 'pong', QOS)
    stop = []

    def on_ping(message):
        if message.data == STOP:
            stop.append(True)
        else:
            publisher.publish(message)
    node.create_subscription(Float64, 'ping', on_ping, QOS)
    return stop


def pong(kind, seconds):
    node, executor = _node('bench_pong', kind)
    stop = _answer_pings(node)
    deadline = time.monotonic() + seconds
    while not stop and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.1)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()


def ping(kind, count, composed=False):
    node, executor = _node('bench_ping', kind)
    if composed:
        _answer_pings(_node('bench_pong', kind, executor)[0])
    publisher = node.create_publisher(Float64, 'ping', QOS)
    message = Float64()
    answers = []
    measuring = []

    def on_pong(reply):
        answers.append(time.perf_counter())
        if measuring and len(answers) <= count:
            publisher.publish(message)     # one ping in flight: the next when it returns
    node.create_subscription(Float64, 'pong', on_pong, QOS)
    deadline = time.monotonic() + 30.0
    while not answers:       # until the pong answers: both directions matched
        if time.monotonic() > deadline:
            raise SystemExit('no answer from the pong within 30 s')
        publisher.publish(message)
        executor.spin_once(timeout_sec=0.05)
    drain = time.monotonic() + 0.5      # the other discovery pings' answers
    while time.monotonic() < drain:
        executor.spin_once(timeout_sec=0.05)
    answers.clear()
    measuring.append(True)
    start = time.perf_counter()
    publisher.publish(message)
    resent = 0
    answered, since = 0, time.perf_counter()
    while len(answers) < count:
        executor.spin_once(timeout_sec=0.1)
        now = time.perf_counter()
        if len(answers) != answered:
            answered, since = len(answers), now
        elif now - since > 0.5:
            # No answer for 0.5 s: a round trip was lost (seen here, rarely, with the
            # EventsExecutor); send again rather than hang, and say so.
            resent += 1
            since = now
            publisher.publish(message)
    rate = count / (answers[count - 1] - start)
    publisher.publish(Float64(data=STOP))
    executor.spin_once(timeout_sec=0.2)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()
    if resent:
        print(f'{resent} round trip(s) lost and sent again', file=sys.stderr)
    print(f'{rate:.1f}')


if __name__ == '__main__':
    role, kind, amount = sys.argv[1], sys.argv[2], sys.argv[3]
    if role == 'pong':
        pong(kind, float(amount))
    else:
        ping(kind, int(amount), composed=role == 'both')
