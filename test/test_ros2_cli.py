"""The installed package driven by the real ROS 2 command line and launch, as its users drive it.

``ros2`` is a Jazzy install's where one is on ``PATH``, else the copy that ``make`` installs
into the venv from ``../shared/ros2-cli``; without either these tests skip, saying why.  Each
test runs on its own claimed domain with loopback discovery, against the colcon install of
the package, and stops the ``ros2`` daemon of its domain when it ends (the verbs that have it
run with ``--no-daemon``); a fixture checks that no daemon outlives the file.
"""

import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

import pytest
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64
import yaml

from helpers import installed_environment
from pm_muscle_ident.files.bags import read_bag
from pm_muscle_ident.session.processes import stop_process


def find_ros2():
    """Return (the ``ros2`` command or None, why there is none)."""
    on_path = shutil.which('ros2')
    if on_path:
        return on_path, ''
    in_venv = pathlib.Path(sys.executable).with_name('ros2')
    if in_venv.is_file():
        return str(in_venv), ''
    return None, ('no ros2 command: neither a ROS 2 install on PATH nor ../shared/ros2-cli '
                  'installed into the venv (make test installs it where it exists)')


ROS2, WHY_NOT = find_ros2()
pytestmark = pytest.mark.skipif(ROS2 is None, reason=WHY_NOT)
DAEMON_DOMAINS = set()


class Ros2:
    """The ``ros2`` command on one claimed domain, against an install prefix."""

    def __init__(self, prefix, claim, folder):
        """Run ``ros2`` with ``prefix`` installed, on ``claim``'s domain, logs in ``folder``."""
        self.env = installed_environment(prefix, claim)
        self.prefix, self.folder = prefix, folder
        self.domain = self.env['ROS_DOMAIN_ID']
        DAEMON_DOMAINS.add(self.domain)
        self._started = []

    def __call__(self, *args, timeout=60, check=True):
        """Run ``ros2 ARGS`` to its end; return the finished process (text output)."""
        result = subprocess.run([ROS2, *map(str, args)], env=self.env, capture_output=True,
                                text=True, timeout=timeout, cwd=self.folder)
        if check:
            assert result.returncode == 0, f'ros2 {args}: {result.stdout}{result.stderr}'
        return result

    def start(self, *args, name):
        """Start ``ros2 ARGS`` (run, launch) in its own process group, its output in a log."""
        log = open(self.folder / f'{name}.log', 'wb')
        process = subprocess.Popen([ROS2, *map(str, args)], env=self.env, stdout=log,
                                   stderr=subprocess.STDOUT, cwd=self.folder,
                                   start_new_session=True, preexec_fn=_sigint_as_at_a_terminal)
        log.close()
        process.log_path = self.folder / f'{name}.log'
        # A node ends cleanly (0) on SIGINT; ros2cli gives an interrupted verb SIGINT's 2.
        process.clean = (0,) if args[0] == 'run' else (0, signal.SIGINT)
        self._started.append(process)
        return process

    def param(self, verb, node, *args):
        """Run ``ros2 param VERB --no-daemon NODE ARGS``; return what it printed.

        Its output and its errors both: a refused ``set`` says so on stderr, with exit status 0.
        """
        # Waiting for the node as long as a loaded machine needs to discover it (1 s default).
        result = self('param', verb, '--no-daemon', '--timeout', '10', node, *args)
        return result.stdout + result.stderr

    def lifecycle(self, verb, node, *args):
        """Run ``ros2 lifecycle VERB --no-daemon NODE ARGS``; return its standard output."""
        return self('lifecycle', verb, '--no-daemon', '--spin-time', '5', node, *args).stdout

    def close(self):
        """Stop what was started (SIGINT to each group, as Ctrl-C) and the domain's daemon."""
        try:
            # 30 s before SIGTERM: a loaded machine can take a ros2 verb's shutdown past 10 s.
            for process in self._started:
                assert stop_process(process, timeout=30.0) in process.clean, \
                    process.log_path.read_text()
        finally:
            self('daemon', 'stop', check=False)


