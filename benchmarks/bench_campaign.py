"""Benchmark: wall time of the identification campaign in lockstep (nine conditions).

The simulator (lockstep) and ident_recorder (campaign, defaults: 10 s settling and 120 s of
PRBS per condition), composed into one process as ``pm-muscle reproduce`` runs them, and beside
it the same campaign with each node in its own process (the previous way, and a user's with
``ros2 run``); one run of each.
"""

import pathlib
import shutil
import tempfile
import time

from pm_muscle_ident.core.experiment import CAMPAIGN, PrbsExperiment
from pm_muscle_ident.runs.campaign import run_campaign


def campaign_wall_time(experiment, processes):
    folder = pathlib.Path(tempfile.mkdtemp(prefix='pm_muscle-campaign-'))
    try:
        start = time.monotonic()
        run_campaign(folder / 'bags', experiment, folder / 'logs', log=lambda text: None,
                     processes=processes)
        return time.monotonic() - start
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def run():
    experiment = PrbsExperiment()
    simulated = len(CAMPAIGN) * (experiment.settle_s + experiment.duration_s)
    rows = []
    for processes, name in ((False, 'composed (this)'), (True, 'processes (previous)')):
        wall = campaign_wall_time(experiment, processes)
        rows.append((name, str(len(CAMPAIGN)), f'{simulated:g} s', f'{wall:.1f} s',
                     f'{simulated / wall:.1f}'))
    return ('Identification campaign in lockstep',
            ('nodes', 'conditions', 'simulated', 'wall time', 'real-time factor'), rows)


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
