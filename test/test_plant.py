"""The plant core on the ideal model: equilibria, damping, end stop, integrator, parameters.

These test the paper's model and our valve, so they run on the ideal model (no rig effects);
the effects are tested in test_effects.py.
"""

import dataclasses
import itertools
import math

import numpy as np
import pytest

from helpers import hold
from pm_muscle_sim.model import effects as effects_module, muscle, plant as plant_model, units
from pm_muscle_sim.model import valve as valve_module
from pm_muscle_sim.model.effects import IDEAL
from pm_muscle_sim.model.plant import equilibrium_pressure, PlantState, static_contraction
from pm_muscle_sim.model.valve import ValveParameters


def PlantParameters(**fields):  # noqa: N802 - the core's class, on the ideal model
    """Return the core's PlantParameters of the ideal model."""
    return plant_model.PlantParameters(**{'effects': IDEAL, **fields})


def MusclePlant(params=None, **options):  # noqa: N802 - the core's class, on the ideal model
    """Return the core's plant on the ideal model."""
    return plant_model.MusclePlant(params or PlantParameters(), **options)


@pytest.mark.parametrize('load_kg', [1.0, 2.0, 4.0, 8.0])
@pytest.mark.parametrize('supply_bar', [3.0, 4.5, 5.0, 5.5])
def test_static_equilibrium_at_full_voltage(load_kg, supply_bar):
    params = PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(supply_bar))
    plant = MusclePlant(params)
    hold(plant, 10.0, 120.0)
    state = plant.state
    supply = params.supply_pressure
    expected = ((muscle.contractile_force(supply) - load_kg * units.STANDARD_GRAVITY)
                / muscle.stiffness(supply))
    # The regulator's fill opening and its pressure drop vanish together as the pressure
    # reaches the supply, so the last fraction of a percent is approached slowly; the
    # contraction, flat in p there, is already at its static value.
    assert state.pressure == pytest.approx(supply, rel=5e-3)
    assert state.contraction == pytest.approx(expected, rel=1e-3)


def test_vents_to_atmosphere_at_zero_voltage():
    plant = MusclePlant()
    hold(plant, 10.0, 30.0)
    pressures = []
    for _ in range(6):
        hold(plant, 0.0, 10.0)
        pressures.append(plant.state.pressure)
    assert all(b < a for a, b in zip(pressures, pressures[1:]))
    assert 0.0 < pressures[-1] < 0.02 * plant.params.supply_pressure
    assert plant.state.contraction == 0.0
    assert plant.state.velocity == 0.0


@pytest.mark.parametrize('voltage', [2.0, 5.0, 8.0])
def test_intermediate_voltage_settles_at_the_regulator_setpoint(voltage):
    params = PlantParameters()
    plant = MusclePlant(params)
    hold(plant, voltage, 60.0)
    state = plant.state
    p_eq = equilibrium_pressure(voltage, params)
    assert 0.0 < p_eq < params.supply_pressure
    assert state.pressure == pytest.approx(p_eq, rel=1e-4)
    assert state.contraction == pytest.approx(static_contraction(voltage, params), rel=1e-3)


def test_equilibrium_pressure_is_monotonic_in_voltage():
    params = PlantParameters()
    pressures = [equilibrium_pressure(u, params) for u in np.linspace(0.0, 10.0, 21)]
    assert pressures[0] == 0.0
    assert pressures[-1] == params.supply_pressure
    assert all(b > a for a, b in zip(pressures, pressures[1:]))


def test_damping_switches_with_the_sign_of_the_pressure_rate():
    plant = MusclePlant()
    plant.advance(10.0, 0.5)
    assert plant.state.inflating
    b_inflating = muscle.damping(plant.state.pressure, plant.state.inflating)
    plant.advance(0.0, 0.05)
    assert not plant.state.inflating
    assert muscle.damping(plant.state.pressure, plant.state.inflating) < b_inflating


def test_end_stop_holds_at_zero_under_any_load():
    # An 8 kg load with no pressure pulls the muscle against its end stop: never y < 0.
    plant = MusclePlant(PlantParameters(load_kg=8.0),
                        state=PlantState(contraction=0.02, velocity=-0.5, pressure=0.0))
    for _ in range(1000):
        state = plant.advance(0.0, 0.01)
        assert state.contraction >= 0.0
    assert state.contraction == 0.0 and state.velocity == 0.0


def test_end_stop_is_left_when_the_force_exceeds_the_load():
    plant = MusclePlant(PlantParameters(load_kg=8.0))
    hold(plant, 0.0, 1.0)
    assert plant.state.contraction == 0.0
    hold(plant, 10.0, 5.0)
    assert plant.state.contraction > 0.02


def prbs_voltage(seconds, seed=1, clock=0.5):
    rng = np.random.default_rng(seed)
    return 10.0 * rng.integers(0, 2, int(math.ceil(seconds / clock)))


def trajectory(internal_rate_hz, seconds=20.0, load_kg=2.0, clock=2.0):
    """Contraction every 10 ms under a PRBS that crosses the damping switch and end stop."""
    levels = prbs_voltage(seconds, clock=clock)
    plant = MusclePlant(PlantParameters(load_kg=load_kg), internal_rate_hz=internal_rate_hz)
    out = []
    for k in range(int(round(seconds / 0.01))):
        out.append(plant.advance(levels[int(k * 0.01 / clock)], 0.01).contraction)
    return np.array(out)


