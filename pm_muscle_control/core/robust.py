"""Robust-control toolkit: Glover–McFarlane loop shaping, stability margins, gap metrics, d2c.

The functions keep MATLAB's names and conventions (Robust Control and Control System
toolboxes) and take and return python-control LTI objects, continuous or discrete, SISO or
MIMO:

* :func:`ncfsyn` — H∞ normalized-coprime-factor loop-shaping synthesis (positive feedback);
* :func:`ncfmargin` — the normalized coprime stability margin b(P, C);
* :func:`loopsens` — the loop's sensitivity S and complementary sensitivity T, and their peaks;
* :func:`gapmetric` — the gap and the ν-gap between two plants;
* :func:`d2c` — discrete to continuous time (inverse zero-order hold, or Tustin);
* :func:`select_nominal` — the plant that minimizes the largest gap to a set (paper eq. 11);
* :func:`reduce_controller` — balanced reduction of a controller that keeps the loop stable.

Continuous-time formulas follow McFarlane & Glover (1990) and Skogestad & Postlethwaite,
*Multivariable Feedback Control*, 2nd ed., §9.4, with D ≠ 0 handled throughout.  Discrete-time
systems are mapped to continuous time by the bilinear (Cayley) transform, which preserves H∞
norms, normalized coprime factorizations, the margin and the gaps exactly
(:func:`pm_muscle_control.core.lti.bilinear_to_continuous`); results are mapped back.
"""

import dataclasses
import math
from typing import Any, Optional, Sequence

import control
import numpy as np
import numpy.typing as npt
import scipy.linalg
import scipy.optimize
import slycot

from pm_muscle_control.core.lti import (as_statespace, bilinear_to_continuous,
                                        bilinear_to_discrete, check_same_domain,
                                        feedback_four_block, hinfnorm, is_discrete, is_stable,
                                        Lti)
from pm_muscle_control.core.rational import StateSpaceMatrices, zoh_inverse
from pm_muscle_sim.model.checks import check_number


@dataclasses.dataclass(frozen=True)
class NcfsynInfo:
    """Extra results of :func:`ncfsyn`, named as MATLAB's ``info`` structure.

    Attributes
    ----------
    gopt:
        The optimal (smallest) γ for the shaped plant, γ_min = sqrt(1 + ρ(XZ)).
    emax:
        The largest achievable stability margin b_max = 1/γ_min.
    Gs:
        The shaped plant W2·G·W1.
    Ks:
        The central controller of the shaped plant (positive feedback).
    W1, W2:
        The weights used.

    """

    gopt: float
    emax: float
    Gs: control.StateSpace
    Ks: control.StateSpace
    W1: control.StateSpace
    W2: control.StateSpace


def _continuous(system: control.StateSpace) -> control.StateSpace:
    return bilinear_to_continuous(system) if is_discrete(system) else system


def _riccati(system: control.StateSpace) -> tuple[npt.NDArray[Any], ...]:
    """Return the NCF Riccati solutions X (control) and Z (filter), and S, R."""
    A, B, C, D = system.A, system.B, system.C, system.D
    S = np.eye(D.shape[1]) + D.T @ D
    R = np.eye(D.shape[0]) + D @ D.T
    S_inv = np.linalg.inv(S)
    R_inv = np.linalg.inv(R)
    A_r = A - B @ S_inv @ D.T @ C
    try:
        X = scipy.linalg.solve_continuous_are(A_r, B, C.T @ R_inv @ C, S)
        Z = scipy.linalg.solve_continuous_are(A_r.T, C.T, B @ S_inv @ B.T, R)
    except (np.linalg.LinAlgError, ValueError) as error:
        raise ValueError('no normalized coprime factorization: the system has unstabilizable '
                         f'or undetectable modes on the imaginary axis ({error})') from error
    return X, Z, S, R


def _normalized_right_factor(system: control.StateSpace) -> control.StateSpace:
    """Return [M; N], the normalized right coprime factors of a continuous system, stacked."""
    A, B, C, D = system.A, system.B, system.C, system.D
    X, _, S, _ = _riccati(system)
    F = -np.linalg.solve(S, D.T @ C + B.T @ X)
    S_root_inv = np.real(scipy.linalg.sqrtm(np.linalg.inv(S)))
    return control.ss(A + B @ F, B @ S_root_inv, np.vstack([F, C + D @ F]),
                      np.vstack([S_root_inv, D @ S_root_inv]))


