"""The χ² tail and quantile in plain Python against scipy.stats.chi2."""

import math

from hypothesis import given, seed, settings, strategies as st
import pytest
import scipy.stats

from pm_muscle_ident.core.chi2 import chi2_ppf, chi2_sf

RELATIVE = 1e-12
"""The agreement asked of each value, relative: the tests' p-values and regions need far less."""
DOF = st.integers(1, 200)


@seed(20261221)
@settings(max_examples=400, deadline=None)
@given(st.floats(1e-8, 3000.0), DOF)
def test_the_tail_is_scipys_far_into_the_tail(x, dof):
    expected = float(scipy.stats.chi2.sf(x, dof))
    got = chi2_sf(x, dof)
    if expected < 1e-300:
        assert got < 1e-290
    else:
        assert got == pytest.approx(expected, rel=RELATIVE)


@seed(20261221)
@settings(max_examples=400, deadline=None)
@given(st.one_of(st.floats(1e-300, 0.5), st.floats(0.5, 1.0, exclude_max=True)), DOF)
def test_the_quantile_is_scipys_and_inverts_the_tail(probability, dof):
    expected = float(scipy.stats.chi2.ppf(probability, dof))
    got = chi2_ppf(probability, dof)
    if expected < 1e-300:
        assert got < 1e-290
        return
    assert got == pytest.approx(expected, rel=RELATIVE)
    if 1e-300 < 1.0 - probability:
        assert chi2_sf(got, dof) == pytest.approx(1.0 - probability, rel=1e-9)


@pytest.mark.parametrize('x, dof', [(0.0, 1), (3.2, 25), (40.0, 25), (1e3, 3), (0.5, 2),
                                    (1170.0, 25), (600.0, 51)])
def test_the_values_the_residual_tests_use_are_scipys(x, dof):
    assert chi2_sf(x, dof) == pytest.approx(float(scipy.stats.chi2.sf(x, dof)), rel=RELATIVE)


@pytest.mark.parametrize('probability, dof', [(0.99, 1), (0.99, 2), (0.99, 4), (0.5, 7),
                                              (0.99, 60)])
def test_the_quantiles_the_regions_use_are_scipys(probability, dof):
    assert chi2_ppf(probability, dof) == pytest.approx(
        float(scipy.stats.chi2.ppf(probability, dof)), rel=RELATIVE)


def test_the_edges():
    assert chi2_sf(-1.0, 3) == 1.0 and chi2_sf(math.inf, 3) == 0.0
    assert math.isnan(chi2_sf(math.nan, 3))
    assert chi2_sf(1e6, 1) == 0.0
    assert chi2_ppf(1e-300, 1) == 0.0


@pytest.mark.parametrize('dof', [0, -2, 2.5, 3.0, True, 'three'])
def test_a_degree_of_freedom_that_is_not_whole_and_positive_is_refused(dof):
    with pytest.raises(ValueError, match='whole number of degrees of freedom'):
        chi2_sf(1.0, dof)
    with pytest.raises(ValueError, match='whole number of degrees of freedom'):
        chi2_ppf(0.5, dof)


@pytest.mark.parametrize('probability', [0.0, 1.0, -0.1, math.nan])
def test_a_quantile_needs_a_probability_inside_zero_to_one(probability):
    with pytest.raises(ValueError, match='probability'):
        chi2_ppf(probability, 2)
