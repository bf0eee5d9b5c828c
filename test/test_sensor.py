"""The potentiometer: its seeded noise, its ADC, its parameters."""

import math

import numpy as np
import pytest

from pm_muscle_sim.model.sensor import Potentiometer, PotentiometerParameters


def test_potentiometer_noise_is_seeded_and_indexed():
    a = Potentiometer(PotentiometerParameters(seed=7))
    b = Potentiometer(PotentiometerParameters(seed=7))
    c = Potentiometer(PotentiometerParameters(seed=8))
    forward = [a.measure(0.02, k) for k in range(3000)]
    backward = [b.measure(0.02, k) for k in reversed(range(3000))][::-1]
    assert forward == backward
    assert forward != [c.measure(0.02, k) for k in range(3000)]
    errors = np.array(forward) - 0.02
    assert np.std(errors) == pytest.approx(0.05e-3, rel=0.1)
    assert abs(np.mean(errors)) < 0.01e-3


def test_potentiometer_quantizes_and_clips():
    sensor = Potentiometer(PotentiometerParameters(noise_stddev=0.0))
    lsb = 0.1 / 4096
    assert sensor.measure(0.0201, 0) / lsb == pytest.approx(round(0.0201 / lsb))
    assert sensor.measure(-0.01, 0) == 0.0
    assert sensor.measure(0.5, 0) == pytest.approx(4095 * lsb)
    exact = Potentiometer(PotentiometerParameters(noise_stddev=0.0, adc_bits=0))
    assert exact.measure(0.0201, 0) == 0.0201


@pytest.mark.parametrize('field, value', [
    ('noise_stddev', -1.0), ('noise_stddev', math.nan), ('adc_bits', 40), ('adc_bits', 1.5),
    ('adc_range', 0.0), ('seed', -1)])
def test_potentiometer_parameters_reject_bad_values(field, value):
    with pytest.raises(ValueError):
        PotentiometerParameters(**{field: value})
