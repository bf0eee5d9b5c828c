"""The one-step predictors of the polynomial model structures, and their Jacobians (no ROS).

The structures are MATLAB's, with the input delayed by nk samples (nk = 1: the zero-order
hold's step alone):

* ARX:    A(q) y = B(q) u + e
* ARMAX:  A(q) y = B(q) u + C(q) e
* OE:     y = B(q)/F(q) u + e
* BJ:     y = B(q)/F(q) u + C(q)/D(q) e

with A = 1 + a1 q⁻¹ + … (and so C, D, F) and B = b1 q⁻ⁿᵏ + … + b_nb q⁻ⁿᵏ⁻ⁿᵇ⁺¹.  Each
predictor gives the prediction errors ε(θ) of a de-meaned record and ∂ε/∂θ, for the
minimizer of :mod:`pm_muscle_ident.core.fit` and for the covariance of its estimate.  A
constant parameter absorbs what the means left of the operating point.  :class:`MergedErrors`
stacks the predictors of several records of one system, each with its own constant and
initial state.
"""

from typing import Any, Optional, Protocol, Sequence, Union

import numpy as np
import numpy.typing as npt

from pm_muscle_ident.core.linear_filter import lfilter

Array = npt.NDArray[Any]
"""A float array: samples, parameters or a Jacobian."""
Records = Union[Array, Sequence[Array]]
"""One record's samples, or a list of records (merged)."""
RecordsLike = Any
"""What a fit takes as records: one record's samples, or a list of records, array-like."""


class Predictor(Protocol):
    """What the minimizer and the covariance need of a structure's predictor."""

    @property
    def size(self) -> int:
        """The number of parameters."""

    def residuals(self, theta: npt.ArrayLike) -> Array:
        """Return the prediction errors ε(θ)."""

    def jacobian(self, theta: npt.ArrayLike) -> Array:
        """Return ∂ε/∂θ, columns in the order of θ."""


_ONE = np.ones(1)


def _stable(coefficients: Array) -> bool:
    """Return whether 1 + c1 q⁻¹ + … has every root inside the unit circle (or is just 1)."""
    if not coefficients.size:
        return True
    if not np.all(np.isfinite(coefficients)):
        return False
    if coefficients.size == 1:
        return bool(abs(coefficients[0]) < 1.0)
    return bool(np.all(np.abs(np.roots(np.r_[1.0, coefficients])) < 1.0))


def start_index(na: int, nb: int, nk: int) -> int:
    """Return the first sample an equation-error predictor can predict: its lags are known."""
    return max(na, nb + nk - 1)


class ArmaxErrors:
    """ε(θ) = (A·y − B·u − d)/C of ARMAX (ARX with nc = 0), θ = (a, b, c, d).

    ∂ε/∂a_i = q⁻ⁱy/C, ∂ε/∂b_i = −q⁻ⁿᵏ⁻ⁱ⁺¹u/C, ∂ε/∂d = −1/C and ∂ε/∂c_i = −q⁻ⁱε/C (ε taken
    as 0 before its first sample): one filter of the regressors.  The minimizer asks for the
    Jacobian where it has just evaluated ε, which is kept.
    """

    def __init__(self, u: Array, y: Array, na: int, nb: int, nc: int, nk: int = 1) -> None:
        """Predict ``y`` from ``u`` (de-meaned) with the orders na, nb, nc and delay nk."""
        self.orders = (na, nb, nc, nk)
        self._nc = nc
        start = start_index(na, nb, nk)
        count = y.size - start
        # The first errors lack their past samples: leave them out rather than let them
        # bias d.
        self._output = y[start:]
        # Rows a, b, c, d as θ orders them: the c rows (the delayed errors) are filled in for
        # each Jacobian, the others are the regressors of the equation error.
        self._columns = np.vstack(
            [[y[start - i:start - i + count] for i in range(1, na + 1)],
             [-u[start - nk - i + 1:start - nk - i + 1 + count] for i in range(1, nb + 1)],
             np.zeros((nc, count)), -np.ones((1, count))])
        self._c = slice(na + nb, na + nb + nc)
        # the rows the equation error is linear in
        self._linear = np.r_[0:na + nb, na + nb + nc]
        self._regressors = self._columns[self._linear]
        self._denominator = np.ones(nc + 1)
        self._theta: Optional[Array] = None
        self._errors: Array = np.zeros(0)

    @property
    def size(self) -> int:
        """The number of parameters."""
        return int(self._columns.shape[0])

    def _filter(self, theta: Array, signals: Array) -> Array:
        """Return ``signals`` filtered by 1/C(q) of ``theta`` (along the last axis)."""
        if not self._nc:
            return signals
        self._denominator[1:] = theta[self._c]
        return lfilter(_ONE, self._denominator, signals)

    def residuals(self, theta: npt.ArrayLike) -> Array:
        """Return ε(θ) (infinite where 1/C is not a stable filter: a failed step)."""
        if self._theta is not None and np.array_equal(theta, self._theta):
            return self._errors
        values = np.array(theta, dtype=float)
        if _stable(values[self._c]):
            equation_error = self._output + values[self._linear] @ self._regressors
            self._errors = self._filter(values, equation_error)
        else:
            self._errors = np.full(self._output.size, np.inf)
        self._theta = values
        return self._errors

    def jacobian(self, theta: npt.ArrayLike) -> Array:
        """Return ∂ε/∂θ, columns in the order of θ (a, b, c, d)."""
        errors = self.residuals(theta)
        assert self._theta is not None      # residuals keeps the θ it evaluated
        first = self._c.start
        for i in range(1, self._nc + 1):
            row = self._columns[first + i - 1]
            row[:i] = 0.0
            np.negative(errors[:errors.size - i], out=row[i:])
        return self._filter(self._theta, self._columns).T


