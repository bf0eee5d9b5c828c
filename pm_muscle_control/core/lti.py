"""State-space helpers shared by the robust-control toolkit and the control laws (no ROS).

Everything takes python-control LTI objects (``StateSpace`` or ``TransferFunction``, continuous
or discrete) and checks them where they enter: a non-LTI argument, an improper transfer
function or a non-finite matrix is a ``ValueError`` or ``TypeError`` with a reason.
"""

import math
from typing import Any, Union

import control
import numpy as np

Lti = Union[control.StateSpace, control.TransferFunction]
"""What the toolkit takes: a python-control system, continuous or discrete."""


def as_statespace(system: Any, name: str = 'system') -> control.StateSpace:
    """Return ``system`` as a ``StateSpace``, checking that it is a proper, finite LTI system."""
    if isinstance(system, control.TransferFunction):
        for i in range(system.noutputs):
            for j in range(system.ninputs):
                num = np.trim_zeros(np.atleast_1d(system.num[i][j]), 'f')
                den = np.trim_zeros(np.atleast_1d(system.den[i][j]), 'f')
                if den.size == 0:
                    raise ValueError(f'{name}: a denominator is zero')
                if num.size > den.size:
                    raise ValueError(f'{name} is not proper (more zeros than poles in entry '
                                     f'({i}, {j})): it has no state-space realization')
        system = control.ss(system)
    elif not isinstance(system, control.StateSpace):
        raise TypeError(f'{name} must be a python-control StateSpace or TransferFunction, '
                        f'got {type(system).__name__}')
    for matrix in (system.A, system.B, system.C, system.D):
        if not np.all(np.isfinite(matrix)):
            raise ValueError(f'{name} has non-finite entries')
    return system


def is_discrete(system: Lti) -> bool:
    """Return True for a discrete-time system (a sample time that is not 0)."""
    return bool(control.isdtime(system, strict=True))


def sample_time(system: Lti) -> Union[float, bool]:
    """Return the sample time of ``system``: 0 for continuous time, True if unspecified."""
    return system.dt if system.dt is not None else 0


def check_same_domain(*systems: Lti) -> None:
    """Raise ValueError unless all ``systems`` are continuous, or discrete with one sample time."""
    kinds = {sample_time(s) for s in systems}
    if len(kinds) > 1:
        raise ValueError('the systems mix continuous and discrete time or sample times: '
                         f'{sorted(map(str, kinds))}')


def is_stable(system: control.StateSpace, margin: float = 0.0) -> bool:
    """Return True if every pole of ``system`` is stable (with a relative ``margin``)."""
    poles = np.linalg.eigvals(system.A) if system.nstates else np.array([])
    if is_discrete(system):
        return bool(np.all(np.abs(poles) < 1.0 - margin))
    scale = max(1.0, float(np.max(np.abs(poles)))) if poles.size else 1.0
    return bool(np.all(poles.real < -margin * scale))


def bilinear_to_continuous(system: control.StateSpace) -> control.StateSpace:
    """Map a discrete system to continuous time by s = (z − 1)/(z + 1) (the Cayley transform).

    The map takes the unit circle onto the imaginary axis (z = e^{jθ} ↦ s = j·tan(θ/2)) and the
    unit disc onto the left half-plane, so it preserves H∞ norms, stability, normalized coprime
    factorizations, stability margins and the gap and ν-gap.  The discrete-time toolkit
    functions compute on this equivalent and map results back with
    :func:`bilinear_to_discrete`.
    """
    A, B, C, D = system.A, system.B, system.C, system.D
    identity = np.eye(A.shape[0])
    if A.shape[0] and np.min(np.abs(np.linalg.eigvals(A) + 1.0)) < 1e-10:
        raise ValueError('a pole at z = -1 has no bilinear image (it maps to s = infinity)')
    shifted = np.linalg.inv(A + identity) if A.shape[0] else np.zeros((0, 0))
    root2 = math.sqrt(2.0)
    return control.ss(shifted @ (A - identity), root2 * shifted @ B, root2 * C @ shifted,
                      D - C @ shifted @ B)


def bilinear_to_discrete(system: control.StateSpace,
                         dt: Union[float, bool]) -> control.StateSpace:
    """Inverse of :func:`bilinear_to_continuous`: z = (1 + s)/(1 − s), sample time ``dt``."""
    A, B, C, D = system.A, system.B, system.C, system.D
    identity = np.eye(A.shape[0])
    if A.shape[0] and np.min(np.abs(np.linalg.eigvals(A) - 1.0)) < 1e-10:
        raise ValueError('a pole at s = 1 has no bilinear image (it maps to z = infinity)')
    shifted = np.linalg.inv(identity - A) if A.shape[0] else np.zeros((0, 0))
    root2 = math.sqrt(2.0)
    return control.ss((identity + A) @ shifted, root2 * shifted @ B, root2 * C @ shifted,
                      D + C @ shifted @ B, dt)


def feedback_four_block(plant: control.StateSpace, controller: control.StateSpace,
                        sign: float) -> control.StateSpace:
    """Return the closed loop [I; K](I − sign·G K)⁻¹[I, G] as a ``StateSpace``.

    Inputs are (w1, w2): w1 adds to the plant's output y, w2 to its input u; outputs are
    (y, u), with u = sign·K·y.  ``sign`` is −1 for negative feedback, +1 for positive.
    """
    G, K = plant, controller
    A, B, C, D = G.A, G.B, G.C, G.D
    Ak, Bk, Ck, Dk = K.A, K.B, K.C, K.D
    p, m = D.shape
    if K.ninputs != p or K.noutputs != m:
        raise ValueError(f'the controller must be {m}x{p} for a {p}x{m} plant, '
                         f'got {K.noutputs}x{K.ninputs}')
    loop = np.eye(p) - sign * D @ Dk
    if np.linalg.cond(loop) > 1e12:
        raise ValueError('the feedback loop is ill-posed: I - sign*D*Dk is singular')
    E = np.linalg.inv(loop)
    n, nk = A.shape[0], Ak.shape[0]
    C_y = np.hstack([E @ C, sign * E @ D @ Ck])
    D_y = np.hstack([E, E @ D])
    C_u = np.hstack([np.zeros((m, n)), sign * Ck]) + sign * Dk @ C_y
    D_u = sign * Dk @ D_y
    A_cl = (np.block([[A, np.zeros((n, nk))], [np.zeros((nk, n)), Ak]])
            + np.vstack([B @ C_u, Bk @ C_y]))
    B_cl = np.vstack([B @ (D_u + np.hstack([np.zeros((m, p)), np.eye(m)])), Bk @ D_y])
    return control.ss(A_cl, B_cl, np.vstack([C_y, C_u]), np.vstack([D_y, D_u]), G.dt)


def hinfnorm(system: control.StateSpace) -> tuple[float, float]:
    """Return (‖system‖∞, peak frequency [rad/s]) of a stable system; inf if it is unstable."""
    if not is_stable(system):
        return math.inf, math.nan
    if system.nstates == 0:
        return float(np.linalg.norm(system.D, 2)), 0.0
    norm, frequency = control.linfnorm(system, tol=1e-10)
    return float(norm), float(frequency)
