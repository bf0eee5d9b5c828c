"""The rig's effects in the plant core: each switchable, each doing what its model says."""

import dataclasses
import itertools
import math
import threading

import numpy as np
import pytest

from helpers import hold
from pm_muscle_sim.model import effects, muscle, units, valve
from pm_muscle_sim.model.plant import (MAX_LOAD_KG, MAX_SUPPLY_PRESSURE, MIN_LOAD_KG,
                                       MIN_SUPPLY_PRESSURE, MusclePlant, PlantParameters)
from pm_muscle_sim.model.valve import pressure_setpoint, ValveParameters

TS = 0.01


def plant_with(load_kg=4.0, supply_bar=5.0, **sizes):
    """Return a plant with only the effects named in ``sizes`` switched on."""
    rig = dataclasses.replace(effects.IDEAL, **sizes)
    return MusclePlant(PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(
        supply_bar), effects=rig))


def test_ideal_model_is_the_plant_before_the_effects_bit_for_bit():
    # Final states of 3 s of random commands: `model: ideal` keeps the plant exactly as
    # recorded when the air's expansion became implicit in the pressure step, and within
    # 1e-4 of the plant before the effects were added (commit 07dcccf), whose explicit step
    # is the same to first order.
    before_the_effects = {
        (2.0, 4.5): (0.012817311049646667, 0.004155088213155068, 49890.895793007236,
                     2.2934766584970445),
        (8.0, 5.5): (0.008670025043365172, 0.004863241209191017, 64887.21989762527,
                     1.3901958622431556),
        (4.0, 3.0): (0.0070452163172293174, 0.007061721430089805, 38675.17558843863,
                     1.1087571253198758),
    }
    recorded = {
        (2.0, 4.5): (0.012817306861607432, 0.004154927347678122, 49890.76537852004,
                     2.2934467334493935),
        (8.0, 5.5): (0.008670162408677474, 0.004862966554500222, 64887.555918533326,
                     1.3902022345548137),
        (4.0, 3.0): (0.007045263183600003, 0.007061442004232218, 38675.272444739705,
                     1.1087562156036497),
    }
    for key, expected in recorded.items():
        assert expected == pytest.approx(before_the_effects[key], rel=1e-4)
    voltages = np.random.default_rng(7).uniform(0, 10, 300)
    for (load, bar), expected in recorded.items():
        plant = MusclePlant(PlantParameters(load_kg=load, supply_pressure=units.bar_to_pa(bar),
                                            effects=effects.IDEAL))
        contractions = []
        for voltage in voltages:
            plant.advance(float(voltage), TS)
            contractions.append(plant.state.contraction)
        state, total = plant.state, float(np.sum(contractions))
        assert (state.contraction, state.velocity, state.pressure, total) == expected


@pytest.mark.parametrize('name, size', [
    ('friction_force', 5.0), ('friction_per_pressure', 2e-5), ('valve_dead_band', 5e3),
    ('valve_hysteresis', 0.3), ('supply_droop', 5e4), ('transport_delay', 0.005)])
def test_each_effect_switches_on_alone_and_changes_the_response(name, size):
    commands = np.repeat([6.0, 3.0, 8.0, 5.0], 150)
    ideal, one = plant_with(), plant_with(**{name: size})
    assert not one.params.effects.is_ideal and ideal.params.effects.is_ideal
    y_ideal = [ideal.advance(float(u), TS).contraction for u in commands]
    y_one = [one.advance(float(u), TS).contraction for u in commands]
    assert np.max(np.abs(np.subtract(y_one, y_ideal))) > 1e-5


@pytest.mark.parametrize('field, value', [
    ('friction_force', -1.0), ('friction_per_pressure', math.nan), ('friction_presliding', 0.0),
    ('friction_elements', 0), ('friction_elements', 2.5), ('friction_sliding_ratio', 0.0),
    ('friction_sliding_ratio', 1.5), ('valve_dead_band', -1.0), ('valve_hysteresis', math.inf),
    ('supply_droop', -5.0), ('transport_delay', 0.5), ('transport_delay', True)])
def test_effects_reject_bad_values(field, value):
    with pytest.raises(ValueError, match=field):
        effects.RigEffects(**{field: value})


def test_plant_parameters_refuse_an_effects_of_another_type():
    with pytest.raises(TypeError, match='effects'):
        PlantParameters(effects={'friction_force': 1.0})


