"""The one-step predictors of ARX, ARMAX, OE and BJ: their errors and Jacobians."""

import control
import numpy as np
import pytest
import scipy.signal

from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.predictors import (ArmaxErrors, arx_regressors, BoxJenkinsErrors,
                                             start_index)

TS = 0.01
PLANT = control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh')
B, A = float(PLANT.num[0][0][0]), float(PLANT.den[0][0][1])


def record(delay, samples=3000, noise=None, seed=0):
    """Return a PRBS u through b q^-delay/(1 + a q^-1), y with ``noise`` added, and e."""
    u = prbs(samples, clock_period=20, levels=(-5.0, 5.0), seed=3)
    x = scipy.signal.lfilter(np.r_[np.zeros(delay), B], [1.0, A], u)
    e = np.random.default_rng(seed).normal(0.0, 2e-4, samples)
    return u, x + (e if noise is None else noise(e)), e


def numeric_jacobian(errors, theta):
    steps = 1e-6 * np.maximum(np.abs(theta), 1e-2)
    return np.column_stack([
        (errors.residuals(theta + np.eye(theta.size)[i] * h)
         - errors.residuals(theta - np.eye(theta.size)[i] * h)) / (2 * h)
        for i, h in enumerate(steps)])


@pytest.mark.parametrize('na, nb, nc, nk', [(1, 1, 1, 3), (2, 2, 2, 4), (2, 3, 0, 1)])
def test_the_armax_jacobian_is_the_finite_difference_one_at_any_delay(na, nb, nc, nk):
    u, y, _ = record(nk)
    errors = ArmaxErrors(u, y, na, nb, nc, nk)
    theta = np.r_[np.linspace(-0.9, 0.1, na) / na, np.full(nb, 1e-5),
                  np.linspace(0.3, -0.1, nc) / max(nc, 1), 1e-6]
    assert errors.size == theta.size
    assert errors.jacobian(theta) == pytest.approx(numeric_jacobian(errors, theta), rel=1e-5,
                                                   abs=1e-9)


@pytest.mark.parametrize('nb, nf, nc, nd, nk', [(1, 1, 0, 0, 1), (1, 1, 1, 1, 3),
                                                (2, 2, 2, 2, 2), (2, 1, 1, 2, 5)])
def test_the_box_jenkins_jacobian_is_the_finite_difference_one(nb, nf, nc, nd, nk):
    u, y, _ = record(nk)
    errors = BoxJenkinsErrors(u, y, nb, nf, nc, nd, nk)
    theta = np.r_[np.full(nb, 1.5e-5), np.linspace(-0.99, 0.05, nf) / nf,
                  np.linspace(0.2, -0.1, nc) / max(nc, 1),
                  np.linspace(-0.8, 0.1, nd) / max(nd, 1), 1e-4, np.linspace(1e-3, 0, nf)]
    assert errors.size == theta.size
    # F's pole near the unit circle leaves central differences good to about 1e-5 only.
    assert errors.jacobian(theta) == pytest.approx(numeric_jacobian(errors, theta), rel=1e-4,
                                                   abs=1e-9)


def test_at_the_true_parameters_each_predictor_leaves_the_noise_itself():
    # OE: y = B/F u + e, the record starting at rest: ε is e.
    u, y, e = record(3)
    oe = BoxJenkinsErrors(u, y, 1, 1, 0, 0, 3)
    assert oe.residuals(np.r_[B, A, 0.0, 0.0]) == pytest.approx(e, abs=1e-15)
    # BJ: y = B/F u + e/(1 − 0.9 q⁻¹): D/C (y − B/F u) with D = 1 − 0.9 q⁻¹, C = 1.
    u, y, e = record(2, noise=lambda e: scipy.signal.lfilter([1.0], [1.0, -0.9], e))
    bj = BoxJenkinsErrors(u, y, 1, 1, 1, 1, 2)
    assert bj.residuals(np.r_[B, A, 0.0, -0.9, 0.0, 0.0]) == pytest.approx(e, abs=1e-15)
    # ARMAX: A y = B u + C e, C = 1 − 0.5 q⁻¹: from its start, ε is e once C's memory of the
    # errors before it fades (0.5^40 of it is left after 40 samples).
    u, y, e = record(4, noise=lambda e: scipy.signal.lfilter([1.0, -0.5], [1.0, A], e))
    armax = ArmaxErrors(u, y, 1, 1, 1, 4)
    start = start_index(1, 1, 4)
    found = armax.residuals(np.r_[A, B, -0.5, 0.0])
    assert found[40:] == pytest.approx(e[start + 40:], abs=1e-15)


def test_arx_regressors_delay_the_input_by_nk():
    u = np.arange(10.0)
    y = 100.0 + np.arange(10.0)
    regressors, target = arx_regressors(u, y, 1, 2, 3)
    start = start_index(1, 2, 3)                    # the lags reach u(t − 4)
    assert start == 4 and np.array_equal(target, y[4:])
    assert np.array_equal(regressors[0], [-y[3], u[1], u[0], 1.0])


def test_an_unstable_noise_or_plant_denominator_is_an_infinite_error():
    u, y, _ = record(1)
    bj = BoxJenkinsErrors(u, y, 1, 1, 1, 1, 1)
    assert np.all(np.isinf(bj.residuals(np.r_[B, -1.001, 0.0, -0.9, 0.0, 0.0])))
    assert np.all(np.isinf(bj.residuals(np.r_[B, A, -1.2, -0.9, 0.0, 0.0])))
    assert np.all(np.isinf(bj.residuals(np.r_[B, A, np.nan, -0.9, 0.0, 0.0])))
    assert np.all(np.isfinite(bj.residuals(np.r_[B, A, 0.0, -0.9, 0.0, 0.0])))