def arx_regressors(u: Array, y: Array, na: int, nb: int, nk: int = 1) -> tuple[Array, Array]:
    """Return the regressor matrix Φ and the target of y(k) = −Σa y + Σb u + d (ARX)."""
    start = start_index(na, nb, nk)
    count = y.size - start
    regressors = np.column_stack(
        [-y[start - i:start - i + count] for i in range(1, na + 1)]
        + [u[start - nk - i + 1:start - nk - i + 1 + count] for i in range(1, nb + 1)]
        + [np.ones(count)])
    return regressors, y[start:]


class BoxJenkinsErrors:
    """ε(θ) = D/C·(y − B/F·u − s − d) of BJ (OE with nc = nd = 0).

    θ = (b, f, c, d, d₀, x₀): the plant's B and F, the noise model's C and D, a constant d₀
    and the nf initial states x₀ of B/F, whose free response s is estimated with the rest
    (the record starts where the muscle settled, not at rest, and F's slow pole would
    otherwise make the start a transient the fit bends to).  With w = B/F·u + s and
    v = y − w − d₀: ∂ε/∂b_i = −(D/CF)·q⁻ⁿᵏ⁻ⁱ⁺¹u, ∂ε/∂f_i = (D/CF)·q⁻ⁱw, ∂ε/∂c_i =
    −q⁻ⁱε/C, ∂ε/∂d_i = q⁻ⁱv/C, ∂ε/∂d₀ = −D/C and ∂ε/∂x₀ = −(D/C)·(the free responses).
    """

    def __init__(self, u: Array, y: Array, nb: int, nf: int, nc: int = 0, nd: int = 0,
                 nk: int = 1) -> None:
        """Predict ``y`` from ``u`` (de-meaned) with the orders nb, nf, nc, nd and delay nk."""
        self.orders = (nb, nf, nc, nd, nk)
        self._u = np.r_[np.zeros(nk), u[:u.size - nk]]          # u(t − nk)
        self._y = y
        offsets = np.cumsum([0, nb, nf, nc, nd, 1, nf])
        self._b, self._f, self._c, self._d = (slice(offsets[k], offsets[k + 1])
                                              for k in range(4))
        self._offset = offsets[4]
        self._states = slice(offsets[5], offsets[6])
        self.size = int(offsets[6])
        self._theta: Optional[Array] = None
        self._errors: Array = np.zeros(0)
        self._parts: Optional[tuple[Any, ...]] = None

    def _responses(self, theta: Array) -> tuple[Array, Array, Array]:
        b, f = theta[self._b], theta[self._f]
        denominator = np.r_[1.0, f]
        # B/F driven by u(t − nk): B's first coefficient acts on u(t − nk), as b1 q⁻ⁿᵏ.
        forced = lfilter(b, denominator, self._u)
        free = np.array([lfilter(_ONE, denominator, np.zeros(self._y.size),
                                 zi=np.eye(f.size)[i])[0]
                         for i in range(f.size)]).reshape(f.size, self._y.size)
        return forced, free, denominator

    def residuals(self, theta: npt.ArrayLike) -> Array:
        """Return ε(θ) (infinite where F or C is not stable: a failed step)."""
        if self._theta is not None and np.array_equal(theta, self._theta):
            return self._errors
        values = np.array(theta, dtype=float)
        self._theta = values
        if not (_stable(values[self._f]) and _stable(values[self._c])):
            self._errors = np.full(self._y.size, np.inf)
            self._parts = None
            return self._errors
        forced, free, denominator = self._responses(values)
        w = forced + values[self._states] @ free
        v = self._y - w - values[self._offset]
        noise = (np.r_[1.0, values[self._d]], np.r_[1.0, values[self._c]])
        self._errors = lfilter(*noise, v)
        self._parts = (w, v, free, denominator, noise)
        return self._errors

    def jacobian(self, theta: npt.ArrayLike) -> Array:
        """Return ∂ε/∂θ, columns in the order of θ."""
        errors = self.residuals(theta)
        if self._parts is None:
            raise ValueError('no Jacobian where F or C is not stable')
        w, v, free, denominator, (d_poly, c_poly) = self._parts
        nb, nf = self.orders[0], self.orders[1]
        rows = np.empty((self.size, errors.size))
        shifted = np.zeros((max(nb, nf, 1), errors.size))

        def delayed(signal: Array, lags: int) -> Array:
            out = shifted[:lags]
            out[:] = 0.0
            for i in range(1, lags + 1):
                out[i - 1, i:] = signal[:signal.size - i]
            return out
        # The plant's rows: through D/(C·F).
        plant_filter = (d_poly, np.convolve(c_poly, denominator))
        rows[self._b] = -lfilter(*plant_filter, np.vstack(
            [self._u] + [np.r_[np.zeros(i), self._u[:self._u.size - i]]
                         for i in range(1, nb)]))
        rows[self._f] = lfilter(*plant_filter, delayed(w, nf))
        if self.orders[2]:
            rows[self._c] = -lfilter(_ONE, c_poly, delayed(errors, self.orders[2]))
        if self.orders[3]:
            rows[self._d] = lfilter(_ONE, c_poly, delayed(v, self.orders[3]))
        noise_filter = (d_poly, c_poly)
        rows[self._offset] = -lfilter(*noise_filter, np.ones(errors.size))
        rows[self._states] = -lfilter(*noise_filter, free)
        return rows.T


