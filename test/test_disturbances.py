"""External disturbances on the plant core: the force input, schedules, and the responses."""

import math

import numpy as np
import pytest

from helpers import hold
from pm_muscle_control.core.closed_loop import disturbance_responses, simulate_loop
from pm_muscle_control.core.laws import make_law
from pm_muscle_sim.model import disturbances, effects, muscle, plant, units
from pm_muscle_sim.model.disturbances import Change, Disturbance


def ideal(load_kg=4.0, supply_bar=5.0):
    return plant.PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(supply_bar),
                                 effects=effects.IDEAL)


@pytest.mark.parametrize('force', [10.0, 20.0, 60.0, -20.0])
@pytest.mark.parametrize('voltage', [5.0, 8.0])
def test_the_static_deflection_under_a_force_is_f_over_k(force, voltage):
    # Friction and noise off (the ideal model, the true contraction): the deflection a
    # force adds is F/K at the pressure the regulator holds.
    params = ideal()
    model = plant.MusclePlant(params)
    hold(model, voltage, 60.0)
    before, pressure = model.state.contraction, model.state.pressure
    model.external_force = force
    hold(model, voltage, 60.0)
    deflection = before - model.state.contraction
    assert model.state.pressure == pytest.approx(pressure, rel=1e-3)
    assert deflection == pytest.approx(force / muscle.stiffness(pressure), rel=0.02)
    assert model.state.contraction == pytest.approx(
        plant.static_contraction(voltage, params, force), rel=1e-3)


def test_a_force_is_a_weight_without_its_mass_and_a_bad_one_is_refused():
    heavier = plant.MusclePlant(ideal(load_kg=6.0))
    pulled = plant.MusclePlant(ideal(load_kg=4.0))
    pulled.external_force = 2.0 * units.STANDARD_GRAVITY
    for model in (heavier, pulled):
        hold(model, 6.0, 60.0)
    assert pulled.state.contraction == pytest.approx(heavier.state.contraction, rel=1e-6)
    for bad in (math.nan, math.inf, 'x', True):
        with pytest.raises((ValueError, TypeError)):
            pulled.external_force = bad
    assert pulled.external_force == pytest.approx(2.0 * units.STANDARD_GRAVITY)
    # The force survives a change of the parameters (a load step keeps it).
    pulled.params = ideal(load_kg=2.0)
    assert pulled.external_force == pytest.approx(2.0 * units.STANDARD_GRAVITY)


def test_a_load_step_inside_a_pulse_is_its_own_change():
    schedule = [Disturbance(5.0, force_n=20.0, duration_s=5.0), Disturbance(7.0, load_kg=6.0)]
    disturbances.check_schedule(schedule, 30.0, 0.01, 'runs[0].disturbances')
    assert [c.period for c in disturbances.changes(schedule, 0.01)] == [500, 700, 1000]


def test_a_pulse_becomes_two_changes_that_restore_the_force():
    schedule = [Disturbance(5.0, force_n=20.0), Disturbance(10.0, force_n=-5.0,
                                                            duration_s=2.5),
                Disturbance(20.0, load_kg=6.0)]
    disturbances.check_schedule(schedule, 30.0, 0.01, 'runs[0].disturbances')
    assert disturbances.changes(schedule, 0.01) == (
        Change(500, 20.0, None, 'force 20 N'), Change(1000, -5.0, None, 'force -5 N'),
        Change(1250, 20.0, None, 'force back to 20 N'), Change(2000, None, 6.0, 'load 6 kg'))


@pytest.mark.parametrize('schedule, message', [
    ([Disturbance(0.0, force_n=20.0)], 'inside the run'),
    ([Disturbance(30.0, force_n=20.0)], 'inside the run'),
    ([Disturbance(25.0, force_n=20.0, duration_s=5.0)], 'end before the run'),
    ([Disturbance(10.0, load_kg=6.0), Disturbance(5.0, force_n=2.0)], 'time order'),
    ([Disturbance(10.0, load_kg=6.0), Disturbance(10.001, force_n=2.0)], 'one per period'),
    ([Disturbance(5.0, force_n=2.0, duration_s=5.0), Disturbance(8.0, force_n=3.0)],
     'previous force pulse'),
    ([Disturbance(5.0, force_n=2.0, duration_s=5.0), Disturbance(10.0, load_kg=6.0)],
     'one change a period'),
])
def test_schedules_that_do_not_fit_the_run_are_refused(schedule, message):
    with pytest.raises(ValueError, match=message):
        disturbances.check_schedule(schedule, 30.0, 0.01, 'runs[0].disturbances')


