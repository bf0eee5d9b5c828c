"""The twin fit: the simulator's physical parameters fitted to records (no ROS).

A simulation-error fit, MATLAB's ``nlgreyest`` on the simulator's own model: each record
(:class:`~pm_muscle_ident.core.twin.TwinRecord`) is replayed on the plant core from its
recorded valve command, and the free parameters minimize the sum of squares of the
simulated contraction less the measured one over the first 70 % of every record.  The rest
of each record is held out.

* **Search coordinates**: the logarithm of a parameter that spans decades, the value over a
  typical size for an effect whose zero switches it off.  Bounds are each parameter's (a
  valve parameter's: ×0.1 to ×10 of the base rig's), narrowed by the user's.
* **Minimization**: bounded nonlinear least squares (scipy's trust-region reflective
  ``least_squares``) from several starts: the base rig first, any drawn ones, then three
  along the friction's valley (its sliding ratio at 0.15, 0.3 and 0.6, the sliding force
  kept: a PRBS sees mostly the sliding friction, and a search from no friction stops far
  along that valley); the Jacobian by forward differences, its columns and the records
  spread over a process pool.  The plant rounds the transport delay to its integration
  step, so the delay's difference step is one integration step and its estimate ends on
  that grid, the better of the steps either side with the rest refitted.
* **σ** from the Jacobian at the optimum.  Simulation errors are correlated over seconds, so
  the covariance is the sandwich (JᵀJ)⁻¹·M·(JᵀJ)⁻¹ whose middle M sums Jᵀε over blocks as long
  as the errors' correlation (batch means); with white errors it is λ·(JᵀJ)⁻¹.  It is a
  local estimate: for a parameter the records barely see (the valve's hysteresis under a
  full-stroke PRBS) it can be far too narrow, which a test against a known truth shows.
* **Identifiability**: a parameter whose 99 % interval spans more than a factor of 10, or, for
  an effect, includes 0, is not identifiable from these records.  An effect the records
  cannot tell from 0 is switched off (held at 0: its default would put an imperfection into
  the twin that the records do not show); any other is held at its base value.  The fit is
  then redone without them, until every free parameter is identifiable.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import time
import typing

import numpy as np
import scipy.optimize

from pm_muscle_ident.core.errors import FitError
from pm_muscle_ident.core.twin import (base_value, LOG, ParameterEstimate, PARAMETERS,
                                       rig_with, simulation_errors, TwinFit, TwinOptions,
                                       TwinParameter, TwinRecord, value_bounds)
from pm_muscle_sim.model.plant import MusclePlant, Rig

Z_99 = 2.5758293035489004
"""The two-sided 99 % quantile of the standard normal."""
MAX_SPAN = 10.0
"""A parameter whose 99 % interval spans more than this factor is not identifiable."""
SCREEN_ITERATIONS = 4
"""Iterations each of several starts runs before only the best goes on."""
SLIDING_RATIO_PROFILE = (0.15, 0.3, 0.6)
"""The friction's sliding ratios a fit restarts at (:func:`_friction_valley`)."""


class _Space:
    """The scaled search coordinates of the free parameters, their bounds and their steps."""

    def __init__(self, base: Rig, names: tuple[str, ...],
                 bounds: typing.Mapping[str, tuple[float, float]], step_s: float) -> None:
        self.names = names
        self.specs = [PARAMETERS[name] for name in names]
        low, high = [], []
        for name in names:
            model_low, model_high = value_bounds(base, name)
            user_low, user_high = bounds.get(name, (model_low, model_high))
            start = base_value(base, name)
            if not user_low <= start <= user_high:
                raise ValueError(f'{name}: the bounds [{user_low:g}, {user_high:g}] exclude '
                                 f'its start {start:g}')
            if user_low < model_low or user_high > model_high:
                raise ValueError(f'{name}: the bounds [{user_low:g}, {user_high:g}] leave the '
                                 f'range the model takes, [{model_low:g}, {model_high:g}]')
            low.append(user_low)
            high.append(user_high)
        self.value_low, self.value_high = np.array(low), np.array(high)
        self.low = self.to_x(self.value_low, clip=False)
        self.high = self.to_x(self.value_high, clip=False)
        steps = []
        for spec in self.specs:
            if spec.name == 'transport_delay':
                steps.append(step_s / spec.typical)     # one integration step
            else:
                steps.append(0.05)
        self.steps = np.array(steps)

    def to_x(self, values: np.ndarray, clip: bool = True) -> np.ndarray:
        x = np.empty(len(self.specs))
        for i, (spec, value) in enumerate(zip(self.specs, values)):
            if spec.scale == LOG:
                x[i] = math.log(max(value, 1e-300))
            else:
                x[i] = value / spec.typical
        if clip:
            x = np.clip(x, self.low, self.high)
        return x

    def to_values(self, x: np.ndarray) -> dict[str, float]:
        values = {}
        for spec, xi, low, high in zip(self.specs, x, self.value_low, self.value_high):
            value = math.exp(xi) if spec.scale == LOG else xi * spec.typical
            values[spec.name] = float(min(max(value, low), high))
        return values


