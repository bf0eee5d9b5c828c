"""Benchmark: the first-order prediction-error fit, its growth with the record, and its peers.

Synthetic data: Table 1's G2 (in m/V) under a 0/10 V PRBS (clock 1 s) with 0.05 mm of output
noise; median of repeated fits.  On the 12,000-sample record (the paper's 120 s at 100 Hz) the
same fit is timed beside its peers, each identifying b/(s + a) from the identical record:

* ``fit_pem`` with its minimizer as it was before the normal equations (each step from a QR
  of [J, ε]), on the same residuals;
* ``fit_pem`` minimizing with scipy's MINPACK Levenberg-Marquardt (``least_squares``, 'lm',
  the same tolerances and analytic Jacobian), which its own minimizer replaced before that;
* the implementation before that (finite-difference Jacobian, the simulated output by
  ``control.forced_response``), rebuilt here from the same residual;
* SIPPY (``sippy-unipi``, in requirements.txt): N4SID of order 1 and its output-error
  model OE(1, 1), both on mean-centred data as ours.

Ours and its previous implementations are timed round-robin, seven rounds, so that their
medians see the same machine.  Each row gives the b and a it found (continuous time, ZOH),
for the same accuracy.
"""

import math
import statistics
import time
import unittest.mock
import warnings

import control
import numpy as np
import scipy.linalg.lapack
import scipy.optimize

from pm_muscle_ident.core import fit, minimize
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.predictors import ArmaxErrors

TS = 0.01
TRUTH = (0.001464, 0.3376)


def record(samples, seed=0):
    truth = control.c2d(control.tf(TRUTH[0], [1.0, TRUTH[1]]), TS, 'zoh')
    u = prbs(samples, clock_period=100, levels=(0.0, 10.0), seed=3)
    y = np.asarray(control.forced_response(truth, U=u).outputs).ravel()
    return u, y + np.random.default_rng(seed).normal(0.0, 5e-5, samples)


def timed(function, repeats):
    times, result = [], None
    for _ in range(repeats):
        start = time.perf_counter()
        result = function()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def continuous(b, pole):
    """Return (b, a) of b/(s + a) from the discrete b/(z − pole) at TS (ZOH)."""
    a = -math.log(pole) / TS
    return b * a / (1.0 - pole), a


def ours(u, y):
    return fit.first_order_coefficients(fit.fit_pem(u, y, TS).continuous)


def with_minpack(u, y):
    """Fit as fit_pem did before its own minimizer: scipy's MINPACK driver, same tolerances."""
    def minpack(residuals, jacobian, start, max_evaluations, ftol=1e-12):
        solution = scipy.optimize.least_squares(residuals, start, jac=jacobian, method='lm',
                                                max_nfev=max_evaluations, xtol=1e-12,
                                                ftol=ftol)
        return minimize.Minimum(solution.x, solution.fun, solution.nfev)
    with unittest.mock.patch.object(fit, 'levenberg_marquardt', minpack):
        return ours(u, y)


def with_qr_step(u, y):
    """Fit with the minimizer the normal equations replaced (its QR step), same residuals."""
    with unittest.mock.patch.object(fit, 'levenberg_marquardt', qr_levenberg_marquardt):
        return ours(u, y)


def qr_levenberg_marquardt(residuals, jacobian, start, max_evaluations, xtol=1e-12,
                           ftol=1e-12, gtol=1e-8):
    """Minimize as the fit's minimizer did: each step from a LAPACK QR of [J, ε]."""
    x = np.array(start, dtype=float)
    count = x.size
    errors = residuals(x)
    cost = float(errors @ errors)
    evaluations, damping, scale = 1, 1e-3, np.zeros(count)
    while True:
        J = jacobian(x)
        norms = np.sqrt(np.einsum('ij,ij->j', J, J))
        scale = np.maximum(scale, norms)
        scale[scale == 0.0] = 1.0
        factor = scipy.linalg.lapack.dgeqrf(np.column_stack([J, errors]))[0]
        R, projected = np.triu(factor[:count, :count]), factor[:count, count]
        gradient = R.T @ projected
        if cost == 0.0 or np.max(np.abs(gradient) / (scale * math.sqrt(cost))) <= gtol:
            return minimize.Minimum(x, errors, evaluations)
        while True:
            if evaluations >= max_evaluations:
                raise fit.FitError('the prediction-error minimization did not converge in '
                                   f'{max_evaluations} evaluations')
            system = np.vstack([R, math.sqrt(damping) * np.diag(scale)])
            step = np.linalg.lstsq(system, np.r_[-projected, np.zeros(count)], rcond=None)[0]
            predicted = float(projected @ projected - np.sum((projected + R @ step) ** 2))
            trial = x + step
            trial_errors = residuals(trial)
            evaluations += 1
            with np.errstate(over='ignore', invalid='ignore'):   # a step into instability
                trial_cost = float(trial_errors @ trial_errors)
            actual = cost - trial_cost       # NaN where the trial's errors are not finite
            ratio = actual / predicted if predicted > 0.0 else -1.0
            if ratio > 1e-4:
                break
            damping *= 4.0
        previous_cost = cost
        x, errors, cost = trial, trial_errors, trial_cost
        damping *= max(1.0 / 3.0, 1.0 - (2.0 * ratio - 1.0) ** 3)
        if (np.linalg.norm(scale * step) <= xtol * np.linalg.norm(scale * x)
                or (abs(actual) <= ftol * previous_cost and predicted <= ftol * previous_cost)):
            return minimize.Minimum(x, errors, evaluations)


