"""The closed-loop core: the loop on the plant, eq. (15), settled windows."""

import math

import numpy as np
import pytest

from pm_muscle_control.core.closed_loop import rms_error, settled_mask, simulate_loop
from pm_muscle_control.core.laws import paper_hinf
from pm_muscle_control.core.reference import ReferenceGenerator
from pm_muscle_sim.model.plant import MusclePlant, PlantParameters

TS = 0.01


def test_rms_is_equation_15():
    r = np.array([1.0, 2.0, 3.0, 4.0])
    y = np.array([0.0, 1.5, 2.0, 5.0])
    # pairs (y_{i+1} - r_i): 0.5, 0.0, 2.0 over N - 1 = 3
    assert rms_error(r, y) == pytest.approx(math.sqrt((0.25 + 0.0 + 4.0) / 3))
    assert rms_error(r, y, [False, True, True]) == pytest.approx(math.sqrt(2.0))


def test_rms_rejects_bad_input():
    with pytest.raises(ValueError, match='same length'):
        rms_error([1.0, 2.0], [1.0])
    with pytest.raises(ValueError, match='keeps no sample'):
        rms_error([1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [False, False])
    with pytest.raises(ValueError, match='non-finite'):
        rms_error([1.0, math.nan, 3.0], [1.0, 2.0, 3.0])


def test_settled_mask_skips_the_time_after_each_jump():
    square = ReferenceGenerator('square', 0.005, 0.02, 2.0, 0.0)
    r = np.array([square(k * TS) for k in range(400)])
    mask = settled_mask(r, TS, 0.5)
    assert mask.size == 399
    # jumps at 0 (the start), 1, 2 and 3 s: each opens 50 unsettled pairs
    assert (~mask).sum() == 4 * 50
    assert not mask[:50].any() and mask[50:100].all() and not mask[100:150].any()


def test_settled_mask_of_a_sine_starts_after_the_settling_time():
    sine = ReferenceGenerator('sine', 0.005, 0.02, 10.0, 0.0)
    r = np.array([sine(k * TS) for k in range(2000)] + [math.nan])
    mask = settled_mask(r, TS, 3.0)
    assert not mask[:300].any() and mask[300:].all()


def test_simulate_is_the_lockstep_loop_on_the_plant():
    law = paper_hinf(TS)
    record = simulate_loop(law, lambda t: 0.01, 300, PlantParameters())
    plant = MusclePlant(PlantParameters())
    other = paper_hinf(TS)
    for k in range(300):
        assert record.contraction[k] == plant.state.contraction
        u = other.update(0.01, plant.state.contraction)
        assert record.voltage[k] == u
        plant.advance(u, TS)
