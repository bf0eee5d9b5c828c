"""Black-box model fitting by the prediction-error method, as MATLAB's ``pem`` (no ROS).

The structures are MATLAB's polynomial models with the input delayed by nk samples
(:mod:`pm_muscle_ident.core.predictors`): ARMAX, the default (A y = B u + C e, na = nb = nc =
n, nk = 1: the discrete innovations-form state space of order n that the paper fits), ARX
(C = 1, least squares), OE (y = B/F u + e: the deterministic part alone, fitted on its
simulation error, which is what a controller design needs) and BJ (y = B/F u + C/D e, an
independent noise model).  Every fit but ARX starts from least-squares ARX and minimizes the
one-step prediction errors by Levenberg–Marquardt.  The deterministic part is converted to
continuous time by the inverse zero-order hold (:func:`pm_muscle_control.core.robust.d2c`),
the delay beyond the hold's one sample as a transport delay (MATLAB's IODelay).  A constant
absorbs the operating point, reported as the offsets of u and y.

Each fit reports the asymptotic covariance of its parameters, the noise variance times the
inverse of the information matrix ψᵀψ of the predictor's gradient (as MATLAB's ``getcov``),
the residual analysis of :mod:`pm_muscle_ident.core.residuals` and its loss; the fit on
held-out data is MATLAB ``compare``'s NRMSE of the simulated (not predicted) output.
"""

import dataclasses
import math

import control
import numpy as np
import scipy.signal

from pm_muscle_control.core.robust import d2c
from pm_muscle_ident.core.predictors import ArmaxErrors, arx_regressors, BoxJenkinsErrors
from pm_muscle_ident.core.residuals import analyse
from pm_muscle_sim.model.checks import check_number

MAX_ORDER = 3
MAX_DELAY = 20
"""The longest input delay nk fitted [samples]."""
STRUCTURES = ('armax', 'arx', 'oe', 'bj')
"""The model structures, MATLAB's (see the module's docstring)."""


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
    structure, delay:
        One of :data:`STRUCTURES`, and the input delay nk [samples].
    f, d:
        The plant's F and the noise model's D (OE, BJ); ``a`` is then empty.
    loss:
        The loss V, the mean square prediction error on the estimation data.
    samples, parameters:
        The estimation samples N and the model's polynomial coefficients d.
    covariance:
        The covariance of the plant's parameters (the denominator's, then b's).
    residuals:
        The :class:`~pm_muscle_ident.core.residuals.ResidualAnalysis` of the held-out data.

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
    structure: str = 'armax'
    delay: int = 1
    f: tuple = ()
    d: tuple = ()
    loss: float = math.nan
    samples: int = 0
    parameters: int = 0
    covariance: np.ndarray = None
    residuals: object = None

    def __reduce__(self):
        """Pickle the discrete model by its matrices: python-control's StateSpace does not pickle.

        (A pool of processes hands fits back pickled.)
        """
        fields = {field.name: getattr(self, field.name) for field in dataclasses.fields(self)}
        model = self.discrete
        fields['discrete'] = (model.A, model.B, model.C, model.D, model.dt)
        return _unpickled_fit, (fields,)

    @property
    def delay_s(self):
        """The transport delay beyond the zero-order hold's sample, (nk − 1)·Ts [s]."""
        return (self.delay - 1) * self.sample_time

    @property
    def plant_denominator(self):
        """The plant's denominator coefficients (A's for ARMAX and ARX, F's for OE and BJ)."""
        return self.f if self.structure in ('oe', 'bj') else self.a

    @property
    def plant_parameters(self):
        """The plant's parameters, as :attr:`covariance` orders them: denominator, then b."""
        return np.r_[self.plant_denominator, self.b]

    @property
    def information_criteria(self):
        """Return MATLAB's (FPE, AIC, BIC) of the fit.

        FPE = V·(1 + d/N)/(1 − d/N), AIC = N·ln V + 2d + N·(ln 2π + 1) and
        BIC = N·ln V + N·(ln 2π + 1) + d·ln N, with V the loss, N the estimation samples and d
        the model's polynomial coefficients.
        """
        n, d, v = self.samples, self.parameters, self.loss
        constant = n * (math.log(2.0 * math.pi) + 1.0)
        return (v * (1.0 + d / n) / (1.0 - d / n), n * math.log(v) + 2 * d + constant,
                n * math.log(v) + constant + d * math.log(n))


def _unpickled_fit(fields):
    return FitResult(**dict(fields, discrete=control.ss(*fields['discrete'])))


