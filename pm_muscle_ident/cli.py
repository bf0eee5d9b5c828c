"""The ``pm-muscle`` offline tool.

Subcommands:

* ``step``: step the simulator's valve over ROS topics and summarize the response.

Later issues add ``fit``, ``gap``, ``design``, ``experiment`` and ``reproduce``.
"""

import argparse
import csv
import math
import sys

from pm_muscle_sim import plant, units
from pm_muscle_sim.response import step_metrics

EXIT_USAGE = 2


def _finite(kind, low, high):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f'not a number: {text!r}') from None
        if not math.isfinite(value) or not low <= value <= high:
            raise argparse.ArgumentTypeError(f'{text} is not in [{low:g}, {high:g}]')
        return value
    return parse


def build_parser():
    """Return the argument parser of ``pm-muscle``."""
    parser = argparse.ArgumentParser(prog='pm-muscle', description=__doc__.split('\n')[0])
    sub = parser.add_subparsers(dest='command', required=True)
    step = sub.add_parser('step', help='valve step response of the simulator node')
    step.add_argument('--voltage', type=_finite(float, 0.0, 10.0), default=10.0,
                      help='valve voltage after the step [V] (default 10)')
    step.add_argument('--load-kg', type=_finite(float, plant.MIN_LOAD_KG, plant.MAX_LOAD_KG),
                      default=4.0, help='load [kg] (default 4)')
    step.add_argument('--supply-bar', type=_finite(
        float, units.pa_to_bar(plant.MIN_SUPPLY_PRESSURE),
        units.pa_to_bar(plant.MAX_SUPPLY_PRESSURE)), default=5.0,
        help='supply pressure, gauge [bar] (default 5)')
    step.add_argument('--step-time', type=_finite(float, 0.0, 3600.0), default=1.0,
                      help='simulated time of the step [s] (default 1)')
    step.add_argument('--duration', type=_finite(float, 1.0, 3600.0), default=20.0,
                      help='simulated time recorded [s] (default 20)')
    step.add_argument('--seed', type=_finite(int, 0, 2 ** 31 - 1), default=0,
                      help='potentiometer noise seed')
    step.add_argument('--csv', metavar='FILE', help='also write the trajectory to FILE')
    step.set_defaults(run=_run_step)
    return parser


def _run_step(args):
    from pm_muscle_sim.step_experiment import run_valve_step  # imports rclpy: only here
    if args.step_time >= args.duration:
        print('pm-muscle step: --step-time must come before the end of --duration',
              file=sys.stderr)
        return EXIT_USAGE
    params = plant.PlantParameters(load_kg=args.load_kg,
                                   supply_pressure=units.bar_to_pa(args.supply_bar))
    print(f'valve step 0 -> {args.voltage:g} V at t = {args.step_time:g} s, '
          f'{args.load_kg:g} kg, {args.supply_bar:g} bar; simulator node in lockstep ...',
          flush=True)
    run = run_valve_step(args.voltage, args.step_time, args.duration,
                         simulator_parameters={'load_kg': args.load_kg,
                                               'supply_pressure_bar': args.supply_bar,
                                               'seed': args.seed})
    if args.csv:
        with open(args.csv, 'w', newline='') as handle:
            writer = csv.writer(handle)
            writer.writerow(['time_s', 'contraction_m', 'valve_voltage_v'])
            writer.writerows(zip(run.time, run.contraction, run.voltage))
    metrics = step_metrics(run.time, run.contraction, args.step_time,
                           band=units.mm_to_m(0.5))
    expected = plant.static_contraction(args.voltage, params)
    simulated = run.time[-1] - run.time[0]
    rows = [
        ('samples', f'{len(run.time)}', ''),
        ('contraction before the step', f'{units.m_to_mm(metrics.initial):.2f}', 'mm'),
        ('final contraction (last 5 %)', f'{units.m_to_mm(metrics.final):.2f}', 'mm'),
        ('static model (Fc - Mg)/K', f'{units.m_to_mm(expected):.2f}', 'mm'),
        ('rise time 10-90 %', f'{metrics.rise_time:.2f}', 's'),
        ('settling time (±0.5 mm)', f'{metrics.settling_time:.2f}', 's'),
        ('overshoot', f'{100 * metrics.overshoot:.1f}', '%'),
        ('wall time: start-up, then the run', f'{run.startup_time:.2f}, {run.wall_time:.2f}',
         's'),
        ('real-time factor of the run', f'{simulated / run.wall_time:.1f}', 'x'),
    ]
    width = max(len(name) for name, _, _ in rows)
    for name, value, unit in rows:
        print(f'  {name:<{width}}  {value:>9} {unit}')
    return 0


def main(argv=None):
    """Run ``pm-muscle``; return the exit status."""
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except KeyboardInterrupt:
        return 130
    except RuntimeError as error:
        print(f'pm-muscle {args.command}: {error}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
