"""The compiled plant steps (_plant_steps.c) against their Python reference."""

import dataclasses
import inspect

import numpy as np
import pytest

from pm_muscle_sim.model import effects, plant as plant_module, units
from pm_muscle_sim.model.plant import MusclePlant, PlantParameters


def random_run(core, rig, seed, periods=1500, load_kg=4.0, supply_bar=5.0, rate_hz=1000.0):
    """Return every state of ``periods`` random commands and durations, as tuples."""
    rng = np.random.default_rng(seed)
    plant = MusclePlant(PlantParameters(load_kg=load_kg, supply_pressure=units.bar_to_pa(
        supply_bar), effects=rig), internal_rate_hz=rate_hz, core=core)
    voltage, states = 5.0, []
    for _ in range(periods):
        if rng.random() < 0.05:
            voltage = float(rng.choice([0.0, 10.0, 12.0, -1.0, rng.uniform(0.0, 10.0)]))
        duration = float(rng.choice([0.01, 0.01, 0.0137, 0.002]))
        s = plant.advance(voltage, duration)
        states.append((s.contraction, s.velocity, s.pressure, s.inflating, s.valve_command,
                       s.valve_input, tuple(s.friction), tuple(s.friction_sliding),
                       s.supply_drop, len(s.in_transit)))
    return states


@pytest.mark.parametrize('rig, load_kg, supply_bar, rate_hz', [
    (effects.IDEAL, 2.0, 4.5, 1000.0),
    (effects.REALISTIC, 4.0, 5.0, 1000.0),
    (effects.REALISTIC, 30.0, 7.0, 2000.0),
    (effects.REALISTIC, 0.5, 1.5, 1000.0),
    (dataclasses.replace(effects.REALISTIC, friction_elements=1, friction_sliding_ratio=1.0),
     8.0, 5.5, 1000.0),
    (dataclasses.replace(effects.REALISTIC, friction_elements=32, transport_delay=0.0),
     4.0, 3.0, 1000.0),
    (dataclasses.replace(effects.IDEAL, valve_dead_band=2e4, supply_droop=5e4), 4.0, 5.0,
     1500.0),
])
def test_the_compiled_steps_are_the_python_reference_bit_for_bit(rig, load_kg, supply_bar,
                                                                 rate_hz):
    for seed in range(2):
        compiled = random_run('compiled', rig, seed, load_kg=load_kg, supply_bar=supply_bar,
                              rate_hz=rate_hz)
        reference = random_run('python', rig, seed, load_kg=load_kg, supply_bar=supply_bar,
                               rate_hz=rate_hz)
        assert compiled == reference


def test_the_compiled_core_is_built_and_the_default():
    # `make` builds it in place and the package's build compiles it: a checkout that runs
    # the reference instead is about 3x slower everywhere, silently.
    assert plant_module.DEFAULT_CORE == 'compiled'
    assert MusclePlant().core == 'compiled'
    with pytest.raises(ValueError, match='core must be one of'):
        MusclePlant(core='fortran')


def test_the_compiled_steps_refuse_what_does_not_fit():
    from pm_muscle_sim.model._plant_steps import run_steps
    constants = plant_module._integration_constants(PlantParameters())
    state = (0.0, 0.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match='another plant version'):
        run_steps(constants[:-1], ((5.0, 10),), 1e-3, *state, [0.0] * 4, [False] * 4)
    with pytest.raises(ValueError, match='friction elements do not match'):
        run_steps(constants, ((5.0, 10),), 1e-3, *state, [0.0] * 3, [False] * 3)
    with pytest.raises(TypeError, match='not a pair'):
        run_steps(constants, [[5.0, 10]], 1e-3, *state, [0.0] * 4, [False] * 4)
    with pytest.raises(TypeError):
        run_steps(constants, ((5.0,),), 1e-3, *state, [0.0] * 4, [False] * 4)
    with pytest.raises(TypeError, match='must be a sequence'):
        run_steps(constants, 5, 1e-3, *state, [0.0] * 4, [False] * 4)


def _counting_reference():
    """Return (the Python steps with a count of reverse flows, the count's one-item list)."""
    source = inspect.getsource(plant_module._python_run_steps)
    branch = '                if upstream < downstream:\n'
    assert branch in source
    namespace = dict(vars(plant_module), REVERSED=[0])
    exec(source.replace(branch, branch + '                    REVERSED[0] += 1\n'), namespace)
    return namespace['_python_run_steps'], namespace['REVERSED']


def _filling_then_a_lower_supply(core, run_steps=None):
    """Fill at 7 bar with a large droop, then drop the supply to 1.5 bar while still filling.

    The inlet then sits below the muscle for a while (the droop of the fill before): the
    fill orifice's flow reverses.  Returns every period's state.
    """
    rig = dataclasses.replace(effects.IDEAL, supply_droop=2e5)
    states = []
    plant = MusclePlant(PlantParameters(supply_pressure=units.bar_to_pa(7.0), effects=rig),
                        core=core)
    for bar, periods in ((7.0, 30), (1.5, 50), (7.0, 20)):
        plant.params = PlantParameters(supply_pressure=units.bar_to_pa(bar), effects=rig)
        if run_steps is not None:
            plant._run_steps = run_steps
        for voltage in [10.0] * periods + [0.0] * 5:
            s = plant.advance(voltage, 0.01)
            states.append((s.contraction, s.velocity, s.pressure, s.supply_drop))
    return states


def test_the_compiled_steps_reverse_the_flow_as_the_reference_does():
    counting, reversed_flows = _counting_reference()
    reference = _filling_then_a_lower_supply('python', counting)
    assert reversed_flows[0] > 0                     # the scenario reaches reverse flow
    assert _filling_then_a_lower_supply('compiled') == reference
    assert _filling_then_a_lower_supply('python') == reference