def _sigint_as_at_a_terminal():
    # A suite started in the background of a script inherits SIGINT ignored (POSIX shells
    # ignore it in asynchronous commands), and Python then leaves it ignored: `ros2 topic pub`
    # stopped publishing on the stop's SIGINT but never ended. Each process gets Ctrl-C's.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.fixture(scope='module', autouse=True)
def no_daemon_outlives_the_file():
    """After the file: no ros2 daemon of the domains its tests used is left running."""
    yield
    left = []
    for entry in pathlib.Path('/proc').iterdir():
        try:
            command = (entry / 'cmdline').read_bytes().split(b'\0')
        except OSError:
            continue
        if any(b'_ros2_daemon' in part for part in command):
            environ = (entry / 'environ').read_bytes().split(b'\0')
            domain = next((v.split(b'=', 1)[1].decode() for v in environ
                           if v.startswith(b'ROS_DOMAIN_ID=')), None)
            if domain in DAEMON_DOMAINS:
                left.append((entry.name, domain))
                os.kill(int(entry.name), signal.SIGTERM)
    assert not left, f'ros2 daemons left running (pid, domain): {left}'


@pytest.fixture
def ros2(colcon_prefix, ros, tmp_path):
    """Give the test the ``ros2`` command on its domain (the one of the ``ros`` probe too)."""
    cli = Ros2(colcon_prefix, ros.claim, tmp_path)
    try:
        yield cli
    finally:
        cli.close()


def wait_for(ros, node, topic, kind=JointState, count=5, timeout=60.0):
    """Subscribe ``node`` to ``topic`` and spin until ``count`` messages came; return them."""
    received = []
    node.create_subscription(kind, topic, received.append, 10)
    ros.spin_until(lambda: len(received) >= count, timeout=timeout, message=topic)
    return received


def test_ros2_pkg_lists_the_executables(ros2):
    listed = ros2('pkg', 'executables', 'pm_muscle').stdout.split('\n')
    assert sorted(line for line in listed if line) == [
        'pm_muscle controller', 'pm_muscle ident_recorder', 'pm_muscle pm-muscle',
        'pm_muscle simulator']


def test_ros2_run_takes_integers_for_doubles_at_start_up_and_at_run_time(ros2, ros):
    simulator = ros2.start('run', 'pm_muscle', 'simulator', '--ros-args', '-p', 'load_kg:=4',
                           '-p', 'supply_pressure_bar:=5', '-p', 'effects.friction_force:=3',
                           name='simulator')
    wait_for(ros, ros.node(Node, 'probe'), 'muscle_state')
    assert ros2.param('get', '/pm_muscle_sim', 'load_kg').strip() == 'Double value is: 4.0'
    assert 'Double value is: 3.0' in ros2.param('get', '/pm_muscle_sim',
                                                'effects.friction_force')
    assert 'successful' in ros2.param('set', '/pm_muscle_sim', 'load_kg', '8')
    assert 'successful' in ros2.param('set', '/pm_muscle_sim', 'supply_pressure_bar', '4.5')
    assert ros.get_parameters('pm_muscle_sim', ['load_kg', 'supply_pressure_bar']) == [8.0, 4.5]
    refused = ros2.param('set', '/pm_muscle_sim', 'load_kg', 'heavy')
    assert 'Setting parameter failed' in refused
    assert 'Setting parameter failed' in ros2.param('set', '/pm_muscle_sim', 'load_kg', '400')
    assert ros.get_parameters('pm_muscle_sim', ['load_kg']) == [8.0]
    assert simulator.poll() is None, simulator.log_path.read_text()


@pytest.mark.parametrize('executable, arguments, message', [
    ('simulator', ['-p', 'load_kg:=heavy'], "'load_kg' to 'heavy' of type 'STRING'"),
    ('simulator', ['-p', 'load_kg:=400'], 'out of range'),
    ('controller', ['-p', 'pid.kp:=fast'], "'pid.kp' to 'fast'"),
    ('ident_recorder', ['-p', 'load_kg:=2', '-p', 'settle_s:=none', '-p', 'output:=bag'],
     "'settle_s' to 'none'"),
    ('simulator', ['-p', 'load_kg'], 'invalid arguments'),
])
def test_a_value_that_is_not_a_number_is_one_line_never_a_traceback(
        ros2, executable, arguments, message):
    result = ros2('run', 'pm_muscle', executable, '--ros-args', *arguments, check=False)
    assert result.returncode == 2, result.stdout + result.stderr
    errors = [line for line in result.stderr.splitlines() if not line.startswith('[ERROR]')]
    assert len(errors) == 1 and message in errors[0], result.stderr
    assert 'Traceback' not in result.stdout + result.stderr


