"""Black-box model fitting by the prediction-error method, as MATLAB's ``pem`` (no ROS).

The structures are MATLAB's polynomial models with the input delayed by nk samples
(:mod:`pm_muscle_ident.core.predictors`): ARMAX, the default (A y = B u + C e, na = nb = nc =
n, nk = 1: the discrete innovations-form state space of order n that the paper fits), ARX
(C = 1, least squares), OE (y = B/F u + e: the deterministic part alone, fitted on its
simulation error, which is what a controller design needs) and BJ (y = B/F u + C/D e, an
independent noise model).  Every fit but ARX starts from least-squares ARX and minimizes the
one-step prediction errors by Levenberg–Marquardt.  The deterministic part is converted to
continuous time by the inverse zero-order hold
(:func:`pm_muscle_control.core.rational.zoh_inverse`), the delay beyond the hold's one sample
as a transport delay (MATLAB's IODelay).  A constant absorbs the operating point, reported as
the offsets of u and y.

Several records of one system fit one model, as MATLAB's ``pem`` of iddata joined by
``merge``: ``u`` and ``y`` are then lists of records.  Each record keeps its own operating
point and initial state (its own constant and B/F's initial states); the other parameters
are shared, and the records' prediction errors are minimized together.  Each record's last
``validation_fraction`` is held out.

Each fit reports the asymptotic covariance of its parameters, the noise variance times the
inverse of the information matrix ψᵀψ of the predictor's gradient (as MATLAB's ``getcov``),
the residual analysis of :mod:`pm_muscle_ident.core.residuals` and its loss; the fit on
held-out data is MATLAB ``compare``'s NRMSE of the simulated (not predicted) output.
"""

import dataclasses
import math
from typing import Any, Callable, Optional, Sequence

import numpy as np
import numpy.typing as npt

from pm_muscle_control.core.rational import (NoZohEquivalent, Rational, StateSpaceMatrices,
                                             zoh_inverse)
from pm_muscle_ident.core.errors import FitError
from pm_muscle_ident.core.linear_filter import lfilter
from pm_muscle_ident.core.minimize import levenberg_marquardt
from pm_muscle_ident.core.model_choices import MAX_ORDER, STRUCTURES
from pm_muscle_ident.core.predictors import (ArmaxErrors, Array, BoxJenkinsErrors,
                                             merged_arx_regressors, MergedErrors, Predictor,
                                             Records, RecordsLike)
