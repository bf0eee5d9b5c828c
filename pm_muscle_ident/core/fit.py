"""Black-box model fitting by the prediction-error method, as MATLAB's ``pem``/``ssest`` (no ROS).

The model is a discrete innovations-form state space of order n with one sample of delay,

    x(k+1) = A x(k) + B u(k) + K e(k),    y(k) = C x(k) + e(k),

parametrized in observer canonical form, which is the ARMAX model
A(q) y = B(q) u + C(q) e with A = 1 + a1 q⁻¹ + … + an q⁻ⁿ, B = b1 q⁻¹ + … + bn q⁻ⁿ and
C = 1 + c1 q⁻¹ + … + cn q⁻ⁿ.  The fit starts from least-squares ARX and minimizes the
one-step prediction errors ε = (A y − B u)/C by nonlinear least squares.  The deterministic
part is converted to continuous time by the inverse zero-order hold
(:func:`pm_muscle_control.core.robust.d2c`).  A constant in the equation error absorbs the
operating point, which is reported as the offsets of u and y.  The fit on held-out data is
MATLAB ``compare``'s NRMSE of the simulated (not predicted) output.
"""

import dataclasses
import math

import control
import numpy as np
import scipy.signal

from pm_muscle_control.core.robust import d2c
from pm_muscle_sim.model.checks import check_number

MAX_ORDER = 3


class FitError(ValueError):
    """Data that cannot give a model, or a fit that failed, with the reason."""


@dataclasses.dataclass(frozen=True)
class FitResult:
    """A fitted model and how well it fits.

    Attributes
    ----------
    order:
        Model order n.
    sample_time:
        Ts [s].
    a, b, c:
        Polynomial coefficients (a1..an, b1..bn, c1..cn).
    discrete:
        The innovations-form model's deterministic part, a discrete ``StateSpace``.
    noise_gain:
        The innovations gain K.
    continuous:
        The deterministic part in continuous time, a ``TransferFunction`` (units of y per u).
    fit_percent:
        NRMSE fit of the simulated output on the held-out data [%] (100 is perfect).
    u_offset, y_offset:
        The operating point: y − y_offset = G·(u − u_offset).
    noise_variance:
        Variance of the prediction errors on the estimation data.
    iterations:
        Function evaluations of the nonlinear least squares.

    """

    order: int
    sample_time: float
    a: tuple
    b: tuple
    c: tuple
    discrete: control.StateSpace
    noise_gain: np.ndarray
    continuous: control.TransferFunction
    fit_percent: float
    u_offset: float
    y_offset: float
    noise_variance: float
    iterations: int


def _check_data(u, y, ts, order, validation_fraction):
    u = np.asarray(u, dtype=float)
    y = np.asarray(y, dtype=float)
    if u.ndim != 1 or y.ndim != 1 or u.size != y.size:
        raise FitError(f'u and y must be 1-D and of equal length, got {u.shape} and {y.shape}')
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(y))):
        raise FitError('the data contain NaN or infinite samples')
    check_number('order', order, 1, MAX_ORDER, integer=True, error=FitError)
    check_number('the sample time', ts, above=0.0, error=FitError)
    check_number('validation_fraction', validation_fraction, above=0.0, high=0.9,
                 error=FitError)
    needed = 50 * (3 * order)
    if u.size * (1 - validation_fraction) < needed:
        raise FitError(f'too short: {u.size} samples, at least {int(needed / 0.7) + 1} needed '
                       f'for order {order}')
    if np.std(u) <= 1e-12 * max(1.0, np.max(np.abs(u))):
        raise FitError('the input is constant: it does not excite the system')
    if np.std(y) == 0.0:
        raise FitError('the output is constant: nothing to fit')
    return u, y


