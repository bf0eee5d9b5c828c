"""ament's code checks: flake8 with ament_flake8's configuration and pep257 docstrings."""

import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parent.parent


def test_flake8_and_pep257():
    # setup.cfg holds ament_flake8's settings; flake8-docstrings runs the pep257 checks.
    result = subprocess.run([sys.executable, '-m', 'flake8'], cwd=REPO, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_cores_do_not_import_ros():
    cores = ['pm_muscle_sim/units.py', 'pm_muscle_sim/muscle.py', 'pm_muscle_sim/valve.py',
             'pm_muscle_sim/plant.py', 'pm_muscle_sim/sensor.py', 'pm_muscle_sim/response.py',
             'pm_muscle_sim/isolation.py', 'pm_muscle_sim/processes.py',
             'pm_muscle_control/lti.py', 'pm_muscle_control/robust.py',
             'pm_muscle_control/laws.py', 'pm_muscle_control/reference.py',
             'pm_muscle_control/controller_file.py', 'pm_muscle_ident/prbs.py',
             'pm_muscle_ident/fit.py', 'pm_muscle_ident/models_file.py',
             'pm_muscle_ident/bags.py', 'pm_muscle_ident/paper.py',
             'pm_muscle_control/closed_loop.py', 'pm_muscle_control/sweep.py',
             'pm_muscle_ident/calibration.py', 'pm_muscle_ident/experiments.py',
             'pm_muscle_ident/pipeline.py', 'pm_muscle_ident/report.py']
    code = ('import importlib, sys\n'
            f'for path in {cores!r}:\n'
            "    importlib.import_module(path[:-3].replace('/', '.'))\n"
            "ros = sorted(m for m in sys.modules if m.split('.')[0] in "
            "('rclpy', 'rcl_interfaces', 'std_msgs', 'sensor_msgs'))\n"
            'assert not ros, ros\n')
    result = subprocess.run([sys.executable, '-c', code], cwd=REPO, capture_output=True,
                            text=True, timeout=60)
    assert result.returncode == 0, result.stderr
