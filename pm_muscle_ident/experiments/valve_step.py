"""A valve step on the simulator node, over ROS topics: the package's first end-to-end job.

The simulator runs in its own process in lockstep (or, with ``composed=True``, its node in
this process); a :class:`ValveDriver` in this process holds the valve at 0 V, steps it at
``step_time`` and answers every measurement, so the run is deterministic and as fast as the
loop allows.
"""

import dataclasses
import time
from typing import Any, Mapping, Optional

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.ros.valve_driver import ValveDriver
from pm_muscle_ident.session.ros_session import RosSession


@dataclasses.dataclass
class StepRun:
    """What a valve-step run recorded.

    Per answered sample its time [s], contraction [m] and valve command [V]; the wall time
    from the first answered sample to the last [s], the wall time before it (starting the
    simulator process and discovery) [s], and where the simulator's log is.
    """

    time: list[float]
    contraction: list[float]
    voltage: list[float]
    wall_time: float
    startup_time: float
    simulator_log: str


def run_valve_step(voltage: float, step_time: float, duration: float,
                   simulator_parameters: Optional[Mapping[str, Any]] = None,
                   log_dir: Optional[FilePath] = None, wall_timeout: float = 600.0,
                   composed: bool = False) -> StepRun:
    """Step the simulator's valve from 0 V to ``voltage`` at ``step_time``; record ``duration``.

    ``simulator_parameters`` are extra ROS parameters of the simulator (``load_kg``, ...);
    ``composed`` creates the simulator node in this process instead of starting its
    executable.  Raises RuntimeError if the simulator dies or the run exceeds ``wall_timeout``.
    """
    # The first measurement waits for the driver, so the record starts at t = 0.
    parameters = dict(simulator_parameters or {}, publish_clock=True, lockstep=True,
                      lockstep_subscribers=1)
    # The driver has no timer: the EventsExecutor serves it.
    with RosSession(log_dir, events=True) as session:
        driver = session.add_node(ValveDriver, lambda t, y: voltage if t >= step_time else 0.0)
        start = time.monotonic()
        if composed:
            session.compose('simulator', parameters)
            log_path = session.log_dir / 'simulator.log'
        else:
            log_path = session.start('simulator', parameters).log_path
        first: list[float] = []

        def done():
            if not first and driver.last_time is not None:
                first.append(time.monotonic())
            return driver.last_time is not None and driver.last_time >= duration
        session.spin_until(done, wall_timeout, f'{duration:g} s of the step run')
        end = time.monotonic()
    t, y, u = (list(column) for column in zip(*driver.samples))
    period = 1.0 / parameters.get('publish_rate_hz', 100.0)
    check_lockstep_record(t, period, session.claim.domain_id)
    return StepRun(t, y, u, end - first[0], first[0] - start, str(log_path))


def check_lockstep_record(times: Any, period: float, domain_id: int) -> None:
    """Raise RuntimeError unless ``times`` are one lockstep run's: every period from 0 s.

    Anything else (samples missing, or stamps of another clock) means that another ROS system
    answered on the run's domain, and the record is not the simulator's.
    """
    steps = [b - a for a, b in zip(times, times[1:])]
    if not times or abs(times[0]) > 1e-9 or any(abs(s - period) > 1e-6 for s in steps):
        raise RuntimeError(f'the record is not one lockstep run of the simulator ({len(times)} '
                           f'samples from {times[0] if times else float("nan"):g} s): another '
                           f'ROS system on domain {domain_id}? Set ROS_DOMAIN_ID to a free one')
