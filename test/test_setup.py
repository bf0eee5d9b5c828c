"""The package builds with colcon into a ROS-style prefix and runs from there.

These tests need no ``ros2`` command (``test_ros2_cli.py`` drives the install with it): each
executable is resolved the way ``ros2 run`` resolves it, the ament index giving the package's
prefix and the executable being ``<prefix>/lib/pm_muscle/<executable>``.
"""

import os
import pathlib
import subprocess
import sys

import pytest
from rclpy.node import Node
from sensor_msgs.msg import JointState

from helpers import copy_sources, installed_environment, ros2_run_path, site_packages

REPO = pathlib.Path(__file__).resolve().parent.parent
EXECUTABLES = ['simulator', 'controller', 'ident_recorder', 'pm-muscle']


def test_colcon_installs_the_ament_layout(colcon_prefix):
    share = colcon_prefix / 'share' / 'pm_muscle'
    assert (colcon_prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
            / 'pm_muscle').is_file()
    assert (share / 'package.xml').is_file()
    assert (share / 'config' / 'simulator.yaml').is_file()
    assert (share / 'config' / 'paper_table1_models.yaml').is_file()
    assert (share / 'config' / 'closed_loop.yaml').is_file()
    assert (share / 'launch' / 'closed_loop.launch.py').is_file()
    site = site_packages(colcon_prefix)
    for case in ('case1_steps.yaml', 'case2_square.yaml', 'case3_sine.yaml'):
        assert (site / 'pm_muscle_ident' / 'files' / 'cases' / case).is_file(), case
    for executable in EXECUTABLES:
        path = ros2_run_path(colcon_prefix, executable)
        assert path.is_file() and os.access(path, os.X_OK), path


def _flattened(tree, prefix=''):
    for key, value in tree.items():
        if isinstance(value, dict):
            yield from _flattened(value, f'{prefix}{key}.')
        else:
            yield f'{prefix}{key}', value


def test_the_simulators_parameters_file_states_its_defaults():
    # The file users start from: every parameter the node declares, at the node's default
    # (it once kept an older rig's effects, and the params file ran another rig than the
    # calibrated default).
    import yaml
    from pm_muscle_sim.ros.simulator_parameters import PARAMETERS
    document = yaml.safe_load((REPO / 'config' / 'simulator.yaml').read_text())
    listed = dict(_flattened(document['/**/pm_muscle_sim']['ros__parameters']))
    defaults = {row.name: row.default for row in PARAMETERS}
    assert set(listed) == set(defaults)
    for name, value in listed.items():
        assert value == pytest.approx(defaults[name]) if isinstance(value, float) \
            else value == defaults[name], name


def test_colcon_compiles_the_plant_steps_and_the_filter(colcon_prefix, ros_domain):
    site = site_packages(colcon_prefix)
    assert list((site / 'pm_muscle_sim' / 'model').glob('_plant_steps*.so'))
    assert list((site / 'pm_muscle_ident' / 'core').glob('_linear_filter*.so'))
    result = subprocess.run(
        [sys.executable, '-c', 'from pm_muscle_sim.model import plant; '
         'print(plant.DEFAULT_CORE, plant.__file__)'],
        env=installed_environment(colcon_prefix, ros_domain), capture_output=True, text=True,
        timeout=60, cwd=colcon_prefix)     # not this checkout's copy
    assert result.returncode == 0, result.stderr
    core, where = result.stdout.split()
    assert core == 'compiled' and where.startswith(str(site))


def test_installed_simulator_runs_with_the_installed_params_file(colcon_prefix, ros, tmp_path):
    states = []
    node = ros.node(Node, 'layout_probe')
    node.create_subscription(JointState, 'muscle_state', states.append, 10)
    params_file = colcon_prefix / 'share' / 'pm_muscle' / 'config' / 'simulator.yaml'
    log = open(tmp_path / 'installed-simulator.log', 'wb')
    process = subprocess.Popen(
        [str(ros2_run_path(colcon_prefix, 'simulator')), '--ros-args',
         '--params-file', str(params_file), '-p', 'load_kg:=2.0'],
        env=installed_environment(colcon_prefix, ros.claim), stdout=log,
        stderr=subprocess.STDOUT, cwd=tmp_path, start_new_session=True)
    try:
        ros.spin_until(lambda: len(states) > 10 or process.poll() is not None,
                       message='measurements from the installed simulator')
        assert process.poll() is None, (tmp_path / 'installed-simulator.log').read_text()
        assert ros.get_parameters('pm_muscle_sim', ['load_kg']) == [2.0]
    finally:
        from pm_muscle_ident.session.processes import stop_process
        assert stop_process(process) == 0
        log.close()
    text = (tmp_path / 'installed-simulator.log').read_text()
    assert 'simulating the realistic model, 2 kg at 5 bar' in text   # the params file's


def test_installed_recorder_validates_its_output(colcon_prefix, ros_domain):
    result = subprocess.run([str(ros2_run_path(colcon_prefix, 'ident_recorder'))],
                            env=installed_environment(colcon_prefix, ros_domain),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert 'output:=<bag or folder> is required' in result.stderr


def test_installed_controller_validates_its_law(colcon_prefix, ros_domain):
    result = subprocess.run([str(ros2_run_path(colcon_prefix, 'controller')), '--ros-args',
                             '-p', 'law:=/no/such/controller.yaml'],
                            env=installed_environment(colcon_prefix, ros_domain),
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert 'cannot read' in result.stderr


def venv_has_the_package():
    return subprocess.run([sys.executable, '-m', 'pip', 'show', '--quiet', 'pm-muscle'],
                          capture_output=True, timeout=60).returncode == 0


def test_pip_install_puts_the_executables_on_path(tmp_path):
    installed_before = venv_has_the_package()     # make's editable install, where it ran
    source = tmp_path / 'src'
    source.mkdir()
    copy_sources(source)
    prefix = tmp_path / 'prefix'
    result = subprocess.run(
        # --ignore-installed: else pip uninstalls the venv's own (editable) copy first.
        [sys.executable, '-m', 'pip', 'install', '--quiet', '--no-deps', '--no-index',
         '--no-build-isolation', '--ignore-installed', '--prefix', str(prefix), str(source)],
        capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stdout + result.stderr
    for executable in EXECUTABLES:
        assert (prefix / 'bin' / executable).is_file(), executable
    help_text = subprocess.run([str(prefix / 'bin' / 'pm-muscle'), '--help'],
                               capture_output=True, text=True, timeout=60,
                               env=dict(os.environ, PYTHONPATH=str(
                                   prefix / 'lib' / f'python{sys.version_info.major}.'
                                   f'{sys.version_info.minor}' / 'site-packages')))
    assert help_text.returncode == 0 and 'step' in help_text.stdout
    assert venv_has_the_package() == installed_before, \
        "the venv's own copy of the package was uninstalled"


def test_setup_installs_the_executables_that_the_runtime_starts():
    import ast
    from pm_muscle_ident.tool import cli
    from pm_muscle_ident.session.processes import NODE_EXECUTABLES
    tree = ast.parse((REPO / 'setup.py').read_text())
    scripts = next(node for node in ast.walk(tree) if isinstance(node, ast.Dict)
                   and any(isinstance(k, ast.Constant) and k.value == 'console_scripts'
                           for k in node.keys))
    entries = dict(item.value.split(' = ') for item in scripts.values[0].elts)
    expected = {name: f'{module.__name__}:main' for name, module in NODE_EXECUTABLES.items()}
    expected['pm-muscle'] = f'{cli.__name__}:main'
    assert entries == expected
    assert sorted(entries) == sorted(EXECUTABLES)
