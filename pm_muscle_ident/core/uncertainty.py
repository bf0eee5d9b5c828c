"""The uncertainty of a fit in continuous time: standard deviations and sampled models (no ROS).

A fit's covariance (:attr:`~pm_muscle_ident.core.fit.FitResult.covariance`) is of the
discrete plant's coefficients; the models file and the robust design use the continuous
model.  :func:`continuous_std` propagates the covariance through the inverse zero-order hold
to first order (the delta method); :func:`sampled_models` draws plants from the estimate's
normal distribution, for bands that do not rest on linearization.
"""

import dataclasses
import math

import numpy as np
import numpy.typing as npt

from pm_muscle_control.core.rational import Rational, zoh_inverse
from pm_muscle_ident.core.fit import canonical_form, FitResult
from pm_muscle_ident.core.predictors import Array

Coefficients = tuple[Array, Array]
"""A continuous plant's (numerator, denominator), descending powers of s."""

BAND_LEVEL = 0.99
"""The probability inside a fit's band of frequency responses."""


def _continuous_coefficients(denominator: npt.ArrayLike, numerator: npt.ArrayLike,
                             ts: float) -> Coefficients:
    """Return the continuous (numerator, denominator) of b/a with one sample of delay.

    Monic; the numerator without its s^n coefficient (zero: the plant is strictly proper).
    First order in closed form; above, the inverse zero-order hold logm([[Ad, Bd], [0, 1]])/Ts
    is taken through the eigenvectors where the poles are distinct (the sampled bands draw
    hundreds of plants, and the Schur–Padé logarithm is a thousand times slower), by
    :func:`zoh_inverse` otherwise.  Raises ValueError for a plant with no continuous
    equivalent.
    """
    denominator, numerator = np.atleast_1d(denominator), np.atleast_1d(numerator)
    if len(denominator) == 1:
        # b/(z + a) is the ZOH of K/(s + p): e^(−p·Ts) = −a, K/p = b/(1 + a)
        a, b = float(denominator[0]), float(numerator[0])
        if a >= 0.0:
            raise ValueError('a negative real pole has no continuous ZOH equivalent')
        pole = -math.log(-a) / ts
        return np.array([pole * b / (1.0 + a)]), np.array([1.0, pole])
    discrete = canonical_form(denominator, numerator, (), ts)[0]
    n = discrete.A.shape[0]
    augmented = np.block([[discrete.A, discrete.B], [np.zeros((1, n)), np.ones((1, 1))]])
    poles = np.linalg.eigvals(discrete.A)
    spacing = np.min(np.abs(np.subtract.outer(np.r_[poles, 1.0], np.r_[poles, 1.0]))
                     + np.eye(n + 1))
    if spacing > 1e-6 and np.all(np.abs(poles) > 1e-6):
        if np.any((np.abs(poles.imag) < 1e-9 * np.abs(poles)) & (poles.real < 0)):
            raise ValueError('a negative real pole has no continuous ZOH equivalent')
        values, vectors = np.linalg.eig(augmented)
        logarithm = (vectors * np.log(values)) @ np.linalg.inv(vectors) / ts
        a_c, b_c = logarithm.real[:n, :n], logarithm.real[:n, n:]
        den = np.poly(a_c)
        num = (np.poly(a_c - b_c @ discrete.C) - den)[1:]
        return num, den
    system = zoh_inverse(discrete).rational()
    num = np.asarray(system.numerator)
    den = np.asarray(system.denominator)
    num = np.r_[np.zeros(n - num.size), num]
    return num / den[0], den / den[0]


def _continuous_std(denominator: npt.ArrayLike, numerator: npt.ArrayLike, covariance: Array,
                    ts: float, shapes: tuple[int, int]) -> Coefficients:
    """Return the standard deviations of the continuous model's coefficients.

    The covariance of the discrete (a, b) is propagated through the inverse zero-order hold
    by its Jacobian (first order: K/(s + p) with p = −ln(−a)/Ts, K = b·p/(1 + a); higher
    orders: central differences).
    """
    denominator, numerator = np.atleast_1d(denominator), np.atleast_1d(numerator)
    n = len(denominator)
    if n == 1:
        a, b = float(denominator[0]), float(numerator[0])
        pole = -math.log(-a) / ts
        dpole_da = -1.0 / (a * ts)
        # d/dθ of (K, p) with θ = (a, b)
        jacobian = np.array([[b * (dpole_da * (1.0 + a) - pole) / (1.0 + a) ** 2,
                              pole / (1.0 + a)],
                             [dpole_da, 0.0]])
        spread = np.sqrt(np.diag(jacobian @ covariance @ jacobian.T))
        return np.r_[np.zeros(shapes[0] - 1), spread[0]], np.r_[0.0, spread[1]]
    theta = np.r_[denominator, numerator]
    columns: list[Array] = []
    for i in range(theta.size):
        step = 1e-6 * max(abs(theta[i]), 1e-3)
        sides: list[Array] = []
        for sign in (1.0, -1.0):
            trial = theta.copy()
            trial[i] += sign * step
            num, den = _continuous_coefficients(trial[:n], trial[n:], ts)
            sides.append(np.r_[num[-shapes[0]:], den])
        columns.append((sides[0] - sides[1]) / (2.0 * step))
    jacobian = np.column_stack(columns)
    spread = np.sqrt(np.maximum(np.diag(jacobian @ covariance @ jacobian.T), 0.0))
    return spread[:shapes[0]], spread[shapes[0]:]


