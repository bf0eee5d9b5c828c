"""A valve step on the simulator node, over ROS topics: the package's first end-to-end job.

The simulator runs in its own process in lockstep; a :class:`ValveDriver` in this process
holds the valve at 0 V, steps it at ``step_time`` and answers every measurement, so the run is
deterministic and as fast as the two processes allow.
"""

import dataclasses
import os
import tempfile
import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

from pm_muscle_sim import isolation, processes
from pm_muscle_sim.valve_driver import ValveDriver


@dataclasses.dataclass
class StepRun:
    """What a valve-step run recorded.

    Per answered sample its time [s], contraction [m] and valve command [V]; the wall time
    from the first answered sample to the last [s], the wall time before it (starting the
    simulator process and discovery) [s], and where the simulator's log is.
    """

    time: list
    contraction: list
    voltage: list
    wall_time: float
    startup_time: float
    simulator_log: str


def run_valve_step(voltage, step_time, duration, simulator_parameters=None, log_dir=None,
                   wall_timeout=600.0):
    """Step the simulator's valve from 0 V to ``voltage`` at ``step_time``; record ``duration``.

    ``simulator_parameters`` are extra ROS parameters of the simulator (``load_kg``, ...).
    Raises RuntimeError if the simulator dies or the run exceeds ``wall_timeout``.
    """
    log_dir = log_dir or tempfile.mkdtemp(prefix='pm_muscle-step-')
    log_path = os.path.join(log_dir, 'simulator.log')
    parameters = dict(simulator_parameters or {})
    parameters.update(publish_clock=True, lockstep=True)
    with isolation.claim_domain_id() as claim:
        isolation.isolate_this_process(claim)
        context = rclpy.Context()
        rclpy.init(args=[], context=context, domain_id=claim.domain_id)
        simulator = None
        try:
            driver = ValveDriver(lambda t, y: voltage if t >= step_time else 0.0,
                                 context=context)
            executor = SingleThreadedExecutor(context=context)
            executor.add_node(driver)
            simulator = processes.start_node('simulator', claim.environment(), log_path,
                                             parameters)
            start = time.monotonic()
            first = []

            def done():
                if not first and driver.last_time is not None:
                    first.append(time.monotonic())
                return driver.last_time is not None and driver.last_time >= duration
            try:
                processes.spin_until(executor, done, {'simulator': simulator},
                                     start + wall_timeout,
                                     f'the step run did not finish in {wall_timeout:g} s')
            except RuntimeError as error:
                raise RuntimeError(f'{error}; see {log_path}') from None
            end = time.monotonic()
            first = first[0]
            samples = list(driver.samples)
        finally:
            if simulator is not None:
                processes.stop_process(simulator)
            rclpy.try_shutdown(context=context)
    t, y, u = (list(column) for column in zip(*samples))
    return StepRun(t, y, u, end - first, first - start, log_path)
