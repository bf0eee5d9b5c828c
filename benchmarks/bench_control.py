"""Benchmark: compute time of the control laws per tick, and of the robust-control toolkit.

Per-tick times are the median over repeated runs of 20,000 updates; the synthesis and metric
times the median of repeated calls.  The first-order gaps are timed beside the general
algorithms they replace for first-order plants (still used for every other plant).  The
6-state case is a random stable 2x2 plant (seed 0), standing in for SLICOT's SB10ID example,
whose data are not available here.
"""

import statistics
import time

import control
import numpy as np

from pm_muscle_control.core import robust
from pm_muscle_control.core.laws import paper_hinf, paper_pid
from pm_muscle_control.core.robust import gapmetric, ncfsyn, select_nominal

TS = 0.01
REPEATS = 7


def per_call(function, calls):
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        for _ in range(calls):
            function()
        times.append((time.perf_counter() - start) / calls)
    return statistics.median(times), min(times), max(times)


def law_tick(law):
    rng = np.random.default_rng(0)
    measurements = iter(rng.uniform(0.0, 0.04, 10 ** 6).tolist())
    return lambda: law.update(0.02, next(measurements))


def run():
    s = control.tf('s')
    table = [(0.1691, 0.3641), (0.1464, 0.3376), (0.1307, 0.3190), (0.1535, 0.3303),
             (0.1439, 0.3260), (0.1362, 0.3307), (0.1520, 0.3216), (0.1478, 0.3284),
             (0.1332, 0.3137)]
    plants = [b / (s + a) for b, a in table]
    six_state = _stable_six_state()
    cases = [
        ('H∞ law (eq. 14), one tick', law_tick(paper_hinf(TS)), 20000, 1e6, 'µs'),
        ('PID law, one tick', law_tick(paper_pid(TS)), 20000, 1e6, 'µs'),
        ('ncfsyn(G2, 49.86/s)', lambda: ncfsyn(plants[1], 49.86 / s), 20, 1e3, 'ms'),
        ('gapmetric(G1, G2)', lambda: gapmetric(plants[0], plants[1]), 20, 1e3, 'ms'),
        ('gapmetric(G1, G2), general algorithms (previous)',
         lambda: general_gaps(plants[0], plants[1]), 3, 1e3, 'ms'),
        ('select_nominal(Table 1), 36 pairs', lambda: select_nominal(plants), 3, 1e3, 'ms'),
        ('select_nominal(Table 1), general algorithms (previous)',
         lambda: [general_gaps(p, q) for i, p in enumerate(plants) for q in plants[i + 1:]],
         1, 1e3, 'ms'),
        ('ncfsyn, 6-state 2x2 plant', lambda: ncfsyn(six_state), 10, 1e3, 'ms'),
        ('gapmetric, 6-state 2x2 plants', lambda: gapmetric(six_state, 1.1 * six_state), 5,
         1e3, 'ms'),
    ]
    rows = []
    for name, function, calls, scale, unit in cases:
        median, low, high = per_call(function, calls)
        rows.append((name, f'{median * scale:.3g} {unit}',
                     f'{low * scale:.3g}-{high * scale:.3g} {unit}'))
    return ('Control laws and robust-control toolkit', ('operation', 'time (median)',
                                                        f'range of {REPEATS} runs'), rows)


def general_gaps(P1, P2):
    """Return the gaps by the two-block H∞ bisection and the frequency sweep, as before."""
    return robust._general_gaps(control.ss(P1), control.ss(P2), 1e-3)


def _stable_six_state():
    rng = np.random.default_rng(0)
    A = rng.standard_normal((6, 6))
    A -= (np.max(np.linalg.eigvals(A).real) + 1.0) * np.eye(6)
    return control.ss(A, rng.standard_normal((6, 2)), rng.standard_normal((2, 6)),
                      np.zeros((2, 2)))


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
