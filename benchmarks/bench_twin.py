"""Benchmark: the twin fit of nine 12,000-sample bags, and its replays beside the core.

The nine records are the recorder's PRBS experiment on the realistic rig at Table 1's
conditions (the plant core, the potentiometer's noise), fitted from the paper's muscle and
our valve without any effect, as ``make reproduce``'s twin stage fits them, over the
machine's cores.  Its peer is the plant core itself, in the same run: one 120 s record
replayed by :func:`~pm_muscle_ident.core.twin.simulate` in this process (the real-time factor
of the core) — the ratio says how much of the fit's wall time the replays are.
"""

import multiprocessing
import os
import statistics
import time

from pm_muscle_ident.core import twin, twin_fit
from pm_muscle_ident.core.calibration import simulate_experiment
from pm_muscle_ident.core.experiment import CAMPAIGN, PrbsExperiment
from pm_muscle_sim.model import effects as effects_model, units
from pm_muscle_sim.model.plant import Rig
from pm_muscle_sim.model.sensor import PotentiometerParameters

REPLAYS = 20
FITS = 2


def _records():
    records = []
    for number, (load, bar) in enumerate(CAMPAIGN):
        u, y = simulate_experiment(Rig().at(load, units.bar_to_pa(bar)), PrbsExperiment(),
                                   PotentiometerParameters(seed=number))
        records.append(twin.TwinRecord(f'G{number + 1}', u, y, load, units.bar_to_pa(bar),
                                       0.01))
    return records


def run():
    records = _records()
    replay = []
    for _ in range(REPLAYS):
        start = time.perf_counter()
        twin.simulate(Rig(), records[4])
        replay.append(time.perf_counter() - start)
    one = statistics.median(replay)
    fits = []
    for _ in range(FITS):
        fit = twin_fit.fit_twin(records, Rig(effects=effects_model.IDEAL))
        fits.append(fit)
    seconds = [f.seconds for f in fits]
    rates = [f.evaluations / f.seconds for f in fits]
    samples = records[0].u.size
    rows = [
        ('replay of one 12,000-sample record on the core (realistic), this process',
         f'{one * 1e3:.1f} ms', f'{samples * 0.01 / one:.0f}× real time, '
         f'{1.0 / one:.0f} replays/s'),
        (f'twin fit of the nine records, {os.cpu_count()} processes, from the ideal model '
         f'({FITS} runs)', f'{min(seconds):.1f}–{max(seconds):.1f} s',
         f'{min(f.evaluations for f in fits)}–{max(f.evaluations for f in fits)} replays of '
         f'the 70 % estimation part, {min(rates):.0f}–{max(rates):.0f} replays/s'),
    ]
    return ('The twin fit (pm-muscle twin) beside the plant core it replays on',
            ('what', 'time', 'peer / rate'), rows)


if __name__ == '__main__':
    multiprocessing.freeze_support()
    title, header, rows = run()
    print(title)
    for row in rows:
        print(' | '.join(row))
