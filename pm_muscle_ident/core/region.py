"""What the data cannot rule out: a fit's 99 % parameter region and its worst ν-gap (no ROS).

A prediction-error estimate θ̂ of the discrete plant's coefficients is asymptotically
normal with the covariance P of the fit (:attr:`~pm_muscle_ident.core.fit.FitResult.covariance`);
its 99 % region is the ellipsoid (θ − θ̂)ᵀP⁻¹(θ − θ̂) ≤ χ²₀.₉₉(p).  :func:`worst_nu_gap` holds
every plant of that region against a nominal plant: it samples the region densely (its
boundary, where a distance to a plant outside it peaks, and two shells inside) and returns
the largest ν-gap δν(W·G0, W·G(θ)) it finds, W an optional loop-shaping weight, with the plant
that attains it.  A region that reaches an unstable plant has a worst ν-gap of 1: the data do
not rule out a plant no margin covers.

The ν-gaps are computed from frequency responses (:func:`nu_gap`), so a transport delay is
exact, not a Padé approximation.
"""

import dataclasses
import math

from typing import Any, Callable, Optional

import numpy as np
import numpy.typing as npt

from pm_muscle_control.core.rational import Rational
from pm_muscle_ident.core.chi2 import chi2_ppf
from pm_muscle_ident.core.fit import FitResult
from pm_muscle_ident.core.predictors import Array
from pm_muscle_ident.core.uncertainty import _continuous_coefficients, Coefficients

Response = Callable[[npt.ArrayLike], npt.NDArray[np.complex128]]
"""A plant's frequency response: ω [rad/s] to its values at jω."""

LEVEL = 0.99
"""The probability of the parameter region."""
SHELLS = (1.0, 2.0 / 3.0, 1.0 / 3.0)
"""The radii, in units of the region's, at which it is sampled."""
_GRID = np.logspace(-4.0, 4.0, 801)
"""The frequencies of a ν-gap [rad/s], refined about the peak."""


@dataclasses.dataclass(frozen=True)
class Estimate:
    """A discrete plant estimate and its covariance, as a fit or a models file gives them.

    ``denominator`` a1…an and ``numerator`` b1…bn (one sample of delay), ``covariance``
    of (a, b) in that order, ``sample_time`` Ts [s] and ``delay_s`` the transport delay
    beyond the hold's sample [s]; ``scale`` multiplies the plant's gain (a unit change).
    """

    denominator: tuple[float, ...]
    numerator: tuple[float, ...]
    covariance: Array
    sample_time: float
    delay_s: float = 0.0
    scale: float = 1.0

    @classmethod
    def of_fit(cls, result: FitResult, scale: float = 1.0) -> 'Estimate':
        """Return the estimate of a :class:`~pm_muscle_ident.core.fit.FitResult`."""
        return cls(tuple(result.plant_denominator), tuple(result.b),
                   np.array(result.covariance), result.sample_time, result.delay_s, scale)

    @property
    def parameters(self) -> Array:
        """θ̂ = (a, b)."""
        return np.asarray(np.r_[self.denominator, self.numerator])

    def continuous(self, theta: Optional[npt.ArrayLike] = None) -> Coefficients:
        """Return the continuous-time (numerator, denominator) of θ (default θ̂), scaled.

        Raises ValueError for a θ with no stable continuous equivalent.
        """
        values = self.parameters if theta is None else np.asarray(theta, dtype=float)
        n = len(self.denominator)
        if not np.all(np.abs(np.roots(np.r_[1.0, values[:n]])) < 1.0):
            raise ValueError('an unstable plant')
        num, den = _continuous_coefficients(values[:n], values[n:], self.sample_time)
        return self.scale * num, den

    def response(self, omega: npt.ArrayLike,
                 theta: Optional[npt.ArrayLike] = None) -> npt.NDArray[np.complex128]:
        """Return the frequency response of θ (default θ̂) at ``omega`` [rad/s], with its delay."""
        num, den = self.continuous(theta)
        s = 1j * np.asarray(omega, dtype=float)
        values: npt.NDArray[np.complex128] = (np.polyval(num, s) / np.polyval(den, s)
                                              * np.exp(-s * self.delay_s))
        return values