def previous(u, y):
    """Fit as it was done before: finite differences for the Jacobian, output by dlsim."""
    split = int(round(u.size * 0.7))
    ue, ye = u[:split] - u[:split].mean(), y[:split] - y[:split].mean()
    arx = fit.arx_least_squares(ue, ye, 1)
    errors = ArmaxErrors(ue, ye, 1, 1, 1)
    solution = scipy.optimize.least_squares(errors.residuals, np.r_[arx[:2], 0.0, arx[2]],
                                            method='lm', xtol=1e-12, ftol=1e-12)
    a1, b1 = solution.x[:2]
    system = control.ss(-a1, b1, 1.0, 0.0, TS)
    control.forced_response(system, U=u[split:] - u[:split].mean())   # the held-out figure
    return continuous(b1, -a1)


def sippy(method):
    from sippy_unipi import system_identification

    def identify(u, y):
        with warnings.catch_warnings():
            warnings.simplefilter('ignore')
            if method == 'N4SID':
                model = system_identification(y, u, 'N4SID', tsample=TS, centering='MeanVal',
                                              SS_fixed_order=1)
                A, B, C = (float(np.ravel(m)[0]) for m in (model.A, model.B, model.C))
                return continuous(B * C, A)
            model = system_identification(y, u, 'OE', tsample=TS, centering='MeanVal',
                                          OE_orders=[1, 1, 0])
        num = np.trim_zeros(np.ravel(model.G.num[0][0]), 'f')
        den = np.ravel(model.G.den[0][0])
        return continuous(float(num[-1] / den[0]), float(-den[-1] / den[0]))
    return identify


def run():
    rows = []
    for samples, repeats in ((10 ** 4, 7), (12000, 7), (10 ** 5, 5), (10 ** 6, 3)):
        u, y = record(samples)
        median, _ = timed(lambda: fit.fit_pem(u, y, TS), repeats)
        rows.append(('fit_pem', f'{samples:,}', f'{median * 1e3:.1f} ms',
                     f'{median / samples * 1e9:.0f} ns', '', '', f'{repeats}'))
    u, y = record(12000)
    # Ours and its previous implementations round-robin, so that each median sees the same
    # machine (this VM's speed moves within a minute); SIPPY's, seconds each, after them.
    mine = (('fit_pem (this)', ours), ('fit_pem with its QR step (previous)', with_qr_step),
            ('fit_pem with MINPACK (before that)', with_minpack),
            ('finite differences (before that)', previous))
    times, found = {name: [] for name, _ in mine}, {}
    for _ in range(7):
        for name, identify in mine:
            median, found[name] = timed(lambda: identify(u, y), 1)
            times[name].append(median)
    base = statistics.median(times['fit_pem (this)'])
    results = [(name, statistics.median(times[name]), found[name], 7) for name, _ in mine]
    for name, identify in (('SIPPY N4SID(1)', sippy('N4SID')), ('SIPPY OE(1, 1)', sippy('OE'))):
        median, estimate = timed(lambda: identify(u, y), 3)
        results.append((name, median, estimate, 3))
    for name, median, (b, a), repeats in results:
        if name == 'fit_pem (this)':
            rows.insert(4, (name, '12,000', f'{median * 1e3:.1f} ms', '', f'{b:.6f}',
                            f'{a:.4f}', f'{repeats}'))
            continue
        ratio = median / base
        shown = f'{ratio:.1f}' if ratio < 10 else f'{ratio:.0f}'     # not "1x" for 1.25x
        rows.append((name, '12,000', f'{median * 1e3:.1f} ms ({shown}x ours)', '',
                     f'{b:.6f}', f'{a:.4f}', f'{repeats}'))
    rows.append(('truth', '', '', '', f'{TRUTH[0]:.6f}', f'{TRUTH[1]:.4f}', ''))
    return ('First-order PEM fit, and its peers on the same record',
            ('fit', 'samples', 'time (median)', 'per sample', 'b [m/(V s)]', 'a [1/s]',
             'runs'), rows)


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
