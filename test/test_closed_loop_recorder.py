"""The closed-loop recorder's bookkeeping: the run's window, the pairing, a lost sample named."""

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticStatus
from rclpy.node import Node
from rclpy.serialization import serialize_message
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64

from helpers import stamped
from pm_muscle_ident.ros.closed_loop_recorder import ClosedLoopRecorder
from pm_muscle_sim.interface.names import EXTERNAL_FORCE, LOAD_MASS
from pm_muscle_sim.model.disturbances import Change
from pm_muscle_sim.ros import diagnostics, topics

PERIOD_NS = 10_000_000


class ListWriter:
    """Stands in for the bag writer: keeps (topic, stamp, data)."""

    def __init__(self):
        self.records = []

    def write(self, topic, stamp, data):
        self.records.append((topic, stamp, data))


def feed_period(recorder, k, start_ns=5 * 10 ** 9, skip=()):
    stamp = start_ns + k * PERIOD_NS
    if 'state' not in skip:
        recorder._on_state(stamped(JointState, stamp, position=[0.01]))
    if 'pressure' not in skip:
        recorder._on_pressure(stamped(FluidPressure, stamp, fluid_pressure=2e5))
    if 'reference' not in skip:
        recorder._on_reference(stamped(JointState, stamp, position=[0.02]))
    if 'command' not in skip:
        recorder._on_command(serialize_message(Float64(data=float(k))))


def test_a_whole_run_is_recorded_within_its_window_and_paired(ros):
    writer = ListWriter()
    recorder = ros.node(ClosedLoopRecorder, writer, 5, PERIOD_NS)
    for k in range(7):          # two periods more than the run: left out
        feed_period(recorder, k)
    assert recorder.done and recorder.failure is None
    by_topic = {}
    for topic, stamp, data in writer.records:
        by_topic.setdefault(topic, []).append((stamp, data))
    assert {topic: len(v) for topic, v in by_topic.items()} == {
        topics.MUSCLE_STATE: 5, topics.MUSCLE_PRESSURE: 5, topics.TRACKED_REFERENCE: 5,
        topics.VALVE_VOLTAGE: 5}
    # the k-th command is stamped with the k-th reference
    commands = by_topic[topics.VALVE_VOLTAGE]
    assert [stamp for stamp, _ in commands] == [5 * 10 ** 9 + k * PERIOD_NS for k in range(5)]
    assert commands[3][1] == serialize_message(Float64(data=3.0))


def test_a_lost_measurement_fails_the_run_with_its_time(ros):
    recorder = ros.node(ClosedLoopRecorder, ListWriter(), 5, PERIOD_NS)
    feed_period(recorder, 0)
    feed_period(recorder, 1, skip=('state',))
    feed_period(recorder, 2)
    assert recorder.failure == (f'{topics.MUSCLE_STATE}: the sample of 0.01 s was lost (the '
                                'recorder fell behind the loop)')
    assert not recorder.done


def test_a_lost_reference_fails_the_run(ros):
    recorder = ros.node(ClosedLoopRecorder, ListWriter(), 5, PERIOD_NS)
    for k in range(4):
        feed_period(recorder, k, skip=('reference',) if k == 2 else ())
    assert recorder.failure.startswith(f'{topics.TRACKED_REFERENCE}: the sample of 0.02 s')


def test_the_nodes_counts_of_stalls_and_vents_are_read_from_their_diagnostics(ros):
    # What a run refuses a bag for, when the nodes run in processes of their own.
    recorder = ros.node(ClosedLoopRecorder, ListWriter(), 5, PERIOD_NS)
    node = ros.node(Node, 'diagnosed')
    for role, key, value in ((diagnostics.PLANT, diagnostics.LOCKSTEP_TIMEOUTS, '2'),
                             (diagnostics.CONTROL, diagnostics.WATCHDOG_TRIPS, '3')):
        recorder._on_diagnostics(diagnostics.status_array(
            node, role, DiagnosticStatus.OK, 'ok', {key: value}, node.get_clock().now().to_msg()))
    assert (recorder.lockstep_timeouts, recorder.watchdog_trips) == (2, 3)


def plant_status(node, stamp_ns, force, load):
    """Return the simulator's diagnostics: the force and load acting from ``stamp_ns``."""
    stamp = Time()
    stamp.sec, stamp.nanosec = divmod(int(stamp_ns), 10 ** 9)
    return diagnostics.status_array(
        node, diagnostics.PLANT, DiagnosticStatus.OK, 'simulating',
        {diagnostics.LOCKSTEP_TIMEOUTS: '0', diagnostics.EXTERNAL_FORCE_N: repr(force),
         diagnostics.LOAD_KG: repr(load)}, stamp)


def test_disturbances_are_sent_at_their_period_and_recorded_as_the_simulator_says(ros):
    start = 5 * 10 ** 9
    changes = (Change(2, 20.0, None, 'force 20 N'), Change(4, 0.0, None, 'force released'),
               Change(4, None, 6.0, 'load 6 kg'))
    writer = ListWriter()
    recorder = ros.node(ClosedLoopRecorder, writer, 6, PERIOD_NS, changes, 4.0)
    recorder._parameters.services_are_ready = lambda: False     # no simulator here
    node = ros.node(Node, 'simulated_plant')
    for k in range(3):
        feed_period(recorder, k)
    # At period 2's measurement the force goes out; the simulator says it acted from 3.
    assert [(c.label, stamp) for c, stamp in recorder.applied] == [
        ('force 20 N', start + 2 * PERIOD_NS)]
    recorder._on_diagnostics(plant_status(node, start + 3 * PERIOD_NS, 20.0, 4.0))
    for k in range(3, 6):
        feed_period(recorder, k)
    # The release goes out at period 4; the load waits for the simulator's parameter service.
    assert [c.label for c, _ in recorder.applied] == ['force 20 N', 'force released']
    assert not recorder.done
    # A change the simulator applied after the run's last period counts, unwritten.
    recorder._on_diagnostics(plant_status(node, start + 5 * PERIOD_NS, 0.0, 4.0))
    recorder._on_diagnostics(plant_status(node, start + 6 * PERIOD_NS, 0.0, 6.0))
    assert recorder.done and recorder.failure is None
    recorded = [(topic, stamp, data) for topic, stamp, data in writer.records
                if topic in (EXTERNAL_FORCE, LOAD_MASS)]
    assert recorded == [
        (EXTERNAL_FORCE, start, serialize_message(Float64(data=0.0))),
        (LOAD_MASS, start, serialize_message(Float64(data=4.0))),
        (EXTERNAL_FORCE, start + 3 * PERIOD_NS, serialize_message(Float64(data=20.0))),
        (EXTERNAL_FORCE, start + 5 * PERIOD_NS, serialize_message(Float64(data=0.0)))]