def response_of(system: Any, delay_s: float = 0.0) -> Response:
    """Return ω ↦ the response at jω of a SISO transfer function, with a transport delay.

    ``system`` is a continuous :class:`Rational` or python-control system.
    """
    rational = Rational.of(system)
    num, den = np.asarray(rational.numerator), np.asarray(rational.denominator)

    def response(omega: npt.ArrayLike) -> npt.NDArray[np.complex128]:
        s = 1j * np.asarray(omega, dtype=float)
        values: npt.NDArray[np.complex128] = (np.polyval(num, s) / np.polyval(den, s)
                                              * np.exp(-s * delay_s))
        return values
    return response


def region_points(estimate: Estimate, count: int = 96, level: float = LEVEL,
                  seed: int = 0) -> Array:
    """Return θ on the boundary of the ``level`` region and on :data:`SHELLS` inside it.

    ``count`` directions: evenly spaced angles for two parameters, seeded uniform random
    directions for more; each taken at every shell's radius.
    """
    theta = estimate.parameters
    p = theta.size
    radius = math.sqrt(chi2_ppf(level, p))
    factor = np.linalg.cholesky(estimate.covariance + 1e-30 * np.eye(p))
    if p == 2:
        angles = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
        directions = np.column_stack([np.cos(angles), np.sin(angles)])
    else:
        directions = np.random.default_rng(seed).normal(size=(count, p))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return np.array([theta + shell * radius * factor @ direction
                     for shell in SHELLS for direction in directions])


def nu_gap(first: npt.NDArray[np.complex128], second: npt.NDArray[np.complex128],
           omega: Array) -> tuple[float, float]:
    """Return δν between two plants from their responses ``first``, ``second`` at ``omega``.

    Both are stable but for poles at the origin that they share (a weight's integrator), and
    strictly proper.  The ν-gap is the peak chordal distance
    |G1 − G2|/√((1 + |G1|²)(1 + |G2|²)) if 1 + G2*·G1 does not wind about the origin (its
    phase returns from ω = 0 to ω = ∞ and it starts on the positive real axis), else 1.
    Returns (δν, the frequency of the peak).
    """
    product = 1.0 + np.conj(second) * first
    phase = np.unwrap(np.angle(product))
    chordal = np.abs(first - second) / np.sqrt((1.0 + np.abs(first) ** 2)
                                               * (1.0 + np.abs(second) ** 2))
    peak = int(np.argmax(chordal))
    if product[0].real <= 0.0 or abs(phase[-1] - phase[0]) > np.pi:
        return 1.0, float(omega[peak])
    return float(chordal[peak]), float(omega[peak])


def _refined_grid(peak_omega: float) -> Array:
    """Return the grid with 200 more frequencies about ``peak_omega``."""
    return np.union1d(_GRID, peak_omega * np.logspace(-0.02, 0.02, 201))


@dataclasses.dataclass(frozen=True)
class WorstCase:
    """The worst plant of a region: its ν-gap to the nominal, θ, and how the search went.

    ``gap`` is δν (1 where the region holds an unstable plant, ``theta`` then that plant),
    ``estimate_gap`` the estimate's own, ``points`` the plants of the region held against
    the nominal.
    """

    gap: float
    estimate_gap: float
    theta: Array
    points: int
    unstable: bool = False


def worst_nu_gap(estimate: Estimate, nominal: Response, weight: Optional[Response] = None,
                 count: int = 96, level: float = LEVEL) -> WorstCase:
    """Return the :class:`WorstCase` of ``estimate``'s region against the plant ``nominal``.

    ``nominal`` is a function of ω returning its frequency response (an
    :meth:`Estimate.response`, say) and ``weight`` (optional) the weight W's, which both
    plants are multiplied by.
    """
    def shaped(response: npt.NDArray[np.complex128],
               omega: Array) -> npt.NDArray[np.complex128]:
        return response if weight is None else response * weight(omega)

    def gap(theta: Array, omega: Array = _GRID) -> tuple[float, float]:
        return nu_gap(shaped(estimate.response(omega, theta), omega),
                      shaped(nominal(omega), omega), omega)

    def refined(theta: Array) -> float:
        coarse, peak = gap(theta)
        return max(coarse, gap(theta, _refined_grid(peak))[0])
    points = region_points(estimate, count, level)
    gaps: list[float] = []
    for theta in points:
        try:
            gaps.append(gap(theta)[0])
        except ValueError:
            return WorstCase(1.0, refined(estimate.parameters), theta, len(gaps) + 1, True)
    best = int(np.argmax(gaps))
    return WorstCase(refined(points[best]), refined(estimate.parameters), points[best],
                     len(points))