def _hysteresis_width(voltage, ramp_s=0.0, **sizes):
    """Return the static loop width [m] at ``voltage``: from above less from below.

    Each branch approaches ``voltage`` from 3 V below or above (over ``ramp_s``, 0 for a
    step) and holds it until the pressure has settled.
    """
    contractions = []
    for start in (voltage + 3.0, voltage - 3.0):
        plant = plant_with(**sizes)
        hold(plant, start, 30.0)
        for u in np.linspace(start, voltage, max(1, int(round(ramp_s / TS)))):
            plant.advance(float(u), TS)
        hold(plant, voltage, 60.0)
        contractions.append(plant.state.contraction)
    return contractions[0] - contractions[1]


def _breakaway_width(voltage, force, per_pressure, ratio=1.0):
    """Return the predicted width 2·r·F(p)/K(p) [m] at the setpoint of ``voltage``."""
    p = pressure_setpoint(voltage, units.bar_to_pa(5.0), ValveParameters())
    return 2 * ratio * (force + per_pressure * p) / muscle.stiffness(p)


def test_friction_makes_a_rate_independent_hysteresis_of_the_predicted_width():
    sizes = {'friction_force': 10.0, 'friction_per_pressure': 5e-5,
             'friction_sliding_ratio': 1.0}
    predicted = _breakaway_width(5.5, 10.0, 5e-5)
    stepped = _hysteresis_width(5.5, **sizes)
    assert stepped == pytest.approx(predicted, rel=0.02)
    # Rate-independent: a slow ramp to the same point leaves the same width.
    assert _hysteresis_width(5.5, ramp_s=40.0, **sizes) == pytest.approx(stepped, rel=0.02)
    assert abs(_hysteresis_width(5.5)) < 1e-6


def test_friction_grows_with_pressure():
    sizes = {'friction_per_pressure': 5e-5, 'friction_force': 0.0,
             'friction_sliding_ratio': 1.0}
    for voltage in (4.5, 7.5):
        assert _hysteresis_width(voltage, **sizes) == pytest.approx(
            _breakaway_width(voltage, 0.0, 5e-5), rel=0.02)
    low, high = (_hysteresis_width(v, **sizes) * muscle.stiffness(pressure_setpoint(
        v, units.bar_to_pa(5.0), ValveParameters())) for v in (4.5, 7.5))
    assert high > 2.0 * low      # the force width follows the pressure: (7.5/4.5)² = 2.8


def test_the_stribeck_drop_makes_the_muscle_slide_at_its_fraction():
    sizes = {'friction_force': 10.0, 'friction_per_pressure': 5e-5}
    assert _hysteresis_width(5.5, friction_sliding_ratio=0.5, **sizes) == pytest.approx(
        _breakaway_width(5.5, 10.0, 5e-5, ratio=0.5), rel=0.02)


def test_friction_holds_the_muscle_until_the_force_exceeds_the_breakaway():
    # After a reversal a small pressure rise must first undo the sliding friction and then
    # overcome the breakaway: the muscle hardly moves (pre-sliding), where without friction
    # it follows.
    sizes = {'friction_force': 20.0, 'friction_per_pressure': 5e-5, 'friction_sliding_ratio': 0.5}
    plain, rubbing = plant_with(), plant_with(**sizes)
    for plant in (plain, rubbing):
        hold(plant, 8.0, 30.0)
        hold(plant, 6.0, 40.0)
    before = plain.state.contraction, rubbing.state.contraction
    for plant in (plain, rubbing):
        hold(plant, 6.1, 40.0)
    moved_plain = plain.state.contraction - before[0]
    moved_rubbing = rubbing.state.contraction - before[1]
    assert moved_plain > 0.3e-3
    assert abs(moved_rubbing) < 0.25 * moved_plain


def test_valve_dead_band_stops_the_pressure_short_of_the_setpoint():
    dead_band = 1.0e4
    plant = plant_with(valve_dead_band=dead_band)
    hold(plant, 7.0, 60.0)
    setpoint = pressure_setpoint(7.0, units.bar_to_pa(5.0), ValveParameters())
    assert setpoint - 1.05 * dead_band < plant.state.pressure < setpoint - 0.9 * dead_band
    hold(plant, 5.0, 60.0)   # from above: it stops above the lower setpoint
    setpoint = pressure_setpoint(5.0, units.bar_to_pa(5.0), ValveParameters())
    assert setpoint + 0.9 * dead_band < plant.state.pressure < setpoint + 1.05 * dead_band


