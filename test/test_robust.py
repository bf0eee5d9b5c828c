"""The robust-control toolkit against published numbers, its properties and its bad input."""

import control
import numpy as np
import pytest
import scipy.linalg

from pm_muscle_control.core import robust
from pm_muscle_control.core.lti import bilinear_to_continuous, feedback_four_block, hinfnorm
from pm_muscle_control.core.robust import (d2c, gapmetric, ncfmargin, ncfsyn, reduce_controller,
                                           select_nominal)
from pm_muscle_sim.model import paper

s = control.tf('s')

# Table 1 of the paper, b/(s + a) in cm/V, and its weight W1 = 49.86/s (section 3.3).
TABLE_1_PLANTS = [b / (s + a) for b, a in paper.TABLE_1.values()]
G2 = TABLE_1_PLANTS[1]
W1_PAPER = control.tf(*paper.W1)


def gamma_min_from_riccati(system, discrete=False):
    """Return the textbook γ_min = sqrt(1 + ρ(XZ)) of a strictly proper plant.

    Skogestad & Postlethwaite eq. (9.67), coded here apart from the toolkit (which goes
    through the bilinear map for discrete plants).
    """
    system = control.ss(system)
    A, B, C = system.A, system.B, system.C
    solve = scipy.linalg.solve_discrete_are if discrete else scipy.linalg.solve_continuous_are
    X = solve(A, B, C.T @ C, np.eye(B.shape[1]))
    Z = solve(A.T, C.T, B @ B.T, np.eye(C.shape[0]))
    return np.sqrt(1 + max(np.linalg.eigvals(X @ Z).real))


def chordal_distance_peak(P1, P2, frequencies):
    """Peak of |P1 − P2| / sqrt((1 + |P1|²)(1 + |P2|²)) over the given points (SISO)."""
    p1 = control.frequency_response(P1, frequencies).complex.ravel()
    p2 = control.frequency_response(P2, frequencies).complex.ravel()
    spread = np.sqrt((1 + np.abs(p1) ** 2) * (1 + np.abs(p2) ** 2))
    return float(np.max(np.abs(p1 - p2) / spread))


def test_paper_b_max_and_controller_eq_14():
    K, CL, gamma, info = ncfsyn(G2, W1_PAPER)
    assert info.emax == pytest.approx(paper.B_MAX, abs=0.0005)       # section 3.4
    assert gamma == pytest.approx(1.001 * info.gopt)
    assert hinfnorm(CL)[0] == pytest.approx(gamma, rel=1e-4)
    assert K.nstates == 3
    reduced, details = reduce_controller(K, 2, plant=G2, sign=+1)
    tf = control.tf(reduced)
    num = np.ravel(tf.num[0][0]) / tf.den[0][0][0]
    den = np.ravel(tf.den[0][0]) / tf.den[0][0][0]
    # Eq. (14): (−110.8 s − 144)/(s² + 6.383 s), positive feedback.
    assert num[-2] == pytest.approx(-110.8, rel=0.02)
    assert num[-1] == pytest.approx(-144.0, rel=0.02)
    assert den[1] == pytest.approx(6.383, rel=0.02)
    assert abs(den[2]) < 1e-6                       # the integrator is kept exactly
    # Residualization (MATLAB balred's MatchDC) leaves a feedthrough the paper rounded away.
    assert len(num) == 2 or abs(num[0]) < 1e-3 * abs(num[-2])
    assert details.unstable_order == 1
    assert details.margin_lost == pytest.approx(0.0, abs=1e-4)


def test_paper_nominal_plant_is_g2_with_max_gap_0_0332():
    index, worst, distances = select_nominal(TABLE_1_PLANTS)
    assert index == 1                                                   # G2, section 3.2
    assert worst == pytest.approx(paper.MAX_GAP_OF_NOMINAL, rel=0.05)
    assert np.allclose(distances, distances.T)
    assert np.all(np.diag(distances) == 0.0)


def test_skogestad_postlethwaite_example_9_3():
    G = 200 / ((10 * s + 1) * (0.05 * s + 1) ** 2)
    W1 = (s + 2) / s
    _, _, _, info = ncfsyn(G, W1)
    # S&P (2nd ed.) Example 9.3 publishes γ_min = 2.34; the textbook formula gives its digits.
    assert info.gopt == pytest.approx(2.34, abs=0.005)
    assert info.gopt == pytest.approx(gamma_min_from_riccati(W1 * G), rel=1e-9)
    assert info.emax == pytest.approx(1 / info.gopt, rel=1e-12)


