"""Helpers the test files share: the command line, messages, bags, plants and ROS sessions.

pm-muscle's command line, stamped messages, bags, the plant held at a voltage, the
closed-loop records of a known plant, and the ``ros`` fixture's session.

Bags are written with rosbags' own writer, as another tool would write them: fully-qualified
topic names (under ``namespace``), the condition in the custom data where one is given.

The closed-loop records' plant is Table 1's 4 kg, 5 bar model b/(s + a) in SI, sampled with
a zero-order hold at Ts = 0.01 s; its output carries coloured noise
v = (1 + 0.5·q⁻¹)/(1 − 0.9·q⁻¹)·e (the Box–Jenkins truth) and the law reads y = x + v,
tracking a 20 ± 5 mm square wave of 20 s.
"""

import contextlib
import math
import os
import pathlib
import shutil
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray
import numpy as np
import rclpy
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer
import scipy.signal
from sensor_msgs.msg import FluidPressure, JointState
from std_msgs.msg import Float64
import yaml

from pm_muscle_control.core.laws import make_law
from pm_muscle_ident.files.bags import CONDITION_KEY, qualified, TOPICS, TYPESTORE
from pm_muscle_ident.session.ros_session import RosSession
from pm_muscle_ident.tool import cli
from pm_muscle_sim.ros import topics

REPO = pathlib.Path(__file__).resolve().parent.parent
SOURCES = ['package.xml', 'setup.py', 'setup.cfg', 'resource', 'config', 'launch',
           'pm_muscle_sim', 'pm_muscle_control', 'pm_muscle_ident']
"""What a colcon workspace's copy of the package holds."""

PM_MUSCLE = (sys.executable, '-m', cli.__name__)
"""``pm-muscle`` from this checkout (``ros2 run pm_muscle pm-muscle`` in a ROS install)."""

PERIOD_NS = 10_000_000
"""The paper's sample time, 10 ms, in ns."""
FLOAT64 = 'std_msgs/msg/Float64'
JOINT_STATE = 'sensor_msgs/msg/JointState'