class _PredictionErrors:
    """The one-step prediction errors ε(θ) of the estimation data, and their Jacobian.

    ε = (A·y − B·u − d)/C, so ∂ε/∂a_i = q⁻ⁱy/C, ∂ε/∂b_i = −q⁻ⁱu/C, ∂ε/∂d = −1/C and
    ∂ε/∂c_i = −q⁻ⁱε/C (ε taken as 0 before its first sample): one filter of the regressors,
    where a finite-difference Jacobian would run the whole residual 3n + 2 times.  The
    minimizer asks for the Jacobian where it has just evaluated ε, which is kept.
    """

    def __init__(self, u, y, n):
        self._n = n
        count = y.size - n
        # The first n errors lack their past samples: leave them out rather than let them
        # bias d.
        self._output = y[n:]
        # Rows a, b, c, d as θ orders them: the c rows (the delayed errors) are filled in for
        # each Jacobian, the others are the regressors of the equation error.
        self._columns = np.vstack([[y[n - i:n - i + count] for i in range(1, n + 1)],
                                   [-u[n - i:n - i + count] for i in range(1, n + 1)],
                                   np.zeros((n, count)), -np.ones((1, count))])
        self._linear = np.r_[0:2 * n, 3 * n]            # the rows the equation error is linear in
        self._regressors = self._columns[self._linear]
        self._denominator = np.ones(n + 1)
        self._theta = self._errors = None

    def _filter(self, theta, signals):
        """Return ``signals`` filtered by 1/C(q) of ``theta`` (along the last axis)."""
        self._denominator[1:] = theta[2 * self._n:3 * self._n]
        return scipy.signal.lfilter(_ONE, self._denominator, signals)

    def residuals(self, theta):
        """Return ε(θ)."""
        if self._theta is not None and np.array_equal(theta, self._theta):
            return self._errors
        theta = np.array(theta, dtype=float)
        if _predictor_stable(theta[2 * self._n:3 * self._n]):
            equation_error = self._output + theta[self._linear] @ self._regressors
            self._errors = self._filter(theta, equation_error)
        else:
            self._errors = np.full(self._output.size, np.inf)
        self._theta = theta
        return self._errors

    def jacobian(self, theta):
        """Return ∂ε/∂θ, columns in the order of θ (a, b, c, d)."""
        errors = self.residuals(theta)
        n = self._n
        for i in range(1, n + 1):
            row = self._columns[2 * n + i - 1]
            row[:i] = 0.0
            np.negative(errors[:errors.size - i], out=row[i:])
        return self._filter(self._theta, self._columns).T


_ONE = np.ones(1)


def _predictor_stable(c):
    """Return whether C(q) = 1 + c1 q⁻¹ + … has every root inside the unit circle.

    The predictor filters by 1/C: outside, ε grows without bound along the record, and
    with white output noise C's root sits next to the plant's pole, at 1 − a·Ts, a step from
    the circle.  The minimizer treats such a θ as a failed step (as MATLAB's pem keeps the
    predictor stable).
    """
    if c.size == 1:
        return abs(c[0]) < 1.0
    return bool(np.all(np.abs(np.roots(np.r_[1.0, c])) < 1.0))


@dataclasses.dataclass(frozen=True)
class Minimum:
    """Where :func:`levenberg_marquardt` stopped: θ, ε(θ) and the evaluations of ε it took."""

    x: np.ndarray
    fun: np.ndarray
    evaluations: int


