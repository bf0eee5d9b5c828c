"""Benchmark: what a fit a lab can trust costs, beside the bare fit and the issue's goals.

* The first-order ARMAX fit of the 12,000-sample record of ``bench_fit`` (Table 1's G2 under
  a PRBS) as ``fit_pem`` makes it, with its covariance, the held-out fit and the residual
  tests; beside it the bare minimization alone, timed round-robin, seven rounds.
* ``--order auto --delay auto`` (``fit_auto``) on the same record, for each structure.
* The nonparametric check of that fit (``spa`` around the shaped crossover), the worst
  shaped ν-gap over its 99 % region (192 plants), and a merge of four such records, seven
  rounds each.
* ``pm-muscle fit`` of a 12,000-sample bag (two minutes at 100 Hz, the paper's record) and of a
  30-minute bag (180,000 samples: 360,000 messages), MCAP with zstd chunks as ``ros2 bag
  record`` writes them, end to end in a process of its own: wall time and that process's peak
  resident memory (its VmHWM), seven and three runs.
"""

import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

from bench_fit import record, TS
import numpy as np
import scipy.signal

from pm_muscle_control.core.rational import Rational
from pm_muscle_ident.core import fit
from pm_muscle_ident.core.selection import fit_auto

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / 'test'))


def bare(u, y):
    split = int(round(u.size * 0.7))
    ue, ye = u[:split] - u[:split].mean(), y[:split] - y[:split].mean()
    return fit.minimize_prediction_errors('armax', ue, ye, 1, 1)


def long_bag(folder, samples=180_000):
    """Write a lab bag of ``samples``: a first-order plant with 3 samples of delay, ARMAX noise."""
    from helpers import lab_bag
    from pm_muscle_ident.core.prbs import prbs
    u = prbs(samples, clock_period=100, levels=(0.0, 10.0), seed=3)
    x = scipy.signal.lfilter([0.0, 0.0, 0.0, 1.5e-5], [1.0, -0.9966], u)
    e = np.random.default_rng(0).normal(0.0, 2e-5, samples)
    y = x + scipy.signal.lfilter([1.0, -0.5], [1.0, -0.9966], e)
    return lab_bag(pathlib.Path(folder) / f'lab{samples}', u, y, namespace='/rig1', extra=True,
                   compressed=True)


# The peak of this process's own memory, VmHWM: ru_maxrss would include the benchmark's
# (Linux carries a parent's peak into its children across fork and exec).
FIT_AND_PEAK = """
import re, sys
from pm_muscle_ident.tool import cli
status = cli.main(sys.argv[1:])
with open('/proc/self/status') as file:
    print(re.search(r'VmHWM:\\s*(\\d+) kB', file.read()).group(1), file=sys.stderr)
sys.exit(status)
"""


def fit_process(bag):
    """Run ``pm-muscle fit`` on ``bag`` in a process of its own; return (wall s, peak RSS MB)."""
    start = time.perf_counter()
    done = subprocess.run([sys.executable, '-c', FIT_AND_PEAK, 'fit', str(bag), '--load-kg',
                           '4', '--supply-bar', '5'], check=True, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    wall = time.perf_counter() - start
    return wall, int(done.stderr.split()[-1]) / 1024.0


def fit_row(what, samples, runs, goal):
    """Return the table row of ``pm-muscle fit`` runs, (wall s, peak MB) each."""
    walls = [wall for wall, _ in runs]
    return (f'`pm-muscle fit` of {what}, end to end (a process)', samples,
            f'{statistics.median(walls):.2f} s (runs {min(walls):.2f}–{max(walls):.2f})',
            f'{max(peak for _, peak in runs):.0f} MB', str(len(runs)), goal)


def median_time(job, rounds=7):
    """Return the median wall time of ``job()`` over ``rounds`` calls [s]."""
    times = []
    for _ in range(rounds):
        start = time.perf_counter()
        job()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def guarantee_rows(u, y):
    """Time the spa check, the worst ν-gap over a region and a merge of four records."""
    import control

    from pm_muscle_ident.core.region import Estimate, response_of, worst_nu_gap
    from pm_muscle_ident.core.spectral import check_model
    from pm_muscle_sim.model import paper, units
    result = fit.fit_pem(u, y, TS)
    to_cm = units.plant_gain_si_to_paper(1.0)
    model_of = response_of(result.continuous)
    loop_of = response_of(result.continuous.scaled(to_cm).times(Rational(*paper.W1)))
    spa_time = median_time(lambda: check_model(u, y, TS, model_of, loop_of))
    estimate = Estimate.of_fit(result, scale=to_cm)
    nominal = response_of(control.tf([0.1464], [1.0, 0.3376]))
    weight = response_of(control.tf(*paper.W1))
    region_time = median_time(lambda: worst_nu_gap(estimate, nominal, weight, count=64))
    records = [record(12000, seed=seed) for seed in range(4)]
    merge_time = median_time(lambda: fit.fit_pem([r[0] for r in records],
                                                 [r[1] for r in records], TS), rounds=3)
    return [('the fit against `spa` (Hann, 1200 lags) from 0.1× to 10× the shaped crossover',
             '12,000', f'{spa_time * 1e3:.1f} ms', '', '7', ''),
            ("worst shaped ν-gap over the fit's 99 % region, 192 plants", '',
             f'{region_time * 1e3:.0f} ms', '', '7', ''),
            ('`--merge` of four such records, ARMAX(1)', '48,000',
             f'{merge_time * 1e3:.0f} ms', '', '3', '')]


def run():
    u, y = record(12000)
    rows = []
    times = {'fit_pem': [], 'bare': []}
    for _ in range(7):
        for name, job in (('fit_pem', lambda: fit.fit_pem(u, y, TS)),
                          ('bare', lambda: bare(u, y))):
            start = time.perf_counter()
            job()
            times[name].append(time.perf_counter() - start)
    with_all, alone = statistics.median(times['fit_pem']), statistics.median(times['bare'])
    rows.append(('first-order ARMAX fit with covariance, held-out fit and residual tests',
                 '12,000', f'{with_all * 1e3:.1f} ms', '', '7',
                 f'≤ 20 ms; the minimization alone {alone * 1e3:.1f} ms'))
    rows += guarantee_rows(u, y)
    for structure in ('armax', 'oe', 'bj'):
        runs = []
        for _ in range(3):
            start = time.perf_counter()
            result, delay, _ = fit_auto(u, y, TS, structure=structure, order='auto',
                                        delay='auto')
            runs.append(time.perf_counter() - start)
        rows.append((f'`--order auto --delay auto`, {structure.upper()}', '12,000',
                     f'{statistics.median(runs):.2f} s', '', '3',
                     f'≤ 0.5 s; chose order {result.order}, nk = {result.delay}'))
    with tempfile.TemporaryDirectory() as folder:
        short = long_bag(folder, samples=12_000)
        start = time.perf_counter()
        bag = long_bag(folder)
        written = time.perf_counter() - start
        runs = [fit_process(short) for _ in range(7)]
        rows.append(fit_row('a 12,000-sample bag', '12,000', runs, '≤ 0.8 s'))
        runs = [fit_process(bag) for _ in range(3)]
    rows.append(fit_row('a 30-minute bag', '180,000', runs,
                        f'≤ 2 s and ≤ 250 MB; the bag took {written:.0f} s to write with '
                        'rosbags'))
    return ('Fits a lab can trust: their cost, and the goals',
            ('what', 'samples', 'time (median)', 'peak memory', 'runs', 'goal, and beside it'),
            rows)