def pm_muscle(*args, env=None, cwd=None, timeout=300):
    """Run ``pm-muscle`` with ``args`` (any objects, as text); return the finished process."""
    return subprocess.run([*PM_MUSCLE, *map(str, args)], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def start_pm_muscle(*args, env=None, **popen):
    """Start ``pm-muscle`` with ``args``; its output (stdout and stderr) is a text pipe."""
    return subprocess.Popen([*PM_MUSCLE, *map(str, args)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, **popen)


def stamped(message_type, stamp_ns, **fields):
    """Return a message with a header stamped ``stamp_ns``, serialized (CDR) as rclpy does."""
    message = message_type(**fields)
    message.header.stamp.sec, message.header.stamp.nanosec = divmod(int(stamp_ns), 10 ** 9)
    return serialize_message(message)


def joint_state(stamp_ns, position, joint='pm_muscle', frame_id=''):
    """Return a serialized ``muscle_state``: one joint at ``position`` [m], stamped."""
    message = JointState(name=[joint], position=[float(position)], velocity=[0.0], effort=[0.0])
    message.header.frame_id = frame_id
    message.header.stamp.sec, message.header.stamp.nanosec = divmod(int(stamp_ns), 10 ** 9)
    return serialize_message(message)


def fluid_pressure(stamp_ns, pascal):
    """Return a serialized ``muscle_pressure`` of ``pascal``, stamped."""
    return stamped(FluidPressure, stamp_ns, fluid_pressure=float(pascal))


def float64(value):
    """Return a serialized std_msgs/Float64 of ``value``."""
    return serialize_message(Float64(data=float(value)))


def write_bag(path, records, condition=None, namespace='', storage='mcap', types=None,
              compressed=False):
    """Write ``records`` [(topic, stamp [ns], serialized message)] as a rosbag2 bag at ``path``.

    A topic's type is the package's (:data:`~pm_muscle_ident.files.bags.TOPICS`) unless
    ``types`` names it; relative names are stored fully qualified in ``namespace``.
    ``compressed`` compresses an MCAP bag's chunks with zstd, as ``ros2 bag record -s mcap``
    does by default.  Returns ``path``.
    """
    types = {**TOPICS, **(types or {})}
    writer = Writer(path, version=9, storage_plugin=StoragePlugin[storage.upper()])
    if compressed:
        writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    if condition is not None:
        writer.set_custom_data(CONDITION_KEY, yaml.safe_dump(dict(condition)))
    writer.open()
    connections = {}
    for topic, stamp, data in records:
        if topic not in connections:
            name = topic if topic.startswith('/') else qualified(namespace, topic)
            connections[topic] = writer.add_connection(name, types[topic], typestore=TYPESTORE)
        writer.write(connections[topic], int(stamp), data)
    writer.close()
    return path


def disturbed_bag(path, bump_m, samples=600, force_at=200, load_at=400, namespace='/rig1'):
    """Write a closed-loop bag as rosbag2 records one: held at 20 mm, a force, a load step.

    The measurement moves by ``bump_m`` for 50 periods after the force acts; topics are
    fully qualified in ``namespace``.
    """
    records = []
    for k in range(samples):
        stamp = k * PERIOD_NS
        y = 0.02 - (bump_m if force_at < k <= force_at + 50 else 0.0) \
            - (0.5 * bump_m if load_at < k <= load_at + 20 else 0.0)
        records += [('muscle_state', stamp, joint_state(stamp, y)),
                    ('tracked_reference', stamp, joint_state(stamp, 0.02)),
                    ('valve_voltage', stamp, float64(6.0))]
    records += [('external_force', 0, float64(0.0)), ('load_mass', 0, float64(4.0)),
                ('external_force', force_at * PERIOD_NS, float64(20.0)),
                ('load_mass', load_at * PERIOD_NS, float64(6.0))]
    types = {'external_force': 'std_msgs/msg/Float64', 'load_mass': 'std_msgs/msg/Float64'}
    return write_bag(path, records, {'load_kg': 4.0, 'supply_pressure_bar': 5.0},
                     namespace=namespace, types=types)


def lab_bag(path, u, y, namespace='', storage='mcap', jitter_ns=0, drop=(), position='state',
            extra=False, command='valve_voltage', seed=0, header_shift_ns=None,
            compressed=False):
    """Write ``u`` [V] and ``y`` [m] as a lab's bag: a measurement every period, then the command.

    Wall-clock stamps, as a real rig's; ``jitter_ns`` spreads them, ``drop`` leaves out those
    measurements, ``position`` names a std_msgs/Float64 topic to carry the contraction instead
    of ``muscle_state``, ``extra`` adds /tf and /rosout, ``command`` names the command topic;
    ``header_shift_ns`` (one per sample) moves the header stamps away from the receive times;
    ``compressed`` is :func:`write_bag`'s.  The messages are written in the order of their
    receive times, as a recorder writes them.
    """
    rng = np.random.default_rng(seed)
    start = 1_700_000_000 * 1_000_000_000        # wall-clock stamps, as a real rig's
    measurement = 'muscle_state' if position == 'state' else position
    types = {command: FLOAT64, measurement: JOINT_STATE if position == 'state' else FLOAT64,
             '/tf': 'tf2_msgs/msg/TFMessage', '/rosout': 'rcl_interfaces/msg/Log'}
    records = []
    if extra:
        records.append(('/tf', start, TYPESTORE.serialize_cdr(
            TYPESTORE.types['tf2_msgs/msg/TFMessage'](transforms=[]), 'tf2_msgs/msg/TFMessage')))
    dropped = set(drop)
    for k, (voltage, contraction) in enumerate(zip(u, y)):
        stamp = start + k * PERIOD_NS + (int(rng.normal(0.0, jitter_ns)) if jitter_ns else 0)
        if k not in dropped:
            header = stamp + (int(header_shift_ns[k]) if header_shift_ns is not None else 0)
            records.append((measurement, stamp, joint_state(header, contraction, frame_id='daq')
                            if position == 'state' else float64(contraction)))
        # The command leaves the rig's PC about a millisecond after the measurement.
        records.append((command, stamp + 1_000_000, float64(voltage)))
    if extra:
        records.append(('/rosout', start + 5 * PERIOD_NS, TYPESTORE.serialize_cdr(
            TYPESTORE.types['rcl_interfaces/msg/Log'](
                stamp=TYPESTORE.types['builtin_interfaces/msg/Time'](sec=0, nanosec=0),
                level=20, name='daq', msg='started', file='', function='', line=0),
            'rcl_interfaces/msg/Log')))
    # In the order they were received, as a recorder writes them.
    records.sort(key=lambda record: record[1])
    return write_bag(path, records, namespace=namespace, storage=storage, types=types,
                     compressed=compressed)


def hold(plant, voltage, seconds, period=0.01):
    """Hold ``voltage`` on ``plant`` for ``seconds`` in control periods; return the contractions.

    The plant's state at the end is ``plant.state``.
    """
    contractions = np.empty(int(round(seconds / period)))
    for k in range(contractions.size):
        plant.advance(voltage, period)
        contractions[k] = plant.state.contraction
    return contractions


def copy_sources(destination):
    """Copy the package's sources (:data:`SOURCES`) into ``destination``, without built files."""
    for name in SOURCES:
        source = REPO / name
        if source.is_dir():
            shutil.copytree(source, destination / name,
                            # the build must compile the plant steps itself
                            ignore=shutil.ignore_patterns('__pycache__', '*.so'))
        else:
            shutil.copy2(source, destination / name)


def colcon_build(workspace):
    """Build a copy of the package with colcon into ``workspace/install``; return that prefix."""
    package = workspace / 'src' / 'pm_muscle'
    package.mkdir(parents=True)
    copy_sources(package)
    colcon = pathlib.Path(sys.executable).parent / 'colcon'
    result = subprocess.run(
        [str(colcon), 'build', '--merge-install', '--base-paths', 'src',
         '--event-handlers', 'console_direct-'],
        cwd=workspace, capture_output=True, text=True, timeout=600,
        env=dict(os.environ, COLCON_HOME=str(workspace / '.colcon')))
    assert result.returncode == 0, result.stdout + result.stderr
    return workspace / 'install'


def site_packages(prefix):
    """Return the Python packages folder of an install ``prefix``."""
    return prefix / 'lib' / f'python{sys.version_info.major}.{sys.version_info.minor}' \
        / 'site-packages'


def ros2_run_path(prefix, executable):
    """Resolve an executable as ``ros2 run pm_muscle <executable>`` does."""
    from ament_index_python.packages import get_package_prefix
    saved = os.environ.get('AMENT_PREFIX_PATH')
    os.environ['AMENT_PREFIX_PATH'] = str(prefix)
    try:
        package_prefix = pathlib.Path(get_package_prefix('pm_muscle'))
    finally:
        if saved is None:
            del os.environ['AMENT_PREFIX_PATH']
        else:
            os.environ['AMENT_PREFIX_PATH'] = saved
    return package_prefix / 'lib' / 'pm_muscle' / executable


def installed_environment(prefix, claim):
    """Return the environment of a process of the install ``prefix`` on ``claim``'s domain.

    The installed copy, not this checkout, is on ``PYTHONPATH``; a ROS install's own entries
    (the ``ros2`` command's packages) stay after it, and the prefix leads ``AMENT_PREFIX_PATH``.
    """
    env = claim.environment()
    inherited = [p for p in env.get('PYTHONPATH', '').split(os.pathsep)
                 if p and pathlib.Path(p).resolve() != REPO]
    env['PYTHONPATH'] = os.pathsep.join([str(site_packages(prefix))] + inherited)
    env['AMENT_PREFIX_PATH'] = os.pathsep.join(
        [str(prefix)] + [p for p in env.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p])
    return env


@contextlib.contextmanager
def read_only_folder(path):
    """Make the folder ``path`` that nothing can be written in, for the ``with`` block.

    Its mode bits are 555; where they do not stop this user (root), it is bind-mounted
    read-only over itself.  Skips the test where neither can be had.
    """
    import pytest
    path.mkdir()
    path.chmod(0o555)
    mounted = False
    if os.access(path, os.W_OK):
        made = subprocess.run(['mount', '--bind', str(path), str(path)], capture_output=True,
                              text=True)
        if made.returncode:
            path.chmod(0o755)
            pytest.skip(f'no read-only folder here: {made.stderr.strip()}')
        mounted = True
        made = subprocess.run(['mount', '-o', 'remount,bind,ro', str(path)],
                              capture_output=True, text=True)
        if made.returncode:
            subprocess.run(['umount', '-l', str(path)], capture_output=True)
            path.chmod(0o755)
            pytest.skip(f'no read-only folder here: {made.stderr.strip()}')
    try:
        yield path
    finally:
        if mounted:
            subprocess.run(['umount', '-l', str(path)], capture_output=True)
        path.chmod(0o755)


CLOSED_LOOP_TS = 0.01
CLOSED_LOOP_B_CM, CLOSED_LOOP_A = 0.1439, 0.3260
CLOSED_LOOP_POLE = -math.exp(-CLOSED_LOOP_A * CLOSED_LOOP_TS)
CLOSED_LOOP_GAIN = CLOSED_LOOP_B_CM * 1e-2 / CLOSED_LOOP_A * (1.0 + CLOSED_LOOP_POLE)
CLOSED_LOOP_TRUTH = np.array([CLOSED_LOOP_POLE, CLOSED_LOOP_GAIN])
"""(f1, b1) of the discrete plant, as FitResult.plant_parameters orders them."""


def closed_loop_record(law, seed, samples=6000, noise_std=5e-5, square=True):
    """Return (u [V], y [m], r [m]) of one closed-loop record under ``law`` ('pid', 'hinf').

    Without ``square`` the reference is held at 20 mm: only the noise drives the loop.
    """
    rng = np.random.default_rng(seed)
    controller = make_law(law, CLOSED_LOOP_TS)
    v = scipy.signal.lfilter([1.0, 0.5], [1.0, -0.9], rng.normal(0.0, noise_std, samples))
    t = np.arange(samples) * CLOSED_LOOP_TS
    r = 0.02 + 0.005 * np.sign(np.sin(2.0 * np.pi * t / 20.0 + 1e-9)) * square
    x = 0.0
    u = np.zeros(samples)
    y = np.zeros(samples)
    for k in range(samples):
        y[k] = x + v[k]
        u[k] = controller.update(r[k], y[k])
        x = -CLOSED_LOOP_POLE * x + CLOSED_LOOP_GAIN * u[k]
    return u, y, r


class RosHarness(RosSession):
    """The package's rclpy session, with the parameter and service calls that tests make.

    Processes may exit with status 0 (a recorder that finished); any other exit fails the
    wait with the process's log.  Timeouts and failures are AssertionErrors.
    """

    def __init__(self, claim, log_dir, events=True):
        super().__init__(log_dir, claim=claim, events=events, error=AssertionError)
        self.__enter__()

    def node(self, factory=Node, *args, **kwargs):
        """Create a node in this context (``factory`` is a Node subclass) and spin it."""
        return self.add_node(factory, *args, **kwargs)

    def start(self, executable, parameters=None, name=None, ros_args=()):
        """Start one of the package's executables in its own process on the test's domain."""
        return super().start(executable, parameters, ros_args=ros_args, name=name,
                             may_exit=True)

    def failure(self, process):
        return f'{process.name} exited with {process.returncode}:\n' + \
            process.log_path.read_text()

    def spin_until(self, predicate, timeout=60.0, message='condition'):
        """Spin until ``predicate()`` is true; fail after ``timeout`` seconds of wall time."""
        super().spin_until(predicate, timeout, message)

    def _call(self, node_name, request, timeout):
        """Call a parameter service of ``node_name``, retrying a request that got no answer.

        Fast DDS can drop the response to a request sent right after the service was
        discovered, before the response path has matched; a new request then goes through.
        """
        client = AsyncParameterClient(self._nodes[0], node_name)
        if not client.wait_for_services(timeout_sec=timeout):
            raise AssertionError(f'no parameter services of {node_name}')
        return self._until_answered(lambda: request(client), timeout,
                                    f'the parameter services of {node_name}')

    def _until_answered(self, send, timeout, what):
        """Send a request (``send`` returns its future) until it is answered; return the answer."""
        import time
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            future = send()
            attempt_end = min(deadline, time.monotonic() + 5.0)
            while not future.done() and time.monotonic() < attempt_end:
                self.executor.spin_once(timeout_sec=0.05)
            if future.done():
                return future.result()
        raise AssertionError(f'no answer from {what}')

    def set_parameters(self, node_name, parameters, timeout=30.0):
        """Set ``parameters`` (rclpy Parameters) on a remote node; return the results."""
        return self._call(node_name, lambda c: c.set_parameters(parameters), timeout).results

    def set_parameters_atomically(self, node_name, parameters, timeout=30.0):
        """Set ``parameters`` on a remote node, all or none; return the one result."""
        return self._call(node_name, lambda c: c.set_parameters_atomically(parameters),
                          timeout).result

    def get_parameters(self, node_name, names, timeout=30.0):
        """Return the values of ``names`` on a remote node, as python values."""
        values = self._call(node_name, lambda c: c.get_parameters(names), timeout).values
        return [rclpy.parameter.parameter_value_to_python(v) for v in values]

    def call_trigger(self, service, timeout=30.0):
        """Call a std_srvs/Trigger ``service``, asking again if an answer is lost; return it."""
        from std_srvs.srv import Trigger
        client = self._nodes[0].create_client(Trigger, service)
        if not client.wait_for_service(timeout_sec=timeout):
            raise AssertionError(f'no service {service}')
        return self._until_answered(lambda: client.call_async(Trigger.Request()), timeout,
                                    service)


# The controller node's tests (test_controller_*.py) ---------------------------------------------

LOCKSTEP_SIM = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.2}


class LoopObserver(Node):
    """Records the plant's measurements, the valve commands and the diagnostics.

    Every one of them, as a recorder does (reliable, keeping all): a lockstep loop runs many
    times faster than real time while the test is busy elsewhere, and a reader that kept the
    last 100 lost commands then, which made a switch look like a jump of the valve.
    """

    def __init__(self, qos=topics.RECORDER_QOS, **kwargs):
        super().__init__('loop_observer', **kwargs)
        self.states, self.commands, self.diagnostics = [], [], {}
        self.create_subscription(JointState, 'muscle_state', self._on_state, qos)
        self.create_subscription(Float64, 'valve_voltage', self._on_command, qos)
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)

    def _on_state(self, msg):
        self.states.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9,
                            msg.position[0]))

    def _on_command(self, msg):
        self.commands.append(msg.data)

    def _on_diagnostics(self, msg):
        for status in msg.status:
            self.diagnostics[status.name] = status

    def value(self, name, key):
        return {kv.key: kv.value for kv in self.diagnostics[name].values}[key]


