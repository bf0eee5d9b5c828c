"""The prediction-error fit on synthetic data with a known answer, and its bad input."""

import math

import control
import numpy as np
import pytest
import scipy.optimize

from pm_muscle_ident.core.fit import (arx_least_squares, first_order_coefficients, fit_pem,
                                      FitError, levenberg_marquardt, nrmse_fit,
                                      simulated_output)
from pm_muscle_ident.core.minimize import predicted_reduction
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.predictors import ArmaxErrors

TS = 0.01


def synthetic(system, samples=12000, noise=5e-5, seed=0):
    u = prbs(samples, clock_period=100, levels=(0.0, 10.0), seed=3)
    y = np.asarray(control.forced_response(system, U=u).outputs).ravel()
    return u, y + np.random.default_rng(seed).normal(0.0, noise, samples)


@pytest.mark.parametrize('seed', [2, 11, 12])
def test_a_noise_model_at_the_unit_circle_still_converges(seed):
    # White output noise makes the ARMAX noise model C = A, whose root 1 − a·Ts lies a step
    # from the unit circle; on these records (60 s, a 0.5 s PRBS clock) the minimizer used to
    # step past it into an unstable predictor and crawl there until its 2000 evaluations ran
    # out.  A step that leaves the predictor unstable is now a failed step.
    truth = control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh')
    u = prbs(6000, clock_period=50, levels=(0.0, 10.0), seed=3)
    y = np.asarray(control.forced_response(truth, U=u).outputs).ravel()
    y = y + np.random.default_rng(seed).normal(0.0, 2e-5, u.size)
    result = fit_pem(u, y, TS)
    b, a = first_order_coefficients(result.continuous)
    assert b == pytest.approx(0.001464, rel=0.01) and a == pytest.approx(0.3376, rel=0.01)
    assert abs(result.c[0]) <= 1.0