def _normalized_left_factor(system: control.StateSpace) -> control.StateSpace:
    """Return [−Ñ, M̃], from the normalized left coprime factors of a continuous system."""
    A, B, C, D = system.A, system.B, system.C, system.D
    _, Z, _, R = _riccati(system)
    H = -(B @ D.T + Z @ C.T) @ np.linalg.inv(R)
    R_root_inv = np.real(scipy.linalg.sqrtm(np.linalg.inv(R)))
    return control.ss(A + H @ C, np.hstack([-(B + H @ D), H]), R_root_inv @ C,
                      np.hstack([-R_root_inv @ D, R_root_inv]))


def _weight(weight: Optional[Lti], size: int, name: str, dt: Any) -> control.StateSpace:
    if weight is None:
        return control.ss([], [], [], np.eye(size), dt)
    weight = as_statespace(weight, name)
    if weight.ninputs != size or weight.noutputs != size:
        raise ValueError(f'{name} must be {size}x{size}, got {weight.noutputs}x{weight.ninputs}')
    return weight


def ncfsyn(G: Lti, W1: Optional[Lti] = None, W2: Optional[Lti] = None,
           tol: float = 1e-3) -> tuple[control.StateSpace, control.StateSpace, float, NcfsynInfo]:
    """Glover–McFarlane H∞ loop-shaping synthesis, as MATLAB's ``ncfsyn``.

    Shapes the plant, Gs = W2·G·W1, computes the central H∞ controller Ks of its normalized
    coprime factor robust stabilization problem at γ = (1 + tol)·γ_min, and returns the
    implemented controller K = W1·Ks·W2 for **positive feedback** (u = K·y), MATLAB's
    convention: for an error-driven law u = C·(r − y), C = −K.

    Returns ``(K, CL, gamma, info)``: CL = [I; Ks](I − Gs·Ks)⁻¹[I, Gs], the closed loop of the
    shaped plant, whose H∞ norm is ``gamma``; ``info`` is an :class:`NcfsynInfo` (``gopt`` =
    γ_min, ``emax`` = b_max = 1/γ_min, ``Gs``, ``Ks``).  Discrete-time plants (and weights, with
    the same sample time) give a discrete-time controller.
    """
    G = as_statespace(G, 'G')
    dt = G.dt
    W1 = _weight(W1, G.ninputs, 'W1', dt)
    W2 = _weight(W2, G.noutputs, 'W2', dt)
    check_same_domain(G, W1, W2)
    check_number('tol', tol, above=0.0)
    Gs = control.minreal(W2 * G * W1, verbose=False)
    Gc = _continuous(Gs)
    X, Z, S, R = _riccati(Gc)
    gamma_min = math.sqrt(1.0 + max(np.linalg.eigvals(X @ Z).real.max(), 0.0))
    gamma = (1.0 + tol) * gamma_min
    A, B, C, D = Gc.A, Gc.B, Gc.C, Gc.D
    n = A.shape[0]
    F = -np.linalg.solve(S, D.T @ C + B.T @ X)
    L = (1.0 - gamma ** 2) * np.eye(n) + X @ Z
    L_inv_t = np.linalg.inv(L.T)
    # Skogestad & Postlethwaite (9.66)-(9.68): the central controller, positive feedback.
    Ks = control.ss(A + B @ F + gamma ** 2 * L_inv_t @ Z @ C.T @ (C + D @ F),
                    gamma ** 2 * L_inv_t @ Z @ C.T, B.T @ X, -D.T)
    if is_discrete(Gs):
        Ks = bilinear_to_discrete(Ks, dt)
    CL = feedback_four_block(Gs, Ks, +1)
    K = W1 * Ks * W2
    info = NcfsynInfo(gopt=gamma_min, emax=1.0 / gamma_min, Gs=Gs, Ks=Ks, W1=W1, W2=W2)
    return K, CL, gamma, info


