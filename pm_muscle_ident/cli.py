"""The ``pm-muscle`` offline tool.

Subcommands:

* ``step``: step the simulator's valve over ROS topics and summarize the response;
* ``gap MODELS``: the gap and ν-gap between the plants of a models file (the paper's Table 2)
  and the min–max nominal plant (eq. 11);
* ``design MODELS``: Glover–McFarlane loop shaping on the nominal plant, controller reduction,
  the robustness check of every plant, and the controller file the controller node loads;
* ``fit BAG...``: prediction-error fits of recorded PRBS experiments, Table 1 beside the
  paper's, and a models file;
* ``recover BAG``: make the bag of a killed recording readable.

Later issues add ``experiment`` and ``reproduce``.  Exit status 2 for bad input.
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

    gap = sub.add_parser('gap', help='gap table and nominal plant of a models file')
    gap.add_argument('models', help='models file (pm_muscle_models/1)')
    gap.add_argument('--metric', choices=('gap', 'nugap'), default='gap',
                     help='distance used to choose the nominal plant (default gap)')
    gap.add_argument('--tol', type=_finite(float, 1e-6, 0.05), default=1e-3,
                     help='relative tolerance of the gap computations')
    gap.set_defaults(run=_run_gap)

    design = sub.add_parser('design', help='loop-shaping design on the nominal plant')
    design.add_argument('models', help='models file (pm_muscle_models/1)')
    design.add_argument('--w1-num', type=_finite(float, -1e9, 1e9), nargs='+', default=[49.86],
                        help="numerator of W1, in the models' units (default 49.86: the "
                             "paper's 49.86/s)")
    design.add_argument('--w1-den', type=_finite(float, -1e9, 1e9), nargs='+',
                        default=[1.0, 0.0], help='denominator of W1 (default 1 0)')
    design.add_argument('--nominal', help='name of the nominal plant (default: eq. 11)')
    design.add_argument('--order', type=_finite(int, 0, 100),
                        help='reduce the controller to this order (default: drop the stable '
                             'states below 1 %% of the largest Hankel singular value)')
    design.add_argument('--tol', type=_finite(float, 1e-6, 0.5), default=1e-3,
                        help='gamma = (1 + tol)·gamma_min (default 1e-3)')
    design.add_argument('--output', required=True, metavar='FILE',
                        help='controller file to write (refuses to overwrite)')
    design.set_defaults(run=_run_design)

    fit = sub.add_parser('fit', help='fit models to recorded PRBS experiments')
    fit.add_argument('bags', nargs='+', help='rosbag2 bags written by ident_recorder')
    fit.add_argument('--order', type=_finite(int, 1, 3), default=1, help='model order 1-3')
    fit.add_argument('--sample-time', type=_finite(float, 1e-4, 1.0), default=0.01,
                     help='sample time of the experiments [s] (default 0.01)')
    fit.add_argument('--output', metavar='MODELS', help='write a models file (in cm/V); '
                     'never overwritten')
    fit.set_defaults(run=_run_fit)

    recover = sub.add_parser('recover', help='make the bag of a killed recording readable')
    recover.add_argument('bag', help='the bag path the recorder was writing')
    recover.set_defaults(run=_run_recover)
    return parser


def _run_fit(args):
    import os

    import control

    from pm_muscle_ident import paper
    from pm_muscle_ident.bags import identification_data
    from pm_muscle_ident.fit import first_order_parameters, fit_pem
    from pm_muscle_ident.models_file import Model, save_models_file
    if args.output and os.path.exists(args.output):
        print(f'pm-muscle fit: {args.output} exists; not overwriting it', file=sys.stderr)
        return EXIT_USAGE
    models = []
    print(f'{"bag":<28}{"load":>6}{"supply":>8}{"fit %":>8}   model [cm/V]')
    for path in args.bags:
        u, y, condition = identification_data(path, args.sample_time)
        try:
            result = fit_pem(u, y, args.sample_time, order=args.order)
        except ValueError as error:
            raise ValueError(f'{path}: {error}') from error
        tf = control.tf(units.plant_gain_si_to_paper(1.0) * result.continuous)
        load = float(condition.get('load_kg', float('nan')))
        supply = float(condition.get('supply_pressure_bar', float('nan')))
        name = os.path.basename(os.path.normpath(path))
        models.append(Model(name, load, supply, tf, result.fit_percent))
        text = _tf_text(tf)
        if args.order == 1:
            b, a = first_order_parameters(result)
            b = units.plant_gain_si_to_paper(b)
            text = f'{b:.4f}/(s + {a:.4f})'
            reference = paper.TABLE_1.get((load, supply))
            if reference:
                text += (f'   paper {reference[0]:.4f}/(s + {reference[1]:.4f}): '
                         f'b {100 * (b / reference[0] - 1):+.1f} %, '
                         f'a {100 * (a / reference[1] - 1):+.1f} %')
        print(f'{name:<28}{load:>6g}{supply:>8g}{result.fit_percent:>8.1f}   {text}')
    if args.output:
        save_models_file(args.output, models, 'cm', 'pm-muscle fit of ' + ', '.join(args.bags))
        print(f'wrote {args.output}')
    return 0


def _run_recover(args):
    from pm_muscle_ident.bags import describe, recover_bag
    count = recover_bag(args.bag)
    print(f'recovered {count} one-second segments: {describe(args.bag)}')
    return 0


def _models(path):
    from pm_muscle_ident.models_file import load_models_file
    models, unit, document = load_models_file(path)
    return models, unit, document


def _print_matrix(names, matrix, digits=4):
    width = max(6, max(len(n) for n in names) + 1)
    print(' ' * width + ''.join(f'{n:>{digits + 4}}' for n in names))
    for name, row in zip(names, matrix):
        print(f'{name:<{width}}' + ''.join(f'{v:>{digits + 4}.{digits}f}' for v in row))


def _run_gap(args):
    import numpy as np

    from pm_muscle_control.robust import gapmetric
    models, unit, document = _models(args.models)
    if len(models) < 2:
        print('pm-muscle gap: the models file needs at least two models', file=sys.stderr)
        return EXIT_USAGE
    names = [m.name for m in models]
    count = len(models)
    gaps, nugaps = np.zeros((count, count)), np.zeros((count, count))
    for i in range(count):
        for j in range(i + 1, count):
            gaps[i, j], nugaps[i, j] = gapmetric(models[i].system, models[j].system, args.tol)
            gaps[j, i], nugaps[j, i] = gaps[i, j], nugaps[i, j]
    print(f'{document.get("source", args.models)}: {count} models, V -> {unit}')
    print('\ngap')
    _print_matrix(names, gaps)
    print('\nnu-gap')
    _print_matrix(names, nugaps)
    chosen = gaps if args.metric == 'gap' else nugaps
    worst = chosen.max(axis=1)
    index = int(np.argmin(worst))
    print(f'\nnominal plant (eq. 11, {args.metric}): {names[index]}, largest {args.metric} '
          f'to the others {worst[index]:.4f}')
    return 0


def _run_design(args):
    import os

    import control

    from pm_muscle_control.controller_file import save_controller_file
    from pm_muscle_control.robust import (gapmetric, ncfmargin, ncfsyn, reduce_controller,
                                          select_nominal)
    if os.path.exists(args.output):
        print(f'pm-muscle design: {args.output} exists; not overwriting it', file=sys.stderr)
        return EXIT_USAGE
    models, unit, _ = _models(args.models)
    names = [m.name for m in models]
    if args.nominal is None:
        if len(models) < 2:
            index = 0
        else:
            index, worst, _ = select_nominal([m.system for m in models], tol=1e-3)
            print(f'nominal plant (eq. 11): {names[index]}, largest gap {worst:.4f}')
    elif args.nominal in names:
        index = names.index(args.nominal)
    else:
        print(f'pm-muscle design: no model named {args.nominal!r} (have {", ".join(names)})',
              file=sys.stderr)
        return EXIT_USAGE
    nominal = models[index]
    W1 = control.tf(args.w1_num, args.w1_den)
    K, _, gamma, info = ncfsyn(nominal.system, W1, tol=args.tol)
    full_margin, _ = ncfmargin(nominal.system, K, +1)
    order = args.order
    if order is None:
        # Keep the kept poles and the stable states whose Hankel singular values reach 1 % of
        # the largest: the rest hardly carry any of the controller's input-output energy.
        _, details = reduce_controller(K, K.nstates)
        largest = max(details.hsv, default=0.0)
        order = details.unstable_order + sum(h >= 0.01 * largest for h in details.hsv)
    reduced, _ = reduce_controller(K, order, plant=nominal.system, sign=+1)
    reduced_tf = control.tf(reduced)
    print(f'shaped plant W2*G*W1 with G = {nominal.name} ({unit}/V), W1 = '
          f'{_poly(args.w1_num)}/({_poly(args.w1_den)})')
    print(f'b_max = {info.emax:.4f}  (gamma_min = {info.gopt:.4f}), gamma = {gamma:.4f}')
    print(f'controller K = W1*Ks*W2, order {K.nstates}, positive feedback (u = K*y)')
    print(f'reduced to order {reduced.nstates}: K = {_tf_text(reduced_tf)}  [V/{unit}]')
    shaped_nominal = info.Gs
    b_design = 1.0 / gamma
    print(f'\nrobustness: each plant inside the ball gap(W1*Gi, W1*G0) < b = {b_design:.4f}, '
          'and the loop with the reduced K stable')
    print(f'{"plant":<8}{"gap to G0":>11}{"shaped gap":>12}{"inside":>8}{"margin":>9}')
    inside_all = True
    for model in models:
        plain, _ = gapmetric(model.system, nominal.system)
        shaped, _ = gapmetric(control.minreal(model.system * W1, verbose=False),
                              shaped_nominal)
        margin, _ = ncfmargin(model.system, reduced, +1)
        inside = shaped < b_design and margin > 0.0
        inside_all &= inside
        print(f'{model.name:<8}{plain:>11.4f}{shaped:>12.4f}{"yes" if inside else "NO":>8}'
              f'{margin:>9.4f}')
    margins = {'b_max': info.emax, 'gamma': gamma, 'margin_full': full_margin,
               'margin_reduced': float(ncfmargin(nominal.system, reduced, +1)[0])}
    save_controller_file(args.output, reduced, f'ncfsyn on {nominal.name}, W1 = '
                         f'{_poly(args.w1_num)}/({_poly(args.w1_den)})', feedback='positive',
                         input_unit=unit, margins=margins)
    print(f'\nwrote {args.output}: run it with  controller --ros-args -p law:={args.output}')
    return 0 if inside_all else 1


def _poly(coefficients):
    degree = len(coefficients) - 1
    text = ''
    for power, c in zip(range(degree, -1, -1), coefficients):
        if c == 0:
            continue
        variable = '' if power == 0 else ('s' if power == 1 else f's^{power}')
        magnitude = '' if abs(c) == 1 and variable else f'{abs(c):g}'
        sign = ('-' if c < 0 else '') if not text else (' - ' if c < 0 else ' + ')
        text += f'{sign}{magnitude}{variable}'
    return text or '0'


def _tf_text(tf):
    num = list(map(float, tf.num[0][0]))
    den = list(map(float, tf.den[0][0]))
    return f'({_poly([round(c, 6) for c in num])})/({_poly([round(c, 6) for c in den])})'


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
    from pm_muscle_control.controller_file import ControllerFileError
    from pm_muscle_ident.bags import BagError
    from pm_muscle_ident.models_file import ModelsFileError
    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except KeyboardInterrupt:
        return 130
    except (ModelsFileError, ControllerFileError, BagError) as error:
        print(f'pm-muscle {args.command}: {error}', file=sys.stderr)
        return EXIT_USAGE
    except ValueError as error:
        print(f'pm-muscle {args.command}: {error}', file=sys.stderr)
        return EXIT_USAGE
    except RuntimeError as error:
        print(f'pm-muscle {args.command}: {error}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