def test_an_unstable_predictor_is_an_infinite_error():
    u, y = synthetic(control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh'), 2000)
    errors = ArmaxErrors(u - u.mean(), y - y.mean(), 1, 1, 1)
    assert np.all(np.isfinite(errors.residuals(np.array([-0.99, 1e-5, -0.999, 0.0]))))
    assert np.all(np.isinf(errors.residuals(np.array([-0.99, 1e-5, -1.001, 0.0]))))
    second = ArmaxErrors(u - u.mean(), y - y.mean(), 2, 2, 2)
    # C = (1 − 0.5 q⁻¹)(1 − 1.2 q⁻¹): one root outside.
    assert np.all(np.isinf(second.residuals(np.array([0.0, 0.0, 0.0, 0.0, -1.7, 0.6, 0.0]))))


def test_recovers_a_known_first_order_system_from_noisy_data():
    # Table 1's G2 in SI (m/V), discretized by ZOH: the continuous b and a come back.
    truth = control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh')
    u, y = synthetic(truth)
    result = fit_pem(u, y, TS, order=1)
    b, a = first_order_coefficients(result.continuous)
    assert b == pytest.approx(0.001464, rel=0.01)
    assert a == pytest.approx(0.3376, rel=0.01)
    pole = np.linalg.eigvals(result.discrete.A)[0]
    assert pole == pytest.approx(math.exp(-0.3376 * TS), rel=1e-4)
    assert result.fit_percent > 90.0


def test_recovers_a_second_order_system():
    truth = control.c2d(control.tf(0.01, [1.0, 3.0, 0.5]), TS, 'zoh')
    u, y = synthetic(truth, noise=1e-5)
    result = fit_pem(u, y, TS, order=2)
    poles = np.sort(np.linalg.eigvals(result.discrete.A).real)
    assert poles == pytest.approx(np.sort(np.linalg.eigvals(control.ss(truth).A).real),
                                  rel=1e-3)
    dc = control.dcgain(result.continuous.lti())
    assert dc == pytest.approx(0.02, rel=0.01)
    # The held-out fit estimates the state that the output does not measure (as compare).
    assert result.fit_percent > 99.0


def test_nrmse_and_simulate():
    truth = control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh')
    u, y = synthetic(truth, noise=0.0)
    result = fit_pem(u, y, TS)
    # Noise-free: the fitted model simulates the record itself.
    assert nrmse_fit(y, simulated_output(result, u, y0=y[0])) == pytest.approx(100.0, abs=1e-9)
    assert nrmse_fit(y, np.full_like(y, y.mean())) == pytest.approx(0.0)
    # An offset of a tenth of the output's spread: 100·(1 − ‖0.1σ‖/‖y − ȳ‖) = 90 %.
    assert nrmse_fit(y, y + 0.1 * np.std(y)) == pytest.approx(90.0, abs=1e-9)


@pytest.mark.parametrize('u, y, message', [
    (np.ones(5000), np.random.default_rng(0).normal(size=5000), 'constant'),
    (np.arange(100.0), np.arange(100.0), 'too short'),
    (np.r_[np.nan, np.ones(4999)], np.ones(5000), 'NaN'),
    (np.ones(10), np.ones(11), 'equal length'),
])
def test_bad_data_name_the_problem(u, y, message):
    with pytest.raises(FitError, match=message):
        fit_pem(u, y, TS)


def test_bad_order_and_sample_time():
    u, y = synthetic(control.c2d(control.tf(1.0, [1.0, 1.0]), TS))
    with pytest.raises(FitError, match='order'):
        fit_pem(u, y, TS, order=4)
    with pytest.raises(FitError, match='sample time'):
        fit_pem(u, y, 0.0)


def test_the_prediction_error_jacobian_is_the_finite_difference_one():
    # The analytic Jacobian the minimizer uses, against central differences of the residual.
    u, y = synthetic(control.c2d(control.tf(0.01, [1.0, 3.0, 0.5]), TS, 'zoh'), samples=3000)
    errors = ArmaxErrors(u - u.mean(), y - y.mean(), 2, 2, 2)
    theta = np.array([-1.9, 0.91, 2e-5, 1e-5, 0.3, -0.2, 1e-6])
    steps = 1e-6 * np.maximum(np.abs(theta), 1e-3)
    numeric = np.column_stack([
        (errors.residuals(theta + np.eye(theta.size)[i] * h)
         - errors.residuals(theta - np.eye(theta.size)[i] * h)) / (2 * h)
        for i, h in enumerate(steps)])
    assert errors.jacobian(theta) == pytest.approx(numeric, rel=1e-5, abs=1e-9)


@pytest.mark.parametrize('order', [1, 2])
def test_simulated_output_is_the_state_space_simulation(order):
    denominator = [1.0, 3.0, 0.5] if order == 2 else [1.0, 0.3376]
    plant = control.tf(0.01 if order == 2 else 0.001464, denominator)
    u, y = synthetic(control.c2d(plant, TS, 'zoh'), noise=1e-5)
    result = fit_pem(u, y, TS, order=order)
    x0 = np.r_[y[0] - result.y_offset, np.zeros(order - 1)]
    expected = np.asarray(control.forced_response(result.discrete.lti(), U=u - result.u_offset,
                                                  X0=x0).outputs).ravel() + result.y_offset
    assert simulated_output(result, u, y0=y[0]) == pytest.approx(expected, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize('order, plant', [
    (1, control.tf(0.001464, [1.0, 0.3376])),
    (2, control.tf(0.01, [1.0, 3.0, 0.5])),
    (3, control.tf(0.05, [1.0, 4.0, 3.5, 0.5])),
])
def test_the_minimizer_finds_minpacks_minimum(order, plant):
    # The fit's own Levenberg-Marquardt against MINPACK's (scipy's least_squares, 'lm'),
    # with the same tolerances from the same ARX start: the same minimum.
    u, y = synthetic(control.c2d(plant, TS, 'zoh'), samples=6000, noise=2e-5)
    u, y = u - u.mean(), y - y.mean()
    arx = arx_least_squares(u, y, order)
    start = np.r_[arx[:2 * order], np.zeros(order), arx[2 * order]]
    errors = ArmaxErrors(u, y, order, order, order)
    ours = levenberg_marquardt(errors.residuals, errors.jacobian, start, 2000)
    minpack = scipy.optimize.least_squares(errors.residuals, start, jac=errors.jacobian,
                                           method='lm', xtol=1e-12, ftol=1e-12)
    assert minpack.success
    assert ours.x == pytest.approx(minpack.x, rel=1e-6, abs=1e-12)
    assert ours.fun @ ours.fun == pytest.approx(minpack.fun @ minpack.fun, rel=1e-12)
    assert np.array_equal(ours.fun, errors.residuals(ours.x))


def test_the_minimizer_rejects_steps_into_non_finite_errors_and_gives_up_in_time():
    # Rosenbrock's valley, with errors that are not finite below x2 = -0.5, where the first
    # Gauss-Newton step lands: the damping must grow past them and still reach (1, 1); a
    # budget too small to get there is an error.
    rejected = []

    def residuals(x):
        if x[1] < -0.5:
            rejected.append(x)
            return np.array([np.inf, np.nan])
        return np.array([10.0 * (x[1] - x[0] ** 2), 1.0 - x[0]])

    def jacobian(x):
        return np.array([[-20.0 * x[0], 10.0], [-1.0, 0.0]])
    found = levenberg_marquardt(residuals, jacobian, [-1.2, 1.0], 500)
    assert found.x == pytest.approx([1.0, 1.0], abs=1e-9)
    assert np.all(np.isfinite(found.fun)) and rejected
    with pytest.raises(FitError, match='did not converge in 3 evaluations'):
        levenberg_marquardt(residuals, jacobian, [-1.2, 1.0], 3)


def test_a_fit_crosses_a_process_boundary_whole():
    # A pool of processes (pm-muscle reproduce) hands fits back pickled.
    import pickle
    u, y = synthetic(control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh'), 3000)
    result = fit_pem(u, y, TS, structure='bj', delay=2)
    copy = pickle.loads(pickle.dumps(result))
    assert copy.plant_parameters.tolist() == result.plant_parameters.tolist()
    assert np.array_equal(copy.covariance, result.covariance)
    assert np.array_equal(copy.discrete.A, result.discrete.A) and copy.discrete.dt == TS
    assert copy.residuals.summary() == result.residuals.summary()
    assert copy.delay_s == result.delay_s == 0.01


def test_a_model_without_a_continuous_equivalent_says_what_fit_can_change():
    # A negative real pole: MATLAB's d2c would offer Tustin, which fit does not.
    from pm_muscle_ident.core.errors import FitError
    from pm_muscle_ident.core.fit import _plant_models
    with pytest.raises(FitError) as raised:
        _plant_models('oe', np.array([0.5]), np.array([0.1]), np.array([]), 0.01)
    message = str(raised.value)
    assert message == ('no continuous-time equivalent: a negative real pole (z = -0.5) has no '
                       'real continuous ZOH equivalent; try another order or delay')


def test_the_predicted_reduction_is_the_linear_models_exactly():
    # The Levenberg–Marquardt gain ratio compares the actual reduction with this one: on a
    # linear ε(θ) the two are the same number.
    rng = np.random.default_rng(5)
    jacobian, errors, step = rng.normal(size=(40, 3)), rng.normal(size=40), rng.normal(size=3)
    expected = errors @ errors - (errors + jacobian @ step) @ (errors + jacobian @ step)
    assert predicted_reduction(jacobian.T @ errors, jacobian.T @ jacobian, step) == \
        pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize('structure, order', [('oe', 1), ('oe', 2), ('bj', 1)])
def test_an_output_error_fit_keeps_its_offset_and_its_held_out_fit(structure, order):
    # The output offset of OE and BJ is a parameter of its own beside each record's initial
    # states; read from an initial state instead, the held-out fit collapses (67 % → −65 %
    # for a lab OE(1)).
    if order == 2:
        plant = control.tf(0.01, [1.0, 3.0, 0.5])
    else:
        plant = control.tf(0.001464, [1.0, 0.3376])
    truth = control.c2d(plant, TS, 'zoh')
    u, y = synthetic(truth, noise=1e-5)
    result = fit_pem(u, y + 0.25, TS, order=order, structure=structure)
    split = int(round(u.size * 0.7))
    # The truth's own held-out fit, which noise alone limits.
    clean = np.asarray(control.forced_response(truth, U=u).outputs).ravel()
    best = nrmse_fit(y[split:] - y[split:].mean(), clean[split:] - clean[split:].mean())
    assert result.fit_percent >= best - 2.0, (result.fit_percent, best)
    # The operating point lies on the true static line y = 0.25 + G(1)·u.
    static = control.dcgain(truth)
    assert result.y_offset == pytest.approx(0.25 + static * result.u_offset, abs=1e-4)


def test_compare_starts_at_the_measured_first_output():
    # Only the states nothing measures are estimated: the first is the measured output.
    truth = control.c2d(control.tf(0.01, [1.0, 3.0, 0.5]), TS, 'zoh')
    u, y = synthetic(truth, noise=1e-4)
    result = fit_pem(u, y, TS, order=2)
    simulated = simulated_output(result, u[:3000], measured=y[:3000])
    assert simulated[0] == pytest.approx(y[0], rel=1e-12)


@pytest.mark.parametrize('structure', ['arx', 'armax', 'oe', 'bj'])
def test_the_held_out_residuals_are_every_held_out_sample(structure):
    truth = control.c2d(control.tf(0.001464, [1.0, 0.3376]), TS, 'zoh')
    u, y = synthetic(truth, samples=3000, noise=1e-4)
    result = fit_pem(u, y, TS, order=1, structure=structure, delay=2)
    assert result.residuals.samples == 3000 - int(round(3000 * 0.7))
