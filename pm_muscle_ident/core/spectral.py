"""A record's empirical frequency response and its band, as MATLAB's ``spa`` (no ROS).

Blackman–Tukey: the sample covariances of the signals up to M lags, weighted by the Hann lag
window w(τ) = ½(1 + cos πτ/M), Fourier transformed into the spectra Φ.  The frequency
response is Ĝ = Φyz/Φuz with an instrument z: the input itself for an open-loop record
(Ĝ = Φyu/Φu, ``spa``'s), the reference of a closed-loop one, which the noise does not reach
through the feedback (Φyu/Φu would tend to −1/K where the noise dominates).  Its variance is
Ljung's (System Identification, eq. 6.73, with z for u):

    Var Ĝ(ω) ≈ (Σ w(τ)²/N)·Φv(ω)·Φz(ω)/|Φuz(ω)|²,

with Φv the spectrum of the output left unexplained, Φy − 2 Re(Ĝ*·Φyu) + |Ĝ|²Φu.  The band
of level p at one frequency is a disc about Ĝ of radius √(χ²₂,p/2·Var Ĝ): its real and
imaginary errors are each normal with half the variance.  The smoothing also biases Ĝ, by
about the window's resolution 2π/(M·Ts) times the response's curvature: the band is only
good where the response changes little over that width, from
:attr:`SpectralEstimate.resolved_from` on.

:func:`check_model` holds a fitted model's *discrete* response (Ĝ estimates the sampled
system, hold and all) against the band around a shaped loop's crossover, as one test of
level 1 %: the band is simultaneous over the m frequencies checked (Bonferroni, each disc of
level 1 − 0.01/m), so that the true model leaves it in at most 1 % of records.  A pointwise
99 % band over 60 frequencies would flag the truth in about 4 records of 10.
"""

import dataclasses
import math
from typing import Any, Callable, Optional

import numpy as np
import numpy.typing as npt

from pm_muscle_ident.core.chi2 import chi2_ppf

Array = npt.NDArray[Any]
Response = Callable[[Array], npt.NDArray[np.complex128]]
"""A response: ω [rad/s] to the values at those frequencies."""

LEVEL = 0.99
"""The probability that the true response lies inside the band at every frequency checked."""
RESOLUTION_PERIODS = 2.0
"""A frequency is resolved from this many times the window's resolution 2π/(M·Ts) on."""


