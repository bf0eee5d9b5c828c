"""The worst ν-gap over a fit's 99 % parameter region, against known truth and closed forms."""

import math

import control
import numpy as np
import pytest
import scipy.signal
import scipy.stats

from pm_muscle_control.core.rational import Rational
from pm_muscle_control.core.robust import gapmetric
from pm_muscle_ident.core.fit import fit_pem
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.region import _GRID, Estimate, nu_gap, region_points, worst_nu_gap
from pm_muscle_ident.reproduction.guarantee import shaped_first_order_nu_gap

TS = 0.01
GAIN = 49.86


def weight(omega):
    return GAIN / (1j * omega)


def first_order(b, a, covariance=np.diag([1e-8, 1e-12]), delay_s=0.0):
    pole = -math.exp(-a * TS)
    return Estimate((pole,), (b / a * (1.0 + pole),), covariance, TS, delay_s)


@pytest.mark.parametrize('first, second', [((0.1439, 0.326), (0.15, 0.34)),
                                           ((0.1691, 0.3641), (0.1307, 0.3190)),
                                           ((0.05, 2.0), (0.3, 0.1))])
def test_the_gap_of_responses_is_the_closed_form(first, second):
    one, two = first_order(*first), first_order(*second)
    plain, _ = nu_gap(one.response(_GRID), two.response(_GRID), _GRID)
    assert plain == pytest.approx(gapmetric(control.tf([first[0]], [1, first[1]]),
                                            control.tf([second[0]], [1, second[1]]))[1],
                                  rel=1e-4)
    shaped, _ = nu_gap(one.response(_GRID) * weight(_GRID),
                       two.response(_GRID) * weight(_GRID), _GRID)
    assert shaped == pytest.approx(shaped_first_order_nu_gap(first, second, GAIN), rel=1e-3)


def test_a_plant_of_opposite_sign_has_the_gap_of_gapmetric():
    # |G(0)| = 5: 1 + G2*·G1 = 1 − |G1|² crosses the origin, so the ν-gap is 1; at
    # |G(0)| = 0.5 it stays positive and the ν-gap is the chordal distance at DC, 0.8
    for b, expected in ((1.5, 1.0), (0.15, 0.8)):
        one, two = first_order(b, 0.3), first_order(-b, 0.3)
        assert nu_gap(one.response(_GRID), two.response(_GRID), _GRID)[0] == pytest.approx(
            expected, rel=1e-6)
        assert gapmetric(control.tf([b], [1, 0.3]), control.tf([-b], [1, 0.3]))[1] == \
            pytest.approx(expected, rel=1e-6)


def test_a_pair_that_winds_has_gap_one_though_it_starts_on_the_positive_axis():
    # G1 = 2/(s + 1), G2 = 2(s − 1)²/(s + 1)³: 1 + G2*·G1 is 5 at DC and winds once about
    # the origin, so δν = 1 while the chordal distance peaks at 0.955
    first = 2.0 / (1j * _GRID + 1.0)
    second = 2.0 * (1j * _GRID - 1.0) ** 2 / (1j * _GRID + 1.0) ** 3
    assert nu_gap(first, second, _GRID)[0] == 1.0
    assert gapmetric(control.tf([2.0], [1.0, 1.0]),
                     control.tf([2.0, -4.0, 2.0], [1.0, 3.0, 3.0, 1.0]))[1] == pytest.approx(1.0)