def levenberg_marquardt(residuals, jacobian, start, max_evaluations, xtol=1e-12, ftol=1e-12,
                        gtol=1e-8):
    """Minimize ``|residuals(θ)|²`` from ``start`` by Levenberg–Marquardt; return a Minimum.

    MINPACK's ``lmder`` (scipy's ``least_squares(method='lm')``) in outline, with its stopping
    tests: Moré's column scaling D (the largest column norms of the Jacobian so far), each
    step solving (JᵀJ + λD²)·δ = −Jᵀε; the damping λ is adapted by the ratio of actual to
    predicted reduction by Nielsen's rule, where MINPACK adjusts a trust radius.  It stops
    when the scaled step is within ``xtol`` of the scaled θ, when both the actual and the
    predicted relative reductions are within ``ftol``, or when ε is within ``gtol`` (cosine)
    of orthogonal to every column of J.  MINPACK factors J itself (a QR of thousands of
    rows per iteration); on a fit's few parameters the normal equations are a p × p
    product, solved as D⁻¹(JᵀJ)D⁻¹ + λI, whose diagonal the scaling keeps at most one, to
    the same minimum (tested against MINPACK; benchmarks/bench_fit.py times both).
    Raises FitError if ``max_evaluations`` of ``residuals`` do not reach a stopping test.
    """
    x = np.array(start, dtype=float)
    count = x.size
    identity = np.eye(count)
    errors = residuals(x)
    cost = float(errors @ errors)
    evaluations, damping, scale = 1, 1e-3, np.zeros(count)
    while True:
        columns = np.ascontiguousarray(jacobian(x).T)     # a row per parameter
        gram, gradient = columns @ columns.T, columns @ errors
        scale = np.maximum(scale, np.sqrt(np.diag(gram)))
        scale[scale == 0.0] = 1.0
        if cost == 0.0 or np.max(np.abs(gradient) / (scale * math.sqrt(cost))) <= gtol:
            return Minimum(x, errors, evaluations)
        scaled_gram = gram / np.outer(scale, scale)
        scaled_gradient = gradient / scale
        while True:
            if evaluations >= max_evaluations:
                raise FitError('the prediction-error minimization did not converge in '
                               f'{max_evaluations} evaluations')
            step = -np.linalg.solve(scaled_gram + damping * identity, scaled_gradient) / scale
            # |ε + Jδ|² = cost + 2·gᵀδ + δᵀJᵀJδ, which the step lowers by this much.
            predicted = -float(2.0 * gradient @ step + step @ gram @ step)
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
            return Minimum(x, errors, evaluations)


def _arx(u, y, n):
    # y(k) = −Σ a_i y(k−i) + Σ b_i u(k−i) + d: the constant d absorbs the operating point.
    count = y.size - n
    regressors = np.column_stack([-y[n - i:n - i + count] for i in range(1, n + 1)]
                                 + [u[n - i:n - i + count] for i in range(1, n + 1)]
                                 + [np.ones(count)])
    if np.linalg.matrix_rank(regressors) < 2 * n + 1:
        raise FitError('the input does not excite the system enough for this order '
                       '(the regression is rank deficient)')
    theta, *_ = np.linalg.lstsq(regressors, y[n:], rcond=None)
    return theta


def _stabilize(c):
    """Reflect roots of C(z) outside the unit circle inside: same spectrum, a stable predictor."""
    roots = np.roots(np.r_[1.0, c])
    outside = np.abs(roots) > 1.0
    if not outside.any():
        return c
    roots[outside] = 1.0 / np.conj(roots[outside])
    return np.real(np.poly(roots))[1:]


def _canonical(a, b, c, ts):
    n = len(a)
    A = np.zeros((n, n))
    A[:, 0] = -np.asarray(a)
    A[:-1, 1:] = np.eye(n - 1)
    B = np.asarray(b, dtype=float).reshape(n, 1)
    K = (np.asarray(c) - np.asarray(a)).reshape(n, 1)
    C = np.zeros((1, n))
    C[0, 0] = 1.0
    return control.ss(A, B, C, np.zeros((1, 1)), ts), K


def nrmse_fit(measured, simulated):
    """Return MATLAB ``compare``'s fit, 100·(1 − ‖y − ŷ‖/‖y − mean(y)‖) [%]."""
    measured = np.asarray(measured, dtype=float)
    simulated = np.asarray(simulated, dtype=float)
    spread = np.linalg.norm(measured - measured.mean())
    if spread == 0.0:
        raise FitError('the measured output is constant: the fit is undefined')
    return float(100.0 * (1.0 - np.linalg.norm(measured - simulated) / spread))