def test_skogestad_postlethwaite_example_9_3_discrete():
    G = control.c2d(control.ss(200 / ((10 * s + 1) * (0.05 * s + 1) ** 2)), 0.01, 'zoh')
    W1 = control.c2d(control.ss((s + 2) / s), 0.01, 'zoh')
    K, CL, gamma, info = ncfsyn(G, W1)
    # No published figure: the discrete Riccati equations of the shaped plant give 2.4086.
    assert info.gopt == pytest.approx(gamma_min_from_riccati(G * W1, discrete=True), rel=1e-9)
    assert info.gopt == pytest.approx(2.4086, abs=1e-4)
    assert control.isdtime(K, strict=True) and K.dt == 0.01
    assert hinfnorm(CL)[0] == pytest.approx(gamma, rel=1e-4)
    assert ncfmargin(info.Gs, info.Ks, +1)[0] == pytest.approx(1 / gamma, rel=1e-4)


def test_discrete_gamma_min_agrees_with_the_discrete_riccati_equations():
    # The bilinear route must agree with γ_min = sqrt(1 + ρ(XZ)) from the DAREs (D = 0).
    G = control.c2d(control.ss(200 / ((10 * s + 1) * (0.05 * s + 1) ** 2) * (s + 2) / s),
                    0.01, 'zoh')
    assert ncfsyn(G)[3].gopt == pytest.approx(gamma_min_from_riccati(G, discrete=True),
                                              rel=1e-9)


def test_matlab_ncfsyn_help_example():
    G = (s + 5) / (s ** 2 + 2 * s + 10)
    K, CL, gamma, info = ncfsyn(G, 1 / s)
    # MATLAB's ncfsyn example plant; γ_min 1.4506 from the textbook formula, coded apart.
    assert info.gopt == pytest.approx(gamma_min_from_riccati(G / s), rel=1e-9)
    assert info.gopt == pytest.approx(1.4506, abs=1e-4)
    margin, _ = ncfmargin(info.Gs, info.Ks, +1)
    assert margin == pytest.approx(1 / gamma, rel=1e-4)


def test_ncfsyn_handles_a_plant_with_feedthrough_and_mimo():
    G = control.ss([[-1.0, 0.0], [0.0, -2.0]], [[1.0, 0.0], [0.0, 1.0]],
                   [[1.0, 1.0], [0.0, 1.0]], [[0.5, 0.0], [0.1, 0.2]])
    K, CL, gamma, info = ncfsyn(G)
    assert K.ninputs == 2 and K.noutputs == 2
    assert hinfnorm(CL)[0] == pytest.approx(gamma, rel=1e-4)
    assert ncfmargin(G, K, +1)[0] == pytest.approx(1 / gamma, rel=1e-4)


def test_ncfmargin_conventions():
    G = 1 / (s + 1)
    # A negative-feedback gain of 1 is stable; as positive feedback it is the unstable 1/(s).
    negative, _ = ncfmargin(G, control.tf(2, 1), -1)
    # Closed form: inf over ω of |1 + PC| / sqrt((1 + |P|²)(1 + |C|²)), reached as ω → ∞.
    assert negative == pytest.approx(1 / np.sqrt(5), abs=1e-4)
    assert ncfmargin(G, control.tf(2, 1), +1)[0] == 0.0


def test_gapmetric_properties():
    P1, P2 = TABLE_1_PLANTS[0], TABLE_1_PLANTS[2]
    gap12, nugap12 = gapmetric(P1, P2)
    gap21, nugap21 = gapmetric(P2, P1)
    assert gap12 == pytest.approx(gap21, rel=1e-3)
    assert nugap12 == pytest.approx(nugap21, rel=1e-6)
    assert 0 <= nugap12 <= gap12 <= 1
    assert gapmetric(P1, P1) == pytest.approx((0.0, 0.0), abs=1e-3)
    # A plant and its negative are far apart; an unstable and a stable pole, at distance 1
    # in the ν-gap (winding condition fails).
    far_gap, far_nugap = gapmetric(1 / (s + 1), -1 / (s + 1))
    # At ω = 0 the chordal distance of 1 and −1 is 2/sqrt(2·2) = 1, the largest possible.
    assert far_nugap == pytest.approx(1.0, abs=1e-4) and far_gap >= far_nugap
    assert gapmetric(1 / (s - 1), 1 / (s + 1))[1] == 1.0