def test_the_controllers_lifecycle_parameters_and_topics_through_the_cli(ros2, ros):
    ros2.start('run', 'pm_muscle', 'simulator', name='simulator')
    ros2.start('run', 'pm_muscle', 'controller', '--ros-args', '-p', 'law:=pid',
               '-p', 'pid.kp:=3000', '-p', 'reference.mode:=topic', name='controller')
    probe = ros.node(Node, 'probe')
    commands = wait_for(ros, probe, 'valve_voltage', Float64, count=20)
    assert ros2.param('get', '/pm_muscle_controller', 'pid.kp').strip() == \
        'Double value is: 3000.0'
    assert 'successful' in ros2.param('set', '/pm_muscle_controller', 'pid.ki', '500')
    assert 'active [3]' in ros2.lifecycle('get', '/pm_muscle_controller')
    # The reference topic, as a user publishes it: the controller tracks it.
    # Twenty times over two seconds: one message can be lost on a loaded machine when the
    # publisher exits (its keep-alive is 0.1 s) before the reliable delivery completes.
    ros2('topic', 'pub', '--times', '20', '--rate', '10', '-w', '1', '/reference',
         'std_msgs/msg/Float64', '{data: 0.015}')
    tracked = wait_for(ros, probe, 'tracked_reference', count=1)
    ros.spin_until(lambda: tracked[-1].position[0] == 0.015, message='the reference tracked')
    # deactivate vents the valve and stops commanding; activate resumes.
    assert 'Transitioning successful' in ros2.lifecycle('set', '/pm_muscle_controller',
                                                        'deactivate')
    ros.spin_until(lambda: commands[-1].data == 0.0, message='the vent command')
    vented = len(commands)
    ros.spin_for(0.5)
    assert len(commands) == vented
    assert 'Transitioning successful' in ros2.lifecycle('set', '/pm_muscle_controller',
                                                        'activate')
    ros.spin_until(lambda: len(commands) > vented + 20 and commands[-1].data > 0.0,
                   message='commands after activate')


def test_ros2_topic_echo_and_service_call_on_every_topic_and_service(ros2, ros):
    ros2.start('run', 'pm_muscle', 'simulator', '--ros-args', '-p', 'publish_clock:=true',
               name='simulator')
    ros2.start('run', 'pm_muscle', 'controller', '--ros-args', '-p', 'reference.mode:=step',
               '-p', 'use_sim_time:=true', name='controller')
    wait_for(ros, ros.node(Node, 'probe'), 'tracked_reference')
    expected = {'/muscle_state': ('sensor_msgs/msg/JointState', 'name:\n- pm_muscle'),
                '/muscle_pressure': ('sensor_msgs/msg/FluidPressure', 'fluid_pressure:'),
                '/valve_voltage': ('std_msgs/msg/Float64', 'data:'),
                '/tracked_reference': ('sensor_msgs/msg/JointState', 'position:'),
                '/clock': ('rosgraph_msgs/msg/Clock', 'clock:'),
                '/diagnostics': ('diagnostic_msgs/msg/DiagnosticArray', 'pm_muscle_sim: plant')}
    for topic, (kind, text) in expected.items():
        # /diagnostics carries one node's status per message: the simulator's is wanted.
        wanted = (['--filter', 'any(s.name.endswith(": plant") for s in m.status)']
                  if topic == '/diagnostics' else [])
        echoed = ros2('topic', 'echo', '--no-daemon', '--once', *wanted, topic, kind).stdout
        assert text in echoed, (topic, echoed)
    listed = ros2('topic', 'list', '--no-daemon', '--spin-time', '5', '-t').stdout
    for topic, kind in (('/valve_voltage', 'std_msgs/msg/Float64'),
                        ('/muscle_state', 'sensor_msgs/msg/JointState'),
                        ('/muscle_pressure', 'sensor_msgs/msg/FluidPressure'),
                        ('/reference', 'std_msgs/msg/Float64')):
        assert f'{topic} [{kind}]' in listed
    for service in ('/pm_muscle_sim/reset', '/pm_muscle_controller/reset'):
        called = ros2('service', 'call', service, 'std_srvs/srv/Trigger').stdout
        assert 'success=True' in called, called


