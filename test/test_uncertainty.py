"""The uncertainty of a fit in continuous time: σ by the delta method, sampled plants, bands."""

import dataclasses

import numpy as np
import pytest
import scipy.signal

from pm_muscle_control.core.rational import Rational
from pm_muscle_ident.core.fit import fit_pem
from pm_muscle_ident.core.prbs import prbs
from pm_muscle_ident.core.uncertainty import (BAND_LEVEL, continuous_std, frequency_band,
                                              sampled_models)

TS = 0.01


def fitted(order=1, noise=0.01, samples=6000):
    u = prbs(samples, clock_period=20, levels=(0.0, 1.0), seed=2)
    if order == 1:
        y = scipy.signal.lfilter([0.0, 0.0, 0.05], [1.0, -0.95], u)
    else:
        y = scipy.signal.lfilter([0.0, 0.0, 0.02, 0.015], [1.0, -1.5, 0.56], u)
    y = y + np.random.default_rng(1).normal(0.0, noise, samples)
    return fit_pem(u, y, TS, order=order, structure='oe', delay=2)


def coefficient_spread(result, count=4000):
    """Return the spread of the continuous coefficients of plants drawn from the fit."""
    models = sampled_models(result, count, seed=3)
    num = np.array([m.numerator for m in models])
    den = np.array([m.denominator for m in models])
    return num.std(axis=0), den.std(axis=0)


@pytest.mark.parametrize('order', [1, 2])
def test_the_continuous_sigma_is_the_spread_of_sampled_plants(order):
    # First order by the closed form, second by central differences: both linearize the
    # inverse zero-order hold, which sampling does not.
    result = fitted(order)
    num_std, den_std = continuous_std(result)
    num_spread, den_spread = coefficient_spread(result)
    scale = result.continuous.denominator[0]
    assert num_std.shape == (len(result.continuous.numerator),)
    assert den_std.shape == (len(result.continuous.denominator),)
    assert den_std[0] == 0.0                  # the monic leading coefficient is exact
    assert np.allclose(num_std / abs(scale), num_spread, rtol=0.06)
    assert np.allclose(den_std[1:] / abs(scale), den_spread[1:], rtol=0.06)


def test_sigma_scales_with_the_noise():
    quiet, noisy = continuous_std(fitted(noise=0.005)), continuous_std(fitted(noise=0.02))
    for low, high in zip(quiet, noisy):
        nonzero = low > 0
        assert np.allclose(high[nonzero] / low[nonzero], 4.0, rtol=0.1)


def test_the_band_holds_the_estimate_and_widens_with_the_uncertainty():
    omega = np.logspace(-2, 2, 40)
    result = fitted()
    band = frequency_band(result, omega, count=400)
    assert BAND_LEVEL == 0.99
    assert np.all(band.magnitude_low <= band.magnitude)
    assert np.all(band.magnitude <= band.magnitude_high)
    assert np.all(band.phase_low <= band.phase_deg + 1e-9)
    # The delay beyond the hold's sample lags the phase by ω·T at every frequency.
    response = np.asarray(result.continuous.response(omega)).ravel()
    plain = np.degrees(np.unwrap(np.angle(response)))
    assert np.allclose(plain - band.phase_deg, np.degrees(omega * result.delay_s))
    doubled = dataclasses.replace(result, covariance=4.0 * result.covariance)
    wide = frequency_band(doubled, omega, count=400)
    width = band.magnitude_high - band.magnitude_low
    assert np.allclose((wide.magnitude_high - wide.magnitude_low) / width, 2.0, rtol=0.25)


def test_a_fit_too_uncertain_to_draw_stable_plants_says_so():
    result = fitted()
    hopeless = dataclasses.replace(result, covariance=np.diag([100.0, 100.0]))
    with pytest.raises(ValueError, match='too large to draw a band'):
        sampled_models(hopeless, 100)
    assert isinstance(sampled_models(result, 5)[0], Rational)