@pytest.mark.parametrize('entry, message', [
    ([1, 2], 'must be a mapping'),
    ({'force_n': 2.0}, 'missing at_s'),
    ({'at_s': 1.0}, 'exactly one'),
    ({'at_s': 1.0, 'force_n': 2.0, 'load_kg': 3.0}, 'exactly one'),
    ({'at_s': 1.0, 'load_kg': 3.0, 'duration_s': 1.0}, 'force pulse'),
    ({'at_s': 1.0, 'force': 3.0}, 'unknown key'),
    ({'at_s': 1.0, 'force_n': 501.0}, 'force_n must be a number in'),
    ({'at_s': 1.0, 'force_n': float('nan')}, 'force_n'),
    ({'at_s': 1.0, 'force_n': 2.0, 'duration_s': 0.0}, 'duration_s must be positive'),
    ({'at_s': -1.0, 'force_n': 2.0}, 'at_s'),
    ({'at_s': 1.0, 'load_kg': 80.0}, 'load_kg'),
    ({'at_s': '1', 'load_kg': 8.0}, 'at_s'),
])
def test_bad_entries_are_refused_saying_which(entry, message):
    with pytest.raises(ValueError, match=message):
        disturbances.parse_disturbance(entry, 'runs[0].disturbances[0]')


def test_a_held_loop_answers_a_force_and_a_load_step_and_the_responses_measure_it():
    ts, samples = 0.01, 4000
    schedule = [Disturbance(10.0, force_n=20.0, duration_s=10.0), Disturbance(30.0, load_kg=6.0)]
    changes = disturbances.changes(schedule, ts)
    record = simulate_loop(make_law('hinf', ts), lambda t: 0.02, samples, ideal(), ts,
                           changes=changes)
    undisturbed = simulate_loop(make_law('hinf', ts), lambda t: 0.02, samples, ideal(), ts)
    # Identical until the force acts at the start of period 1000: sample 1000 is the last
    # unmoved one.
    assert np.array_equal(record.contraction[:1001], undisturbed.contraction[:1001])
    assert record.contraction[1001] != undisturbed.contraction[1001]
    events = [(c.label, c.period * ts) for c in changes]
    responses = disturbance_responses(record.time, record.reference, record.contraction,
                                      events)
    assert [r.label for r in responses] == ['force 20 N', 'force released', 'load 6 kg']
    force, release, load = responses
    # The force pulls the muscle down (less contraction), its release up: both recovered.
    assert record.contraction[1001:1100].min() < 0.02 - 0.5 * force.peak_deviation
    assert units.mm_to_m(0.5) < force.peak_deviation < units.mm_to_m(20.0)
    for response in responses:
        assert 0.0 < response.recovery_s < 10.0
        assert response.iae > 0.0
    error = np.abs(record.contraction - record.reference)
    assert force.peak_deviation == pytest.approx(error[1001:2001].max())
    assert force.iae == pytest.approx(error[1001:2001].sum() * ts)
    assert force.window_s == pytest.approx(10.0)
    last_outside = np.flatnonzero(error[1001:2001] >= units.mm_to_m(0.5))[-1]
    assert force.recovery_s == pytest.approx((last_outside + 2) * ts)
    assert load.window_s == pytest.approx((samples - 1 - 3000) * ts)


def test_a_response_that_never_recovers_is_nan_and_one_that_never_leaves_is_zero():
    t = np.arange(100) * 0.01
    r = np.zeros(100)
    y = np.where(t > 0.5, 0.01, 0.0)
    never, = disturbance_responses(t, r, y, [('force', 0.5)])
    assert math.isnan(never.recovery_s)
    calm, = disturbance_responses(t, r, np.zeros(100), [('force', 0.5)])
    assert calm.recovery_s == 0.0 and calm.peak_deviation == 0.0
    with pytest.raises(ValueError, match='time order'):
        disturbance_responses(t, r, y, [('a', 0.6), ('b', 0.2)])
