"""Closed-loop experiments through the real nodes, recorded to rosbag2 bags.

For each run of a case the simulator and the controller nodes run on a domain ID of their
own: the simulator in lockstep publishing ``/clock``, the controller answering each
measurement (``trigger:=measurement``) with the case's reference wave at the measurement's
stamp.  A :class:`~pm_muscle_ident.ros.closed_loop_recorder.ClosedLoopRecorder` listens to the
loop and records it until the run has its N samples.  The simulator holds its first
measurement until the controller and the recorder subscribe, and the run starts at the
controller's first answer.

The two nodes are composed into this process by default (the executables' node classes and
parameters, spun with the recorder by one ``EventsExecutor``: no hop to another process per
message); ``processes=True`` starts them as ``ros2 run`` would, each in its own process.
Either way the loop is in lockstep, so the bag holds the same messages (a test).  A run in
which the controller's watchdog vented the valve is refused: in lockstep that extra command
would have stepped the simulator.

A run with disturbances has the recorder apply them (on ``external_force`` and through the
simulator's ``load_kg``) and record what acted, to the period (see
:mod:`~pm_muscle_ident.ros.closed_loop_recorder`).  Through processes the recorder applies
each change as it reads the measurements, from a process of its own, and the loop does not
wait for it: the simulator is then paced at :data:`DISTURBED_MAX_SPEED` times real time, so
that a recorder behind the loop by a moment still makes each change within the run.
"""

import os
import pathlib
import shutil
import time
from typing import Any

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.files.bags import BagWriteError, JournalBagWriter, partial_path
from pm_muscle_ident.files.case_file import Case, Run
from pm_muscle_ident.ros.closed_loop_recorder import ClosedLoopRecorder
from pm_muscle_ident.session.ros_session import RosSession
from pm_muscle_sim.model import disturbances as disturbance_model

STARTUP_TIMEOUT_S = 60.0
"""Wall time the controller has to come up."""
DISTURBED_MAX_SPEED = 10.0
"""The simulator's ``lockstep_max_speed`` in a run with disturbances through processes."""


class ClosedLoopRunError(RuntimeError):
    """A closed-loop run that could not be completed, with the reason."""


def recording_path(bag: FilePath) -> pathlib.Path:
    """Return where the bag ``bag`` is recorded until the run is complete."""
    bag = pathlib.Path(bag)
    return bag.with_name(bag.name + '.recording')


def run_condition(case: Case, run: Run, law_label: str, law: object) -> dict[str, Any]:
    """Return what the bag of one closed-loop run records about it."""
    condition = {'case': case.name, 'run': run.label, 'law': law_label, 'controller': str(law),
                 'load_kg': run.load_kg, 'supply_pressure_bar': run.supply_pressure_bar,
                 'reference': run.reference.to_document(), 'samples': case.samples,
                 'sample_time_s': case.sample_time_s, 'settle_s': case.settle_s}
    if run.disturbances:    # as scheduled; the external_force and load_mass topics: as acted
        condition['disturbances'] = [item.to_document() for item in run.disturbances]
    return condition


def node_parameters(case: Case, run: Run,
                    law: object) -> tuple[dict[str, Any], dict[str, Any]]:
    """Return the (controller, simulator) parameters of one closed-loop run."""
    rate = 1.0 / case.sample_time_s
    # On sim time the watchdog counts simulated periods, as lockstep needs: on wall time the
    # controller would vent before the first measurement, and those commands would step the
    # simulator.  That costs the loop the simulator's /clock on every period.
    controller = {'law': str(law), 'use_sim_time': True, 'trigger': 'measurement',
                  'rate_hz': rate, **run.controller_parameters()}
    simulator = {'load_kg': run.load_kg, 'supply_pressure_bar': run.supply_pressure_bar,
                 'publish_rate_hz': rate, 'publish_clock': True, 'lockstep': True,
                 # the controller and the recorder see the run from its start
                 'lockstep_subscribers': 2}
    return controller, simulator