def test_valve_hysteresis_is_a_play_on_the_command():
    width = 0.4
    from_below, from_above = plant_with(valve_hysteresis=width), plant_with(
        valve_hysteresis=width)
    hold(from_below, 5.0, 60.0)
    hold(from_above, 8.0, 30.0)
    hold(from_above, 5.0, 60.0)
    supply = units.bar_to_pa(5.0)
    assert from_below.state.valve_input == pytest.approx(5.0 - width / 2)
    assert from_above.state.valve_input == pytest.approx(5.0 + width / 2)
    assert from_below.state.pressure == pytest.approx(
        pressure_setpoint(5.0 - width / 2, supply, ValveParameters()), rel=0.01)
    assert from_above.state.pressure == pytest.approx(
        pressure_setpoint(5.0 + width / 2, supply, ValveParameters()), rel=0.01)


def test_supply_droop_slows_the_filling_not_the_end_point():
    plain, drooping = plant_with(), plant_with(supply_droop=1.0e5)
    early_plain, early_drooping = hold(plain, 10.0, 0.5), hold(drooping, 10.0, 0.5)
    assert drooping.state.pressure < 0.97 * plain.state.pressure
    assert early_drooping[-1] < early_plain[-1]
    hold(plain, 10.0, 120.0)
    hold(drooping, 10.0, 120.0)
    assert drooping.state.pressure == pytest.approx(plain.state.pressure, rel=5e-3)
    assert drooping.state.supply_drop < 0.01 * 1.0e5


def test_a_delay_of_one_period_shifts_the_response_by_one_period():
    commands = np.repeat([6.0, 2.0, 9.0, 4.0], 100)
    prompt, delayed = plant_with(), plant_with(transport_delay=TS)
    y_prompt = [prompt.advance(float(u), TS).contraction for u in commands]
    y_delayed = [delayed.advance(float(u), TS).contraction for u in commands]
    # The delayed plant sees 0 V (its initial command) in the first period, then each command
    # one period late.
    shifted = plant_with()
    shifted.advance(0.0, TS)
    y_shifted = [shifted.advance(float(u), TS).contraction for u in commands[:-1]]
    assert np.array_equal(y_delayed[1:], y_shifted)
    assert y_delayed[0] == 0.0 and y_prompt[-1] != y_delayed[-1]


def test_a_fractional_delay_holds_the_previous_command_for_its_steps():
    plant = plant_with(transport_delay=0.004)
    plant.advance(10.0, TS)
    assert plant.state.valve_command == 10.0 and not plant.state.in_transit
    reference = plant_with()
    reference.advance(0.0, 0.004)
    reference.advance(10.0, 0.006)
    assert plant.state.pressure == pytest.approx(reference.state.pressure, rel=1e-12)


@pytest.mark.parametrize('delay_s, held_s', [(0.0045, 0.005), (0.0005, 0.001), (0.0024, 0.002),
                                             (0.0026, 0.003), (0.0095, 0.01)])
def test_a_delay_of_a_fraction_of_a_step_acts_from_the_nearest_step_and_ends(delay_s, held_s):
    # At 1 kHz: a tie (x.5 steps) goes to the later step; a delay of 4.5 steps once never
    # ended (the loop took chunks of zero steps).  Run with a deadline: a hang is a failure.
    outcome = []

    def run():
        plant = plant_with(transport_delay=delay_s)
        plant.advance(10.0, TS)
        outcome.append(plant.state)
    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    worker.join(timeout=10.0)
    assert outcome, f'a delay of {delay_s} s never ended'
    reference = plant_with()
    reference.advance(0.0, held_s)
    if held_s < TS:
        reference.advance(10.0, TS - held_s)
    assert outcome[0].pressure == pytest.approx(reference.state.pressure, rel=1e-12)
    if held_s < TS:
        assert outcome[0].valve_command == 10.0 and not outcome[0].in_transit


def test_the_supply_droop_at_full_fill_flow_is_its_size():
    # From deflated at 10 V the fill orifice is fully open and choked: the flow is the
    # orifice's largest at this supply, and the inlet drops by exactly the droop.
    plant = plant_with(supply_droop=1.0e5)
    plant.advance(10.0, 0.001)                   # one integration step
    assert plant.state.supply_drop == pytest.approx(1.0e5, rel=1e-12)


