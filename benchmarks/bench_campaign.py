"""Benchmark: wall time of the identification campaign in lockstep (nine conditions).

The defaults: 10 s settling and 120 s of PRBS per condition.  As ``pm-muscle reproduce`` runs
it (each condition on a simulator of its own, the simulator and ident_recorder composed into
one process), one condition at a time and two side by side; the same with each node in its own
process; and beside them the previous way, a user's with ``ros2 run``: one simulator and one
``ident_recorder`` with ``campaign:=true``, each in its own process.  One run of each.
"""

import pathlib
import shutil
import tempfile
import time

from pm_muscle_ident.core.experiment import CAMPAIGN, PrbsExperiment
from pm_muscle_ident.experiments.campaign import campaign_bags, run_campaign, SIMULATOR_LOCKSTEP
from pm_muscle_ident.session.ros_session import RosSession


def user_campaign(folder, experiment):
    """Run the campaign as a user does: two processes, ``campaign:=true``."""
    with RosSession(folder / 'logs') as session:
        session.start('simulator', SIMULATOR_LOCKSTEP)
        recorder = session.start('ident_recorder', {
            'output': str(folder / 'bags'), 'campaign': True,
            'prbs.duration_s': experiment.duration_s, 'settle_s': experiment.settle_s},
            may_exit=True)
        session.spin_until(lambda: recorder.poll() == 0, 3600.0, 'the campaign')
    if not all(bag.exists() for bag in campaign_bags(folder / 'bags')):
        raise RuntimeError('the campaign did not write its nine bags')


def wall_time(run):
    folder = pathlib.Path(tempfile.mkdtemp(prefix='pm_muscle-campaign-'))
    try:
        start = time.monotonic()
        run(folder)
        return time.monotonic() - start
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def run():
    experiment = PrbsExperiment()
    simulated = len(CAMPAIGN) * (experiment.settle_s + experiment.duration_s)

    def ours(processes, workers):
        return lambda folder: run_campaign(folder / 'bags', experiment, folder / 'logs',
                                           log=lambda text: None, processes=processes,
                                           workers=workers)
    layouts = (
        ('composed, a simulator per condition, one at a time', ours(False, 1)),
        ('composed, a simulator per condition, two side by side (make reproduce)',
         ours(False, 2)),
        ('processes, a simulator per condition, one at a time', ours(True, 1)),
        ('processes, one simulator, campaign:=true (previous; ros2 run)',
         lambda folder: user_campaign(folder, experiment)),
    )
    rows = []
    for name, campaign in layouts:
        wall = wall_time(campaign)
        rows.append((name, str(len(CAMPAIGN)), f'{simulated:g} s', f'{wall:.1f} s',
                     f'{simulated / wall:.1f}'))
    return ('Identification campaign in lockstep',
            ('nodes', 'conditions', 'simulated', 'wall time', 'real-time factor'), rows)


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