def continuous_std(result: FitResult) -> Coefficients:
    """Return the standard deviations of ``result.continuous``'s numerator and denominator.

    Arrays shaped as the transfer function's coefficients (descending powers of s).
    """
    num, den = result.continuous.numerator, result.continuous.denominator
    scale = den[0]
    if result.covariance is None:
        raise ValueError('the fit has no covariance')
    num_std, den_std = _continuous_std(result.plant_denominator, result.b, result.covariance,
                                       result.sample_time, (len(num), len(den)))
    return num_std * abs(scale), den_std * abs(scale)


def _sampled_coefficients(result: FitResult, count: int, seed: int) -> list[Coefficients]:
    """Return ``count`` continuous (numerator, denominator) drawn as :func:`sampled_models`."""
    if result.covariance is None:
        raise ValueError('the fit has no covariance')
    rng = np.random.default_rng(seed)
    n = result.order
    drawn: list[Coefficients] = []
    for draw in rng.multivariate_normal(result.plant_parameters, result.covariance,
                                        size=10 * count):
        if len(drawn) == count:
            break
        if np.all(np.abs(np.roots(np.r_[1.0, draw[:n]])) < 1.0):
            try:
                drawn.append(_continuous_coefficients(draw[:n], draw[n:], result.sample_time))
            except ValueError:
                continue
    if len(drawn) < count:
        raise ValueError(f'only {len(drawn)} of {10 * count} plants drawn from the fit are '
                         'stable: its uncertainty is too large to draw a band')
    return drawn


def sampled_models(result: FitResult, count: int, seed: int = 0) -> list[Rational]:
    """Return ``count`` continuous plants (:class:`Rational`) drawn from the fit's distribution.

    The plant's discrete coefficients are drawn from N(θ̂, P) (:attr:`covariance`); draws
    whose poles leave the unit circle or that have no continuous equivalent are drawn again
    (up to ten times ``count`` draws in all); ValueError if too few are left.
    """
    return [Rational(tuple(num), tuple(den))
            for num, den in _sampled_coefficients(result, count, seed)]


@dataclasses.dataclass(frozen=True)
class FrequencyBand:
    """A fit's frequency response and its band, arrays over the frequencies asked for.

    ``magnitude`` [units of y per u] and ``phase_deg`` of the estimate;
    ``magnitude_low``/``magnitude_high`` and ``phase_low``/``phase_high`` hold
    :data:`BAND_LEVEL` of the sampled plants between them.
    """

    magnitude: Array
    phase_deg: Array
    magnitude_low: Array
    magnitude_high: Array
    phase_low: Array
    phase_high: Array


def frequency_band(result: FitResult, omega: npt.ArrayLike, count: int = 400,
                   seed: int = 0) -> FrequencyBand:
    """Return the fit's :class:`FrequencyBand` at ``omega`` [rad/s].

    The band holds :data:`BAND_LEVEL` of ``count`` sampled plants.  The delay beyond the hold's
    sample adds its phase lag, −ω·delay.
    """
    frequencies = np.asarray(omega, dtype=float)
    s = 1j * frequencies
    lag = np.degrees(frequencies * result.delay_s)

    def response(num: Array, den: Array) -> Coefficients:
        values = np.polyval(num, s) / np.polyval(den, s)
        return np.abs(values), np.degrees(np.unwrap(np.angle(values))) - lag
    magnitude, phase = response(np.asarray(result.continuous.numerator),
                                np.asarray(result.continuous.denominator))
    samples = [response(num, den) for num, den in _sampled_coefficients(result, count, seed)]
    magnitudes = np.array([m for m, _ in samples])
    phases = np.array([p for _, p in samples])
    tail = 50.0 * (1.0 - BAND_LEVEL)
    return FrequencyBand(magnitude=magnitude, phase_deg=phase,
                         magnitude_low=np.percentile(magnitudes, tail, axis=0),
                         magnitude_high=np.percentile(magnitudes, 100.0 - tail, axis=0),
                         phase_low=np.percentile(phases, tail, axis=0),
                         phase_high=np.percentile(phases, 100.0 - tail, axis=0))