def ncfmargin(P: Lti, C: Lti, sign: int = -1) -> tuple[float, float]:
    """Return ``(margin, freq)``: the normalized coprime stability margin b(P, C).

    b(P, C) = 1/‖[I; C](I − sign·P·C)⁻¹[I, P]‖∞, as MATLAB's ``ncfmargin``: ``sign`` −1 (the
    default) for negative feedback, +1 for positive feedback (an :func:`ncfsyn` controller).
    ``freq`` [rad/s] is where the norm peaks.  The margin is 0 if the loop is unstable.
    """
    if sign not in (-1, 1):
        raise ValueError(f'sign must be -1 (negative feedback) or +1, got {sign!r}')
    P = as_statespace(P, 'P')
    C = as_statespace(C, 'C')
    check_same_domain(P, C)
    loop = feedback_four_block(P, C, sign)
    if not is_stable(loop):
        return 0.0, math.nan
    norm, frequency = hinfnorm(loop)
    return 1.0 / norm, frequency


@dataclasses.dataclass(frozen=True)
class LoopSensitivities:
    """The sensitivities of a feedback loop, as MATLAB's ``loopsens`` gives them (output side).

    ``sensitivity`` S = (I − sign·P·C)⁻¹ maps an output disturbance to the output,
    ``complementary`` T = I − S the reference to the output; ``peak_sensitivity`` is
    Ms = ‖S‖∞ and ``peak_complementary`` Mt = ‖T‖∞, both inf when the loop is unstable.
    """

    sensitivity: control.StateSpace
    complementary: control.StateSpace
    stable: bool
    peak_sensitivity: float
    peak_complementary: float


def loopsens(P: Lti, C: Lti, sign: int = -1) -> LoopSensitivities:
    """Return the :class:`LoopSensitivities` of ``P`` under ``C`` (``sign`` as :func:`ncfmargin`).

    SISO or square MIMO, continuous or discrete, as ``P`` and ``C`` are.
    """
    if sign not in (-1, 1):
        raise ValueError(f'sign must be -1 (negative feedback) or +1, got {sign!r}')
    P = as_statespace(P, 'P')
    C = as_statespace(C, 'C')
    check_same_domain(P, C)
    outputs = P.noutputs
    loop = feedback_four_block(P, C, sign)
    S = loop[:outputs, :outputs]
    T = control.ss([], [], [], np.eye(outputs), P.dt) - S
    stable = is_stable(loop)
    peaks = (hinfnorm(S)[0], hinfnorm(T)[0]) if stable else (math.inf, math.inf)
    return LoopSensitivities(S, T, stable, *peaks)


def _directed_gap(P1: control.StateSpace, P2: control.StateSpace, tol: float) -> float:
    """Return δ⃗(P1, P2) = inf over stable Q of ‖[M1; N1] − [M2; N2]·Q‖∞ (continuous time).

    This two-block model-matching problem is solved as a standard H∞ problem (z = G1·w − G2·u,
    y = w) whose stabilizing controllers are exactly the stable Q, by bisection on γ.  A level
    γ counts as achieved only when SLICOT's SB10FD returns a controller whose closed-loop norm
    is at most γ: its own admissibility test is not sufficient here.
    """
    G1 = _normalized_right_factor(P1)
    G2 = _normalized_right_factor(P2)
    n1, n2 = G1.nstates, G2.nstates
    m, q = G1.ninputs, G1.noutputs
    A = scipy.linalg.block_diag(G1.A, G2.A)
    B = np.hstack([np.vstack([G1.B, np.zeros((n2, m))]), np.vstack([np.zeros((n1, m)), G2.B])])
    C = np.vstack([np.hstack([G1.C, -G2.C]), np.zeros((m, n1 + n2))])
    D = np.block([[G1.D, -G2.D], [np.eye(m), np.zeros((m, m))]])

    def achieved(gamma: float) -> float:
        try:
            Ak, Bk, Ck, Dk, _ = slycot.sb10fd(n1 + n2, 2 * m, q + m, m, m, gamma, A, B, C, D)
        except slycot.exceptions.SlycotArithmeticError as error:
            if error.info in (6, 7, 8):
                return math.inf
            raise
        Q = control.ss(Ak, Bk, Ck, Dk)
        if not is_stable(Q):
            return math.inf
        return hinfnorm(G1 - G2 * Q)[0]

    if n1 + n2 == 0:
        return float(np.linalg.norm(G1.D - G2.D @ np.linalg.lstsq(G2.D, G1.D, rcond=None)[0], 2))
    low, high = 0.0, 1.0     # Q = 0 gives ‖G1‖∞ = 1, an upper bound
    best = 1.0
    while high - low > tol * high:
        middle = 0.5 * (low + high)
        norm = achieved(middle)
        best = min(best, norm)
        if norm <= middle * (1.0 + 1e-9):
            high = middle
        else:
            low = middle
            if norm < high:
                high = norm     # the controller found is itself a witness
    return min(high, best)