def test_gapmetric_of_an_integrating_plant():
    gap, nugap = gapmetric(1 / s, 1 / (s + 0.1))
    # Closed form: the chordal distance 0.1/sqrt((ω² + 1)(ω² + 1.01)) peaks at ω = 0.
    assert nugap == pytest.approx(0.1 / np.sqrt(1.01), abs=1e-4)
    assert nugap <= gap < 0.2


def test_gapmetric_discrete_matches_its_continuous_equivalent():
    P1 = control.c2d(control.ss(TABLE_1_PLANTS[0]), 0.01, 'zoh')
    P2 = control.c2d(control.ss(TABLE_1_PLANTS[2]), 0.01, 'zoh')
    expected = gapmetric(bilinear_to_continuous(P1), bilinear_to_continuous(P2))
    assert gapmetric(P1, P2) == pytest.approx(expected, rel=1e-6)


def test_discrete_nugap_is_the_chordal_distance_on_the_unit_circle():
    # Computed directly at z = e^{jθ}, without the bilinear map the toolkit goes through;
    # both plants are stable with the same DC sign, so the winding condition holds.
    P1 = control.c2d(control.ss(TABLE_1_PLANTS[0]), 0.01, 'zoh')
    P2 = control.c2d(control.ss(TABLE_1_PLANTS[2]), 0.01, 'zoh')
    theta = np.concatenate([[0.0], np.logspace(-7, np.log10(np.pi), 20001)])
    direct = chordal_distance_peak(P1, P2, theta / 0.01)
    assert gapmetric(P1, P2)[1] == pytest.approx(direct, abs=1e-4)


@pytest.mark.parametrize('method', ['zoh', 'tustin'])
def test_d2c_inverts_c2d(method):
    G = control.ss(200 / ((10 * s + 1) * (0.05 * s + 1) ** 2))
    back = d2c(control.c2d(G, 0.01, method), method)
    w = np.logspace(-2, 2, 50)
    assert np.allclose(control.frequency_response(back, w).complex,
                       control.frequency_response(G, w).complex, rtol=1e-6, atol=1e-9)


def test_d2c_recovers_table_1_from_its_zoh_model():
    back = control.tf(d2c(control.c2d(control.ss(G2), 0.01, 'zoh')))
    den = np.ravel(back.den[0][0])
    assert back.num[0][0][-1] / den[0] == pytest.approx(0.1464, rel=1e-9)
    assert den[-1] / den[0] == pytest.approx(0.3376, rel=1e-9)


@pytest.mark.parametrize('pole', [0.9966310167822235, 0.5, 1e-3, 1.0, 1.2])
def test_d2c_first_order_shortcut_equals_the_matrix_logarithm(pole):
    # Two inputs and two outputs: the shortcut holds for any B, C and D of one state.
    sysd = control.ss([[pole]], [[1.4612e-5, -3.0]], [[1.0], [2.0]], [[0.0, 1.0], [0.5, 0.0]],
                      0.01)
    back = d2c(sysd)
    block = np.block([[sysd.A, sysd.B], [np.zeros((2, 1)), np.eye(2)]])
    logarithm = np.real(scipy.linalg.logm(block)) / 0.01
    assert not control.isdtime(back, strict=True)
    assert np.allclose(back.A, logarithm[:1, :1], rtol=1e-12, atol=0.0)
    assert np.allclose(back.B, logarithm[:1, 1:], rtol=1e-10, atol=1e-14)
    assert np.array_equal(back.C, sysd.C) and np.array_equal(back.D, sysd.D)


def test_feedback_four_block_matches_python_control():
    G = control.ss(1 / (s + 1))
    K = control.ss(control.tf(2, [1, 3]))
    loop = feedback_four_block(G, K, -1)
    # The (y ← w2) block is G/(1 + GK).
    expected = control.feedback(G, K, sign=-1)
    w = np.logspace(-1, 1, 7)
    assert np.allclose(control.frequency_response(loop[0, 1], w).complex,
                       control.frequency_response(expected, w).complex)


