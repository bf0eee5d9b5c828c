"""Coefficient-array models and the inverse zero-order hold, against python-control."""

import control
import numpy as np
import pytest

from pm_muscle_control.core.rational import (NoZohEquivalent, Rational, StateSpaceMatrices,
                                             zoh_inverse)
from pm_muscle_control.core.robust import d2c


def _discrete(poles, gains, ts=0.01):
    """Return a stable discrete SISO model of the given poles, in observer form."""
    a = np.poly(poles)[1:]
    n = len(a)
    A = np.zeros((n, n))
    A[:, 0] = -a
    A[:-1, 1:] = np.eye(n - 1)
    return StateSpaceMatrices(A, np.reshape(gains, (n, 1)), np.eye(1, n), np.zeros((1, 1)), ts)


@pytest.mark.parametrize('poles, gains', [
    ([0.9966], [1.5e-5]),
    ([0.99, 0.95], [2e-4, -1.9e-4]),
    ([0.98, 0.9 + 0.05j, 0.9 - 0.05j], [1e-3, 2e-4, -5e-4]),
])
def test_the_zoh_inverse_and_the_transfer_function_are_python_controls(poles, gains):
    discrete = _discrete(poles, gains)
    ours = zoh_inverse(discrete).rational()
    theirs = control.tf(d2c(discrete.lti(), 'zoh'))
    assert ours == Rational.of(theirs)
    assert ours.numerator == tuple(np.trim_zeros(np.ravel(theirs.num[0][0]), 'f'))
    omega = np.logspace(-2, 2, 50)
    assert np.allclose(ours.response(omega), theirs(1j * omega), rtol=1e-12)
    # and the hold of the continuous model is the discrete one again
    again = control.c2d(ours.lti(), discrete.dt, 'zoh')
    assert np.allclose(again(np.exp(1j * omega * 0.01)), discrete.lti()(np.exp(1j * omega * 0.01)),
                       rtol=1e-9)


@pytest.mark.parametrize('poles, reason', [([-0.5], 'negative real pole'),
                                           ([1e-8], 'near z = 0')])
def test_a_pole_with_no_continuous_equivalent_is_refused(poles, reason):
    with pytest.raises(NoZohEquivalent, match=reason):
        zoh_inverse(_discrete(poles, [1.0]))


def test_products_and_scaling_are_python_controls():
    plant = Rational((0.1464,), (1.0, 0.3376))
    weight = Rational((49.86,), (1.0, 0.0))
    theirs = 100.0 * plant.lti() * weight.lti()
    assert plant.scaled(100.0).times(weight) == Rational.of(theirs)
    with pytest.raises(ValueError, match='sample times'):
        plant.times(Rational((1.0,), (1.0, -0.5), 0.01))


@pytest.mark.parametrize('numerator, denominator, dt, match', [
    ((1.0,), (0.0, 0.0), 0.0, 'non-zero denominator'),
    ((float('nan'),), (1.0, 1.0), 0.0, 'finite'),
    ((1.0,), (1.0, 1.0), -0.01, 'sample time'),
])
def test_a_bad_transfer_function_is_refused(numerator, denominator, dt, match):
    with pytest.raises(ValueError, match=match):
        Rational(numerator, denominator, dt)


def test_leading_zeros_are_trimmed_and_a_discrete_response_is_on_the_unit_circle():
    tf = Rational((0.0, 0.0, 2.0), (0.0, 1.0, -0.5), 0.1)
    assert (tf.numerator, tf.denominator, tf.order) == ((2.0,), (1.0, -0.5), 1)
    assert tf.response([0.0])[0] == pytest.approx(4.0)
    assert Rational.of(tf.lti()) == tf