@dataclasses.dataclass(frozen=True)
class SpectralEstimate:
    """The empirical frequency response at ``omega`` [rad/s] and its variance.

    ``response`` is Ĝ(jω) (complex, units of y per u), ``variance`` Var Ĝ, ``lags`` M,
    ``samples`` N, ``sample_time`` Ts and ``instrument`` 'input' or 'reference';
    ``level`` is the probability inside the disc at one frequency (:data:`LEVEL`, or a
    simultaneous band's per-frequency level).
    """

    omega: Array
    response: npt.NDArray[np.complex128]
    variance: Array
    lags: int
    samples: int
    sample_time: float
    instrument: str
    level: float = LEVEL

    @property
    def radius(self) -> Array:
        """The radius of the :attr:`level` disc about Ĝ at each frequency."""
        return np.sqrt(chi2_ppf(self.level, 2) * self.variance / 2.0)

    @property
    def resolved_from(self) -> float:
        """The lowest frequency the window resolves [rad/s] (:data:`RESOLUTION_PERIODS`)."""
        return RESOLUTION_PERIODS * 2.0 * math.pi / (self.lags * self.sample_time)

    def band(self) -> tuple[Array, Array, Array, Array]:
        """Return (magnitude low, magnitude high, phase low, phase high [deg]) of the disc."""
        magnitude = np.abs(self.response)
        radius = self.radius
        spread = np.degrees(np.arcsin(np.clip(radius / np.maximum(magnitude, 1e-300),
                                              0.0, 1.0)))
        spread[radius >= magnitude] = 180.0
        phase = np.degrees(np.unwrap(np.angle(self.response)))
        return (np.maximum(magnitude - radius, 0.0), magnitude + radius, phase - spread,
                phase + spread)

    def outside(self, response: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Return where a model's ``response`` at :attr:`omega` leaves the disc (booleans)."""
        outside: npt.NDArray[np.bool_] = np.abs(np.asarray(response) - self.response) > self.radius
        return outside


def default_lags(samples: int, sample_time: float, lowest_omega: Optional[float] = None) -> int:
    """Return M: ``spa``'s min(N/10, 30), or enough to resolve ``lowest_omega`` [rad/s].

    Resolving ``lowest_omega`` takes M = 2·2π/(ω·Ts) (:data:`RESOLUTION_PERIODS`), at
    most N/10 (beyond it the variance is no longer small).
    """
    if lowest_omega is None:
        return int(max(1, min(samples // 10, 30)))
    wanted = math.ceil(RESOLUTION_PERIODS * 2.0 * math.pi / (lowest_omega * sample_time))
    return int(max(1, min(samples // 10, wanted)))


def _covariances(x: Array, z: Array, lags: int) -> Array:
    """Return R_xz(τ) = (1/N)·Σ x(t)·z(t − τ) for τ = −M…M (zero-mean signals, one FFT)."""
    n = x.size
    size = 1 << int(np.ceil(np.log2(2 * n)))
    full = np.fft.irfft(np.fft.rfft(x, size) * np.conj(np.fft.rfft(z, size)), size) / n
    return np.asarray(np.r_[full[size - lags:], full[:lags + 1]])


def spa(u: npt.ArrayLike, y: npt.ArrayLike, sample_time: float, omega: npt.ArrayLike,
        lags: Optional[int] = None, reference: Optional[npt.ArrayLike] = None,
        ) -> SpectralEstimate:
    """Return the :class:`SpectralEstimate` of a record at ``omega`` [rad/s].

    ``u`` and ``y`` are the record's input and output, ``reference`` (optional) a closed-loop
    record's reference, the instrument then; ``lags`` M defaults to :func:`default_lags`
    resolving the lowest ``omega``.  Raises ValueError for unusable data.
    """
    inputs = np.asarray(u, dtype=float)
    outputs = np.asarray(y, dtype=float)
    z = inputs if reference is None else np.asarray(reference, dtype=float)
    if not (inputs.ndim == outputs.ndim == z.ndim == 1
            and inputs.size == outputs.size == z.size):
        raise ValueError('u, y and the reference must be 1-D and of one length')
    if not (np.all(np.isfinite(inputs)) and np.all(np.isfinite(outputs))):
        raise ValueError('the data contain NaN or infinite samples')
    keep = np.isfinite(z)          # a reference starts when the controller does
    inputs, outputs, z = inputs[keep], outputs[keep], z[keep]
    n = inputs.size
    frequencies = np.asarray(omega, dtype=float)
    if lags is None:
        lags = default_lags(n, sample_time, float(np.min(frequencies)))
    if n < 20 or not 1 <= lags < n:
        raise ValueError(f'{n} samples are too few for a spectral estimate of {lags} lags')
    inputs, outputs, z = inputs - inputs.mean(), outputs - outputs.mean(), z - z.mean()
    if np.std(z) == 0.0:
        raise ValueError('the instrument is constant: nothing excites the system')
    tau = np.arange(-lags, lags + 1)
    window = 0.5 * (1.0 + np.cos(np.pi * tau / lags))
    kernel = np.exp(-1j * np.outer(frequencies * sample_time, tau)) * window
    count = lags

    def spectrum(x: Array, w: Array) -> npt.NDArray[np.complex128]:
        values: npt.NDArray[np.complex128] = kernel @ _covariances(x, w, count)
        return values
    phi_yz, phi_uz = spectrum(outputs, z), spectrum(inputs, z)
    phi_z = spectrum(z, z).real
    phi_y, phi_u = spectrum(outputs, outputs).real, spectrum(inputs, inputs).real
    phi_yu = spectrum(outputs, inputs)
    response = phi_yz / phi_uz
    unexplained = np.maximum(phi_y - 2.0 * np.real(np.conj(response) * phi_yu)
                             + np.abs(response) ** 2 * phi_u, 0.0)
    variance = (np.sum(window ** 2) / n) * unexplained * phi_z / np.abs(phi_uz) ** 2
    return SpectralEstimate(frequencies, response, variance, int(lags), n, float(sample_time),
                            'input' if reference is None else 'reference')


def crossover(response_of: Response, omega: Array) -> Optional[float]:
    """Return the lowest frequency of ``omega`` where |L| falls through 1, or None.

    ``response_of`` maps ω to the loop's response L(jω).
    """
    magnitude = np.abs(response_of(omega))
    falls = np.flatnonzero((magnitude[:-1] >= 1.0) & (magnitude[1:] < 1.0))
    if not falls.size:
        return None
    k = int(falls[0])
    # log-linear between the two grid points
    t = math.log(magnitude[k]) / (math.log(magnitude[k]) - math.log(magnitude[k + 1]))
    return float(omega[k] * (omega[k + 1] / omega[k]) ** t)


@dataclasses.dataclass(frozen=True)
class SpectralCheck:
    """A model held against a record's empirical frequency response.

    ``estimate`` is the :class:`SpectralEstimate` between 0.1× and 10× the shaped loop's
    ``crossover`` [rad/s] (None: the loop never crosses 1, and nothing is checked), its
    band simultaneous over the frequencies checked; ``model`` the model's discrete response
    at its frequencies, ``checked`` the (low, high) range held against the band (from where
    the window resolves) and ``outside`` the frequencies of it where the model leaves the
    band: a 1 % test (:data:`LEVEL`) that the model is the record's.  A record that gives
    no estimate (a constant reference: nothing but the noise excites the loop) has
    ``estimate`` None and the ``reason``.
    """

    estimate: Optional[SpectralEstimate]
    model: npt.NDArray[np.complex128]
    crossover: Optional[float]
    checked: Optional[tuple[float, float]]
    outside: tuple[float, ...]
    reason: str = ''

    @property
    def flagged(self) -> bool:
        """Whether the model leaves the band in the checked range."""
        return bool(self.outside)


def simultaneous_level(frequencies: int, level: float = LEVEL) -> float:
    """Return the level of each disc of a band simultaneous at ``level`` over ``frequencies``.

    Bonferroni: 1 − (1 − level)/m, so that the chance of any of the m discs missing the
    truth is at most 1 − level, however the estimates at nearby frequencies correlate.
    """
    return 1.0 - (1.0 - level) / max(1, frequencies)


CHECK_DECADE = 10.0
"""The check spans the crossover divided and multiplied by this."""


def check_model(u: npt.ArrayLike, y: npt.ArrayLike, sample_time: float, model_of: Response,
                loop_of: Response, reference: Optional[npt.ArrayLike] = None,
                points: int = 60) -> SpectralCheck:
    """Return the :class:`SpectralCheck` of a model against one record.

    ``model_of`` and ``loop_of`` map ω to the model's discrete response (units of y per
    u; :meth:`~pm_muscle_ident.core.fit.FitResult.discrete_response`) and to the shaped
    loop's (W·G, dimensionless); ``reference`` is a closed-loop record's.
    """
    nyquist = math.pi / sample_time
    grid = np.logspace(-4.0, math.log10(nyquist), 4000)
    found = crossover(loop_of, grid)
    centre = found if found is not None else 1.0
    high = min(CHECK_DECADE * centre, 0.9 * nyquist)
    omega = np.logspace(math.log10(centre / CHECK_DECADE), math.log10(high), points)
    model = model_of(omega)
    try:
        estimate = spa(u, y, sample_time, omega, reference=reference)
    except ValueError as error:
        return SpectralCheck(None, model, found, None, (), str(error))
    if found is None:
        return SpectralCheck(estimate, model, None, None, ())
    low = max(centre / CHECK_DECADE, estimate.resolved_from)
    checked = (omega >= low) & (omega <= high)
    if checked.any():
        estimate = dataclasses.replace(estimate, level=simultaneous_level(int(checked.sum())))
    outside = omega[checked & estimate.outside(model)]
    return SpectralCheck(estimate, model, found, (low, high) if checked.any() else None,
                         tuple(float(w) for w in outside))