_WORKER_RECORDS: list[TwinRecord] = []


def _install(records: list[TwinRecord]) -> None:
    global _WORKER_RECORDS
    _WORKER_RECORDS = records


def _job(item: tuple[Rig | None, int]) -> np.ndarray:
    rig, index = item
    record = _WORKER_RECORDS[index]
    return simulation_errors(rig, record, record.estimation_samples)


class _Evaluator:
    """Residuals and their Jacobian over every record, on a pool or in this process."""

    def __init__(self, base: Rig, records: list[TwinRecord], pool: typing.Any):
        self.base, self.records, self.pool = base, records, pool
        self.evaluations = 0
        self.last: tuple[bytes, np.ndarray] | None = None

    def _map(self, rigs: list[Rig | None]) -> list[np.ndarray]:
        jobs = [(rig, j) for rig in rigs for j in range(len(self.records))]
        self.evaluations += len(jobs)
        if self.pool is not None:
            results = self.pool.map(_job, jobs, chunksize=1)
        else:
            _install(self.records)
            results = [_job(job) for job in jobs]
        count = len(self.records)
        return [np.concatenate(results[i * count:(i + 1) * count]) for i in range(len(rigs))]

    def rig(self, space: _Space, x: np.ndarray) -> Rig | None:
        try:
            return rig_with(self.base, space.to_values(x))
        except ValueError:
            return None      # a combination the model refuses: every replay fails

    def residuals(self, space: _Space, x: np.ndarray) -> np.ndarray:
        key = np.asarray(x, dtype=float).tobytes()
        if self.last is None or self.last[0] != key:
            self.last = (key, self._map([self.rig(space, x)])[0])
        return self.last[1]

    def jacobian(self, space: _Space, x: np.ndarray) -> np.ndarray:
        base = self.residuals(space, x)
        points = []
        signs = []
        for i, step in enumerate(space.steps):
            shifted = np.array(x, dtype=float)
            sign = 1.0 if shifted[i] + step <= space.high[i] else -1.0
            shifted[i] += sign * step
            points.append(self.rig(space, shifted))
            signs.append(sign * step)
        columns = self._map(points)
        return np.column_stack([(column - base) / h for column, h in zip(columns, signs)])


def _covariance(jacobian: np.ndarray, errors: np.ndarray,
                blocks: list[tuple[int, int]]) -> np.ndarray:
    """Return the sandwich covariance of the scaled parameters (see the module).

    ``blocks`` are (start, stop) rows of one record each.  Columns that do not move the
    errors, and directions the Jacobian does not see, get an infinite variance.
    """
    gram = jacobian.T @ jacobian
    count = gram.shape[0]
    norms = np.sqrt(np.diag(gram))
    seen = norms > 0.0
    covariance = np.full((count, count), math.inf)
    if not np.any(seen):
        return covariance
    index = np.flatnonzero(seen)
    scaled = jacobian[:, index] / norms[index]
    values, vectors = np.linalg.eigh(scaled.T @ scaled)
    tolerance = values.max() * 1e-10
    inverse = (vectors / np.where(values > tolerance, values, np.inf)) @ vectors.T
    meat = np.zeros((index.size, index.size))
    for start, stop in blocks:
        e = errors[start:stop]
        length = _correlation_length(e)
        scores = scaled[start:stop] * e[:, None]
        rows = (stop - start) // length * length
        sums = scores[:rows].reshape(-1, length, index.size).sum(axis=1)
        if rows < stop - start:
            sums = np.vstack([sums, scores[rows:].sum(axis=0)])
        meat += sums.T @ sums
    inner = inverse @ meat @ inverse / np.outer(norms[index], norms[index])
    blind = np.abs(vectors[:, values <= tolerance]).max(axis=1, initial=0.0) > 1e-6
    inner[blind, :] = math.inf
    inner[:, blind] = math.inf
    covariance[np.ix_(index, index)] = inner
    return covariance


