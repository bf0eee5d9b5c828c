"""Test harness: every ROS process of the test run is isolated to loopback and its own domain.

The whole run claims a ROS domain ID at import (before any test imports rclpy) and applies it to
this process; each test that starts nodes claims one more of its own, so that a node left by one
test can never be seen by the next.
"""

import os

# One BLAS thread per process: the suite's workers and the nodes they start already fill the
# cores, and OpenBLAS's own threads would spin for their turn (the CPU time they cost the
# suite is in benchmarks/RESULTS.md).  Set before anything loads numpy; the processes the
# tests start inherit it.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')

import pytest  # noqa: E402  (after the BLAS threads are set)

from pm_muscle_ident.session import isolation  # noqa: E402

_SESSION_CLAIM = isolation.claim_domain_id()
isolation.isolate_this_process(_SESSION_CLAIM)

# Node processes import the package from this checkout, wherever they start.
_REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.environ['PYTHONPATH'] = os.pathsep.join(
    [_REPO] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p])


@pytest.fixture
def ros_domain():
    """Claim a ROS domain ID for one test."""
    with isolation.claim_domain_id() as claim:
        yield claim


@pytest.fixture
def ros(ros_domain, tmp_path):
    """Give the test an rclpy context, executor and node launcher on its own domain.

    Spun by an EventsExecutor, as the package spins composed nodes: it takes each message as
    it comes, where the SingleThreadedExecutor rebuilds its wait set for each, and a test
    that listens to a lockstep loop keeps up with it on a busy machine.
    """
    from helpers import RosHarness
    harness = RosHarness(ros_domain, tmp_path)
    try:
        yield harness
    finally:
        harness.close()


@pytest.fixture
def small_disk(tmp_path):
    """Mount a 256 KiB file system (tmpfs) of the test's own; skip where none can be."""
    import subprocess
    mount = tmp_path / 'disk'
    mount.mkdir()
    made = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=256k', 'tmpfs', str(mount)],
                          capture_output=True, text=True)
    if made.returncode != 0:
        pytest.skip(f'cannot mount a small file system here: {made.stderr.strip()}')
    try:
        yield mount
    finally:
        subprocess.run(['umount', '-l', str(mount)], capture_output=True)


@pytest.fixture(scope='session')
def colcon_prefix(tmp_path_factory):
    """Build the package with colcon once for the run; return the install prefix."""
    from helpers import colcon_build
    return colcon_build(tmp_path_factory.mktemp('ws'))


@pytest.fixture(scope='session')
def lab_record():
    """Return (u [V], y [m], first-order fit (b [m/V], a)) of the core's PRBS experiment."""
    from pm_muscle_ident.core import calibration
    from pm_muscle_ident.core.experiment import PrbsExperiment
    from pm_muscle_ident.core.fit import first_order_coefficients, fit_pem
    from pm_muscle_sim.model.plant import PlantParameters
    u, y = calibration.simulate_experiment(PlantParameters(), PrbsExperiment())
    return u, y, first_order_coefficients(fit_pem(u, y, 0.01).continuous)


def pytest_report_header(config):
    """Show the isolation of the run."""
    return (f"ROS_DOMAIN_ID={os.environ['ROS_DOMAIN_ID']} "
            f"ROS_AUTOMATIC_DISCOVERY_RANGE={os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE']}")
