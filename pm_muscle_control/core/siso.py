"""SISO transfer functions down to the discrete state space a law runs, with numpy alone (no ROS).

The controller node builds its law from here rather than from python-control: importing
python-control (with the scipy.signal and matplotlib it loads) takes longer than the rest of
the node's start-up (benchmarks/RESULTS.md), and a node on a control PC needs none of it.
The offline tools keep python-control; :func:`from_lti` takes its systems.

The path of a controller K(s) (or K(z)) to the law's matrices:

1. :func:`transfer_function` checks it (finite, proper, a non-zero denominator) and makes the
   denominator monic;
2. :func:`cancel_common_roots` removes pole-zero pairs that coincide, which would leave a mode
   the law's anti-windup observer cannot move (a minimal realization, as ``minreal``);
3. :func:`realize` realizes it in observer canonical form (:func:`observer_form`) and, if
   continuous, :func:`discretize` applies Tustin's s = (2/Ts)(z − 1)/(z + 1) or the
   zero-order hold to the matrices;
4. :func:`observer_gain` places the poles of the law's anti-windup observer.
"""

import math
import sys
from typing import Any, NamedTuple

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.floating[Any]]


class TransferFunction(NamedTuple):
    """A SISO transfer function: coefficients in descending powers of s (``dt`` 0) or z.

    ``dt`` > 0 for z; the denominator monic, the numerator no longer than it (proper).
    """

    numerator: FloatArray
    denominator: FloatArray
    dt: float


Matrices = tuple[FloatArray, FloatArray, FloatArray, float]
"""(A, B, C, D) of a SISO state space: B and C as 1-D arrays, D a number."""

CANCEL_TOLERANCE = 1e-8
"""Relative distance within which a zero and a pole cancel."""


def transfer_function(numerator: npt.ArrayLike, denominator: npt.ArrayLike, dt: float = 0.0,
                      name: str = 'controller') -> TransferFunction:
    """Return the checked :data:`TransferFunction` numerator/denominator, ``dt`` (0: continuous).

    Raises ValueError naming ``name`` for non-finite coefficients, a zero denominator, an
    improper ratio (more zeros than poles: no state-space realization) or a negative ``dt``.
    """
    numerator = np.atleast_1d(np.asarray(numerator, dtype=float))
    denominator = np.atleast_1d(np.asarray(denominator, dtype=float))
    if numerator.ndim != 1 or denominator.ndim != 1:
        raise ValueError(f'{name}: the coefficients must be two lists of numbers (SISO)')
    if not (np.all(np.isfinite(numerator)) and np.all(np.isfinite(denominator))):
        raise ValueError(f'{name} has non-finite coefficients')
    if not (math.isfinite(dt) and dt >= 0.0):
        raise ValueError(f'{name}: the sample time must be 0 (continuous) or positive, got {dt}')
    denominator = np.trim_zeros(denominator, 'f')
    if denominator.size == 0:
        raise ValueError(f'{name}: the denominator is zero')
    numerator = np.trim_zeros(numerator, 'f')
    if numerator.size == 0:
        numerator = np.zeros(1)
    if numerator.size > denominator.size:
        raise ValueError(f'{name} is not proper (more zeros than poles): it has no '
                         'state-space realization')
    lead = denominator[0]
    return TransferFunction(numerator / lead, denominator / lead, float(dt))


def from_lti(system: Any, name: str = 'controller') -> TransferFunction:
    """Return a SISO python-control system (transfer function or state space) as ours.

    TypeError for anything that is neither ours nor python-control's, ValueError for a
    system that is not SISO, or discrete with an unspecified sample time.
    """
    if isinstance(system, TransferFunction):
        return transfer_function(*system, name=name)
    # A python-control system can only exist once python-control is loaded: asking
    # sys.modules keeps this module from loading it.
    control = sys.modules.get('control')
    if control is None or not isinstance(system, (control.TransferFunction,
                                                  control.StateSpace)):
        raise TypeError(f'{name} must be a transfer function (pm_muscle or python-control) '
                        f'or a python-control StateSpace, got {type(system).__name__}')
    if system.ninputs != 1 or system.noutputs != 1:
        raise ValueError(f'{name} must be SISO (error in, voltage out)')
    if isinstance(system, control.StateSpace):
        for matrix in (system.A, system.B, system.C, system.D):
            if not np.all(np.isfinite(matrix)):
                raise ValueError(f'{name} has non-finite entries')
        system = control.tf(system)
    if system.dt is True:
        raise ValueError(f'{name} is discrete with an unspecified sample time')
    return transfer_function(system.num[0][0], system.den[0][0], system.dt or 0.0, name)


