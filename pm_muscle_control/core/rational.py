"""SISO models as coefficient arrays, and the inverse zero-order hold, with numpy alone (no ROS).

The identification path (fit, uncertainty, the models file, ``pm-muscle fit``) works on these
rather than on python-control's systems: importing python-control (with the scipy.signal and
matplotlib it loads) costs more than a whole fit of a lab's bag.  The offline tools that need
python-control's algebra (the robust design, gap metrics, figures) convert with ``lti()``.

The conversions give the same floating-point values as python-control's: the state-space to
transfer-function step is SLICOT's TB04AD, which python-control calls too, and the leading
zeros are trimmed as its ``TransferFunction`` trims them.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Union

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


class NoZohEquivalent(ValueError):
    """A discrete system that has no real continuous ZOH equivalent.

    ``reason`` says why; the message adds that the Tustin inverse may still exist.
    """

    def __init__(self, reason: str) -> None:
        """Say ``reason``, and that ``method="tustin"`` may do."""
        self.reason = reason
        super().__init__(f'{reason}; try method="tustin"')


def _trimmed(coefficients: npt.ArrayLike) -> tuple[float, ...]:
    """Return the coefficients without leading zeros ((0.0,) if all are zero), as floats."""
    values = np.atleast_1d(np.asarray(coefficients, dtype=float))
    nonzero = np.flatnonzero(values)
    return tuple(float(v) for v in values[nonzero[0]:]) if nonzero.size else (0.0,)


@dataclasses.dataclass(frozen=True)
class Rational:
    """A SISO transfer function: coefficients in descending powers of s, or of z if ``dt`` > 0.

    ``dt`` is the sample time [s], 0 for continuous time.  Leading zeros are trimmed.
    """

    numerator: tuple[float, ...]
    denominator: tuple[float, ...]
    dt: float = 0.0

    def __post_init__(self) -> None:
        """Trim and check the coefficients: finite, a non-zero denominator, ``dt`` ≥ 0."""
        numerator, denominator = _trimmed(self.numerator), _trimmed(self.denominator)
        if not all(map(math.isfinite, numerator + denominator)):
            raise ValueError('a transfer function needs finite coefficients')
        if denominator == (0.0,):
            raise ValueError('a transfer function needs a non-zero denominator')
        if not (math.isfinite(self.dt) and self.dt >= 0.0):
            raise ValueError(f'the sample time must be finite and non-negative, got {self.dt}')
        object.__setattr__(self, 'numerator', numerator)
        object.__setattr__(self, 'denominator', denominator)
        object.__setattr__(self, 'dt', float(self.dt))

    @classmethod
    def of(cls, system: Union[Rational, Any]) -> Rational:
        """Return ``system``, a Rational or a SISO python-control system, as a Rational."""
        if isinstance(system, Rational):
            return system
        import control
        tf = control.tf(system)
        if tf.ninputs != 1 or tf.noutputs != 1:
            raise ValueError(f'a SISO system is needed, got {tf.noutputs}×{tf.ninputs}')
        dt = tf.dt
        if dt is True:
            raise ValueError('a discrete system needs its sample time')
        return cls(tuple(np.ravel(tf.num[0][0])), tuple(np.ravel(tf.den[0][0])),
                   float(dt or 0.0))

    @property
    def order(self) -> int:
        """The degree of the denominator."""
        return len(self.denominator) - 1

    def response(self, omega: npt.ArrayLike) -> npt.NDArray[np.complex128]:
        """Return the frequency response at ``omega`` [rad/s] (at e^{jωdt} if discrete)."""
        omega = np.asarray(omega, dtype=float)
        point = np.exp(1j * omega * self.dt) if self.dt else 1j * omega
        return np.polyval(self.numerator, point) / np.polyval(self.denominator, point)

    def scaled(self, gain: float) -> Rational:
        """Return the transfer function times ``gain`` (the numerator scaled)."""
        return Rational(tuple(gain * np.asarray(self.numerator)), self.denominator, self.dt)

    def times(self, other: Rational) -> Rational:
        """Return the series product self·other (of one sample time)."""
        if other.dt != self.dt:
            raise ValueError(f'a product of sample times {self.dt} and {other.dt}')
        return Rational(tuple(np.convolve(self.numerator, other.numerator)),
                        tuple(np.convolve(self.denominator, other.denominator)), self.dt)

    def lti(self) -> Any:
        """Return the python-control ``TransferFunction`` (importing python-control)."""
        import control
        return control.tf(list(self.numerator), list(self.denominator), self.dt)


@dataclasses.dataclass(frozen=True)
class StateSpaceMatrices:
    """A state-space model x⁺ = A·x + B·u, y = C·x + D·u; ``dt`` [s], 0 for continuous time."""

    A: FloatArray
    B: FloatArray
    C: FloatArray
    D: FloatArray
    dt: float = 0.0

    def lti(self) -> Any:
        """Return the python-control ``StateSpace`` (importing python-control)."""
        import control
        return control.ss(self.A, self.B, self.C, self.D, self.dt)

    def rational(self) -> Rational:
        """Return the SISO transfer function, as python-control's conversion gives it."""
        states = self.A.shape[0]
        if states == 0:
            return Rational((float(self.D[0, 0]),), (1.0,), self.dt)
        from slycot import tb04ad
        converted = tb04ad(states, 1, 1, np.array(self.A), np.array(self.B),
                           np.array(self.C), np.array(self.D), tol1=0.0)
        return Rational(tuple(converted[6][0, 0, :]), tuple(converted[5][0, :]), self.dt)


