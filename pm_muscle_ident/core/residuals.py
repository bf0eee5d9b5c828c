"""Residual analysis of a fit, as MATLAB's ``resid`` does it, with tests at the 1 % level (no ROS).

The prediction errors ε of a model that captured the data are white and independent of the
input.  :func:`analyse` computes their normalized autocorrelation at lags 1…M and their
cross-correlation with the input at lags −M…M (M = 25, as ``resid``), the 99 % band
±2.58/√N they are drawn against, and one verdict each from a test over all the lags:

* **whiteness**: the Ljung–Box statistic Q = N(N + 2)·Σ r(k)²/(N − k), χ²(M) for white ε;
* **independence of the input**: with ε white, the cross-covariances at the lags, over the
  samples where every lag of u is known, are Φᵀε/N (Φ the lagged inputs), normal with
  covariance λ·ΦᵀΦ/N², so ζ = εᵀΦ(ΦᵀΦ)⁺Φᵀε/λ, the projection of ε on the lagged inputs,
  is χ² with as many degrees of freedom as Φ has rank (a sine spans two directions, a PRBS
  every lag).

In closed loop (``feedback``) the input answers the output, so ε(t) is correlated with the
inputs that follow it (and, the law reading y(t), with u(t)): only the lags 1…M, where u
precedes ε, are tested, as ``resid`` reads closed-loop data.

A lag-by-lag reading of the band is not a 1 % test: 25 lags each inside a 99 % band would
fail a correct model about one time in five.  Each statistic here is one test, so a correct
model passes it about 99 % of the time.
"""

import dataclasses
from typing import Iterable, Union

import numpy as np
import numpy.typing as npt

from pm_muscle_ident.core.chi2 import chi2_sf

LAGS = 25
"""M: the autocorrelation's lags 1…M and the cross-correlation's −M…M."""
LEVEL = 0.01
"""The tests' level: a correct model fails each about 1 % of the time."""
BAND_SIGMAS = 2.576
"""The 99 % band of a single lag, in standard deviations (±2.58/√N)."""


@dataclasses.dataclass(frozen=True)
class ResidualVerdicts:
    """What a models file records of a fit's residual analysis: the verdicts and p-values."""

    whiteness_passed: bool
    cross_correlation_passed: bool
    whiteness_p: float
    cross_correlation_p: float
    worst_autocorrelation: float
    worst_cross_correlation: float

    def to_document(self) -> dict[str, Union[bool, float]]:
        """Return the mapping a models file records (``residuals``)."""
        return {field.name: getattr(self, field.name) for field in dataclasses.fields(self)}


@dataclasses.dataclass(frozen=True)
class ResidualAnalysis:
    """The residual analysis of a fit (see the module's docstring).

    ``autocorrelation`` is r(1…M), ``cross_correlation`` r_εu at ``cross_lags`` (−M…M, or
    1…M in closed loop), both normalized; ``band`` the 99 % band of one lag; the p-values
    are the tests', passed at ``LEVEL``.
    """

    samples: int
    autocorrelation: npt.NDArray[np.float64]
    cross_correlation: npt.NDArray[np.float64]
    band: float
    whiteness_p: float
    cross_correlation_p: float
    cross_correlation_dof: int
    cross_lags: tuple[int, ...] = tuple(range(-LAGS, LAGS + 1))

    @property
    def whiteness_passed(self) -> bool:
        """Whether the residuals pass the Ljung–Box test of whiteness at 1 %."""
        return self.whiteness_p >= LEVEL

    @property
    def cross_correlation_passed(self) -> bool:
        """Whether the residuals pass the test of independence from the input at 1 %."""
        return self.cross_correlation_p >= LEVEL

    @property
    def worst_autocorrelation(self) -> float:
        """The largest |r(k)| over the lags."""
        return float(np.max(np.abs(self.autocorrelation)))

    @property
    def worst_cross_correlation(self) -> float:
        """The largest |r_εu(k)| over the lags."""
        return float(np.max(np.abs(self.cross_correlation)))

    def summary(self) -> ResidualVerdicts:
        """Return the :class:`ResidualVerdicts` a models file records."""
        return ResidualVerdicts(bool(self.whiteness_passed), bool(self.cross_correlation_passed),
                                float(self.whiteness_p), float(self.cross_correlation_p),
                                self.worst_autocorrelation, self.worst_cross_correlation)

    def verdicts(self) -> str:
        """Return the two verdicts as text: ``white (p 0.41), independent of u (p 0.12)``."""
        return (f'{whiteness_text(self.whiteness_passed, self.whiteness_p)}, '
                f'{independence_text(self.cross_correlation_passed, self.cross_correlation_p)}')