def test_ros2_topic_pub_drives_the_simulators_valve(ros2, ros):
    ros2.start('run', 'pm_muscle', 'simulator', name='simulator')
    states = wait_for(ros, ros.node(Node, 'probe'), 'muscle_state')
    publisher = ros2.start('topic', 'pub', '-r', '20', '/valve_voltage', 'std_msgs/msg/Float64',
                           '{data: 10.0}', name='pub')
    ros.spin_until(lambda: states[-1].position[0] > 0.02, timeout=60.0,
                   message='the muscle contracting under 10 V')
    assert publisher.poll() is None


def test_ros2_topic_pub_pulls_a_held_muscle_and_the_controller_brings_it_back(ros2, ros):
    ros2.start('run', 'pm_muscle', 'simulator', name='simulator')
    ros2.start('run', 'pm_muscle', 'controller', '--ros-args', '-p', 'reference.mode:=step',
               '-p', 'reference.amplitude_m:=0.02', name='controller')
    states = wait_for(ros, ros.node(Node, 'probe'), 'muscle_state')

    def held(count=100, within=0.3e-3):
        tail = [m.position[0] for m in states[-count:]]
        return len(tail) == count and abs(sum(tail) / count - 0.02) < within
    ros.spin_until(held, timeout=60.0, message='the muscle held at 20 mm')
    pulled = len(states)
    # The force holds after the publisher has gone: the last valid value acts until the next.
    ros2.start('topic', 'pub', '--times', '5', '--rate', '10', '-w', '1', '/external_force',
               'std_msgs/msg/Float64', '{data: 60.0}', name='force')
    ros.spin_until(lambda: min((m.position[0] for m in states[pulled:]), default=1.0)
                   < 0.02 - 1.2e-3,
                   timeout=30.0, message='the muscle pulled down by the force')
    ros.spin_until(held, timeout=60.0, message='the controller bringing it back to 20 mm')
    echoed = ros2('topic', 'echo', '--no-daemon', '--once', '--filter',
                  'any(s.name.endswith(": plant") for s in m.status)', '/diagnostics',
                  'diagnostic_msgs/msg/DiagnosticArray').stdout
    assert "key: external_force_n\n    value: '60.0'" in echoed, echoed


def test_ros2_param_dump_feeds_params_file(ros2, ros, tmp_path):
    first = ros2.start('run', 'pm_muscle', 'simulator', '--ros-args', '-p', 'load_kg:=7',
                       '-p', 'effects.valve_dead_band:=2000', name='first')
    wait_for(ros, ros.node(Node, 'probe'), 'muscle_state')
    dumped = tmp_path / 'dumped.yaml'
    dumped.write_text(ros2('param', 'dump', '--no-daemon', '--timeout', '10',
                           '/pm_muscle_sim').stdout)
    assert stop_process(first) == 0
    ros2.start('run', 'pm_muscle', 'simulator', '--ros-args', '--params-file', dumped,
               name='second')
    wait_for(ros, ros.node(Node, 'probe2'), 'muscle_state')
    assert ros.get_parameters('pm_muscle_sim', ['load_kg', 'effects.valve_dead_band']) == \
        [7.0, 2000.0]


def _launched_parameters(ros2, ros, namespace, names):
    node = f'{namespace}/pm_muscle_controller'
    probe = ros.node(Node, 'launch_probe' + namespace.replace('/', '_'))
    ros.spin_until(lambda: node in {f'{ns.rstrip("/")}/{name}' for name, ns
                                    in probe.get_node_names_and_namespaces()},
                   timeout=60.0, message=node)
    return {name: ros2.param('get', node, name).strip() for name in names}


