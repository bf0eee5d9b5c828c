"""The paper's identification campaign through the real nodes: nine PRBS bags.

Each condition is one experiment on a simulator of its own, started for it: the simulator
(lockstep, publishing ``/clock``) and ``ident_recorder`` (one experiment: it sets the condition
on the simulator through its parameter service, resets it, settles and records; it stamps with
the measurements, so it needs no ``/clock``) on a domain of their own.  A bag therefore depends
on its condition alone, not on the conditions before it nor on the timing of the run: the
same bags one condition at a time or several side by side (``workers``), and the noise of each
keyed from its own start, as the core's replay of the experiment
(:func:`pm_muscle_ident.core.calibration.simulate_experiment`) keys it.

The two nodes are composed into the worker's process by default (their node classes and
parameters, one ``EventsExecutor``), or with ``processes=True`` each in its own process as a
user would start them; the bags hold the same messages either way (a test).  A user runs the
whole campaign with one simulator and ``ident_recorder`` with ``campaign:=true``.  Bags that an
interrupted campaign left unfinished are discarded first and recorded again.
"""

import pathlib
import shutil
from typing import Callable, Optional

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name, PrbsExperiment
from pm_muscle_ident.experiments.side_by_side import run_side_by_side
from pm_muscle_ident.files.bags import message_count, partial_path
from pm_muscle_ident.session.ros_session import RosSession

SIMULATOR_LOCKSTEP = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.5}
"""A simulator in lockstep for a campaign of ``ident_recorder`` (as the tests start it)."""
CONDITION_TIMEOUT_S = 1200.0
"""Wall time one condition's experiment may take."""


def campaign_bags(folder: pathlib.Path) -> list[pathlib.Path]:
    """Return the campaign's bag paths in ``folder``, in the order of :data:`CAMPAIGN`."""
    return [folder / campaign_bag_name(*condition) for condition in CAMPAIGN]


def discard_unfinished(folder: pathlib.Path, experiment: PrbsExperiment,
                       log: Callable[[str], None]) -> None:
    """Remove interrupted recordings and bags with fewer samples than ``experiment`` has."""
    for bag in campaign_bags(folder):
        if partial_path(bag).exists():
            log(f'discarding the interrupted recording {bag.name}')
            shutil.rmtree(partial_path(bag))
        if bag.exists() and message_count(bag, 'muscle_state') != experiment.samples:
            log(f'discarding the incomplete bag {bag.name}')
            shutil.rmtree(bag)


def run_campaign(folder: pathlib.Path, experiment: PrbsExperiment, log_dir: FilePath,
                 log: Callable[[str], None] = print, error: type[Exception] = RuntimeError,
                 processes: bool = False, workers: Optional[int] = 1) -> None:
    """Record the campaign's missing bags into ``folder``; ``log`` is told the progress.

    ``experiment`` is the :class:`~pm_muscle_ident.core.experiment.PrbsExperiment` (its
    duration and settling time are passed to the recorder); ``workers`` conditions run side by
    side, each in a process and on a domain of its own (``None``: one per core; one at a time
    on the user's ``ROS_DOMAIN_ID``, see :func:`~pm_muscle_ident.session.isolation.side_by_side`);
    ``processes`` runs each condition's nodes in processes of their own instead of composing
    them.  Raises ``error`` if a node fails.
    """
    folder.mkdir(parents=True, exist_ok=True)
    discard_unfinished(folder, experiment, log)
    bags = campaign_bags(folder)
    pending = [(condition, bag) for condition, bag in zip(CAMPAIGN, bags) if not bag.exists()]
    progress = [len(bags) - len(pending)]
    log(f'{progress[0]}/{len(bags)} bags')

    def finished(bag, result):
        progress[0] += 1
        log(f'{progress[0]}/{len(bags)} bags')
    run_side_by_side(record_condition, {bag: (condition, bag, experiment, log_dir, processes,
                                              error) for condition, bag in pending},
                     workers, finished)


def record_condition(condition: tuple[float, float], bag: pathlib.Path,
                     experiment: PrbsExperiment, log_dir: FilePath, processes: bool = False,
                     error: type[Exception] = RuntimeError) -> None:
    """Record the experiment of ``condition`` (load [kg], supply [bar]) to ``bag``.

    On a simulator started for it; the nodes composed into this process, or with
    ``processes`` each in its own.  Raises ``error`` if a node fails.
    """
    load, supply = condition
    recorder_parameters = {'output': str(bag.resolve()), 'load_kg': float(load),
                           'supply_pressure_bar': float(supply),
                           'prbs.duration_s': experiment.duration_s,
                           'settle_s': experiment.settle_s}
    # The first measurement waits for the recorder, and the simulator for the recorder's first
    # command while it sets the condition: a lockstep timeout there (a loaded machine) would
    # advance the simulator a period, and shift the noise of the whole record by one sample.
    simulator_parameters = dict(SIMULATOR_LOCKSTEP, lockstep_subscribers=1,
                                lockstep_timeout_s=10.0)
    with RosSession(log_dir, events=not processes, error=error) as session:
        if processes:
            session.start('simulator', simulator_parameters, name=f'{bag.name}.simulator')
            recorder = session.start('ident_recorder', recorder_parameters,
                                     name=f'{bag.name}.recorder', may_exit=True)
            session.spin_until(lambda: recorder.poll() == 0, CONDITION_TIMEOUT_S,
                               f'the experiment {bag.name}')
            return
        simulator = session.compose('simulator', simulator_parameters, name=bag.name)
        recorder = session.compose('ident_recorder', recorder_parameters)
        session.spin_until(lambda: recorder.finished, CONDITION_TIMEOUT_S,
                           f'the experiment {bag.name}')
        if recorder.failed:
            raise error(f'the experiment {bag.name} failed: {recorder.failed}; see the log '
                        f'in {log_dir}')
        if simulator.lockstep_timeouts:
            # The simulator advanced without a command: the record is not the experiment.
            shutil.rmtree(bag, ignore_errors=True)
            raise error(f'the experiment {bag.name} stalled: the simulator advanced '
                        f'{simulator.lockstep_timeouts} period(s) without a command; see the '
                        f'log in {log_dir}')