def sensor_state(position, period):
    """Return the JointState a 100 Hz sensor publishes in its ``period``-th period."""
    state = JointState(name=['pm_muscle'], position=[position])
    state.header.stamp.sec, state.header.stamp.nanosec = divmod(period * 10_000_000, 10 ** 9)
    return state


def controller_parameters(**extra):
    values = {'use_sim_time': True, 'reference.mode': 'step', 'reference.amplitude_m': 0.01,
              'reference.start_s': 0.5}
    values.update(extra)
    return values


def run_loop(ros, seconds, controller, simulator=None):
    observer = ros.node(LoopObserver)
    # The first measurement waits for the controller's and the observer's subscriptions, so
    # that the observer sees the loop from its start (it runs far faster than real time).
    ros.start('simulator', dict(LOCKSTEP_SIM, lockstep_subscribers=2, **(simulator or {})))
    ros.start('controller', controller)
    ros.spin_until(lambda: observer.states and observer.states[-1][0] >= seconds,
                   timeout=120.0, message=f'{seconds} s of closed loop')
    return observer


class DiagnosticsProbe(Node):
    """Records the diagnostics only: it is no subscriber of muscle_state."""

    def __init__(self, **kwargs):
        super().__init__('diagnostics_probe', **kwargs)
        self.diagnostics = {}
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 10)

    _on_diagnostics = LoopObserver._on_diagnostics
    value = LoopObserver.value


def in_process_controller(ros, **parameters):
    """Return a controller node in this process (not spun: the test feeds its callbacks)."""
    from pm_muscle_control.ros.controller_node import ControllerNode
    return ros.node(ControllerNode, parameter_overrides=[
        Parameter(name, value=value) for name, value in parameters.items()])


def integrated(node, updates):
    """Return the output of the node's law built afresh after ``updates`` on a 10 mm error."""
    from pm_muscle_control.ros.controller_parameters import build_law, LAW_PARAMETERS
    law = build_law(node._current_values(LAW_PARAMETERS), node._period)
    for _ in range(updates):
        output = law.update(0.01, 0.0)
    return output


INTEGRATOR = {'use_sim_time': True, 'trigger': 'measurement', 'law': 'pid', 'pid.kp': 0.0,
              'pid.kd': 0.0, 'pid.ki': 10.0, 'reference.mode': 'step',
              'reference.amplitude_m': 0.01}
"""A pure integrator on a 10 mm error: 10 V/(m·s) × 0.01 m = 0.1 V/s."""
