"""Unit tests of the plant core: equations (1)-(4), the valve, the integrator, the sensor.

These test the paper's model and our valve, so they run on the ideal model (no rig effects);
the effects are tested in test_rig_effects.py.
"""

import dataclasses
import math

import numpy as np
import pytest

from pm_muscle_sim.model import muscle, plant as plant_model, units
from pm_muscle_sim.model.effects import IDEAL
from pm_muscle_sim.model.plant import equilibrium_pressure, PlantState, static_contraction
from pm_muscle_sim.model.sensor import Potentiometer, PotentiometerParameters
from pm_muscle_sim.model.valve import orifice_mass_flow, ValveParameters


def PlantParameters(**fields):  # noqa: N802 - the core's class, on the ideal model
    """Return the core's PlantParameters of the ideal model."""
    return plant_model.PlantParameters(**{'effects': IDEAL, **fields})


def MusclePlant(params=None, **options):  # noqa: N802 - the core's class, on the ideal model
    """Return the core's plant on the ideal model."""
    return plant_model.MusclePlant(params or PlantParameters(), **options)


def settle(plant, voltage, seconds=60.0):
    """Hold ``voltage`` for ``seconds`` in 10 ms control periods and return the state."""
    for _ in range(int(round(seconds / 0.01))):
        plant.advance(voltage, 0.01)
    return plant.state


def test_paper_coefficients_in_si():
    # Eq. (2)-(4) at 500 kPa in the paper's units, against the SI functions.
    p = 500.0 * units.PA_PER_KPA
    assert muscle.contractile_force(p) == pytest.approx(2.43 * 500 - 1.29e-3 * 500 ** 2)
    assert muscle.stiffness(p) == pytest.approx((5.71 + 0.0307 * 500) * 1e3)
    assert muscle.damping(p, True) == pytest.approx((1.01 + 0.00691 * 500) * 1e3)
    assert muscle.damping(p, False) == pytest.approx((0.6 - 0.000803 * 500) * 1e3)


def test_brief_static_contraction_at_5_bar_4_kg():
    # The brief: (Fc − Mg)/K ≈ 40 mm at 5 bar and 4 kg, the paper's 0-45 mm stroke.
    y = muscle.static_contraction(units.bar_to_pa(5.0), 4.0)
    assert units.m_to_mm(y) == pytest.approx(40.52, abs=0.01)


@pytest.mark.parametrize('load_kg', [1.0, 2.0, 4.0, 8.0])
@pytest.mark.parametrize('supply_bar', [3.0, 4.5, 5.0, 5.5])
def test_static_equilibrium_at_full_voltage(load_kg, supply_bar):
    params = PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(supply_bar))
    state = settle(MusclePlant(params), 10.0, 120.0)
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
    settle(plant, 10.0, 30.0)
    pressures = [settle(plant, 0.0, 10.0).pressure for _ in range(6)]
    assert all(b < a for a, b in zip(pressures, pressures[1:]))
    assert 0.0 < pressures[-1] < 0.02 * plant.params.supply_pressure
    assert plant.state.contraction == 0.0
    assert plant.state.velocity == 0.0


@pytest.mark.parametrize('voltage', [2.0, 5.0, 8.0])
def test_intermediate_voltage_settles_at_the_regulator_setpoint(voltage):
    params = PlantParameters()
    state = settle(MusclePlant(params), voltage)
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
    settle(plant, 0.0, 1.0)
    assert plant.state.contraction == 0.0
    settle(plant, 10.0, 5.0)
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


@pytest.mark.parametrize('field, value', [
    ('fill_conductance', 0.0), ('exhaust_conductance', -1e-9), ('dead_volume', math.nan),
    ('critical_pressure_ratio', 1.0), ('polytropic_index', 2.0),
    ('volume_per_contraction', -1.0)])
def test_valve_parameters_reject_bad_values(field, value):
    with pytest.raises(ValueError):
        ValveParameters(**{field: value})


def test_orifice_flow_chokes_reverses_and_vanishes():
    c, b = 1e-9, 0.3
    choked = orifice_mass_flow(c, 6e5, 1e5, b)
    assert choked == pytest.approx(c * 1.185 * 6e5)
    assert orifice_mass_flow(c, 6e5, 0.5e5, b) == choked     # below b the flow is choked
    assert 0.0 < orifice_mass_flow(c, 6e5, 4e5, b) < choked
    assert orifice_mass_flow(c, 4e5, 6e5, b) == -orifice_mass_flow(c, 6e5, 4e5, b)
    assert orifice_mass_flow(c, 6e5, 6e5, b) == 0.0
    # Continuous at the laminar transition.
    edge = 6e5 * 0.999
    assert orifice_mass_flow(c, 6e5, edge * (1 - 1e-9), b) == pytest.approx(
        orifice_mass_flow(c, 6e5, edge * (1 + 1e-9), b), rel=1e-5)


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