def whiteness_text(passed: bool, p: float) -> str:
    """Return the whiteness verdict as text: ``white (p 0.41)`` or ``NOT white (p 3e-05)``."""
    return f'{"" if passed else "NOT "}white (p {p:.2g})'


def independence_text(passed: bool, p: float) -> str:
    """Return the independence verdict as text: ``independent of u (p 0.12)`` or ``NOT …``."""
    return f'{"" if passed else "NOT "}independent of u (p {p:.2g})'


def _covariances(x: npt.NDArray[np.float64], z: npt.NDArray[np.float64],
                 lags: Iterable[int]) -> npt.NDArray[np.float64]:
    """Return (1/N)·Σ x(t)·z(t − k) for k in ``lags`` (zero-mean signals, one FFT)."""
    n = x.size
    size = 1 << int(np.ceil(np.log2(2 * n)))
    spectrum = np.fft.rfft(x, size) * np.conj(np.fft.rfft(z, size))
    full = np.fft.irfft(spectrum, size) / n
    return np.array([full[k] if k >= 0 else full[size + k] for k in lags])


def analyse(errors: npt.ArrayLike, u: npt.ArrayLike, lags: int = LAGS,
            feedback: bool = False) -> ResidualAnalysis:
    """Return the :class:`ResidualAnalysis` of prediction ``errors`` against the input ``u``.

    ``errors`` and ``u`` are aligned sample by sample (u(t) beside ε(t)); with ``feedback``
    (a closed-loop record) the cross-correlation is tested at the lags 1…M alone.
    """
    e = np.asarray(errors, dtype=float)
    v = np.asarray(u, dtype=float)
    if e.shape != v.shape or e.ndim != 1:
        raise ValueError(f'the errors and the input must be aligned sample by sample: '
                         f'{e.shape} and {v.shape}')
    e, v = e - e.mean(), v - v.mean()
    n = e.size
    variance = float(e @ e) / n
    auto = _covariances(e, e, range(1, lags + 1)) / variance
    q = n * (n + 2) * float(np.sum(auto ** 2 / (n - np.arange(1, lags + 1))))
    whiteness_p = chi2_sf(q, lags)
    shifts = np.arange(1, lags + 1) if feedback else np.arange(-lags, lags + 1)
    cross = _covariances(e, v, shifts)
    normalized = cross / np.sqrt(variance * float(v @ v) / n)
    # ζ = N·cᵀ(λR)⁺c with R = ΦᵀΦ/N of the lagged inputs Φ over the samples where every lag
    # is known: the projection of ε on the lagged inputs, χ²(rank Φ) exactly for white ε.
    # The Toeplitz matrix of the input's autocovariances stands in for R only in the limit:
    # for a narrow-band input (a sine) it is of full rank where Φ is of rank 2, and the test
    # then passes nearly everything.
    first, last = max(0, int(shifts.max())), n + min(0, int(shifts.min()))
    lagged = np.lib.stride_tricks.sliding_window_view(v, last - first)[first - shifts]
    lagged = lagged - lagged.mean(axis=1, keepdims=True)    # ε's mean is no information
    projections = lagged @ e[first:last]
    values, vectors = np.linalg.eigh(lagged @ lagged.T)
    keep = values > 1e-10 * values.max()
    projected = vectors[:, keep].T @ projections
    zeta = float(np.sum(projected ** 2 / values[keep])) / variance
    dof = int(keep.sum())
    return ResidualAnalysis(n, auto, normalized, BAND_SIGMAS / np.sqrt(n), whiteness_p,
                            chi2_sf(zeta, dof), dof,
                            tuple(int(k) for k in shifts))