@pytest.mark.parametrize('load_kg', [1.0, 4.0])
def test_integrator_converges_when_the_step_is_halved(load_kg):
    coarse = trajectory(1000.0, load_kg=load_kg)
    fine = trajectory(2000.0, load_kg=load_kg)
    assert coarse.max() > 0.03 and coarse.min() == 0.0   # both the stroke and the end stop
    assert np.max(np.abs(coarse - fine)) < units.mm_to_m(0.01)


def test_integrator_is_stable_for_a_light_load():
    # At 0.1 kg the mechanical pole is at −B/M ≈ −5e4 rad/s, 50 times the step rate.
    plant = MusclePlant(PlantParameters(load_kg=0.1))
    for voltage in prbs_voltage(5.0):
        state = plant.advance(voltage, 0.5)
        values = (state.contraction, state.velocity, state.pressure)
        assert all(math.isfinite(x) for x in values)
        assert 0.0 <= state.contraction < 0.06


def test_advance_rejects_non_finite_input_and_keeps_the_state():
    plant = MusclePlant()
    plant.advance(10.0, 1.0)
    before = dataclasses.replace(plant.state)
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(ValueError):
            plant.advance(bad, 0.01)
    with pytest.raises(ValueError):
        plant.advance(5.0, 0.0)
    assert plant.state == before


def test_voltage_outside_the_range_saturates():
    high, top = MusclePlant(), MusclePlant()
    low, bottom = MusclePlant(), MusclePlant()
    for _ in range(100):
        high.advance(25.0, 0.01)
        top.advance(10.0, 0.01)
        low.advance(-3.0, 0.01)
        bottom.advance(0.0, 0.01)
    assert high.state == top.state
    assert low.state == bottom.state


@pytest.mark.parametrize('field, value', [
    ('load_kg', 0.0), ('load_kg', math.nan), ('load_kg', 100.0), ('load_kg', 'heavy'),
    ('supply_pressure', units.bar_to_pa(8.0)), ('supply_pressure', -1.0),
    ('supply_pressure', math.inf)])
def test_plant_parameters_reject_bad_values(field, value):
    with pytest.raises(ValueError):
        PlantParameters(**{field: value})


def _run_to_extremes(params):
    """Run 0.6 s of full fills and vents; return the states, or the plant's refusal."""
    try:
        plant = plant_model.MusclePlant(params)
    except ValueError as refusal:
        return str(refusal)
    states = []
    for k in range(60):
        state = plant.advance(10.0 if (k // 15) % 2 == 0 else 0.0, 0.01)
        states.append((state.contraction, state.velocity, state.pressure))
    return states


def _physical(states, params):
    supply = units.gauge_to_absolute(params.supply_pressure)
    return all(math.isfinite(y) and math.isfinite(v) and 0.0 <= y <= 0.1
               and 0.0 < units.gauge_to_absolute(p) <= 1.05 * supply for y, v, p in states)


@pytest.mark.parametrize('ranges, field', [(valve_module.RANGES, 'valve'),
                                           (effects_module.RANGES, 'effects')])
def test_every_corner_of_the_accepted_ranges_runs_physically_or_is_refused(ranges, field):
    # Every combination of each parameter's lowest and highest accepted value, at the
    # lightest load on the highest supply and the heaviest on the lowest: the plant either
    # refuses it with its reason or runs it with finite, physical states (0 to 100 mm,
    # pressures between vacuum and the supply, what compression adds aside).
    names = list(ranges)
    refused = 0
    for corner in itertools.product(*(ranges[name] for name in names)):
        values = {name: int(v) if name == 'friction_elements' else float(v)
                  for name, v in zip(names, corner)}
        part = (valve_module.ValveParameters(**values) if field == 'valve'
                else effects_module.RigEffects(**values))
        for load, bar in ((0.1, 7.0), (50.0, 1.0)):
            params = plant_model.PlantParameters(load_kg=load, supply_pressure=units.bar_to_pa(
                bar), **{field: part})
            outcome = _run_to_extremes(params)
            if isinstance(outcome, str):
                assert 'too fast to integrate' in outcome
                refused += 1
            else:
                assert _physical(outcome, params), (values, load, bar)
    assert refused < 2 ** len(names)       # the ranges are not all refusal


def test_a_fast_valve_is_integrated_in_finer_steps_to_the_same_trajectory():
    # The largest exhaust conductance: its pressure's time constant is well under the 1 ms
    # step, so the plant takes finer steps, and a finer rate still changes nothing.
    fast = ValveParameters(exhaust_conductance=valve_module.RANGES['exhaust_conductance'][1])
    params = PlantParameters(valve=fast)
    plant = MusclePlant(params)
    assert plant.integration_rate_hz == pytest.approx(
        1.0 / (plant_model.PRESSURE_STEP_FRACTION * plant_model.pressure_time_constant(params)))
    assert plant.integration_rate_hz > 10 * plant_model.MIN_INTERNAL_RATE_HZ
    finer = MusclePlant(params, internal_rate_hz=plant_model.MAX_INTEGRATION_RATE_HZ)
    for voltage in (10.0, 0.0, 6.0):
        ours, reference = hold(plant, voltage, 3.0), hold(finer, voltage, 3.0)
        assert np.max(np.abs(ours - reference)) < 2e-5
        assert plant.state.pressure == pytest.approx(finer.state.pressure, abs=50.0)
    assert plant_model.integration_rate_hz(PlantParameters()) == 1000.0   # the default's


def test_a_valve_too_fast_to_integrate_is_refused_saying_why():
    corner = ValveParameters(fill_conductance=1e-7, exhaust_conductance=1e-7, dead_volume=1e-6,
                             proportional_band=1e3)
    with pytest.raises(ValueError, match='too fast to integrate .* a larger dead_volume'):
        MusclePlant(PlantParameters(valve=corner))