def _nugap(P1: control.StateSpace, P2: control.StateSpace) -> float:
    """Return Vinnicombe's ν-gap of two continuous systems (1 where the winding test fails).

    With [M1; N1] and [M2; N2] the normalized right coprime factors and [−Ñ2, M̃2] the left
    ones, δν = max over ω of σ̄(−Ñ2·M1 + M̃2·N1) (the chordal distance) if det(M2*M1 + N2*N1)
    vanishes nowhere on the imaginary axis and does not wind around 0, else 1.  Evaluating the
    factors, which are stable, avoids the plants' own poles on the axis (integrators).
    """
    G1 = _normalized_right_factor(P1)
    G2 = _normalized_right_factor(P2)
    G2_left = _normalized_left_factor(P2)
    poles = np.concatenate([np.linalg.eigvals(s.A) for s in (G1, G2) if s.nstates]
                           + [np.array([1.0])])
    magnitudes = np.abs(poles[np.abs(poles) > 1e-12])
    omega = np.concatenate([[0.0], np.logspace(np.log10(magnitudes.min()) - 4,
                                               np.log10(magnitudes.max()) + 4, 4001)])
    for _ in range(4):
        g1 = _frequency_response(G1, omega)
        g2 = _frequency_response(G2, omega)
        det = np.append(np.linalg.det(np.einsum('jik,jlk->kil', g2.conj(), g1)),
                        np.linalg.det(G2.D.T @ G1.D))
        if np.min(np.abs(det)) < 1e-10:
            return 1.0
        phase = np.unwrap(np.angle(det))
        if np.max(np.abs(np.diff(phase))) < 0.5:
            break
        omega = np.interp(np.linspace(0, omega.size - 1, 4 * omega.size - 3),
                          np.arange(omega.size), omega)
    else:
        raise RuntimeError('the winding number of det(G2*G1) could not be resolved')
    # For real systems the phase change over (−∞, ∞) is twice that over [0, ∞).
    if round((phase[-1] - phase[0]) / math.pi) != 0:
        return 1.0
    chordal = _chordal(G1, G2_left, omega)
    k = int(np.argmax(chordal))
    best = float(chordal[k])
    for _ in range(3):      # refine around the peak
        local = np.linspace(omega[max(k - 1, 0)], omega[min(k + 1, omega.size - 1)], 101)
        values = _chordal(G1, G2_left, local)
        omega, k = local, int(np.argmax(values))
        best = max(best, float(values[k]))
    return min(best, 1.0)