def run_closed_loop(case: Case, run: Run, law_label: str, law: object, bag: FilePath,
                    log_dir: FilePath, wall_timeout: float = 600.0, storage: str = 'mcap',
                    processes: bool = False) -> float:
    """Run one closed-loop experiment and record it to ``bag``; return the wall time [s].

    ``case`` is a :class:`~pm_muscle_ident.files.case_file.Case` and ``run`` one of its runs;
    ``law`` is the controller's ``law`` parameter (``hinf``, ``pid`` or a controller file),
    ``law_label`` its name in the bag's condition.  Raises :class:`ClosedLoopRunError` if a node
    dies, fails to start, or the run exceeds ``wall_timeout``; the bag is then not written.
    ``processes`` runs the nodes in processes of their own instead of composing them here.
    The bag is recorded under :func:`recording_path` and renamed when complete, so ``bag``
    exists only whole; an unfinished recording that a killed run left there is discarded.
    """
    bag = pathlib.Path(bag)
    if bag.exists():
        raise FileExistsError(f'{bag} exists: a bag is never overwritten')
    recording = recording_path(bag)
    for leftover in (recording, partial_path(recording)):    # what a killed run left
        shutil.rmtree(leftover, ignore_errors=True)
    started = time.monotonic()
    writer = JournalBagWriter(recording, run_condition(case, run, law_label, law),
                              storage=storage, disturbances=bool(run.disturbances),
                              storage_name=bag.name)
    try:
        _record(case, run, law, writer, pathlib.Path(log_dir), bag.name, wall_timeout,
                processes)
        writer.close()
    except BagWriteError as error:
        # A run is redone whole, never recovered: the unfinished bag goes, journal and all.
        writer.abort()
        raise ClosedLoopRunError(f'cannot write {bag}: {error.reason}; the unfinished bag is '
                                 'removed') from None
    except BaseException:
        writer.abort()
        # An interruption inside close() can leave the bag written but not yet renamed: it
        # is discarded with the journal, and a resumed run records it again.
        shutil.rmtree(recording, ignore_errors=True)
        raise
    os.replace(writer.path, bag)
    return time.monotonic() - started


def _record(case, run, law, writer, log_dir, name, wall_timeout, processes):
    """Run the nodes and the recorder until ``writer`` holds the whole run."""
    controller_parameters, simulator_parameters = node_parameters(case, run, law)
    if processes and run.disturbances:
        simulator_parameters['lockstep_max_speed'] = DISTURBED_MAX_SPEED
    with RosSession(log_dir, events=True, error=ClosedLoopRunError) as session:
        period_ns = int(round(case.sample_time_s * 1e9))
        recorder = session.add_node(
            ClosedLoopRecorder, writer, case.samples, period_ns,
            disturbance_model.changes(run.disturbances, case.sample_time_s), run.load_kg)
        # The controller first: the recorder must know its publishers before the simulator,
        # which holds its first measurement for the controller and the recorder
        # (lockstep_subscribers), starts the loop, or the first command could be missed.
        if processes:
            session.start('controller', controller_parameters, name=f'{name}.controller')
        else:
            controller = session.compose('controller', controller_parameters, name=name)
        session.spin_until(recorder.controller_is_up, STARTUP_TIMEOUT_S, 'the controller')
        if processes:
            session.start('simulator', simulator_parameters, name=f'{name}.simulator')
        else:
            simulator = session.compose('simulator', simulator_parameters)
        session.spin_until(lambda: recorder.done or recorder.failure, wall_timeout,
                           'the run to finish')
        if recorder.failure:
            raise ClosedLoopRunError(f'the recording is incomplete: {recorder.failure}')
        # Composed, the nodes' own counts are exact; from processes, their last diagnostics.
        timeouts = recorder.lockstep_timeouts if processes else simulator.lockstep_timeouts
        trips = recorder.watchdog_trips if processes else controller.watchdog_trips
        if timeouts:
            raise ClosedLoopRunError(
                f'the loop stalled: the simulator advanced {timeouts} period(s) without a '
                f'command; see the logs in {log_dir}')
        if trips:
            raise ClosedLoopRunError(
                f'the controller vented the valve {trips} time(s) (its watchdog tripped): '
                f'the run is not a closed loop; see the logs in {log_dir}')