def zoh_inverse(discrete: StateSpaceMatrices) -> StateSpaceMatrices:
    """Return the continuous system whose zero-order hold at ``discrete.dt`` is ``discrete``.

    A = log(Ad)/Ts through the matrix logarithm of [[Ad, Bd], [0, I]] (MATLAB's ``d2c``).  A
    pole at or near z = 0, or on the negative real axis, has no real continuous equivalent:
    :class:`NoZohEquivalent` says so.
    """
    if not discrete.dt > 0.0:
        raise ValueError('the inverse zero-order hold needs a discrete system with a sample time')
    dt = discrete.dt
    A, B, C, D = discrete.A, discrete.B, discrete.C, discrete.D
    n, m = B.shape
    poles = np.linalg.eigvals(A) if n else np.array([])
    if poles.size and np.min(np.abs(poles)) < 1e-6:
        raise NoZohEquivalent('a pole at or near z = 0 has no continuous ZOH equivalent '
                              f'(|z| = {np.min(np.abs(poles)):.3g})')
    negative = poles[(np.abs(poles.imag) < 1e-9 * np.abs(poles)) & (poles.real < 0)]
    if negative.size:
        raise NoZohEquivalent(f'a negative real pole (z = {negative[0].real:.6g}) has no '
                              'real continuous ZOH equivalent')
    if n == 1:
        # logm([[p, b], [0, I]]) = [[ln p, b·ln p/(p − 1)], [0, 0]]: no Schur–Padé needed.
        pole = float(A[0, 0])
        rate = math.log(pole)
        gain = math.log1p(pole - 1.0) / (pole - 1.0) if pole != 1.0 else 1.0
        return StateSpaceMatrices(np.array([[rate / dt]]), np.asarray(B * (gain / dt), float),
                                  np.asarray(C, float), np.asarray(D, float))
    import scipy.linalg
    block = np.block([[A, B], [np.zeros((m, n)), np.eye(m)]])
    logarithm = scipy.linalg.logm(block) / dt
    if np.max(np.abs(np.imag(logarithm))) > 1e-8 * max(1.0, np.max(np.abs(logarithm))):
        raise NoZohEquivalent('the matrix logarithm is not real: no real ZOH equivalent')
    logarithm = np.real(logarithm)
    return StateSpaceMatrices(logarithm[:n, :n], logarithm[:n, n:], np.asarray(C, float),
                              np.asarray(D, float))
