"""Benchmark: simulated seconds per wall second of the plant core (no ROS).

A 60 s experiment in 10 ms control periods, at each load and internal rate, on the ideal
model and on the realistic one (every effect on: friction, valve dead band and hysteresis,
supply droop, transport delay), with the compiled steps (the default) and with the Python
reference they replaced (the same doubles), repeated round-robin; the table gives the median
real-time factor and the spread over the repetitions.
"""

import statistics
import time

import numpy as np

from pm_muscle_sim.model.effects import MODELS
from pm_muscle_sim.model.plant import CORES, MusclePlant, PlantParameters

SECONDS = 60.0
PERIOD = 0.01
REPEATS = 7


def real_time_factor(model, load_kg, internal_rate_hz, levels, core):
    plant = MusclePlant(PlantParameters(load_kg=load_kg, effects=MODELS[model]),
                        internal_rate_hz=internal_rate_hz, core=core)
    start = time.perf_counter()
    for voltage in levels:
        plant.advance(voltage, PERIOD)
    return SECONDS / (time.perf_counter() - start)


def run():
    rng = np.random.default_rng(0)
    clock = 50   # periods per input level (0.5 s)
    count = int(SECONDS / PERIOD / clock)
    inputs = {
        # One orifice shut at a time, as in the identification experiments.
        'PRBS 0/10 V': np.repeat(10.0 * rng.integers(0, 2, count), clock),
        # Both orifices open, as under feedback control.
        'uniform 0-10 V': np.repeat(rng.uniform(0.0, 10.0, count), clock),
    }
    cases = [(model, name, 1000.0, load) for name in inputs for load in (2.0, 4.0, 8.0)
             for model in ('ideal', 'realistic')]
    cases += [(model, name, 2000.0, 4.0) for name in inputs for model in ('ideal', 'realistic')]
    levels = {name: [float(v) for v in values] for name, values in inputs.items()}
    factors = {(case, core): [] for case in cases for core in CORES}
    for _ in range(REPEATS):
        # Round-robin, so that a noisy spell of the machine spreads over every case.
        for case in cases:
            model, name, rate, load = case
            for core in CORES:
                factors[case, core].append(
                    real_time_factor(model, load, rate, levels[name], core))
    rows = []
    for case in cases:
        model, name, rate, load = case
        values = factors[case, 'compiled']
        median = statistics.median(values)
        ideal = statistics.median(factors[('ideal', name, rate, load), 'compiled'])
        python = statistics.median(factors[case, 'python'])
        rows.append((model, name, f'{rate:g} Hz', f'{load:g} kg', f'{median:.0f}',
                     f'{min(values):.0f}-{max(values):.0f}', f'{median / ideal:.2f}',
                     f'{python:.0f}', f'{median / python:.1f}'))
    header = ('model', 'valve input', 'internal rate', 'load', 'real-time factor (median)',
              f'range of {REPEATS} runs', 'of the ideal', 'Python steps (previous)',
              'compiled / Python')
    return 'Plant core, 60 s experiment in 10 ms control periods', header, rows


if __name__ == '__main__':
    from run_all import print_table
    print_table(*run())