def _chordal(G1: control.StateSpace, G2_left: control.StateSpace,
             omega: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    product = np.einsum('ijk,jlk->kil', _frequency_response(G2_left, omega),
                        _frequency_response(G1, omega))
    norms: npt.NDArray[np.float64] = np.linalg.norm(product, ord=2, axis=(1, 2))
    return norms


def _frequency_response(system: control.StateSpace,
                        omega: npt.NDArray[np.float64]) -> npt.NDArray[np.complex128]:
    """Return C(jωI − A)⁻¹B + D of a continuous state-space system, shape (p, m, len(ω)).

    One batched LU solve over the whole grid, where python-control evaluates point by point
    through SLICOT; the same values to rounding (benchmarks/RESULTS.md times both).
    """
    A, B, C, D = system.A, system.B, system.C, system.D
    if not system.nstates:
        return np.repeat(D.astype(complex)[:, :, None], len(omega), axis=2)
    shifted = 1j * np.asarray(omega, dtype=float)[:, None, None] * np.eye(A.shape[0]) - A
    response = C @ np.linalg.solve(shifted, np.broadcast_to(B, (len(omega),) + B.shape)) + D
    return np.moveaxis(response, 0, 2)


def _first_order(system: control.StateSpace) -> Optional[tuple[float, float]]:
    """Return (b, a) if ``system`` is b/(s + a), continuous, SISO, b ≠ 0; else None."""
    if (is_discrete(system) or system.nstates != 1 or system.ninputs != 1
            or system.noutputs != 1 or system.D[0, 0] != 0.0):
        return None
    gain = float(system.B[0, 0] * system.C[0, 0])
    return (gain, -float(system.A[0, 0])) if gain != 0.0 else None


def _first_order_nugap(b1: float, a1: float, b2: float, a2: float) -> float:
    """Return the ν-gap of b1/(s + a1) and b2/(s + a2) in closed form.

    The normalized factors are M = (s + a)/(s + c), N = b/(s + c) with c = sqrt(a² + b²), so
    the squared chordal distance is (p·x + q)/((x + c1²)(x + c2²)) in x = ω², with
    p = (b1 − b2)² and q = (b1·a2 − b2·a1)²: its maximum on x ≥ 0 is at x = 0 or at the
    positive root of p·x² + 2q·x − (p·c1²c2² − q·(c1² + c2²)).  The winding condition holds
    iff M2*M1 + N2*N1, whose numerator is ω² + a1a2 + b1b2 + jω(a2 − a1), never reaches the
    negative real axis, that is iff a1a2 + b1b2 > 0.
    """
    if a1 * a2 + b1 * b2 <= 0.0:
        return 1.0
    p, q = (b1 - b2) ** 2, (b1 * a2 - b2 * a1) ** 2
    c1_2, c2_2 = a1 * a1 + b1 * b1, a2 * a2 + b2 * b2
    candidates = [0.0]
    discriminant = q * q + p * (p * c1_2 * c2_2 - q * (c1_2 + c2_2))
    if p > 0.0 and discriminant >= 0.0:
        candidates.append(max((math.sqrt(discriminant) - q) / p, 0.0))
    peak = max((p * x + q) / ((x + c1_2) * (x + c2_2)) for x in candidates)
    return min(math.sqrt(peak), 1.0)


def _first_order_directed_gap(b1: float, a1: float, b2: float, a2: float,
                              nugap: float) -> float:
    """Return δ⃗(P1, P2) of P_i = b_i/(s + a_i) from its ν-gap, exactly.

    With X = M2~M1 + N2~N1 and κ the chordal distance, ‖[M1; N1] − [M2; N2]Q‖ ≤ γ for some
    stable Q iff the Hankel norm of X/W is at most 1, W the stable minimum-phase spectral
    factor of γ² − κ² (Nehari).  X has a single antistable pole, at c2, so that norm is
    |residue|/(2c2) and the test reduces to |(a2 − c2)(c2 + a1) + b1b2| ≤ γ·(c2² + β c2 + δ),
    where s² + βs + δ is W's numerator: δ = sqrt(c1²c2² − q/γ²), β = sqrt(c1² + c2² − p/γ²
    + 2δ).  The right side grows with γ, so the directed gap is the ν-gap when the test
    passes there, else the root of the equality (never above 1).
    """
    p, q = (b1 - b2) ** 2, (b1 * a2 - b2 * a1) ** 2
    c1_2, c2_2 = a1 * a1 + b1 * b1, a2 * a2 + b2 * b2
    c2 = math.sqrt(c2_2)
    residue = abs((a2 - c2) * (c2 + a1) + b1 * b2)

    def slack(gamma: float) -> float:
        delta = math.sqrt(max(c1_2 * c2_2 - q / gamma ** 2, 0.0))
        beta = math.sqrt(max(c1_2 + c2_2 - p / gamma ** 2 + 2.0 * delta, 0.0))
        return gamma * (c2_2 + beta * c2 + delta) - residue

    if nugap == 0.0:      # p = q = 0: the same plant
        return 0.0
    if nugap >= 1.0 or slack(1.0) < 0.0:
        return 1.0
    if slack(nugap) >= 0.0:
        return nugap
    return float(scipy.optimize.brentq(slack, nugap, 1.0, xtol=1e-15, rtol=1e-14))


def _general_gaps(c1: control.StateSpace, c2: control.StateSpace,
                  tol: float) -> tuple[float, float]:
    """Return (gap, ν-gap) of two continuous systems by the general algorithms."""
    gap = max(_directed_gap(c1, c2, tol), _directed_gap(c2, c1, tol))
    nugap = _nugap(c1, c2)
    return min(max(gap, nugap), 1.0), nugap   # both to tol: keep 0 <= nugap <= gap <= 1


def gapmetric(P1: Lti, P2: Lti, tol: float = 1e-3) -> tuple[float, float]:
    """Return ``(gap, nugap)``: the gap and Vinnicombe's ν-gap between two plants.

    As MATLAB's ``gapmetric``: the gap is the larger of the two directed gaps between the
    normalized right coprime factors, each a two-block H∞ problem computed to a relative
    ``tol``; the ν-gap is the peak chordal distance between the frequency responses when the
    winding-number condition holds, and 1 when it fails.  0 ≤ nugap ≤ gap ≤ 1.  Two
    continuous first-order plants b/(s + a), the paper's models, have both in closed form,
    exact whatever ``tol``.
    """
    P1 = as_statespace(P1, 'P1')
    P2 = as_statespace(P2, 'P2')
    check_same_domain(P1, P2)
    if (P1.ninputs, P1.noutputs) != (P2.ninputs, P2.noutputs):
        raise ValueError(f'P1 and P2 must have the same size, got {P1.noutputs}x{P1.ninputs} '
                         f'and {P2.noutputs}x{P2.ninputs}')
    check_number('tol', tol, above=0.0, high=0.1)
    first, second = _first_order(P1), _first_order(P2)
    if first is not None and second is not None:
        nugap = _first_order_nugap(*first, *second)
        gap = max(_first_order_directed_gap(*first, *second, nugap),
                  _first_order_directed_gap(*second, *first, nugap))
        return gap, nugap
    return _general_gaps(_continuous(P1), _continuous(P2), tol)


def d2c(sysd: Lti, method: str = 'zoh') -> control.StateSpace:
    """Convert a discrete-time system to continuous time, as MATLAB's ``d2c``.

    ``method`` is ``'zoh'`` (the inverse of a zero-order hold: A = log(Ad)/Ts through the matrix
    logarithm of [[Ad, Bd], [0, I]]) or ``'tustin'`` (the inverse bilinear transform).  A pole
    at or near z = 0, or on the negative real axis, has no real continuous ZOH equivalent: a
    ValueError says so.
    """
    sysd = as_statespace(sysd, 'sysd')
    if not is_discrete(sysd) or sysd.dt is True:
        raise ValueError('d2c needs a discrete-time system with a known sample time')
    dt = float(sysd.dt)
    if method == 'zoh':
        continuous = zoh_inverse(StateSpaceMatrices(sysd.A, sysd.B, sysd.C, sysd.D, dt))
        return control.ss(continuous.A, continuous.B, continuous.C, continuous.D, 0)
    if method == 'tustin':
        poles = np.linalg.eigvals(sysd.A) if sysd.nstates else np.array([])
        if poles.size and np.min(np.abs(poles + 1.0)) < 1e-9:
            raise ValueError('a pole at z = -1 has no Tustin equivalent')
        continuous = bilinear_to_continuous(sysd)
        # s_unit = (z−1)/(z+1) = s·dt/2: rescale time by 2/dt.
        scale = 2.0 / dt
        return control.ss(continuous.A * scale, continuous.B * math.sqrt(scale),
                          continuous.C * math.sqrt(scale), continuous.D)
    raise ValueError(f"method must be 'zoh' or 'tustin', got {method!r}")


def gap_matrices(plants: Sequence[Lti], tol: float = 1e-3) -> tuple[
        npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Return the symmetric matrices (gap, ν-gap) between every pair of ``plants``."""
    systems = [as_statespace(p, f'plants[{i}]') for i, p in enumerate(plants)]
    count = len(systems)
    gaps, nugaps = np.zeros((count, count)), np.zeros((count, count))
    for i in range(count):
        for j in range(i + 1, count):
            gaps[i, j], nugaps[i, j] = gapmetric(systems[i], systems[j], tol)
            gaps[j, i], nugaps[j, i] = gaps[i, j], nugaps[i, j]
    return gaps, nugaps


def nominal_of(distances: npt.ArrayLike) -> tuple[int, float]:
    """Return (index, worst) of eq. (11) on a distance matrix: min over i of max over j."""
    worst = np.asarray(distances).max(axis=1)
    index = int(np.argmin(worst))
    return index, float(worst[index])


def select_nominal(plants: Sequence[Lti], metric: str = 'gap',
                   tol: float = 1e-3) -> tuple[int, float, npt.NDArray[np.float64]]:
    """Pick the nominal plant of a set by eq. (11) of the paper: min over G0 of max δ(G0, Gi).

    Returns ``(index, worst, distances)``: the index of the nominal plant, its largest distance
    to the others and the symmetric matrix of distances.  ``metric`` is ``'gap'`` or
    ``'nugap'``.
    """
    if metric not in ('gap', 'nugap'):
        raise ValueError(f"metric must be 'gap' or 'nugap', got {metric!r}")
    if len(plants) < 2:
        raise ValueError('select_nominal needs at least two plants')
    gaps, nugaps = gap_matrices(plants, tol)
    distances = gaps if metric == 'gap' else nugaps
    return (*nominal_of(distances), distances)


@dataclasses.dataclass(frozen=True)
class ReductionInfo:
    """What :func:`reduce_controller` did.

    Attributes
    ----------
    hsv:
        Hankel singular values of the controller's stable part (largest first).
    unstable_order:
        Number of kept poles on or right of the imaginary axis (or on or outside the unit
        circle).
    margin_full, margin_reduced:
        ncfmargin of the plant with the full and the reduced controller (None without plant).
    margin_lost:
        margin_full − margin_reduced (None without plant).

    """

    hsv: tuple[float, ...]
    unstable_order: int
    margin_full: Optional[float] = None
    margin_reduced: Optional[float] = None
    margin_lost: Optional[float] = None


def reduce_controller(K: Lti, order: int, plant: Optional[Lti] = None, sign: int = +1,
                      method: str = 'matchdc') -> tuple[control.StateSpace, ReductionInfo]:
    """Reduce a controller to ``order`` states by balanced reduction of its stable part.

    As MATLAB's ``balred``: the poles on or right of the stability boundary (an integrator)
    are kept exactly, the stable part is balanced and truncated (``method='truncate'``) or
    residualized so that the DC gain is kept (``'matchdc'``, MATLAB's default).  With
    ``plant``, the reduced loop (``sign`` as in :func:`ncfmargin`) must stay stable, else a
    ValueError; the margins before and after are reported.  Returns ``(Kr, info)``.
    """
    K = as_statespace(K, 'K')
    if isinstance(order, bool) or not isinstance(order, int) or not 0 <= order <= K.nstates:
        raise ValueError(f'order must be an integer in [0, {K.nstates}], got {order!r}')
    if method not in ('matchdc', 'truncate'):
        raise ValueError(f"method must be 'matchdc' or 'truncate', got {method!r}")
    Kc = _continuous(K)
    poles = np.linalg.eigvals(Kc.A) if Kc.nstates else np.array([])
    scale = max(1.0, float(np.max(np.abs(poles)))) if poles.size else 1.0
    boundary = -1e-8 * scale
    unstable = int(np.sum(poles.real >= boundary))
    if order < unstable:
        raise ValueError(f'order {order} is below the {unstable} poles on or right of the '
                         'stability boundary, which balanced reduction keeps')
    stable = _stable_part(Kc, boundary)
    hsv = tuple(float(v) for v in control.hsvd(stable)) if stable.nstates else ()
    reduced = Kc if order == Kc.nstates else control.balred(Kc, order, method=method,
                                                            alpha=boundary)
    Kr = bilinear_to_discrete(reduced, K.dt) if is_discrete(K) else reduced
    if plant is None:
        return Kr, ReductionInfo(hsv=hsv, unstable_order=unstable)
    full, _ = ncfmargin(plant, K, sign)
    after, _ = ncfmargin(plant, Kr, sign)
    if after == 0.0:
        raise ValueError(f'the controller reduced to order {order} does not stabilize the '
                         f'plant (the full controller has margin {full:.4f})')
    return Kr, ReductionInfo(hsv=hsv, unstable_order=unstable, margin_full=full,
                             margin_reduced=after, margin_lost=full - after)


def _stable_part(system: control.StateSpace, boundary: float) -> control.StateSpace:
    """Return the stable part of a continuous system (ordered Schur form, block decoupled)."""
    T, U, count = scipy.linalg.schur(system.A, output='real',
                                     sort=lambda re, im: re < boundary)
    if count == 0:
        return control.ss([], [], [], system.D)
    B = U.T @ system.B
    C = system.C @ U
    A11, A12, A22 = T[:count, :count], T[:count, count:], T[count:, count:]
    # Decouple: X solves A11 X − X A22 + A12 = 0, so that the stable block separates.
    X = scipy.linalg.solve_sylvester(A11, -A22, -A12)
    B1 = B[:count] - X @ B[count:]
    return control.ss(A11, B1, C[:, :count], np.zeros_like(system.D))