def simulated_output(result, u, y0=None, measured=None):
    """Return the model's simulated output for the input ``u`` (offsets added back).

    ``y0``, the measured first output, sets the initial state's first component (the
    canonical form's first state is the output).  With ``measured`` (the measured output
    over ``u``, whose first sample is then ``y0``), the other components, which nothing
    measures, are estimated by least squares on it, as ``compare`` estimates initial
    conditions; left at zero they would start a higher-order model far from the record.
    """
    u = np.asarray(u, dtype=float) - result.u_offset
    x0 = np.zeros(result.order)
    if measured is not None:
        y0 = measured[0]
    if y0 is not None:
        x0[0] = y0 - result.y_offset
    # The observer canonical form's state is lfilter's (transposed direct form II) state.
    numerator, denominator = np.r_[0.0, result.b], np.r_[1.0, result.a]
    simulated, _ = scipy.signal.lfilter(numerator, denominator, u, zi=x0)
    if measured is not None and result.order > 1:
        zero = np.zeros_like(u)
        free = np.column_stack([
            scipy.signal.lfilter(numerator, denominator, zero, zi=np.eye(result.order)[i])[0]
            for i in range(1, result.order)])
        residual = np.asarray(measured, dtype=float) - result.y_offset - simulated
        unmeasured, *_ = np.linalg.lstsq(free, residual, rcond=None)
        simulated = simulated + free @ unmeasured
    return simulated + result.y_offset


def fit_pem(u, y, ts, order=1, validation_fraction=0.3, max_evaluations=2000):
    """Fit an innovations-form model of ``order`` to input ``u`` and output ``y`` at ``ts``.

    The last ``validation_fraction`` of the record is held out and only used for the fit
    figure.  Raises :class:`FitError` naming the problem for unusable data (lengths, NaN,
    constant or too short input, rank-deficient regression), an unstable or non-convertible
    model, or a minimization that does not converge.
    """
    u, y = _check_data(u, y, ts, order, validation_fraction)
    split = int(round(u.size * (1.0 - validation_fraction)))
    u_offset, y_offset = float(u[:split].mean()), float(y[:split].mean())
    ue, ye = u[:split] - u_offset, y[:split] - y_offset
    n = order
    arx = _arx(ue, ye, n)
    start = np.r_[arx[:2 * n], np.zeros(n), arx[2 * n]]
    errors = _PredictionErrors(ue, ye, n)
    solution = levenberg_marquardt(errors.residuals, errors.jacobian, start, max_evaluations)
    a, b = solution.x[:n], solution.x[n:2 * n]
    c, d = _stabilize(solution.x[2 * n:3 * n]), solution.x[3 * n]
    discrete, noise_gain = _canonical(a, b, c, ts)
    poles = np.linalg.eigvals(discrete.A)
    if np.any(np.abs(poles) >= 1.0):
        raise FitError(f'the fitted model is not stable (poles {np.round(poles, 6)}); try '
                       'another order or more data')
    try:
        continuous = control.tf(d2c(discrete, 'zoh'))
    except ValueError as error:
        raise FitError(f'no continuous-time equivalent: {error}') from error
    result = FitResult(order=n, sample_time=float(ts), a=tuple(map(float, a)),
                       b=tuple(map(float, b)), c=tuple(map(float, c)), discrete=discrete,
                       noise_gain=noise_gain, continuous=continuous, fit_percent=math.nan,
                       u_offset=u_offset, y_offset=y_offset + d / (1.0 + float(np.sum(a))),
                       noise_variance=float(np.var(solution.fun)),
                       iterations=solution.evaluations)
    fit = nrmse_fit(y[split:], simulated_output(result, u[split:], measured=y[split:]))
    return dataclasses.replace(result, fit_percent=fit)


def first_order_coefficients(system):
    """Return (b, a) of a SISO first-order transfer function b/(s + a) (a fit's ``continuous``)."""
    num = np.trim_zeros(np.ravel(system.num[0][0]), 'f')
    den = np.trim_zeros(np.ravel(system.den[0][0]), 'f')
    if den.size != 2 or num.size != 1:
        raise ValueError(f'not a first-order model b/(s + a): {system}')
    return float(num[-1] / den[0]), float(den[-1] / den[0])
