"""The ARMAX and OE fits beside SIPPY's (``sippy-unipi``) on the same records.

A first-order plant with three samples of delay, y = 0.05·q⁻³/(1 − 0.95·q⁻¹)·u + v, 42 s at
100 Hz, starting at rest: ARMAX noise v = C/A·e for the ARMAX fits, white for the OE fits.
SIPPY sees the estimation part of the record (the first 70 %, which ours fits) with its mean
removed, as ours; its delay θ is nk − 1.  The estimates are compared in units of our
reported σ: a peer that minimizes the same loss must land well inside it.
"""

import warnings

import numpy as np
import pytest
import scipy.signal

from pm_muscle_ident.core.fit import first_order_coefficients, fit_pem
from pm_muscle_ident.core.prbs import prbs

TS = 0.01
F, B, DELAY = -0.95, 0.05, 3
SAMPLES = 6000


def record(seed, noise):
    rng = np.random.default_rng(seed)
    u = prbs(SAMPLES, clock_period=20, levels=(0.0, 1.0), seed=2)
    e = rng.normal(0.0, 0.01, SAMPLES)
    v = scipy.signal.lfilter([1.0, -0.5], [1.0, F], e) if noise == 'armax' else e
    return u, scipy.signal.lfilter([0.0] * DELAY + [B], [1.0, F], u) + v


def sippy_fit(structure, u, y, method='ILLS'):
    """Return SIPPY's discrete (f or a, b) of a first-order fit of ``structure``."""
    from sippy_unipi import system_identification
    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        if structure == 'armax':
            model = system_identification(y, u, 'ARMAX', tsample=TS, centering='MeanVal',
                                          ARMAX_orders=[1, 1, 1, DELAY - 1],
                                          ARMAX_mod=method)
        else:
            model = system_identification(y, u, 'OE', tsample=TS, centering='MeanVal',
                                          OE_orders=[1, 1, DELAY - 1])
    # b·z⁻³/(1 + a·z⁻¹) = b/(z³ + a·z²)
    num = np.trim_zeros(np.ravel(model.G.num[0][0]), 'f')
    den = np.ravel(model.G.den[0][0])
    return np.array([den[1] / den[0], num[0] / den[0]])


@pytest.mark.parametrize('structure, method, within', [
    ('armax', 'OPT', 0.05),     # the same prediction-error minimum, by casadi's IPOPT
    ('armax', 'ILLS', 1.0),     # iterated linear least squares: near it, not at it
    ('oe', 'OE', 1.0)])
@pytest.mark.parametrize('seed', [0, 1])
def test_the_fit_agrees_with_sippy(structure, method, within, seed):
    u, y = record(seed, structure)
    ours = fit_pem(u, y, TS, structure=structure, delay=DELAY)
    split = round(0.7 * SAMPLES)
    theirs = sippy_fit(structure, u[:split], y[:split], method)
    sigma = np.sqrt(np.diag(ours.covariance))
    assert np.all(np.abs(theirs - ours.plant_parameters) <= within * sigma), \
        (theirs - ours.plant_parameters) / sigma
    # And in continuous time, which the models file holds: within 1 %.
    b, a = first_order_coefficients(ours.continuous)
    pole = -np.log(-theirs[0]) / TS
    assert a == pytest.approx(pole, rel=0.01)
    assert b == pytest.approx(theirs[1] * pole / (1.0 + theirs[0]), rel=0.01)