def test_realistic_model_converges_when_the_step_is_halved():
    commands = np.repeat([7.0, 4.0, 9.0, 2.0, 6.0], 200)
    final = {}
    for rate in (1000.0, 2000.0):
        plant = MusclePlant(PlantParameters(effects=effects.REALISTIC), internal_rate_hz=rate)
        final[rate] = [plant.advance(float(u), TS).contraction for u in commands]
    assert np.max(np.abs(np.subtract(final[1000.0], final[2000.0]))) < 0.1e-3


def test_reset_clears_the_effects_state():
    plant = MusclePlant(PlantParameters(effects=effects.REALISTIC))
    hold(plant, 8.0, 5.0)
    plant.advance(3.0, TS)
    plant.reset()
    fresh = MusclePlant(PlantParameters(effects=effects.REALISTIC))
    assert plant.state == fresh.state
    assert hold(plant, 6.0, 3.0) == pytest.approx(hold(fresh, 6.0, 3.0), abs=0)


def _corner_plant(settings):
    """Return the realistic PlantParameters with ``settings`` [(group, name, value)]."""
    grouped = {'valve': {}, 'effects': {}, 'plant': {}}
    for group, name, value in settings:
        grouped[group][name] = int(value) if name == 'friction_elements' else value
    return PlantParameters(valve=dataclasses.replace(valve.ValveParameters(),
                                                     **grouped['valve']),
                           effects=dataclasses.replace(effects.REALISTIC,
                                                       **grouped['effects']),
                           **grouped['plant'])


def _pressures_are_physical(settings):
    """Integrate 3 s each of fill, vent, fill and half; return None, or what went wrong.

    Physical: finite, above half an atmosphere absolute (the muscle contracts, and so draws
    its volume out, only while its pressure pulls: a gauge pressure far below 0 is the
    integrator's, not the air's), and at most the supply plus the valve's dead band and
    proportional band (within them the regulator has not fully opened its exhaust, and a
    muscle that extends compresses the air).  A combination the core refuses, with its
    reason, passes too.
    """
    try:
        params = _corner_plant(settings)
        core = MusclePlant(params)
    except ValueError as error:
        assert str(error), settings
        return None
    ceiling = (units.gauge_to_absolute(params.supply_pressure)
               + params.effects.valve_dead_band + params.valve.proportional_band)
    for voltage in [10.0] * 300 + [0.0] * 300 + [10.0] * 300 + [5.0] * 300:
        core.advance(voltage, 0.01)
        state = core.state
        absolute = state.pressure + units.ATMOSPHERIC_PRESSURE
        if not (math.isfinite(state.contraction) and math.isfinite(state.velocity)
                and 0.5 * units.ATMOSPHERIC_PRESSURE < absolute <= ceiling):
            return f'{absolute:.6g} Pa absolute (ceiling {ceiling:.6g} Pa)'
    return None


def test_every_corner_of_every_range_integrates_to_physical_pressures():
    # One parameter at a time and in pairs, at each end of its accepted range: the core either
    # refuses the combination with its reason or integrates it to physical pressures.  (The
    # air's expansion was explicit in the pressure step: a millilitre of dead volume growing
    # 50 ml a millimetre took the pressure to 9.9 kPa absolute with the fill open.)
    ranges = ([('valve', name, bounds) for name, bounds in valve.RANGES.items()]
              + [('effects', name, bounds) for name, bounds in effects.RANGES.items()]
              + [('plant', 'load_kg', (MIN_LOAD_KG, MAX_LOAD_KG)),
                 ('plant', 'supply_pressure', (MIN_SUPPLY_PRESSURE, MAX_SUPPLY_PRESSURE))])
    corners = [[(group, name, value)] for group, name, bounds in ranges for value in bounds]
    corners += [[(g1, n1, v1), (g2, n2, v2)]
                for (g1, n1, b1), (g2, n2, b2) in itertools.combinations(ranges, 2)
                for v1 in b1 for v2 in b2]
    assert len(corners) == 800
    failures = [(settings, found) for settings in corners
                if (found := _pressures_are_physical(settings)) is not None]
    assert not failures, failures[:5]
    # The combination of the fault-injection report, every one inside its range.
    assert _pressures_are_physical([
        ('valve', 'exhaust_conductance', 1e-13), ('valve', 'dead_volume', 1e-6),
        ('valve', 'volume_per_contraction', 0.05), ('valve', 'polytropic_index', 1.0),
        ('valve', 'air_temperature', 400.0), ('valve', 'critical_pressure_ratio', 0.0),
        ('effects', 'valve_hysteresis', 2.0), ('plant', 'load_kg', 0.1)]) is None