def check_fit_data(u, y, ts, order, validation_fraction, structure, delay):
    """Return ``u`` and ``y`` as float arrays, or raise :class:`FitError` naming the problem.

    The arguments are :func:`fit_pem`'s.
    """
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
    if structure not in STRUCTURES:
        raise FitError(f'structure must be one of {", ".join(STRUCTURES)}, got {structure!r}')
    check_number('the delay nk', delay, 1, MAX_DELAY, integer=True, error=FitError)
    estimation = u.size * (1 - validation_fraction)
    # 50 estimation samples a parameter, beyond the delay's
    needed = 50 * (3 * order) + delay
    if estimation < needed:
        delayed = f' and a delay of {delay} samples' if delay > 1 else ''
        raise FitError(f'too short: {u.size} samples, at least '
                       f'{int(needed / (1 - validation_fraction)) + 1} needed for order '
                       f'{order}{delayed}')
    if np.std(u) <= 1e-12 * max(1.0, np.max(np.abs(u))):
        raise FitError('the input is constant: it does not excite the system')
    if np.std(y) == 0.0:
        raise FitError('the output is constant: nothing to fit')
    return u, y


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
    of orthogonal to every column of J (a damping so large that the step itself is within
    ``xtol`` ends it too).  MINPACK factors J itself (a QR of thousands of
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
        if not (np.all(np.isfinite(gram)) and np.all(np.isfinite(gradient))):
            raise FitError('the prediction-error minimization diverged (its gradient is not '
                           'finite)')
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
            if np.linalg.norm(scale * step) <= xtol * np.linalg.norm(scale * x):
                return Minimum(x, errors, evaluations)   # no step left can lower the cost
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


def arx_least_squares(u, y, n, nk=1):
    """Return θ = (a, b, d) of ARX(n, n, nk) by least squares.

    The constant d absorbs the operating point.
    """
    regressors, target = arx_regressors(u, y, n, n, nk)
    if np.linalg.matrix_rank(regressors) < 2 * n + 1:
        raise FitError('the input does not excite the system enough for this order '
                       '(the regression is rank deficient)')
    theta, *_ = np.linalg.lstsq(regressors, target, rcond=None)
    return theta


def _stabilize(c):
    """Reflect roots of C(z) outside the unit circle inside: same spectrum, a stable predictor."""
    roots = np.roots(np.r_[1.0, c])
    outside = np.abs(roots) > 1.0
    if not outside.any():
        return c
    roots[outside] = 1.0 / np.conj(roots[outside])
    return np.real(np.poly(roots))[1:]


def canonical_form(a, b, c, ts):
    """Return the observer canonical form of b/a (one sample of delay) and its gain c − a.

    ``a``, ``b`` and ``c`` are the coefficients a1…an, b1…bn and c1…cn (``c`` empty: C = 1);
    ``ts`` the sample time [s].
    """
    n = len(a)
    A = np.zeros((n, n))
    A[:, 0] = -np.asarray(a)
    A[:-1, 1:] = np.eye(n - 1)
    B = np.asarray(b, dtype=float).reshape(n, 1)
    K = (np.asarray(c if len(c) else np.zeros(n)) - np.asarray(a)).reshape(n, 1)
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
    # B(q)/A(q) with B's first coefficient at q⁻ⁿᵏ; its state is lfilter's (transposed
    # direct form II), the observer canonical form's for nk = 1.
    numerator = np.r_[np.zeros(result.delay), result.b]
    denominator = np.r_[1.0, result.plant_denominator]
    states = max(numerator.size, denominator.size) - 1
    x0 = np.zeros(states)
    if measured is not None:
        y0 = measured[0]
    if y0 is not None:
        x0[0] = y0 - result.y_offset
    simulated, _ = scipy.signal.lfilter(numerator, denominator, u, zi=x0)
    if measured is not None and states > 1:
        zero = np.zeros_like(u)
        free = np.column_stack([
            scipy.signal.lfilter(numerator, denominator, zero, zi=np.eye(states)[i])[0]
            for i in range(1, states)])
        residual = np.asarray(measured, dtype=float) - result.y_offset - simulated
        unmeasured, *_ = np.linalg.lstsq(free, residual, rcond=None)
        simulated = simulated + free @ unmeasured
    return simulated + result.y_offset


def _plant_parameters(structure, n):
    """Return the indices in θ of the plant's denominator and numerator, and a count.

    The count is of the model's polynomial coefficients, the d of the information criteria.
    """
    if structure in ('arx', 'armax'):
        count = {'arx': 2 * n, 'armax': 3 * n}[structure]
        return np.r_[0:n], np.r_[n:2 * n], count
    return np.r_[n:2 * n], np.r_[0:n], {'oe': 2 * n, 'bj': 4 * n}[structure]


def predictor(structure, ue, ye, n, nk):
    """Return the one-step predictor of ``structure``, order ``n``, delay ``nk``."""
    if structure in ('arx', 'armax'):
        return ArmaxErrors(ue, ye, n, n, n if structure == 'armax' else 0, nk)
    noise_orders = n if structure == 'bj' else 0
    return BoxJenkinsErrors(ue, ye, n, n, noise_orders, noise_orders, nk)


def linear_parameters(structure, n):
    """Return the indices of θ that the prediction errors are linear in: B and the offsets.

    With the rest of θ held (A or F and the noise model), the errors are affine in these.
    """
    if structure in ('arx', 'armax'):
        return np.r_[n:2 * n, {'arx': 2 * n, 'armax': 3 * n}[structure]]
    noise_orders = n if structure == 'bj' else 0
    offset = 2 * n + 2 * noise_orders
    return np.r_[0:n, offset:offset + n + 1]


def minimize_prediction_errors(structure, ue, ye, n, nk, max_evaluations=2000,
                               warm_start=None):
    """Return θ fitted to ``ue``, ``ye``, its errors ε, a function of ∂ε/∂θ, the evaluations.

    ``ue`` and ``ye`` are the de-meaned estimation data, ``n`` the order and ``nk`` the delay;
    θ is ordered as the structure's predictor orders it
    (:mod:`~pm_muscle_ident.core.predictors`).  The minimization starts from least-squares
    ARX, or from ``warm_start`` (a θ of the same structure and order, a neighbouring delay's)
    where that has the smaller loss.  Raises :class:`FitError` if the regression is rank
    deficient or the minimization does not converge.
    """
    arx = arx_least_squares(ue, ye, n, nk)
    if structure == 'arx':
        regressors, target = arx_regressors(ue, ye, n, n, nk)
        return arx, target - regressors @ arx, lambda: -regressors, 1
    errors = predictor(structure, ue, ye, n, nk)
    if structure == 'armax':
        start = np.r_[arx[:2 * n], np.zeros(n), arx[2 * n]]
    else:
        # B/F from ARX's B/A (A kept stable), the offset d/A(1) and the initial state at the
        # first output; the noise model from white.
        f = np.asarray(_stabilize(arx[:n]))
        offset = arx[2 * n] / (1.0 + float(np.sum(f)))
        states = np.zeros(n)
        states[0] = ye[0] - offset
        noise_orders = n if structure == 'bj' else 0
        start = np.r_[arx[n:2 * n], f, np.zeros(2 * noise_orders), offset, states]
    if warm_start is not None:
        with np.errstate(over='ignore', invalid='ignore'):
            costs = [float(np.sum(errors.residuals(theta) ** 2)) for theta in (start, warm_start)]
        if costs[1] < costs[0]:
            start = warm_start
    # B/F's initial states and a noise model near cancellation leave OE and BJ long valleys
    # that the minimizer crawls along; a loss reduction of a hundredth of one χ² unit,
    # 0.01/N relative, changes nothing the data can tell, so they stop there.  ARMAX keeps
    # the tight test its fits (the paper's) were made with.
    ftol = 1e-12 if structure == 'armax' else min(1e-8, 0.01 / ye.size)
    solution = levenberg_marquardt(errors.residuals, errors.jacobian, start, max_evaluations,
                                   ftol=ftol)
    return (solution.x, solution.fun, lambda: errors.jacobian(solution.x),
            solution.evaluations)


def _covariance(jacobian, prediction_errors):
    """Return the asymptotic covariance λ·(ψᵀψ)⁻¹ of θ, λ = εᵀε/(N − p) (MATLAB's getcov).

    ψ = −∂ε/∂θ, the predictor's gradient.
    """
    samples, count = jacobian.shape
    variance = float(prediction_errors @ prediction_errors) / (samples - count)
    information = jacobian.T @ jacobian
    try:
        return variance * np.linalg.inv(information)
    except np.linalg.LinAlgError as error:
        raise FitError('the parameters are not identifiable from these data (the '
                       'information matrix is singular); try a lower order') from error


def _validation_errors(structure, theta, u, y, n, nk, split):
    """Return the one-step prediction errors of θ on the held-out data, and u beside them.

    ``u`` and ``y`` are the whole de-meaned record and ``split`` the first held-out sample.
    The predictor runs over the whole record, so that it enters the held-out data in the
    state the estimation data left it: restarted there, a noise model with a root near the
    unit circle (ARMAX's C of a drifting output) would add a transient of hundreds of
    samples that the whiteness test would take for a misfit.
    """
    errors = predictor(structure, u, y, n, nk).residuals(theta)
    held_out = errors[split - (u.size - errors.size):]
    return held_out, u[split:]


def _floats(values):
    return tuple(float(value) for value in values)


def fit_pem(u, y, ts, order=1, validation_fraction=0.3, max_evaluations=2000,
            structure='armax', delay=1):
    """Fit a polynomial model of ``structure`` and ``order`` to input ``u`` and output ``y``.

    ``ts`` is the sample time [s] and ``delay`` the input delay nk [samples].  The last
    ``validation_fraction`` of the record is held out: the fit figure and the residual
    analysis are computed on it.  Raises :class:`FitError` naming the problem for unusable
    data (lengths, NaN, constant input, a record too short for the order and the delay,
    rank-deficient regression), an unstable or non-convertible model, unidentifiable
    parameters, or a minimization that does not converge.
    """
    u, y = check_fit_data(u, y, ts, order, validation_fraction, structure, delay)
    split = int(round(u.size * (1.0 - validation_fraction)))
    u_offset, y_offset = float(u[:split].mean()), float(y[:split].mean())
    ue, ye = u[:split] - u_offset, y[:split] - y_offset
    n, nk = order, delay
    theta, errors, jacobian, evaluations = minimize_prediction_errors(
        structure, ue, ye, n, nk, max_evaluations)
    denominator_index, numerator_index, coefficients = _plant_parameters(structure, n)
    plant_index = np.r_[denominator_index, numerator_index]
    covariance = _covariance(jacobian(), errors)[np.ix_(plant_index, plant_index)]
    denominator, b = theta[denominator_index], theta[numerator_index]
    a = f = c = d = ()
    if structure in ('arx', 'armax'):
        a = denominator
        c = _stabilize(theta[2 * n:3 * n]) if structure == 'armax' else ()
        offset = theta[-1] / (1.0 + float(np.sum(a)))
    else:
        f = denominator
        if structure == 'bj':
            c, d = theta[2 * n:3 * n], theta[3 * n:4 * n]
        offset = theta[-n - 1]
    discrete, noise_gain = canonical_form(denominator, b, c, ts)
    if structure == 'oe':
        noise_gain = np.zeros_like(noise_gain)      # y = B/F u + e: e enters no state
    elif structure == 'bj':
        noise_gain = None                            # C/D has states of its own
    poles = np.linalg.eigvals(discrete.A)
    if np.any(np.abs(poles) >= 1.0):
        raise FitError(f'the fitted model is not stable (poles {np.round(poles, 6)}); try '
                       'another order or more data')
    try:
        continuous = control.tf(d2c(discrete, 'zoh'))
    except ValueError as error:
        raise FitError(f'no continuous-time equivalent: {error}') from error
    samples = errors.size
    result = FitResult(order=n, sample_time=float(ts), a=_floats(a), b=_floats(b),
                       c=_floats(c), discrete=discrete, noise_gain=noise_gain,
                       continuous=continuous, fit_percent=math.nan, u_offset=u_offset,
                       y_offset=y_offset + offset, noise_variance=float(np.var(errors)),
                       iterations=evaluations, structure=structure, delay=nk,
                       f=_floats(f), d=_floats(d), loss=float(errors @ errors) / samples,
                       samples=samples, parameters=coefficients, covariance=covariance)
    validation_errors, aligned_input = _validation_errors(
        structure, theta, u - u_offset, y - y_offset, n, nk, split)
    fit = nrmse_fit(y[split:], simulated_output(result, u[split:], measured=y[split:]))
    return dataclasses.replace(result, fit_percent=fit,
                               residuals=analyse(validation_errors, aligned_input))


def first_order_coefficients(system):
    """Return (b, a) of a SISO first-order transfer function b/(s + a) (a fit's ``continuous``)."""
    num = np.trim_zeros(np.ravel(system.num[0][0]), 'f')
    den = np.trim_zeros(np.ravel(system.den[0][0]), 'f')
    if den.size != 2 or num.size != 1:
        raise ValueError(f'not a first-order model b/(s + a): {system}')
    return float(num[-1] / den[0]), float(den[-1] / den[0])