from pm_muscle_ident.core.residuals import analyse, ResidualAnalysis
from pm_muscle_sim.model.checks import check_number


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
        The innovations-form model's deterministic part, discrete state-space matrices.
    noise_gain:
        The innovations gain K.
    continuous:
        The deterministic part in continuous time, a :class:`Rational` (units of y per u).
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
    noise_std:
        The σ of the noise model's coefficients, as MATLAB's ``present`` lists them: C's
        (ARMAX; of θ before C's roots are reflected into the unit circle, if they were),
        then D's (BJ); empty for ARX and OE.
    residuals:
        The :class:`~pm_muscle_ident.core.residuals.ResidualAnalysis` of the held-out data.
    records:
        The records fitted together (1 but for merged records); ``u_offset`` and
        ``y_offset`` are then the first record's.
    feedback:
        Whether the records are closed-loop (a controller set u from y).

    """

    order: int
    sample_time: float
    a: tuple[float, ...]
    b: tuple[float, ...]
    c: tuple[float, ...]
    discrete: StateSpaceMatrices
    noise_gain: Optional[Array]
    continuous: Rational
    fit_percent: float
    u_offset: float
    y_offset: float
    noise_variance: float
    iterations: int
    structure: str = 'armax'
    delay: int = 1
    f: tuple[float, ...] = ()
    d: tuple[float, ...] = ()
    loss: float = math.nan
    samples: int = 0
    parameters: int = 0
    covariance: Optional[Array] = None
    residuals: Optional[ResidualAnalysis] = None
    records: int = 1
    feedback: bool = False
    noise_std: tuple[float, ...] = ()

    @property
    def delay_s(self) -> float:
        """The transport delay beyond the zero-order hold's sample, (nk − 1)·Ts [s]."""
        return (self.delay - 1) * self.sample_time

    @property
    def plant_denominator(self) -> tuple[float, ...]:
        """The plant's denominator coefficients (A's for ARMAX and ARX, F's for OE and BJ)."""
        return self.f if self.structure in ('oe', 'bj') else self.a

    def discrete_response(self, omega: npt.ArrayLike) -> npt.NDArray[np.complex128]:
        """Return the plant's response G(e^{jωTs}) at ``omega`` [rad/s], units of y per u.

        The discrete model's own, with its zero-order hold and delay: what an empirical
        response of the sampled record (``spa``) estimates, not the continuous model's.
        """
        shift = np.exp(-1j * np.asarray(omega, dtype=float) * self.sample_time)
        numerator = sum(b * shift ** (k + self.delay) for k, b in enumerate(self.b))
        denominator = 1.0 + sum(a * shift ** (k + 1)
                                for k, a in enumerate(self.plant_denominator))
        response: npt.NDArray[np.complex128] = np.asarray(numerator / denominator)
        return response

    @property
    def plant_parameters(self) -> Array:
        """The plant's parameters, as :attr:`covariance` orders them: denominator, then b."""
        return np.asarray(np.r_[self.plant_denominator, self.b])

    @property
    def information_criteria(self) -> tuple[float, float, float]:
        """Return MATLAB's (FPE, AIC, BIC) of the fit.

        FPE = V·(1 + d/N)/(1 − d/N), AIC = N·ln V + 2d + N·(ln 2π + 1) and
        BIC = N·ln V + N·(ln 2π + 1) + d·ln N, with V the loss, N the estimation samples and d
        the model's polynomial coefficients.
        """
        n, d, v = self.samples, self.parameters, self.loss
        constant = n * (math.log(2.0 * math.pi) + 1.0)
        return (v * (1.0 + d / n) / (1.0 - d / n), n * math.log(v) + 2 * d + constant,
                n * math.log(v) + constant + d * math.log(n))


def check_fit_data(u: RecordsLike, y: RecordsLike, ts: float, order: int,
                   validation_fraction: float, structure: str,
                   delay: int) -> tuple[list[Array], list[Array]]:
    """Return the records of ``u`` and ``y``: lists of float arrays, one per record.

    ``u`` and ``y`` are one record's samples, or lists of records (merged); the other
    arguments are :func:`fit_pem`'s.  Raises :class:`FitError` naming the problem.
    """
    merged = isinstance(u, (list, tuple)) and len(u) > 0 and not np.isscalar(u[0])
    us = [np.asarray(part, dtype=float) for part in (u if merged else [u])]
    ys = [np.asarray(part, dtype=float) for part in (y if merged else [y])]
    if len(us) != len(ys):
        raise FitError(f'{len(us)} input records for {len(ys)} output records')
    check_number('order', order, 1, MAX_ORDER, integer=True, error=FitError)
    check_number('the sample time', ts, above=0.0, error=FitError)
    check_number('validation_fraction', validation_fraction, above=0.0, high=0.9,
                 error=FitError)
    if structure not in STRUCTURES:
        raise FitError(f'structure must be one of {", ".join(STRUCTURES)}, got {structure!r}')
    check_number('the delay nk', delay, 1, integer=True, error=FitError)
    # 50 estimation samples a parameter, beyond the delay's; a record of a merge needs as
    # many for its own constant and initial states, and enough to start its predictor.
    needed = 50 * (3 * order) + delay
    own = 50 * (order + 1) + order + delay
    for k, (record_u, record_y) in enumerate(zip(us, ys)):
        which = f'record {k + 1}: ' if merged else ''
        if record_u.ndim != 1 or record_y.ndim != 1 or record_u.size != record_y.size:
            raise FitError(f'{which}u and y must be 1-D and of equal length, got '
                           f'{record_u.shape} and {record_y.shape}')
        if not (np.all(np.isfinite(record_u)) and np.all(np.isfinite(record_y))):
            raise FitError(f'{which}the data contain NaN or infinite samples')
        if merged and record_u.size * (1 - validation_fraction) < own:
            raise FitError(f'{which}too short: {record_u.size} samples, at least '
                           f'{int(own / (1 - validation_fraction)) + 1} needed in each '
                           f'record of a merge for order {order}')
    estimation = sum(part.size for part in us) * (1 - validation_fraction)
    needed += 50 * (order + 1) * (len(us) - 1)
    if estimation < needed:
        delayed = f' and a delay of {delay} samples' if delay > 1 else ''
        size = sum(part.size for part in us)
        raise FitError(f'too short: {size} samples, at least '
                       f'{int(needed / (1 - validation_fraction)) + 1} needed for order '
                       f'{order}{delayed}' + (f' and {len(us)} records' if merged else ''))
    if all(np.std(part) <= 1e-12 * max(1.0, np.max(np.abs(part))) for part in us):
        raise FitError('the input is constant: it does not excite the system')
    if all(np.std(part) == 0.0 for part in ys):
        raise FitError('the output is constant: nothing to fit')
    return us, ys


def arx_least_squares(u: Records, y: Records, n: int, nk: int = 1) -> Array:
    """Return θ = (a, b, d) of ARX(n, n, nk) by least squares.

    The constant d absorbs the operating point; for a list of records (merged), each has
    its own: θ = (a, b, d₁, d₂, …).
    """
    regressors, target = merged_arx_regressors(u, y, n, nk)
    if np.linalg.matrix_rank(regressors) < regressors.shape[1]:
        raise FitError('the input does not excite the system enough for this order '
                       '(the regression is rank deficient)')
    theta: Array = np.linalg.lstsq(regressors, target, rcond=None)[0]
    return theta


def _stabilize(c: Array) -> Array:
    """Reflect roots of C(z) outside the unit circle inside: same spectrum, a stable predictor."""
    roots = np.roots(np.r_[1.0, c])
    outside = np.abs(roots) > 1.0
    if not outside.any():
        return c
    roots[outside] = 1.0 / np.conj(roots[outside])
    reflected: Array = np.real(np.poly(roots))[1:]
    return reflected


def canonical_form(a: npt.ArrayLike, b: npt.ArrayLike, c: npt.ArrayLike,
                   ts: float) -> tuple[StateSpaceMatrices, Array]:
    """Return the observer canonical form of b/a (one sample of delay) and its gain c − a.

    ``a``, ``b`` and ``c`` are the coefficients a1…an, b1…bn and c1…cn (``c`` empty: C = 1);
    ``ts`` the sample time [s].
    """
    a = np.asarray(a, dtype=float)
    c = np.asarray(c, dtype=float)
    n = a.size
    A = np.zeros((n, n))
    A[:, 0] = -a
    A[:-1, 1:] = np.eye(n - 1)
    B = np.asarray(b, dtype=float).reshape(n, 1)
    K = ((c if c.size else np.zeros(n)) - a).reshape(n, 1)
    C = np.zeros((1, n))
    C[0, 0] = 1.0
    return StateSpaceMatrices(A, B, C, np.zeros((1, 1)), ts), K


def nrmse_fit(measured: npt.ArrayLike, simulated: npt.ArrayLike) -> float:
    """Return MATLAB ``compare``'s fit, 100·(1 − ‖y − ŷ‖/‖y − mean(y)‖) [%]."""
    y = np.asarray(measured, dtype=float)
    y_hat = np.asarray(simulated, dtype=float)
    spread = np.linalg.norm(y - y.mean())
    if spread == 0.0:
        raise FitError('the measured output is constant: the fit is undefined')
    return float(100.0 * (1.0 - np.linalg.norm(y - y_hat) / spread))


def simulated_output(result: FitResult, u: npt.ArrayLike, y0: Optional[float] = None,
                     measured: Optional[npt.ArrayLike] = None) -> Array:
    """Return the model's simulated output for the input ``u`` (offsets added back).

    ``y0``, the measured first output, sets the initial state's first component (the
    canonical form's first state is the output).  With ``measured`` (the measured output
    over ``u``, whose first sample is then ``y0``), the other components, which nothing
    measures, are estimated by least squares on it, as ``compare`` estimates initial
    conditions; left at zero they would start a higher-order model far from the record.
    """
    inputs = np.asarray(u, dtype=float) - result.u_offset
    # B(q)/A(q) with B's first coefficient at q⁻ⁿᵏ; its state is lfilter's (transposed
    # direct form II), the observer canonical form's for nk = 1.
    numerator = np.r_[np.zeros(result.delay), result.b]
    denominator = np.r_[1.0, result.plant_denominator]
    states = max(numerator.size, denominator.size) - 1
    x0 = np.zeros(states)
    output = None if measured is None else np.asarray(measured, dtype=float)
    if output is not None:
        y0 = float(output[0])
    if y0 is not None:
        x0[0] = y0 - result.y_offset
    simulated, _ = lfilter(numerator, denominator, inputs, zi=x0)
    if output is not None and states > 1:
        zero = np.zeros_like(inputs)
        free = np.column_stack([
            lfilter(numerator, denominator, zero, zi=np.eye(states)[i])[0]
            for i in range(1, states)])
        residual = output - result.y_offset - simulated
        unmeasured, *_ = np.linalg.lstsq(free, residual, rcond=None)
        simulated = simulated + free @ unmeasured
    return simulated + result.y_offset


def _plant_parameters(structure: str, n: int) -> tuple[npt.NDArray[np.intp],
                                                       npt.NDArray[np.intp], int]:
    """Return the indices in θ of the plant's denominator and numerator, and a count.

    The count is of the model's polynomial coefficients, the d of the information criteria.
    """
    if structure in ('arx', 'armax'):
        count = {'arx': 2 * n, 'armax': 3 * n}[structure]
        return np.r_[0:n], np.r_[n:2 * n], count
    return np.r_[n:2 * n], np.r_[0:n], {'oe': 2 * n, 'bj': 4 * n}[structure]


def own_parameters(structure: str, n: int) -> int:
    """Return how many of θ's last parameters belong to one record: constant, initial states."""
    return 1 if structure in ('arx', 'armax') else n + 1


def predictor(structure: str, ue: Records, ye: Records, n: int, nk: int) -> Predictor:
    """Return the one-step predictor of ``structure``, order ``n``, delay ``nk``.

    ``ue`` and ``ye`` are one record, or lists of records (a :class:`MergedErrors`).
    """
    if not isinstance(ue, np.ndarray) or not isinstance(ye, np.ndarray):
        if len(ue) == 1:
            return predictor(structure, ue[0], ye[0], n, nk)
        return MergedErrors([predictor(structure, u, y, n, nk) for u, y in zip(ue, ye)],
                            own_parameters(structure, n))
    if structure in ('arx', 'armax'):
        return ArmaxErrors(ue, ye, n, n, n if structure == 'armax' else 0, nk)
    noise_orders = n if structure == 'bj' else 0
    return BoxJenkinsErrors(ue, ye, n, n, noise_orders, noise_orders, nk)


def linear_parameters(structure: str, n: int, records: int = 1) -> npt.NDArray[np.intp]:
    """Return the indices of θ that the prediction errors are linear in: B and the offsets.

    With the rest of θ held (A or F and the noise model), the errors are affine in these;
    ``records`` is the count of merged records, each with its own constant and states.
    """
    own = own_parameters(structure, n)
    if structure in ('arx', 'armax'):
        common = {'arx': 2 * n, 'armax': 3 * n}[structure]
        return np.asarray(np.r_[n:2 * n, common:common + records * own])
    noise_orders = n if structure == 'bj' else 0
    common = 2 * n + 2 * noise_orders
    return np.asarray(np.r_[0:n, common:common + records * own])


def minimize_prediction_errors(structure: str, ue: Records, ye: Records, n: int, nk: int,
                               max_evaluations: int = 2000,
                               warm_start: Optional[Array] = None,
                               ) -> tuple[Array, Array, Callable[[], Array], int]:
    """Return θ fitted to ``ue``, ``ye``, its errors ε, a function of ∂ε/∂θ, the evaluations.

    ``ue`` and ``ye`` are the de-meaned estimation data (one record, or lists of records),
    ``n`` the order and ``nk`` the delay; θ is ordered as the structure's predictor orders it
    (:mod:`~pm_muscle_ident.core.predictors`), each merged record's own parameters last.
    The minimization starts from least-squares ARX, or from ``warm_start`` (a θ of the same
    structure and order, a neighbouring delay's) where that has the smaller loss.  Raises
    :class:`FitError` if the regression is rank deficient or the minimization does not
    converge.
    """
    arx = arx_least_squares(ue, ye, n, nk)
    if structure == 'arx':
        regressors, target = merged_arx_regressors(ue, ye, n, nk)
        return arx, target - regressors @ arx, lambda: -regressors, 1
    errors = predictor(structure, ue, ye, n, nk)
    constants = arx[2 * n:]
    if structure == 'armax':
        start = np.r_[arx[:2 * n], np.zeros(n), constants]
    else:
        # B/F from ARX's B/A (A kept stable), each record's offset d/A(1) and its initial
        # state at its first output; the noise model from white.
        f = np.asarray(_stabilize(arx[:n]))
        own = []
        for constant, first in zip(constants, as_records(ye)):
            offset = constant / (1.0 + float(np.sum(f)))
            states = np.zeros(n)
            states[0] = first[0] - offset
            own += [offset, *states]
        noise_orders = n if structure == 'bj' else 0
        start = np.r_[arx[n:2 * n], f, np.zeros(2 * noise_orders), own]
    if warm_start is not None:
        with np.errstate(over='ignore', invalid='ignore'):
            costs = [float(np.sum(errors.residuals(theta) ** 2)) for theta in (start, warm_start)]
        if costs[1] < costs[0]:
            start = warm_start
    # B/F's initial states and a noise model near cancellation leave OE and BJ long valleys
    # that the minimizer crawls along; a loss reduction of a hundredth of one χ² unit,
    # 0.01/N relative, changes nothing the data can tell, so they stop there.  ARMAX keeps
    # the tight test its fits (the paper's) were made with.
    samples = sum(part.size for part in as_records(ye))
    ftol = 1e-12 if structure == 'armax' else min(1e-8, 0.01 / samples)
    solution = levenberg_marquardt(errors.residuals, errors.jacobian, start, max_evaluations,
                                   ftol=ftol)
    return (solution.x, solution.fun, lambda: errors.jacobian(solution.x),
            solution.evaluations)


def as_records(data: Records) -> list[Array]:
    """Return one record's samples, or a list of records, as a list of records."""
    return [data] if isinstance(data, np.ndarray) else list(data)


def _covariance(jacobian: Array, prediction_errors: Array) -> Array:
    """Return the asymptotic covariance λ·(ψᵀψ)⁻¹ of θ, λ = εᵀε/(N − p) (MATLAB's getcov).

    ψ = −∂ε/∂θ, the predictor's gradient.
    """
    samples, count = jacobian.shape
    variance = float(prediction_errors @ prediction_errors) / (samples - count)
    information = jacobian.T @ jacobian
    try:
        covariance: Array = variance * np.linalg.inv(information)
        return covariance
    except np.linalg.LinAlgError as error:
        raise FitError('the parameters are not identifiable from these data (the '
                       'information matrix is singular); try a lower order') from error


def _validation_errors(structure: str, theta: Array, u: Array, y: Array, n: int, nk: int,
                       split: int) -> tuple[Array, Array]:
    """Return the one-step prediction errors of θ on a record's held-out data, and u beside.

    ``u`` and ``y`` are the whole de-meaned record, ``split`` its first held-out sample and
    θ the record's own (:meth:`MergedErrors.record_parameters`).
    The predictor runs over the whole record, so that it enters the held-out data in the
    state the estimation data left it: restarted there, a noise model with a root near the
    unit circle (ARMAX's C of a drifting output) would add a transient of hundreds of
    samples that the whiteness test would take for a misfit.
    """
    errors = predictor(structure, u, y, n, nk).residuals(theta)
    held_out = errors[split - (u.size - errors.size):]
    return held_out, u[split:]


def _floats(values: npt.ArrayLike) -> tuple[float, ...]:
    return tuple(float(value) for value in np.ravel(values))


def fit_pem(u: RecordsLike, y: RecordsLike, ts: float, order: int = 1,
            validation_fraction: float = 0.3, max_evaluations: int = 2000,
            structure: str = 'armax', delay: int = 1, feedback: bool = False) -> FitResult:
    """Fit a polynomial model of ``structure`` and ``order`` to input ``u`` and output ``y``.

    ``ts`` is the sample time [s] and ``delay`` the input delay nk [samples].  ``u`` and
    ``y`` are one record, or lists of records of one system fitted together (merged; see the
    module).  The last ``validation_fraction`` of each record is held out: the fit figure
    and the residual analysis are computed on it.  ``feedback`` says the records are
    closed-loop: the fit is then the direct prediction-error method, consistent for ARMAX
    and BJ (:func:`~pm_muscle_ident.core.predictors.closed_loop_bias`), and the residuals
    are tested as such.  Raises :class:`FitError` naming the problem for unusable data
    (lengths, NaN, constant input, a record too short for the order and the delay,
    rank-deficient regression), an unstable or non-convertible model, unidentifiable
    parameters, or a minimization that does not converge.
    """
    us, ys = check_fit_data(u, y, ts, order, validation_fraction, structure, delay)
    splits = [int(round(part.size * (1.0 - validation_fraction))) for part in us]
    u_offsets = [float(part[:split].mean()) for part, split in zip(us, splits)]
    y_offsets = [float(part[:split].mean()) for part, split in zip(ys, splits)]
    ue = [part[:split] - offset for part, split, offset in zip(us, splits, u_offsets)]
    ye = [part[:split] - offset for part, split, offset in zip(ys, splits, y_offsets)]
    n, nk = order, delay
    theta, errors, jacobian, evaluations = minimize_prediction_errors(structure, ue, ye, n, nk,
                                                                      max_evaluations)
    denominator_index, numerator_index, coefficients = _plant_parameters(structure, n)
    plant_index = np.r_[denominator_index, numerator_index]
    full_covariance = _covariance(jacobian(), errors)
    covariance = full_covariance[np.ix_(plant_index, plant_index)]
    # The noise model's C (ARMAX, BJ) and D (BJ) follow the plant's parameters in θ.
    noise_count = {'armax': n, 'bj': 2 * n}.get(structure, 0)
    noise_std = np.sqrt(np.diag(full_covariance)[2 * n:2 * n + noise_count])
    denominator, b = theta[denominator_index], theta[numerator_index]
    record_thetas, offsets = _record_parameters(structure, theta, n, len(us))
    a: Any = ()
    f: Any = ()
    c: Any = ()
    d: Any = ()
    if structure in ('arx', 'armax'):
        a = denominator
        c = _stabilize(theta[2 * n:3 * n]) if structure == 'armax' else ()
    else:
        f = denominator
        if structure == 'bj':
            c, d = theta[2 * n:3 * n], theta[3 * n:4 * n]
    discrete, noise_gain, continuous = _plant_models(structure, denominator, b, c, ts)
    samples = errors.size
    result = FitResult(order=n, sample_time=float(ts), a=_floats(a), b=_floats(b),
                       c=_floats(c), discrete=discrete, noise_gain=noise_gain,
                       continuous=continuous, fit_percent=math.nan, u_offset=u_offsets[0],
                       y_offset=y_offsets[0] + offsets[0],
                       noise_variance=float(np.var(errors)), iterations=evaluations,
                       structure=structure, delay=nk, f=_floats(f), d=_floats(d),
                       loss=float(errors @ errors) / samples, samples=samples,
                       parameters=coefficients, covariance=covariance, records=len(us),
                       feedback=bool(feedback), noise_std=_floats(noise_std))
    points = [(u_offset, y_offset + offset)
              for u_offset, y_offset, offset in zip(u_offsets, y_offsets, offsets)]
    fit, residuals = _held_out(result, record_thetas, points, us, ys, splits)
    return dataclasses.replace(result, fit_percent=fit, residuals=residuals)


def _plant_models(structure: str, denominator: Array, b: Array, c: npt.ArrayLike,
                  ts: float) -> tuple[StateSpaceMatrices, Optional[Array], Rational]:
    """Return the discrete model, its innovations gain and the continuous deterministic part.

    Raises :class:`FitError` for an unstable model or one with no continuous equivalent.
    """
    discrete, gain = canonical_form(denominator, b, c, ts)
    noise_gain: Optional[Array] = gain
    if structure == 'oe':
        noise_gain = np.zeros_like(gain)      # y = B/F u + e: e enters no state
    elif structure == 'bj':
        noise_gain = None                            # C/D has states of its own
    poles = np.linalg.eigvals(discrete.A)
    if np.any(np.abs(poles) >= 1.0):
        raise FitError(f'the fitted model is not stable (poles {np.round(poles, 6)}); try '
                       'another order or more data')
    try:
        continuous = zoh_inverse(discrete).rational()
    except NoZohEquivalent as error:
        raise FitError(f'no continuous-time equivalent: {error.reason}; try another order or '
                       'delay') from error
    return discrete, noise_gain, continuous


def _record_parameters(structure: str, theta: Array, n: int,
                       records: int) -> tuple[list[Array], list[float]]:
    """Return each record's θ (in its own predictor's order) and its output offset."""
    own = own_parameters(structure, n)
    common = theta.size - own * records
    thetas = [np.r_[theta[:common], theta[common + k * own:common + (k + 1) * own]]
              for k in range(records)]
    if structure in ('arx', 'armax'):
        gain = 1.0 + float(np.sum(theta[:n]))
        return thetas, [float(own_theta[-1]) / gain for own_theta in thetas]
    return thetas, [float(own_theta[-n - 1]) for own_theta in thetas]


def _held_out(result: FitResult, record_thetas: Sequence[Array],
              points: Sequence[tuple[float, float]], us: Sequence[Array], ys: Sequence[Array],
              splits: Sequence[int]) -> tuple[float, ResidualAnalysis]:
    """Return compare's fit and the residual analysis of the records' held-out data.

    ``points`` are each record's operating point (u offset, y offset); the fit is of the
    held-out data of every record about its own mean.
    """
    held_out: list[Array] = []
    inputs: list[Array] = []
    measured: list[Array] = []
    simulated: list[Array] = []
    n, nk = result.order, result.delay
    for k, (u, y, split) in enumerate(zip(us, ys, splits)):
        u_offset, y_offset = points[k]
        own_point = dataclasses.replace(result, u_offset=u_offset, y_offset=y_offset)
        de_meaned = y - float(y[:split].mean())
        errors, aligned = _validation_errors(result.structure, record_thetas[k],
                                             u - float(u[:split].mean()), de_meaned, n, nk,
                                             split)
        held_out.append(errors)
        inputs.append(aligned)
        simulated.append(simulated_output(own_point, u[split:], measured=y[split:])
                         - y[split:].mean())
        measured.append(y[split:] - y[split:].mean())
    return (nrmse_fit(np.concatenate(measured), np.concatenate(simulated)),
            analyse(np.concatenate(held_out), np.concatenate(inputs),
                    feedback=result.feedback))


def first_order_coefficients(system: Rational) -> tuple[float, float]:
    """Return (b, a) of a first-order transfer function b/(s + a) (a fit's ``continuous``)."""
    num, den = system.numerator, system.denominator
    if len(den) != 2 or len(num) != 1:
        raise ValueError(f'not a first-order model b/(s + a): {num}/{den}')
    return float(num[-1] / den[0]), float(den[-1] / den[0])