def cancel_common_roots(tf: TransferFunction,
                        tolerance: float = CANCEL_TOLERANCE) -> TransferFunction:
    """Return ``tf`` without the zero-pole pairs closer than ``tolerance`` (relative).

    A ratio without such pairs is returned as it is, coefficient for coefficient.
    """
    numerator, denominator, dt = tf
    if numerator.size < 2 or denominator.size < 2 or not np.any(numerator):
        return tf
    zeros, poles = list(np.roots(numerator)), list(np.roots(denominator))
    kept_zeros: list[complex] = []
    for zero in zeros:
        distances = [abs(zero - pole) for pole in poles]
        nearest = int(np.argmin(distances))
        if distances[nearest] <= tolerance * max(1.0, abs(poles[nearest])):
            del poles[nearest]
        else:
            kept_zeros.append(zero)
    if len(kept_zeros) == len(zeros):
        return tf
    return TransferFunction(numerator[0] * np.atleast_1d(np.real(np.poly(kept_zeros))),
                            np.atleast_1d(np.real(np.poly(poles))), dt)


def discretize(A: FloatArray, B: FloatArray, C: FloatArray, D: float, sample_time: float,
               method: str = 'tustin') -> Matrices:
    """Return the continuous (A, B, C, D) discretized at ``sample_time`` by ``method``.

    In state space, not on the polynomials: a discrete polynomial's coefficients lose the
    poles that crowd near z = 1 at a fast sample rate, its matrices do not.  Tustin is
    scipy's ``cont2discrete(method='bilinear')``, as python-control's ``c2d`` applies it.
    """
    order = A.shape[0]
    if method == 'tustin':
        identity = np.eye(order)
        left = identity - 0.5 * sample_time * A
        Ad = np.linalg.solve(left, identity + 0.5 * sample_time * A)
        Bd = np.linalg.solve(left, sample_time * B)
        Cd = np.linalg.solve(left.T, C)
        return Ad, Bd, Cd, D + 0.5 * float(C @ Bd)
    if method == 'zoh':
        if order == 0:
            return A, B, C, D
        # Only a ZOH law needs the matrix exponential: scipy.linalg, loaded when used.
        from scipy.linalg import expm
        block = np.zeros((order + 1, order + 1))
        block[:order, :order], block[:order, order] = A * sample_time, B * sample_time
        exponential = expm(block)
        return exponential[:order, :order], exponential[:order, order], C, D
    raise ValueError(f"method must be 'tustin' or 'zoh', got {method!r}")


def realize(tf: TransferFunction, sample_time: float, method: str = 'tustin') -> Matrices:
    """Return the discrete (A, B, C, D) of ``tf`` at ``sample_time`` (discretized if continuous).

    ValueError if ``tf`` is discrete at another sample time.
    """
    matrices = observer_form(tf)
    if not tf.dt:
        return discretize(*matrices, sample_time, method)
    if not math.isclose(tf.dt, sample_time, rel_tol=1e-9):
        raise ValueError(f'the controller is discrete at {tf.dt} s, not at the sample time '
                         f'{sample_time} s')
    return matrices


def observer_form(tf: TransferFunction) -> Matrices:
    """Return (A, B, C, D) of ``tf`` in observer canonical form (C = [1, 0, ..., 0]).

    A's first column is minus the denominator's coefficients after the leading 1, with ones
    on its superdiagonal; B holds the numerator less D times the denominator.
    """
    numerator, denominator, _ = tf
    order = denominator.size - 1
    numerator = np.concatenate([np.zeros(order + 1 - numerator.size), numerator])
    D = float(numerator[0])
    A = np.zeros((order, order))
    if order:
        A[:, 0] = -denominator[1:]
        A[:-1, 1:] = np.eye(order - 1)
    B = numerator[1:] - D * denominator[1:]
    C = np.zeros(order)
    if order:
        C[0] = 1.0
    return A, B, C, D


def observer_gain(A: FloatArray, C: FloatArray, poles: npt.ArrayLike,
                  tolerance: float = 1e-6) -> FloatArray:
    """Return L that gives A − L·C the ``poles`` (one output: L is unique), by Ackermann.

    L = φ(A)·O⁻¹·eₙ, with φ the polynomial of the poles and O the observability matrix.
    ValueError if (A, C) is not observable enough for the poles to be placed within
    ``tolerance``.
    """
    order = A.shape[0]
    if order == 0:
        return np.zeros(0)
    rows = [C]
    for _ in range(order - 1):
        rows.append(rows[-1] @ A)
    observability = np.array(rows)
    wanted = np.real(np.poly(poles))
    polynomial = np.zeros_like(A)
    for coefficient in wanted:           # Horner: φ(A) = (...(A + φ₁I)A + ...) + φₙI
        polynomial = polynomial @ A + coefficient * np.eye(order)
    last = np.zeros(order)
    last[-1] = 1.0
    try:
        L = polynomial @ np.linalg.solve(observability, last)
    except np.linalg.LinAlgError:
        raise ValueError('the controller has a mode its output does not show: the '
                         'anti-windup observer cannot be placed') from None
    placed = np.sort_complex(np.linalg.eigvals(A - np.outer(L, C)))
    if not np.allclose(placed, np.sort_complex(np.asarray(poles, dtype=complex)),
                       atol=tolerance):
        raise ValueError(f'the anti-windup observer poles could not be placed within '
                         f'{tolerance:g} (got {placed})')
    return L
