"""The paper's identification campaign through the real nodes: nine PRBS bags.

The simulator (lockstep, publishing ``/clock``) and ``ident_recorder`` (``campaign:=true``,
``resume:=true``; it stamps with the measurements, so it needs no ``/clock``) run on a domain
of their own, composed into this process by default (their node classes and parameters, one
``EventsExecutor``), or with ``processes=True`` each in its own process as a user would start
them.  The recorder sets each condition on the simulator through its parameter service and
answers every measurement, so the campaign runs deterministically, the same bags either way,
and as fast as the loop allows.  Bags that an interrupted campaign left unfinished are
discarded first and recorded again.
"""

import shutil

from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name
from pm_muscle_ident.files.bags import message_count, partial_path
from pm_muscle_ident.runtime.session import RosSession

SIMULATOR_LOCKSTEP = {'publish_clock': True, 'lockstep': True, 'lockstep_timeout_s': 0.5}
CAMPAIGN_TIMEOUT_S = 3600.0


def campaign_bags(folder):
    """Return the campaign's bag paths in ``folder``, in the order of :data:`CAMPAIGN`."""
    return [folder / campaign_bag_name(*condition) for condition in CAMPAIGN]


def discard_unfinished(folder, experiment, log):
    """Remove interrupted recordings and bags with fewer samples than ``experiment`` has."""
    for bag in campaign_bags(folder):
        if partial_path(bag).exists():
            log(f'discarding the interrupted recording {bag.name}')
            shutil.rmtree(partial_path(bag))
        if bag.exists() and message_count(bag, 'muscle_state') != experiment.samples:
            log(f'discarding the incomplete bag {bag.name}')
            shutil.rmtree(bag)


def run_campaign(folder, experiment, log_dir, log=print, error=RuntimeError, processes=False):
    """Record the campaign's missing bags into ``folder``; ``log`` is told the progress.

    ``experiment`` is the :class:`~pm_muscle_ident.core.experiment.PrbsExperiment` (its
    duration and settling time are passed to the recorder).  Raises ``error`` if a node fails.
    ``processes`` runs the two nodes in processes of their own instead of composing them.
    """
    folder.mkdir(parents=True, exist_ok=True)
    discard_unfinished(folder, experiment, log)
    bags = campaign_bags(folder)
    if all(bag.exists() for bag in bags):
        return
    reported = []
    recorder_parameters = {'output': str(folder.resolve()), 'campaign': True, 'resume': True,
                           'prbs.duration_s': experiment.duration_s,
                           'settle_s': experiment.settle_s}

    def finished():
        count = sum(bag.exists() for bag in bags)
        if not reported or reported[-1] != count:
            log(f'{count}/{len(bags)} bags')
            reported.append(count)
        return recorder.poll() == 0 if processes else recorder.finished

    with RosSession(log_dir, events=not processes, error=error) as session:
        if processes:
            session.start('simulator', SIMULATOR_LOCKSTEP, name='ident_simulator')
            recorder = session.start('ident_recorder', recorder_parameters, may_exit=True)
        else:
            session.compose('simulator', SIMULATOR_LOCKSTEP, name='identification')
            recorder = session.compose('ident_recorder', recorder_parameters)
        session.spin_until(finished, CAMPAIGN_TIMEOUT_S, 'the campaign')
        if not processes and recorder.failed:
            raise error(f'the campaign failed: {recorder.failed}; see the log in {log_dir}')
    log(f'{len(bags)}/{len(bags)} bags')