class MergedErrors:
    """ε(θ) of several records of one system, stacked, as MATLAB's ``merge`` of iddata.

    ``parts`` are one predictor per record (all of one structure, orders and delay); the
    last ``own`` parameters of each are the record's own (its constant and, for B/F, its
    initial states: each record starts where it started), the others are shared.  θ is
    the shared parameters, then each record's own in turn.
    """

    def __init__(self, parts: Sequence[Predictor], own: int) -> None:
        """Stack the predictors ``parts``, of which the last ``own`` parameters are per record."""
        self.parts = tuple(parts)
        self.own = own
        self.common = self.parts[0].size - own
        self.size = self.common + own * len(self.parts)

    def record_parameters(self, theta: Array, record: int) -> Array:
        """Return the θ of record number ``record`` in its own predictor's order."""
        start = self.common + record * self.own
        own: Array = np.r_[theta[:self.common], theta[start:start + self.own]]
        return own

    def residuals(self, theta: npt.ArrayLike) -> Array:
        """Return ε(θ), record after record."""
        values = np.asarray(theta, dtype=float)
        return np.concatenate([part.residuals(self.record_parameters(values, k))
                               for k, part in enumerate(self.parts)])

    def jacobian(self, theta: npt.ArrayLike) -> Array:
        """Return ∂ε/∂θ, columns in the order of θ."""
        values = np.asarray(theta, dtype=float)
        blocks = []
        for k, part in enumerate(self.parts):
            rows = part.jacobian(self.record_parameters(values, k))
            block = np.zeros((rows.shape[0], self.size))
            block[:, :self.common] = rows[:, :self.common]
            start = self.common + k * self.own
            block[:, start:start + self.own] = rows[:, self.common:]
            blocks.append(block)
        return np.vstack(blocks)


def merged_arx_regressors(u: Records, y: Records, n: int, nk: int) -> tuple[Array, Array]:
    """Return ARX's regressors and target of one record or of a list of records.

    Each record of a list has a constant of its own: the last columns.
    """
    if isinstance(u, np.ndarray) and isinstance(y, np.ndarray):
        return arx_regressors(u, y, n, n, nk)
    parts = [arx_regressors(part_u, part_y, n, n, nk) for part_u, part_y in zip(u, y)]
    rows = [regressors.shape[0] for regressors, _ in parts]
    constants = np.zeros((sum(rows), len(parts)))
    for k, first in enumerate(np.cumsum([0] + rows[:-1])):
        constants[first:first + rows[k], k] = 1.0
    shared = np.vstack([regressors[:, :-1] for regressors, _ in parts])
    return np.hstack([shared, constants]), np.concatenate([target for _, target in parts])


def closed_loop_bias(structure: str) -> str:
    """Return why ``structure`` is biased on closed-loop records, or '' where it is not.

    The direct prediction-error method is consistent in closed loop when the noise model
    can be the true one (ARMAX's C/A, BJ's C/D); a fixed noise model is biased, since the
    feedback correlates the input with the noise it leaves out.
    """
    if structure == 'oe':
        return ('OE is biased on closed-loop records: its noise model is fixed at white, and '
                'the feedback correlates u with the coloured noise it leaves out; fit '
                'armax or bj (the direct prediction-error method with a noise model)')
    if structure == 'arx':
        return ('ARX is consistent on closed-loop records only if the noise is an equation '
                'error, 1/A·e; fit armax or bj for any other noise')
    return ''