def test_ros2_launch_applies_its_file_without_and_with_a_namespace(ros2, ros):
    assert 'namespace' in ros2('launch', 'pm_muscle', 'closed_loop.launch.py',
                               '--show-args').stdout
    ros2.start('launch', 'pm_muscle', 'closed_loop.launch.py', name='plain')
    ros2.start('launch', 'pm_muscle', 'closed_loop.launch.py', 'namespace:=rig1', name='rig1')
    for namespace in ('', '/rig1'):
        values = _launched_parameters(ros2, ros, namespace, ['reference.mode', 'trigger'])
        assert values == {'reference.mode': 'String value is: square',
                          'trigger': 'String value is: measurement'}, namespace
    # The namespaced loop runs: its controller tracks the file's square wave.
    tracked = wait_for(ros, ros.node(Node, 'probe'), '/rig1/tracked_reference')
    assert tracked[-1].position[0] in (0.015, 0.025)


def test_two_rigs_in_two_namespaces_from_one_users_file(ros2, ros, tmp_path):
    # As the README shows a user's file for several muscles: what is common under /**/,
    # what differs under each rig's namespace.
    users = tmp_path / 'rigs.yaml'
    users.write_text(yaml.safe_dump({
        '/**/pm_muscle_sim': {'ros__parameters': {'supply_pressure_bar': 5}},
        '/rig1/pm_muscle_sim': {'ros__parameters': {'load_kg': 2}},
        '/rig2/pm_muscle_sim': {'ros__parameters': {'load_kg': 8}},
        '/**/pm_muscle_controller': {'ros__parameters': {
            'law': 'pid', 'trigger': 'measurement',
            'reference': {'mode': 'sine', 'offset_m': 0.02, 'amplitude_m': 0.004,
                          'period_s': 10}}}}))
    for rig in ('rig1', 'rig2'):
        ros2.start('launch', 'pm_muscle', 'closed_loop.launch.py', f'namespace:={rig}',
                   f'params_file:={users}', name=rig)
    for rig, load in (('rig1', 2.0), ('rig2', 8.0)):
        _launched_parameters(ros2, ros, f'/{rig}', ['law'])
        assert ros.get_parameters(f'/{rig}/pm_muscle_sim',
                                  ['load_kg', 'supply_pressure_bar']) == [load, 5.0]
        assert ros.get_parameters(f'/{rig}/pm_muscle_controller',
                                  ['law', 'reference.mode']) == ['pid', 'sine']


def test_ident_recorder_and_simulator_in_a_namespace_through_ros2_run(ros2, ros, tmp_path):
    namespace = ['-r', '__ns:=/rig1']
    ros2.start('run', 'pm_muscle', 'simulator', '--ros-args', *namespace,
               '-p', 'publish_clock:=true', '-p', 'lockstep:=true', name='simulator')
    wait_for(ros, ros.node(Node, 'probe'), '/rig1/muscle_state', count=1)
    bag = tmp_path / 'bag'
    recorder = ros2('run', 'pm_muscle', 'ident_recorder', '--ros-args', *namespace,
                    '-p', 'use_sim_time:=true', '-p', 'load_kg:=2', '-p', 'settle_s:=1',
                    '-p', 'prbs.duration_s:=3', '-p', f'output:={bag}', timeout=120)
    assert 'FATAL' not in recorder.stdout + recorder.stderr
    condition, topics = read_bag(bag)
    assert condition['load_kg'] == 2.0 and len(topics['muscle_state']) == 300
    # The simulator took the recorder's condition through its namespaced parameter service.
    assert ros.get_parameters('/rig1/pm_muscle_sim', ['load_kg']) == [2.0]


def test_the_offline_tool_through_ros2_run(ros2, colcon_prefix):
    table_1 = colcon_prefix / 'share' / 'pm_muscle' / 'config' / 'paper_table1_models.yaml'
    gap = ros2('run', 'pm_muscle', 'pm-muscle', 'gap', table_1).stdout
    assert re.search(r'nominal plant \(eq. 11, gap\): G2', gap), gap
    helped = ros2('run', 'pm_muscle', 'pm-muscle', '--help').stdout
    assert '``' not in helped and 'offline tool' in helped


def test_the_daemon_is_stopped_by_each_test(ros2):
    # A verb without --no-daemon starts the daemon; the fixture's close stops it.
    ros2('node', 'list')
    started = time.monotonic()
    ros2.close()
    assert time.monotonic() - started < 30
    assert 'is not running' in ros2('daemon', 'status', check=False).stdout