def test_the_design_is_held_against_each_models_region():
    from pm_muscle_ident.files.models_file import DiscreteEstimate, Model
    from pm_muscle_ident.reproduction.pipeline import loop_shaping_design
    from pm_muscle_sim.model import paper

    def model(name, b, a, gain_variance):
        pole = -math.exp(-a * TS)
        estimate = DiscreteEstimate(TS, (pole,), (b / a * (1.0 + pole),),
                                    ((1e-12, 0.0), (0.0, gain_variance)))
        return Model(name, 4.0, 5.0, Rational((b,), (1.0, a)), estimate=estimate)
    # the same plant twice, its discrete gain 0.00144 known to 1e-6 and to 4e-4: the
    # second's region, all stable, reaches beyond b_max though its estimate is the nominal
    models = [model('sure', 0.1439, 0.326, 1e-12), model('unsure', 0.1439, 0.326, 1.6e-7)]
    design = loop_shaping_design(models, control.tf(*paper.W1), nominal=0)
    sure, unsure = design.checks
    assert sure.inside and unsure.inside
    assert sure.worst_inside and sure.worst_shaped_gap < design.b_max
    assert unsure.worst_shaped_gap > design.b_max and not unsure.worst_inside
    assert unsure.worst_margin > 0.0         # the reduced controller still stabilizes it
    assert design.robust and design.robust_to_data is False
    plain = Model('plain', 4.0, 5.0, Rational((0.1439,), (1.0, 0.326)))
    unknown = loop_shaping_design([models[0], plain], control.tf(*paper.W1), nominal=0)
    assert unknown.checks[1].worst_inside is None and unknown.robust_to_data is None


def test_the_points_lie_on_the_region_and_inside_it():
    covariance = np.array([[4e-8, 1e-10], [1e-10, 1e-12]])
    estimate = first_order(0.15, 0.33, covariance)
    points = region_points(estimate, count=32)
    deviations = points - estimate.parameters
    distances = np.einsum('ij,jk,ik->i', deviations, np.linalg.inv(covariance), deviations)
    bound = scipy.stats.chi2.ppf(0.99, 2)
    assert distances.max() == pytest.approx(bound, rel=1e-9)
    assert sorted(set(np.round(distances / bound, 6))) == pytest.approx([1 / 9, 4 / 9, 1.0])


def test_no_plant_drawn_inside_the_region_is_further_than_its_worst():
    estimate = first_order(0.15, 0.33, np.array([[4e-8, 3e-11], [3e-11, 1e-12]]))
    nominal = first_order(0.1439, 0.326)
    worst = worst_nu_gap(estimate, nominal.response, weight)
    assert worst.gap > worst.estimate_gap
    rng = np.random.default_rng(0)
    bound = scipy.stats.chi2.ppf(0.99, 2)
    drawn = rng.multivariate_normal(estimate.parameters, estimate.covariance, 300)
    deviations = drawn - estimate.parameters
    inside = drawn[np.einsum('ij,jk,ik->i', deviations, np.linalg.inv(estimate.covariance),
                             deviations) <= bound]
    gaps = [nu_gap(estimate.response(_GRID, theta) * weight(_GRID),
                   nominal.response(_GRID) * weight(_GRID), _GRID)[0] for theta in inside]
    assert max(gaps) <= worst.gap * (1 + 1e-6)
    assert max(gaps) > worst.estimate_gap


def test_a_region_that_reaches_an_unstable_plant_has_gap_one():
    estimate = first_order(0.15, 0.01, np.diag([1e-7, 1e-12]))     # pole 0.9999 ± 0.0008
    worst = worst_nu_gap(estimate, first_order(0.15, 0.33).response, weight)
    assert worst.unstable and worst.gap == 1.0
    assert worst.estimate_gap < 1.0


def test_the_truth_is_within_the_worst_case_of_fits_of_it():
    # 20 seeded fits of a known first-order plant: the truth's gap to a nominal is bounded
    # by each fit's worst case (the truth lies in the 99 % region of nearly every one)
    b, a = 0.15, 0.33
    truth = first_order(b, a)
    nominal = first_order(0.13, 0.30)
    true_gap = nu_gap(truth.response(_GRID) * weight(_GRID),
                      nominal.response(_GRID) * weight(_GRID), _GRID)[0]
    bounded, widths = 0, []
    for seed in range(20):
        rng = np.random.default_rng(seed)
        u = prbs(4000, clock_period=50, levels=(0.0, 10.0), seed=1 + seed % 7)
        y = scipy.signal.lfilter([0.0, *truth.numerator], [1.0, *truth.denominator], u)
        y = y * 1.0 + rng.normal(0.0, 2e-3, u.size)
        fit = fit_pem(u, y, TS, structure='oe')
        worst = worst_nu_gap(Estimate.of_fit(fit), nominal.response, weight, count=32)
        bounded += true_gap <= worst.gap
        widths.append(worst.gap - worst.estimate_gap)
    assert bounded >= 19
    assert min(widths) > 0.0
