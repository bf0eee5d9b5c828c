"""The reference generator's waveforms."""

import math

import pytest

from pm_muscle_control.core.reference import ReferenceGenerator


def test_reference_waveforms():
    step = ReferenceGenerator('step', 0.01, 0.002, 10.0, 1.0)
    assert [step(t) for t in (0.0, 0.99, 1.0, 50.0)] == [0.002, 0.002, 0.012, 0.012]
    square = ReferenceGenerator('square', 0.005, 0.02, 20.0, 2.0)
    assert [square(t) for t in (0.0, 2.0, 11.9, 12.0, 21.9, 22.0)] == pytest.approx(
        [0.02, 0.025, 0.025, 0.015, 0.015, 0.025])
    sine = ReferenceGenerator('sine', 0.005, 0.02, 20.0, 0.0)
    assert [sine(t) for t in (0.0, 5.0, 10.0, 15.0, 2.5)] == pytest.approx(
        [0.02, 0.025, 0.02, 0.015, 0.02 + 0.005 * math.sin(math.pi / 4)], abs=1e-12)