@pytest.mark.parametrize('call, message', [
    (lambda: ncfsyn((s + 1) ** 2 / (s + 2)), 'not proper'),
    (lambda: ncfsyn('plant'), 'StateSpace or TransferFunction'),
    (lambda: ncfsyn(G2, W1=control.tf([[[1], [1]]], [[[1], [1]]])), 'must be 1x1'),
    (lambda: ncfsyn(G2, tol=-1), 'tol'),
    (lambda: ncfsyn(control.c2d(control.ss(G2), 0.01), W1_PAPER), 'mix continuous'),
    (lambda: ncfmargin(G2, 1 / s, sign=0), 'sign'),
    (lambda: gapmetric(G2, control.tf([[[1, 1]]], [[[1, 2]]]) * np.ones((2, 1))), 'same size'),
    (lambda: d2c(G2), 'discrete-time'),
    (lambda: d2c(control.ss(0.0, 1.0, 1.0, 0.0, 0.01)), 'z = 0'),
    (lambda: d2c(control.ss(-0.5, 1.0, 1.0, 0.0, 0.01)), 'negative real pole'),
    (lambda: d2c(control.c2d(control.ss(G2), 0.01), 'foh'), 'method'),
    (lambda: select_nominal([G2]), 'at least two'),
    (lambda: reduce_controller(control.ss(1 / s * 1 / (s + 1)), 0), 'stability boundary'),
    (lambda: reduce_controller(control.ss(1 / (s + 1)), 5), 'order'),
])
def test_bad_input_is_a_clear_error(call, message):
    with pytest.raises((ValueError, TypeError), match=message):
        call()


def test_reduction_that_destabilizes_is_refused():
    G = 1 / (s + 1) ** 2
    K = control.ss(10 * (s + 0.2) / (s + 0.01) * (s + 1) / (s + 10) * (s + 2) / (s + 20))
    assert ncfmargin(G, K, -1)[0] > 0.05
    with pytest.raises(ValueError, match='does not stabilize'):
        reduce_controller(K, 1, plant=G, sign=-1, method='truncate')


def test_gapmetric_mimo_properties():
    A = np.array([[-1.0, 0.5], [0.0, -2.0]])
    G = control.ss(A, np.eye(2), np.array([[1.0, 0.0], [0.3, 1.0]]), np.zeros((2, 2)))
    H = control.ss(1.2 * A, np.eye(2), np.array([[1.0, 0.1], [0.3, 1.0]]), np.zeros((2, 2)))
    assert gapmetric(G, G) == pytest.approx((0.0, 0.0), abs=1e-3)
    gap, nugap = gapmetric(G, H)
    back, nuback = gapmetric(H, G)
    assert 0 < nugap <= gap <= 1
    assert gap == pytest.approx(back, rel=1e-3) and nugap == pytest.approx(nuback, rel=1e-6)


def _first_order_pairs(count, seed):
    """Random pairs b/(s + a): stable, unstable, integrating, of either sign."""
    rng = np.random.default_rng(seed)
    pairs = [((0.1691, 0.3641), (0.1464, 0.3376)), ((1.0, 0.0), (1.0, 0.1)),
             ((1.0, 1.0), (-1.0, 1.0)), ((1.0, -1.0), (1.0, 1.0))]
    for _ in range(count):
        pairs.append(tuple((rng.uniform(-2, 2), rng.uniform(-2, 2)) for _ in range(2)))
    return pairs


@pytest.mark.parametrize('first, second', _first_order_pairs(20, seed=5))
def test_first_order_gaps_in_closed_form_match_the_general_algorithms(first, second):
    # The closed forms (Nehari on a rank-one Hankel operator, the chordal distance's peak in
    # ω²) against the two-block H∞ bisection and the frequency sweep they replace for
    # first-order plants; the bisection, an upper bound, is run to 1e-6.
    P1, P2 = control.ss(first[0] / (s + first[1])), control.ss(second[0] / (s + second[1]))
    general_gap, general_nugap = robust._general_gaps(P1, P2, 1e-6)
    gap, nugap = gapmetric(P1, P2)
    assert nugap == pytest.approx(general_nugap, abs=1e-8)
    assert general_gap - 2e-6 <= gap <= general_gap + 1e-9
    assert 0.0 <= nugap <= gap <= 1.0


def test_a_first_order_pair_whose_gap_exceeds_its_nugap():
    # Both unstable: the directed gap is the root of the Nehari condition, not the ν-gap.
    P1, P2 = -1.145 / (s - 1.804), -1.187 / (s - 1.131)
    gap, nugap = gapmetric(P1, P2)
    assert gap > nugap + 5e-4
    assert gap == pytest.approx(robust._general_gaps(control.ss(P1), control.ss(P2), 1e-6)[0],
                                abs=2e-6)


