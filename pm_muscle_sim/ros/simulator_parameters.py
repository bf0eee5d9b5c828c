"""The simulator node's parameters: their table, and the plant and sensor they make (no node).

Beside :mod:`~pm_muscle_sim.ros.simulator_node` as ``controller_parameters`` is beside the
controller: the rows that ``declare_parameters`` declares, the conversion of their values (the
paper's units where its tables use them, bar and kg) into the core's SI parameters, and the
check of the values the rows' ranges cannot express.
"""

from typing import Any, Callable, Mapping, Optional

from pm_muscle_sim.model import disturbances, effects, muscle, plant, units, valve
from pm_muscle_sim.model.sensor import PotentiometerParameters
from pm_muscle_sim.ros.parameters import group_names, ParameterSpec

PLANT_GROUP = 'plant'
"""The group of the parameters that make the plant's and the sensor's core parameters."""
_DEFAULT_VALVE = valve.ValveParameters()
_DEFAULT_SENSOR = PotentiometerParameters()

# ROS parameter → (core field, conversion from the parameter's unit to SI).
_PLANT_FIELDS: dict[str, tuple[str, Callable[[float], float]]] = {
    'load_kg': ('load_kg', float),
    'supply_pressure_bar': ('supply_pressure', units.bar_to_pa),
}
_VALVE_FIELDS = {f'valve.{name}': name for name in valve.ValveParameters.__dataclass_fields__}
_EFFECT_FIELDS = {f'effects.{name}': name for name in effects.RigEffects.__dataclass_fields__}
_MUSCLE_FIELDS = {f'muscle.{name}': name
                  for name in muscle.MuscleCoefficients.__dataclass_fields__}
_SENSOR_FIELDS = {
    'noise_stddev_m': 'noise_stddev',
    'adc_bits': 'adc_bits',
    'adc_range_m': 'adc_range',
    'seed': 'seed',
}


def _valve(name, description, unit):
    # The core's ranges: a value the node accepts is one the plant takes.
    low, high = valve.RANGES[name]
    return ParameterSpec(f'valve.{name}', float(getattr(_DEFAULT_VALVE, name)), description, low,
                         high, unit, group=PLANT_GROUP)


def _effect(name, description, unit):
    default = getattr(effects.REALISTIC, name)
    low, high = effects.RANGES[name]
    return ParameterSpec(f'effects.{name}', default if isinstance(default, int) else
                         float(default), description, low, high, unit, group=PLANT_GROUP)


def _muscle(name, description, unit):
    low, high = muscle.RANGES[name]
    return ParameterSpec(f'muscle.{name}', float(getattr(muscle.PAPER, name)), description, low,
                         high, unit, group=PLANT_GROUP)