def _correlation_length(errors: np.ndarray) -> int:
    """Return the lag at which the errors' autocorrelation first falls below 0.1 (≥ 1).

    At most a twentieth of the record, so that the batch means have at least 20 blocks.
    """
    e = errors - errors.mean()
    variance = float(e @ e)
    longest = max(1, errors.size // 20)
    if variance == 0.0:
        return 1
    spectrum = np.fft.rfft(e, 2 * e.size)
    autocorrelation = np.fft.irfft(spectrum * np.conj(spectrum))[:longest + 1] / variance
    below = np.flatnonzero(autocorrelation < 0.1)
    return int(min(below[0], longest)) if below.size else longest


def check_options(base: Rig, options: TwinOptions) -> Rig:
    """Return the rig a fit starts from (``base`` with the fixed values), or raise ValueError.

    Refuses fixed values the model refuses and bounds that exclude a free parameter's start
    or leave its range, before any record is read.
    """
    try:
        start = rig_with(base, options.fixed)
    except ValueError as error:
        raise ValueError(f'the fixed values: {error}') from None
    if not options.free:
        raise ValueError('no parameter is free: free at least one')
    _Space(start, tuple(options.free), options.bounds, 1e-3)
    return start


def fit_twin(records: typing.Sequence[TwinRecord], base: Rig = Rig(),
             options: TwinOptions = TwinOptions(), processes: int | None = None,
             log: typing.Callable[[str], None] | None = None) -> TwinFit:
    """Fit a twin of the rig that recorded ``records``, starting from ``base``.

    The module's docstring says how.  ``processes`` sizes the process pool (default one per
    core; 1 runs in this process); ``log`` is told of each start and round.  Raises
    ValueError for records or options that cannot make a fit, and
    :class:`~pm_muscle_ident.core.errors.FitError` for a fit that does not converge.
    """
    started = time.perf_counter()
    records = list(records)
    if not records:
        raise ValueError('no record to fit a twin to')
    sample_times = {r.sample_time for r in records}
    if len(sample_times) > 1:
        raise ValueError(f'records of several sample times: {sorted(sample_times)}')
    start_rig = check_options(base, options)
    for record in records:
        record.plant_parameters(start_rig)      # a condition the model refuses, named here
    processes = processes or os.cpu_count() or 1
    pool = None
    if processes > 1:
        pool = multiprocessing.get_context('spawn').Pool(
            min(processes, (len(options.free) + 1) * len(records)), initializer=_install,
            initargs=(records,))
    try:
        evaluator = _Evaluator(start_rig, records, pool)
        outcome = _rounds(evaluator, records, options, log or (lambda text: None))
    finally:
        if pool is not None:
            pool.close()
            pool.join()
    return TwinFit(rig=rig_with(evaluator.base, outcome.values),
                   parameters=_estimates(base, options, outcome),
                   correlation_names=outcome.free, correlation=outcome.correlation,
                   rms_error=float(np.sqrt(np.mean(outcome.errors ** 2))),
                   samples=int(outcome.errors.size), rounds=outcome.rounds,
                   starts=options.starts, evaluations=evaluator.evaluations,
                   seconds=time.perf_counter() - started)


class _Outcome(typing.NamedTuple):
    """The last round of a fit: its free parameters, their values, intervals and σ."""

    free: tuple[str, ...]
    values: dict[str, float]
    intervals: dict[str, tuple[float, float, float]]
    sigmas: np.ndarray
    correlation: np.ndarray
    errors: np.ndarray
    held: dict[str, tuple[float, str, tuple[float, float, float]]]
    rounds: int


def _rounds(evaluator: _Evaluator, records: list[TwinRecord], options: TwinOptions,
            log: typing.Callable[[str], None]) -> _Outcome:
    """Fit, hold what is not identifiable, and fit again until everything free is."""
    step_s = 1.0 / MusclePlant(records[0].plant_parameters(evaluator.base)).integration_rate_hz
    free = tuple(options.free)
    rng = np.random.default_rng(options.seed)
    held: dict[str, tuple[float, str, tuple[float, float, float]]] = {}
    rounds, x_start = 0, None
    while True:
        rounds += 1
        space = _Space(evaluator.base, free, options.bounds, step_s)
        starts = [x_start if x_start is not None else
                  space.to_x(np.array([base_value(evaluator.base, n) for n in free]))]
        if rounds == 1:
            starts += [_random_start(space, starts[0], rng) for _ in range(options.starts - 1)]
        x_best = _search(evaluator, space, starts, options, log, rounds).x
        valley = _friction_valley(space, x_best, evaluator.base) if rounds == 1 else []
        if valley:
            ratios = ', '.join(f'{r:g}' for r in SLIDING_RATIO_PROFILE)
            log(f"round 1: the friction's sliding ratio profiled at {ratios}, the sliding "
                'force kept')
            x_best = _search(evaluator, space, [x_best, *valley], options, log, rounds).x
        if 'transport_delay' in free:
            x_best = _on_delay_grid(evaluator, space, x_best, step_s, profile=rounds == 1)
        errors = evaluator.residuals(space, x_best)
        covariance = _covariance(evaluator.jacobian(space, x_best), errors,
                                 _blocks(records))
        values = space.to_values(x_best)
        intervals = {name: _interval(PARAMETERS[name], values[name], x_best[i],
                                     covariance[i, i]) for i, name in enumerate(free)}
        dropping = {name: reason for name, (low, _, high) in intervals.items()
                    if (reason := _unidentifiable(PARAMETERS[name], low, high))}
        if not dropping:
            sigmas = np.sqrt(np.diag(covariance))
            with np.errstate(invalid='ignore', divide='ignore'):
                correlation = covariance / np.outer(sigmas, sigmas)
            return _Outcome(free, values, intervals, sigmas, correlation, errors, held,
                            rounds)
        for name, reason in dropping.items():
            zero = PARAMETERS[name].is_effect and intervals[name][0] <= 0.0
            held[name] = (0.0 if zero else base_value(evaluator.base, name), reason,
                          intervals[name])
        log(f'not identifiable, held: {", ".join(sorted(dropping))}; fitting again')
        keep = [i for i, name in enumerate(free) if name not in dropping]
        free = tuple(free[i] for i in keep)
        if not free:
            raise FitError('no parameter is identifiable from these records: record with a '
                           'stronger excitation, or free fewer parameters')
        x_start = x_best[keep]
        evaluator.base = rig_with(evaluator.base, {n: held[n][0] for n in dropping})
        evaluator.last = None


def _blocks(records: list[TwinRecord]) -> list[tuple[int, int]]:
    """Return the (start, stop) rows of each record's errors in the stacked residuals."""
    blocks, at = [], 0
    for record in records:
        blocks.append((at, at + record.estimation_samples - 1))
        at += record.estimation_samples - 1
    return blocks


def _estimates(base: Rig, options: TwinOptions,
               outcome: _Outcome) -> tuple[ParameterEstimate, ...]:
    """Return every parameter's estimate: free, held, fixed or left at the base rig's."""
    estimates = []
    for name, spec in PARAMETERS.items():
        base_number = base_value(base, name)
        if name in outcome.values:
            low, _, high = outcome.intervals[name]
            sigma = _value_sigma(spec, outcome.values[name],
                                 outcome.sigmas[outcome.free.index(name)])
            estimates.append(ParameterEstimate(name, spec.unit, base_number,
                                               outcome.values[name], sigma, low, high, 'free'))
        elif name in outcome.held:
            value, reason, (low, _, high) = outcome.held[name]
            estimates.append(ParameterEstimate(name, spec.unit, base_number, value, math.nan,
                                               low, high, 'not identifiable', reason))
        elif name in options.fixed:
            estimates.append(ParameterEstimate(name, spec.unit, base_number,
                                               float(options.fixed[name]), math.nan,
                                               math.nan, math.nan, 'fixed'))
        else:
            estimates.append(ParameterEstimate(name, spec.unit, base_number, base_number,
                                               math.nan, math.nan, math.nan, 'base'))
    return tuple(estimates)


def _least_squares(residuals: typing.Callable[[np.ndarray], np.ndarray],
                   jacobian: typing.Callable[[np.ndarray], np.ndarray], x0: np.ndarray,
                   low: np.ndarray, high: np.ndarray, iterations: int) -> typing.Any:
    """Return scipy's bounded trust-region least squares from ``x0``, as every search runs it."""
    return scipy.optimize.least_squares(residuals, x0, jac=jacobian, bounds=(low, high),
                                        method='trf', x_scale='jac', ftol=1e-4, xtol=1e-4,
                                        gtol=1e-6, max_nfev=iterations)


def _search(evaluator: _Evaluator, space: _Space, starts: list[np.ndarray],
            options: TwinOptions, log: typing.Callable[[str], None],
            round_number: int) -> typing.Any:
    """Return the least-squares solution from the best of ``starts``.

    With several starts each first runs :data:`SCREEN_ITERATIONS` iterations, and only the
    one at the lowest cost goes on to convergence.  Raises FitError if it does not converge
    within ``options.max_iterations``.
    """
    def solve(x0: np.ndarray, iterations: int) -> typing.Any:
        return _least_squares(lambda x: evaluator.residuals(space, x),
                              lambda x: evaluator.jacobian(space, x), x0, space.low,
                              space.high, iterations)

    def rms_mm(solution: typing.Any) -> float:
        return math.sqrt(2.0 * solution.cost / solution.fun.size) * 1e3

    x0 = starts[0]
    if len(starts) > 1:
        screened = [solve(start, SCREEN_ITERATIONS) for start in starts]
        costs = [solution.cost for solution in screened]
        chosen = int(np.argmin(costs))
        x0 = screened[chosen].x
        log(f'round {round_number}: {len(starts)} starts, RMS errors after '
            f'{SCREEN_ITERATIONS} iterations ' +
            ', '.join(f'{rms_mm(s):.3f}' for s in screened) +
            f' mm; going on from start {chosen + 1}')
    solution = solve(x0, options.max_iterations)
    log(f'round {round_number}: RMS error {rms_mm(solution):.3f} mm after {solution.nfev} '
        'iterations' + ('' if solution.status > 0 else ' (did not converge)'))
    if solution.status <= 0:
        raise FitError(f'the twin fit did not converge in {options.max_iterations} '
                       'iterations (more with --max-iterations, or fewer free parameters)')
    return solution


def _on_delay_grid(evaluator: _Evaluator, space: _Space, x: np.ndarray, step_s: float,
                   profile: bool) -> np.ndarray:
    """Return ``x`` with the transport delay on the integration grid.

    The plant rounds the delay to its integration step, so the cost is a staircase in it and
    its neighbours trade against the other parameters.  With ``profile``, or when the delay
    lies farther than a quarter step from the grid, the whole steps on either side are each
    held while the others take :data:`SCREEN_ITERATIONS` iterations, and the better one is
    kept; otherwise the delay is put on its nearest step (a later round, which started on
    the grid).
    """
    index = space.names.index('transport_delay')
    value = space.to_values(x)['transport_delay']
    low, high = space.value_low[index], space.value_high[index]
    nearest = min(max(round(value / step_s) * step_s, low), high)
    if not profile and abs(value - nearest) <= 0.25 * step_s:
        snapped = np.array(x, dtype=float)
        snapped[index] = nearest / space.specs[index].typical
        return snapped
    candidates = sorted({min(max(math.floor(value / step_s + 1e-9) * step_s, low), high),
                         min(max(math.ceil(value / step_s - 1e-9) * step_s, low), high)})
    others = np.arange(x.size) != index
    best_x, best_cost = x, math.inf
    for candidate in candidates:
        held = np.array(x, dtype=float)
        held[index] = candidate / space.specs[index].typical

        def full(z: np.ndarray, held: np.ndarray = held) -> np.ndarray:
            point = held.copy()
            point[others] = z
            return point
        solution = _least_squares(lambda z: evaluator.residuals(space, full(z)),
                                  lambda z: evaluator.jacobian(space, full(z))[:, others],
                                  held[others], space.low[others], space.high[others],
                                  SCREEN_ITERATIONS)
        if 2.0 * solution.cost < best_cost:
            best_x, best_cost = full(solution.x), 2.0 * solution.cost
    return best_x


def _friction_valley(space: _Space, x: np.ndarray, base: Rig) -> list[np.ndarray]:
    """Return starts along the friction's valley from ``x``, or none without friction free.

    A PRBS that moves the muscle end to end sees mostly the sliding friction r·F(p), and
    the breakaway F(p) and the ratio r trade along a valley whose floor is nearly flat: a
    search from one end stops far along it.  Each start puts the ratio at one of
    :data:`SLIDING_RATIO_PROFILE` with the breakaway scaled to keep the sliding force, and
    the pre-sliding back at its base value.
    """
    names = space.names
    if 'friction_sliding_ratio' not in names or not (
            'friction_force' in names or 'friction_per_pressure' in names):
        return []
    values = space.to_values(x)
    ratio = values['friction_sliding_ratio']
    starts = []
    for target in SLIDING_RATIO_PROFILE:
        if abs(math.log(target / ratio)) < math.log(1.3):
            continue
        moved = dict(values, friction_sliding_ratio=target)
        for name in ('friction_force', 'friction_per_pressure'):
            if name in moved:
                moved[name] = values[name] * ratio / target
        if 'friction_presliding' in moved:
            moved['friction_presliding'] = base_value(base, 'friction_presliding')
        starts.append(space.to_x(np.array([moved[name] for name in names])))
    return starts


def _random_start(space: _Space, x0: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Return a start drawn over the search space.

    A parameter bounded relative to its base value within ×/÷ 3 of it; one with bounds of
    its own log-uniformly over them (a friction's sliding ratio from 0.02 to 1); an effect
    uniformly from 0 to three times its typical size.
    """
    x = np.array(x0, dtype=float)
    for i, spec in enumerate(space.specs):
        if spec.scale == LOG and spec.relative:
            x[i] += rng.uniform(-math.log(3.0), math.log(3.0))
        elif spec.scale == LOG:
            x[i] = rng.uniform(space.low[i], space.high[i])
        else:
            x[i] = rng.uniform(0.0, 3.0)
    clipped: np.ndarray = np.clip(x, space.low, space.high)
    return clipped


def _interval(spec: TwinParameter, value: float, x: float,
              variance: float) -> tuple[float, float, float]:
    """Return the 99 % interval (low, value, high) of a parameter in its own units."""
    sigma = math.sqrt(variance) if math.isfinite(variance) else math.inf
    if spec.scale == LOG:
        return math.exp(x - Z_99 * sigma), value, math.exp(min(x + Z_99 * sigma, 700.0))
    return value - Z_99 * sigma * spec.typical, value, value + Z_99 * sigma * spec.typical


def _value_sigma(spec: TwinParameter, value: float, sigma_x: float) -> float:
    """Return σ in the parameter's units (a log parameter's by the delta method)."""
    return value * sigma_x if spec.scale == LOG else sigma_x * spec.typical


def _unidentifiable(spec: TwinParameter, low: float, high: float) -> str:
    """Return why a 99 % interval makes a parameter not identifiable, or ''."""
    if spec.is_effect and low <= 0.0:
        return '0 within its 99 % interval'
    if not (low > 0.0 and math.isfinite(high)) or high / low > MAX_SPAN:
        span = high / low if low > 0.0 and math.isfinite(high) else math.inf
        return f'its 99 % interval spans a factor of {span:.3g} (more than {MAX_SPAN:g})'
    return ''