def test_select_nominal_of_table_1_matches_the_general_algorithms():
    index, worst, distances = select_nominal(TABLE_1_PLANTS)
    general = np.zeros_like(distances)
    for i, j in zip(*np.triu_indices(len(TABLE_1_PLANTS), 1)):
        general[i, j] = general[j, i] = robust._general_gaps(
            control.ss(TABLE_1_PLANTS[i]), control.ss(TABLE_1_PLANTS[j]), 1e-3)[0]
    assert distances == pytest.approx(general, rel=1e-3, abs=1e-6)
    assert (index, worst) == (int(np.argmin(general.max(axis=1))),
                              pytest.approx(general.max(axis=1).min(), rel=1e-3))


def _random_stable_system(rng, states, outputs, inputs):
    """Return a seeded random stable system, its poles at least 0.2 left of the jω axis.

    Built here from ``rng`` because control.rss draws from numpy's global generator: a test
    on its systems is a different test on every run (one of them, once, ill-conditioned at
    ω = 0 beyond what rounding alone explains).  An orthogonal change of basis keeps the
    resolvent's condition near that of the poles themselves.
    """
    blocks, left = [], states
    while left:
        real = -rng.uniform(0.2, 5.0)
        if left >= 2 and rng.random() < 0.5:
            imaginary = rng.uniform(0.5, 10.0)
            blocks.append(np.array([[real, imaginary], [-imaginary, real]]))
            left -= 2
        else:
            blocks.append(np.array([[real]]))
            left -= 1
    modal = np.zeros((states, states))
    start = 0
    for block in blocks:
        size = block.shape[0]
        modal[start:start + size, start:start + size] = block
        start += size
    basis, _ = np.linalg.qr(rng.normal(size=(states, states)))
    return control.ss(basis @ modal @ basis.T, rng.normal(size=(states, inputs)),
                      rng.normal(size=(outputs, states)), rng.normal(size=(outputs, inputs)))


@pytest.mark.parametrize('states, outputs, inputs', [(0, 1, 1), (1, 1, 1), (4, 2, 2), (6, 2, 3)])
@pytest.mark.parametrize('seed', range(5))
def test_the_batched_frequency_response_is_python_controls(states, outputs, inputs, seed):
    rng = np.random.default_rng(seed)
    system = (control.ss([], [], [], rng.normal(size=(outputs, inputs))) if not states
              else _random_stable_system(rng, states, outputs, inputs))
    omega = np.concatenate([[0.0], np.logspace(-3, 3, 200)])
    expected = control.frequency_response(system, omega).complex.reshape(
        outputs, inputs, omega.size)
    # Rounding only: the two solve the same well-conditioned systems by different routes
    # (a batched LU here, SLICOT's Hessenberg form there), and on another CPU's BLAS kernels.
    scale = np.max(np.abs(expected))
    assert np.allclose(robust._frequency_response(system, omega), expected, rtol=1e-10,
                       atol=1e-12 * scale)


def test_the_gap_is_computed_to_the_tolerance_asked_for():
    # Second-order plants take the general algorithm (bisection to a relative tol): a looser
    # tolerance moves the gap by at most it, never below the true gap; a tighter one holds
    # it to its own.  (An ignored tol would leave 1e-6 at the default's 1e-3.)
    first = control.tf([1.0], [1.0, 1.4, 1.0])
    second = control.tf([1.3], [1.0, 0.9, 1.2])
    reference = gapmetric(first, second, tol=1e-9)[0]
    for tol in (1e-6, 1e-3, 0.05):
        gap = gapmetric(first, second, tol=tol)[0]
        assert reference * (1 - 1e-9) <= gap <= reference * (1 + tol) + 1e-12, tol
    assert abs(gapmetric(first, second, tol=1e-6)[0] - reference) <= 1e-6 * reference
    assert gapmetric(first, second, tol=0.05)[0] != gapmetric(first, second, tol=1e-6)[0]


def test_ncfsyn_sets_gamma_at_its_tolerance_above_gamma_min():
    # The paper's nominal plant and weight: γ = (1 + tol)·γ_min, for each tol.
    plant = control.tf([paper.TABLE_1[(4.0, 4.5)][0]], [1.0, paper.TABLE_1[(4.0, 4.5)][1]])
    weight = control.tf(*paper.W1)
    gammas = {tol: ncfsyn(plant, weight, tol=tol)[2] for tol in (1e-3, 0.2)}
    gamma_min = gammas[1e-3] / 1.001
    assert gammas[0.2] == pytest.approx(1.2 * gamma_min, rel=1e-9)