PARAMETERS = (
    ParameterSpec('model', 'realistic', "plant model: 'realistic' (the paper's muscle, our "
                  "valve and the rig's effects.*) or 'ideal' (without the effects)",
                  group=PLANT_GROUP),
    ParameterSpec('load_kg', 4.0, 'mass hanging on the muscle', plant.MIN_LOAD_KG,
                  plant.MAX_LOAD_KG, 'kg', group=PLANT_GROUP),
    ParameterSpec('supply_pressure_bar', 5.0, 'valve supply pressure (gauge)',
                  units.pa_to_bar(plant.MIN_SUPPLY_PRESSURE),
                  units.pa_to_bar(plant.MAX_SUPPLY_PRESSURE), 'bar', group=PLANT_GROUP),
    _valve('characteristic_exponent', 'exponent k of the setpoint p_set = p_supply*(u/10)^k',
           '1'),
    _valve('proportional_band', 'pressure error that opens an orifice fully', 'Pa'),
    _valve('fill_conductance', 'ISO 6358 sonic conductance of the fill orifice, fully open',
           'm^3/(s*Pa)'),
    _valve('exhaust_conductance', 'ISO 6358 sonic conductance of the exhaust orifice, fully '
           'open', 'm^3/(s*Pa)'),
    _valve('critical_pressure_ratio', 'ISO 6358 critical pressure ratio b', '1'),
    _valve('dead_volume', 'air volume of muscle and tubing at zero contraction', 'm^3'),
    _valve('volume_per_contraction', 'growth of the air volume per metre of contraction',
           'm^3/m'),
    _valve('polytropic_index', 'polytropic exponent of the air (1 isothermal, 1.4 adiabatic)',
           '1'),
    _valve('air_temperature', 'supply air temperature', 'K'),
    _effect('friction_force', 'braid friction: breakaway force at atmospheric pressure', 'N'),
    _effect('friction_per_pressure', 'braid friction: growth of the breakaway force with the '
            'gauge pressure', 'N/Pa'),
    _effect('friction_presliding', 'braid friction: deflection at which the stiffest element '
            'slips', 'm'),
    _effect('friction_elements', 'braid friction: number of Maxwell-slip elements', None),
    _effect('friction_sliding_ratio', 'braid friction: sliding over breakaway force (1: no '
            'Stribeck drop)', None),
    _effect('valve_dead_band', 'pressure error within which both orifices stay shut', 'Pa'),
    _effect('valve_hysteresis', 'width of the play between command and setpoint', 'V'),
    _effect('supply_droop', "drop of the valve's inlet pressure at its full fill flow", 'Pa'),
    _effect('transport_delay', 'time from the start of a period to the command reaching the '
            'valve', 's'),
    _muscle('fc_linear', 'contractile force Fc = fc_linear*p + fc_quadratic*p^2 (eq. 2): '
            'linear coefficient', 'N/Pa'),
    _muscle('fc_quadratic', 'contractile force (eq. 2): quadratic coefficient', 'N/Pa^2'),
    _muscle('k_constant', 'stiffness K = k_constant + k_slope*p (eq. 3) at 0 Pa gauge', 'N/m'),
    _muscle('k_slope', 'stiffness (eq. 3): growth with the gauge pressure', 'N/(m*Pa)'),
    _muscle('b_inflate_constant', 'damping while inflating (eq. 4) at 0 Pa gauge', 'N*s/m'),
    _muscle('b_inflate_slope', 'damping while inflating (eq. 4): growth with the pressure',
            'N*s/(m*Pa)'),
    _muscle('b_deflate_constant', 'damping while deflating (eq. 4) at 0 Pa gauge', 'N*s/m'),
    _muscle('b_deflate_slope', 'damping while deflating (eq. 4): growth with the pressure',
            'N*s/(m*Pa)'),
    ParameterSpec('noise_stddev_m', _DEFAULT_SENSOR.noise_stddev,
                  'standard deviation of the potentiometer noise', 0.0, 0.01, 'm',
                  group=PLANT_GROUP),
    ParameterSpec('adc_bits', _DEFAULT_SENSOR.adc_bits, 'potentiometer ADC resolution, 0 for none',
                  0, 32, 'bit', group=PLANT_GROUP),
    ParameterSpec('adc_range_m', _DEFAULT_SENSOR.adc_range, 'potentiometer ADC full scale, from 0',
                  0.001, 1.0, 'm', group=PLANT_GROUP),
    ParameterSpec('seed', _DEFAULT_SENSOR.seed, 'seed of the potentiometer noise', 0, 2 ** 31 - 1,
                  read_only=True, group=PLANT_GROUP),
    ParameterSpec('publish_rate_hz', 100.0, 'control period: measurement (and /clock) rate', 1.0,
                  1000.0, 'Hz', read_only=True),
    ParameterSpec('internal_rate_hz', plant.MIN_INTERNAL_RATE_HZ, 'integration rate of the plant',
                  plant.MIN_INTERNAL_RATE_HZ, 100000.0, 'Hz', read_only=True),
    ParameterSpec('publish_clock', False, 'be the time source: publish the simulated time on '
                  '/clock', read_only=True),
    ParameterSpec('lockstep', False, 'advance one period per valve_voltage command (needs '
                  'publish_clock)', read_only=True),
    ParameterSpec('lockstep_timeout_s', 1.0, 'wall time to wait for a command before advancing '
                  'anyway', 0.001, 60.0, 's'),
    ParameterSpec('lockstep_subscribers', 0, 'in lockstep, muscle_state subscriptions to wait for '
                  'before the first measurement', 0, 100, read_only=True),
    ParameterSpec('lockstep_max_speed', 0.0, 'in lockstep, the fastest the simulated time runs, '
                  'as a multiple of real time: 0 (as fast as the loop goes) or at least 1',
                  0.0, 1.0e4),
    ParameterSpec('frame_id', 'pm_muscle', 'frame_id of the published headers', read_only=True),
    ParameterSpec('max_external_force_n', disturbances.MAX_EXTERNAL_FORCE_N, 'largest '
                  'external_force applied: a larger one is clamped to it and counted', 0.0,
                  1.0e4, 'N'),
)
"""The simulator's parameters, declared from this table; group ``plant`` sets the plant."""

PLANT_PARAMETERS = group_names(PARAMETERS, PLANT_GROUP)


def max_speed_problem(value: float) -> Optional[str]:
    """Return why ``lockstep_max_speed`` cannot be ``value``, or None.

    The pacing sleeps in the command callback, holding the node's executor: below real time
    each period would keep the simulator's services and parameters waiting for longer than
    the period itself.
    """
    if 0.0 < value < 1.0:
        return (f'lockstep_max_speed must be 0 (no cap) or at least 1 (real time), got {value:g}: '
                'below real time the simulator would keep its services waiting each period')
    return None


def core_parameters(values: Mapping[str, Any]) -> tuple[plant.PlantParameters,
                                                        PotentiometerParameters]:
    """Build the plant's and the sensor's core parameters from ROS parameter values.

    ``values`` maps every plant, valve, effect and sensor parameter name to its value.  Raises
    ValueError (with the core's reason) if they are not valid.
    """
    valve_params = valve.ValveParameters(
        **{field: float(values[name]) for name, field in _VALVE_FIELDS.items()})
    if values['model'] not in effects.MODELS:
        raise ValueError(f"model must be one of {', '.join(map(repr, effects.MODELS))}, got "
                         f"{values['model']!r}")
    rig = (effects.RigEffects(**{field: values[name] for name, field in _EFFECT_FIELDS.items()})
           if values['model'] == 'realistic' else effects.IDEAL)
    muscle_params = muscle.MuscleCoefficients(
        **{field: float(values[name]) for name, field in _MUSCLE_FIELDS.items()})
    plant_params = plant.PlantParameters(
        valve=valve_params, effects=rig, muscle=muscle_params,
        **{field: convert(values[name]) for name, (field, convert) in _PLANT_FIELDS.items()})
    sensor_params = PotentiometerParameters(
        **{field: values[name] for name, field in _SENSOR_FIELDS.items()})
    return plant_params, sensor_params
