"""The ``pm-muscle`` offline tool.

Subcommands:

* ``step``: step the simulator's valve over ROS topics and summarize the response;
* ``gap MODELS``: the gap and ν-gap between the plants of a models file (the paper's Table 2)
  and the min–max nominal plant (eq. 11);
* ``design MODELS``: Glover–McFarlane loop shaping on the nominal plant, controller reduction,
  the robustness check of every plant, and the controller file the controller node loads;
* ``fit BAG...``: prediction-error fits of recorded PRBS experiments, Table 1 beside the
  paper's, and a models file;
* ``recover BAG``: make the bag of a killed recording readable;
* ``experiment CASE``: a closed-loop case of the paper (or a case file) through the real nodes,
  recorded to bags, with its RMS (eq. 15) beside the paper's;
* ``reproduce``: the whole paper on the simulator into a report folder (resumable).

Exit status 2 for bad input.
"""

import csv
import signal
import sys
from typing import Optional, Sequence

from pm_muscle_ident.core.model_choices import (CRITERIA, LOAD_RANGE_KG, MAX_DELAY, MAX_ORDER,
                                                STRUCTURES, SUPPLY_RANGE_BAR)
from pm_muscle_ident.reproduction.formatting import polynomial, transfer_function
from pm_muscle_ident.tool import twin_command
from pm_muscle_ident.tool.arguments import (add_bag_selection, check_output, check_output_folder,
                                            check_writable, EXIT_USAGE, finite, number_or_auto,
                                            OneLineParser, UsageError)
from pm_muscle_sim.model import plant, units

# The commands import what they compute with when they run: the help, the argument checks
# and their errors need the standard library alone (test_lint holds it).
LAW_NAMES = ('hinf', 'pid')
"""The preset laws (:data:`pm_muscle_control.core.laws.LAW_NAMES`, which a test ties)."""

MAX_DELAY_SAMPLES = 10 ** 6
"""The largest --delay the parser takes; the record then says whether it is long enough."""
DESCRIPTION = ('The offline tool of pm_muscle: fit models to recorded experiments, gap tables '
               'and the nominal plant, the loop-shaping design, closed-loop experiments '
               'through the real nodes, and the whole paper reproduced into a report.')


def _add_step(sub):
    step = sub.add_parser('step', help='valve step response of the simulator node')
    step.add_argument('--voltage', type=finite(float, 0.0, 10.0), default=10.0,
                      help='valve voltage after the step [V] (default 10)')
    step.add_argument('--load-kg', type=finite(float, plant.MIN_LOAD_KG, plant.MAX_LOAD_KG),
                      default=4.0, help='load [kg] (default 4)')
    step.add_argument('--supply-bar', type=finite(
        float, units.pa_to_bar(plant.MIN_SUPPLY_PRESSURE),
        units.pa_to_bar(plant.MAX_SUPPLY_PRESSURE)), default=5.0,
        help='supply pressure, gauge [bar] (default 5)')
    step.add_argument('--step-time', type=finite(float, 0.0, 3600.0), default=1.0,
                      help='simulated time of the step [s] (default 1)')
    step.add_argument('--duration', type=finite(float, 1.0, 3600.0), default=20.0,
                      help='simulated time recorded [s] (default 20)')
    step.add_argument('--seed', type=finite(int, 0, 2 ** 31 - 1), default=0,
                      help='potentiometer noise seed')
    step.add_argument('--csv', metavar='FILE', help='also write the trajectory to FILE')
    step.set_defaults(run=_run_step)


def _add_gap(sub):
    gap = sub.add_parser('gap', help='gap table and nominal plant of a models file')
    gap.add_argument('models', help='models file (pm_muscle_models/1)')
    gap.add_argument('--metric', choices=('gap', 'nugap'), default='gap',
                     help='distance used to choose the nominal plant (default gap)')
    gap.add_argument('--tol', type=finite(float, 1e-6, 0.05), default=1e-3,
                     help='relative tolerance of the gap computations')
    gap.set_defaults(run=_run_gap)


def _add_design(sub):
    design = sub.add_parser('design', help='loop-shaping design on the nominal plant')
    design.add_argument('models', help='models file (pm_muscle_models/1)')
    design.add_argument('--w1-num', type=finite(float, -1e9, 1e9), nargs='+', default=[49.86],
                        help="numerator of W1, in the models' units (default 49.86: the "
                             "paper's 49.86/s)")
    design.add_argument('--w1-den', type=finite(float, -1e9, 1e9), nargs='+',
                        default=[1.0, 0.0], help='denominator of W1 (default 1 0)')
    design.add_argument('--nominal', help='name of the nominal plant (default: eq. 11)')
    design.add_argument('--order', type=finite(int, 0, 100),
                        help='reduce the controller to this order (default: drop the stable '
                             'states below 1 %% of the largest Hankel singular value)')
    design.add_argument('--tol', type=finite(float, 1e-6, 0.5), default=1e-3,
                        help='gamma = (1 + tol)·gamma_min (default 1e-3)')
    design.add_argument('--output', required=True, metavar='FILE',
                        help='controller file to write (refuses to overwrite)')
    design.add_argument('--verify-on', metavar='RIG.yaml',
                        help="run the robustness map's test for the designed law and the "
                             "paper's on this rig (a twin from pm-muscle twin, or any "
                             'simulator parameters file): where each will hunt')
    design.add_argument('--verify-at', action='append', default=[], metavar='LOAD:SUPPLY',
                        help='a condition for --verify-on [kg:bar]; repeat (default: the '
                             "robustness map's grid)")
    design.set_defaults(run=_run_design)


def _add_fit(sub):
    fit = sub.add_parser('fit', help='fit models to recorded PRBS experiments')
    fit.add_argument('bags', nargs='+', help='rosbag2 bags (ident_recorder, ros2 bag record)')
    fit.add_argument('--structure', choices=STRUCTURES, default='armax',
                     help="armax (default: the paper's), arx, oe (the deterministic part "
                          'alone, by its simulation error) or bj (with an independent noise '
                          'model)')
    fit.add_argument('--order', type=number_or_auto(1, MAX_ORDER), default=1,
                     help=f'model order 1-{MAX_ORDER}, or auto: the smallest --criterion '
                          '(default 1)')
    fit.add_argument('--delay', type=number_or_auto(1, MAX_DELAY_SAMPLES), default=1,
                     help="input delay nk in samples (1: the zero-order hold's alone, the "
                          'default; at most what the record allows), or auto: the fit of '
                          f'smallest loss, searched over 1-{MAX_DELAY} and wider while its '
                          'best is at the edge')
    fit.add_argument('--criterion', choices=CRITERIA, default='aic',
                     help='what --order auto minimizes (default aic)')
    fit.add_argument('--merge', action='store_true',
                     help='fit one model to all the bags, records of one condition (as '
                          "MATLAB's merge): each keeps its own operating point and initial "
                          'state')
    fit.add_argument('--w1-num', type=finite(float, -1e9, 1e9), nargs='+', default=[49.86],
                     help='numerator of the loop-shaping weight W1 in V/cm per cm/V, whose '
                          "shaped loop's crossover centres the nonparametric check (default "
                          "49.86: the paper's 49.86/s)")
    fit.add_argument('--w1-den', type=finite(float, -1e9, 1e9), nargs='+',
                     default=[1.0, 0.0], help='denominator of W1 (default 1 0)')
    fit.add_argument('--plot', metavar='DIR',
                     help="write each fit's figure, DIR/<model>_fit.png: Bode with its 99 %% "
                          'band, residual correlations')
    fit.add_argument('--sample-time', type=finite(float, 1e-4, 1.0), default=0.01,
                     help='sample time of the experiments [s] (default 0.01)')
    add_bag_selection(fit)
    fit.add_argument('--load-kg', type=finite(float, *LOAD_RANGE_KG),
                     help='load of the experiments [kg], for bags that record none')
    fit.add_argument('--supply-bar', type=finite(float, *SUPPLY_RANGE_BAR),
                     help='supply pressure of the experiments [bar], for bags that record '
                          'none')
    fit.add_argument('--output', metavar='MODELS', help='write a models file (in cm/V); '
                     'never overwritten')
    fit.set_defaults(run=_run_fit)


def _add_recover(sub):
    recover = sub.add_parser('recover', help='make the bag of a killed recording readable')
    recover.add_argument('bag', help='the bag path the recorder was writing')
    recover.add_argument('--output', metavar='DIR',
                         help='write the bag into this existing folder instead, with the same '
                              'name (another disk, when the recording filled this one)')
    recover.set_defaults(run=_run_recover)


def _add_experiment(sub):
    experiment = sub.add_parser('experiment', help='closed-loop experiments of a case')
    experiment.add_argument('case', help='case1, case2, case3, closed_loop_identification '
                            '(the nine conditions, for pm-muscle fit) or a case file '
                            '(pm_muscle_case/1)')
    experiment.add_argument('--law', action='append', metavar='LAW',
                            help='hinf, pid or a controller file; repeat for several '
                                 '(default: hinf and pid)')
    experiment.add_argument('--samples', type=finite(int, 10, 10 ** 7),
                            help="samples per run (default: the case's N)")
    experiment.add_argument('--output', required=True, metavar='DIR',
                            help='folder of the bags (DIR/<case>/<law>_<run>); existing bags '
                                 'are never overwritten')
    experiment.add_argument('--models', metavar='MODELS',
                            help="a models file (pm-muscle fit's): print each law's Ms = "
                                 '||S||inf and ||T||inf on each of its models')
    experiment.set_defaults(run=_run_experiment)


def _add_reproduce(sub):
    reproduce = sub.add_parser('reproduce', help='the whole paper on the simulator, '
                               'into a report folder')
    reproduce.add_argument('--output', default='pm_muscle_report', metavar='DIR',
                           help='report folder; run again to resume (default '
                                'pm_muscle_report)')
    reproduce.add_argument('--profile', choices=('full', 'quick'), default='full',
                           help='full: the paper (under 10 min on 2 cores); quick: short '
                                'experiments, a smoke test')
    reproduce.set_defaults(run=_run_reproduce)


def build_parser() -> OneLineParser:
    """Return the argument parser of ``pm-muscle``."""
    parser = OneLineParser(prog='pm-muscle', description=DESCRIPTION)
    sub = parser.add_subparsers(dest='command', required=True, parser_class=OneLineParser)
    _add_step(sub)
    _add_gap(sub)
    _add_design(sub)
    _add_fit(sub)
    twin_command.add_parser(sub)
    _add_recover(sub)
    _add_experiment(sub)
    _add_reproduce(sub)
    return parser


def _weight(args):
    """Return W1 = --w1-num/--w1-den as (numerator, denominator), or raise UsageError."""
    if not any(args.w1_num) or not args.w1_den[0] or len(args.w1_num) > len(args.w1_den):
        raise UsageError('W1 = --w1-num/--w1-den must be a proper, non-zero transfer function '
                         'with a non-zero leading denominator coefficient')
    return tuple(args.w1_num), tuple(args.w1_den)


def _run_fit(args):
    import os

    from pm_muscle_ident.files.models_file import save_models_file
    from pm_muscle_ident.files.recorded_disturbances import measured_disturbances
    from pm_muscle_ident.tool import fit_report
    from pm_muscle_ident.reproduction.fitting import fit_bags, FitOptions
    check_output(args.output)
    if args.plot is not None:
        check_output_folder(args.plot)
    if args.merge and len(args.bags) < 2:
        raise UsageError('--merge fits several bags together: give two or more')
    options = FitOptions(args.structure, args.order, args.delay, args.criterion, _weight(args))
    fitted = fit_bags(args.bags, options, args.sample_time, args.load_kg, args.supply_bar,
                      merge=args.merge, command_topic=args.command_topic,
                      measurement_topic=args.measurement_topic, joint=args.joint,
                      time=args.time, source=args.source)
    print(f'{"bag":<28}{"load":>6}{"supply":>8}{"fit %":>8}   model [cm/V]')
    for item in fitted:
        print(_fit_row(item))
    for bag in args.bags:
        for line in measured_disturbances(bag):
            print(f'note: {line}')
    for item in fitted:
        if len(item.records) > 1:
            print(f'\n{item.model.name}: {len(item.records)} records merged')
            for bag, data in zip(args.bags, item.records):
                print(f'  {bag}: {data.u.size} samples, {data.timing.summary()}')
        else:
            print(f'\n{item.model.name}: {item.timing.summary()}')
        if item.delay is not None:
            print('\n'.join(fit_report.delay_lines(item.delay, args.sample_time)))
        if item.orders:
            print('\n'.join(fit_report.order_table(item.orders, item.result,
                                                   args.criterion)))
        print('\n'.join(fit_report.parameter_lines(item)))
        print('\n'.join(fit_report.spectral_lines(item)))
    if args.plot is not None:
        _write_fit_figures(fitted, args.plot)
    if args.output:
        folder = os.path.dirname(os.path.abspath(args.output))
        sources = ', '.join(os.path.relpath(os.path.abspath(bag), folder) for bag in args.bags)
        save_models_file(args.output, [item.model for item in fitted], 'cm',
                         f'pm-muscle fit of {sources}')
        print(f'wrote {args.output}')
    return 0


def _write_fit_figures(fitted, folder):
    import os

    from pm_muscle_ident.tool.fit_figures import fit_figure, FIGURE_SUFFIX
    os.makedirs(folder, exist_ok=True)
    for item in fitted:
        path = os.path.join(folder, item.model.name + FIGURE_SUFFIX)
        try:
            fit_figure(item, path)
        except ValueError as error:     # a fit too uncertain to draw plants from
            print(f'no figure for {item.model.name}: {error}')
            continue
        print(f'wrote {path}')


def _fit_row(item):
    model = item.model
    text = transfer_function(model.system)
    if item.first_order:
        b, a = item.first_order
        text = f'{b:.4f}/(s + {a:.4f})'
        if item.paper:
            text += (f'   paper {item.paper[0]:.4f}/(s + {item.paper[1]:.4f}): '
                     f'b {100 * (b / item.paper[0] - 1):+.1f} %, '
                     f'a {100 * (a / item.paper[1] - 1):+.1f} %')
    return (f'{model.name:<28}{model.load_kg:>6g}{model.supply_pressure_bar:>8g}'
            f'{model.fit_percent:>8.1f}   {text}')


def _run_recover(args):
    import os

    from pm_muscle_ident.files.bags import describe, recover_bag
    if args.output is not None:
        check_output_folder(args.output, must_exist=True)
    count = recover_bag(args.bag, args.output)
    written = args.bag if args.output is None else os.path.join(args.output,
                                                                os.path.basename(args.bag))
    print(f'recovered {count} messages: {describe(written)}')
    return 0


def _law_label(law):
    import os
    return law if law in LAW_NAMES else os.path.splitext(os.path.basename(law))[0]


def _run_experiment(args):
    import os

    from pm_muscle_ident.files.case_file import load_case, run_bag_name
    from pm_muscle_control.files.controller_file import law_from_spec
    from pm_muscle_ident.files.records import closed_loop_data
    from pm_muscle_ident.experiments.closed_loop_run import run_closed_loop
    check_output_folder(args.output)
    case = load_case(args.case)
    if args.samples:
        case = case.shortened(args.samples)
    laws = args.law or list(LAW_NAMES)
    for law in laws:       # a bad law is an error before anything runs; a doubtful one, said
        law_from_spec(law, case.sample_time_s, warn=lambda line: print(
            f'pm-muscle experiment: warning: {line}', file=sys.stderr))
    labels = [_law_label(law) for law in laws]
    if len(set(labels)) != len(labels):
        raise UsageError('two laws with the same name')
    models = _models(args.models)[0] if args.models else None
    folder = os.path.join(args.output, case.name)
    bags = {(law, run.label): os.path.join(folder, run_bag_name(_law_label(law), run))
            for law in laws for run in case.runs}
    taken = [bag for bag in bags.values() if os.path.exists(bag)]
    if taken:
        raise UsageError(f'{taken[0]} exists; bags are never overwritten')
    print(f'{case.title}: {len(case.runs)} run(s) x {len(laws)} law(s), N = {case.samples}',
          flush=True)
    rows, responses = [], []
    for law in laws:
        for run in case.runs:
            bag = bags[(law, run.label)]
            controller = law if law in LAW_NAMES else os.path.abspath(law)
            wall = run_closed_loop(case, run, _law_label(law), controller, bag,
                                   os.path.join(args.output, 'logs'))
            record = closed_loop_data(bag, case.samples)
            paper_rms = run.paper_rms(law)
            rows.append((_law_label(law), run.label, units.m_to_mm(record.rms()),
                         units.m_to_mm(record.rms(case.settle_s)), paper_rms))
            responses += [(_law_label(law), run.label, item) for item in record.responses()]
            print(f'  {_law_label(law)} {run.label}: {wall:.1f} s -> {bag}', flush=True)
    _print_rms(case, rows)
    if responses:
        _print_responses(responses)
    if models:
        _print_sensitivity_peaks(dict(zip(labels, laws)), models)
    return 0


def _print_sensitivity_peaks(laws, models):
    import os

    from pm_muscle_ident.reproduction.disturbance_sections import sensitivity_peaks
    from pm_muscle_ident.reproduction.pipeline import error_driven_controller
    loops = {label: error_driven_controller(law if law in LAW_NAMES else os.path.abspath(law))
             for label, law in laws.items()}
    skipped = [label for label, loop in loops.items() if loop is None]
    peaks = sensitivity_peaks(models, {label: (loop, -1) for label, loop in loops.items()
                                       if loop is not None})
    print('\nSensitivity peaks on each model (Ms = ||S||inf, Mt = ||T||inf; inf: unstable)')
    print(f'{"law":<12}' + ''.join(f'{m.name:>16}' for m in models))
    for label in dict.fromkeys(item.law for item in peaks):
        cells = [f'{item.ms:.2f} / {item.mt:.2f}' for item in peaks if item.law == label]
        print(f'{label:<12}' + ''.join(f'{cell:>16}' for cell in cells))
    for label in skipped:
        print(f'{label:<12}a discrete controller file: not computed')


def _print_responses(rows):
    from pm_muscle_control.core.closed_loop import RECOVERY_BAND_M
    print(f'\nDisturbances, as the bags record them (recovery into '
          f'±{units.m_to_mm(RECOVERY_BAND_M):g} mm; IAE until the next)')
    print(f'{"law":<12}{"run":<14}{"disturbance":<20}{"at [s]":>8}{"peak [mm]":>11}'
          f'{"recovery [s]":>14}{"IAE [mm s]":>12}')
    for label, run_label, item in rows:
        recovery = 'never' if item.recovery_s != item.recovery_s else f'{item.recovery_s:.2f}'
        print(f'{label:<12}{run_label:<14}{item.label:<20}{item.at_s:>8.2f}'
              f'{units.m_to_mm(item.peak_deviation):>11.3f}{recovery:>14}'
              f'{units.m_to_mm(item.iae):>12.3f}')


def _print_rms(case, rows):
    print(f'\nRMS, eq. (15) [mm] (settled: from {case.settle_s:g} s after each jump)')
    print(f'{"law":<12}{"run":<10}{"whole":>9}{"settled":>9}{"paper":>8}')
    for label, run_label, whole, settled, paper_rms in rows:
        paper_text = f'{paper_rms:.2f}' if paper_rms is not None else '-'
        print(f'{label:<12}{run_label:<10}{whole:>9.3f}{settled:>9.3f}{paper_text:>8}')


def _run_reproduce(args):
    import time

    from pm_muscle_ident.reproduction.reproduce import Reproduction
    started = time.monotonic()
    check_output_folder(args.output)
    reproduction = Reproduction(args.output, args.profile,
                                log=lambda text: print(text, flush=True))
    report = reproduction.run()
    print(f'\nreport: {report}  ({time.monotonic() - started:.0f} s)')
    return 0


def _models(path):
    from pm_muscle_ident.files.models_file import load_models_file
    models, unit, document = load_models_file(path)
    return models, unit, document


def _print_delay_note(models):
    from pm_muscle_ident.tool.fit_report import delay_note
    note = delay_note(models)
    if note:
        print(note)


def _print_matrix(names, matrix, digits=4):
    width = max(6, max(len(n) for n in names) + 1)
    print(' ' * width + ''.join(f'{n:>{digits + 4}}' for n in names))
    for name, row in zip(names, matrix):
        print(f'{name:<{width}}' + ''.join(f'{v:>{digits + 4}.{digits}f}' for v in row))


def _run_gap(args):
    models, unit, document = _models(args.models)
    if len(models) < 2:
        raise UsageError('the models file needs at least two models')
    # python-control only once the file is known good: a refusal takes a blink
    from pm_muscle_control.core.robust import gap_matrices, nominal_of
    names = [m.name for m in models]
    gaps, nugaps = gap_matrices([m.with_pade_delay for m in models], args.tol)
    print(f'{document.get("source", args.models)}: {len(models)} models, V -> {unit}')
    _print_delay_note(models)
    print('\ngap')
    _print_matrix(names, gaps)
    print('\nnu-gap')
    _print_matrix(names, nugaps)
    index, worst = nominal_of(gaps if args.metric == 'gap' else nugaps)
    print(f'\nnominal plant (eq. 11, {args.metric}): {names[index]}, largest {args.metric} '
          f'to the others {worst:.4f}')
    return 0


def _run_design(args):
    check_output(args.output)
    models, unit, _ = _models(args.models)
    names = [m.name for m in models]
    nominal = None
    if args.nominal is not None:
        if args.nominal not in names:
            raise UsageError(f'no model named {args.nominal!r} (have {", ".join(names)})')
        nominal = names.index(args.nominal)
    weight_coefficients = _weight(args)
    rig, conditions = twin_command.verification(args)
    # python-control only once every argument is known good: a refusal takes a blink
    import control

    from pm_muscle_control.files.controller_file import save_controller_file
    from pm_muscle_ident.reproduction.pipeline import loop_shaping_design
    weight = control.tf(*weight_coefficients)
    design = loop_shaping_design(models, weight, nominal, args.order, args.tol)
    _print_delay_note(models)
    chosen = models[design.nominal]
    if args.nominal is None and len(models) > 1:
        print(f'nominal plant (eq. 11): {chosen.name}, largest gap '
              f'{design.nominal_worst_gap:.4f}')
    weight_text = f'({polynomial(args.w1_num)})/({polynomial(args.w1_den)})'
    print(f'shaped plant W2*G*W1 with G = {chosen.name} ({unit}/V), W1 = {weight_text}')
    print(f'b_max = {design.b_max:.4f}  (gamma_min = {1.0 / design.b_max:.4f}), '
          f'gamma = {design.gamma:.4f}')
    print(f'controller K = W1*Ks*W2, order {design.controller.nstates}, positive feedback '
          '(u = K*y)')
    print(f'reduced to order {design.reduced.nstates}: K = '
          f'{transfer_function(control.tf(design.reduced))}  [V/{unit}]')
    print(f'\nrobustness: each plant inside the ball gap(W1*Gi, W1*G0) < b = '
          f'{1.0 / design.gamma:.4f}, and the loop with the reduced K stable')
    print(f'{"plant":<8}{"gap to G0":>11}{"shaped gap":>12}{"inside":>8}{"margin":>9}')
    for check in design.checks:
        print(f'{check.name:<8}{check.gap:>11.4f}{check.shaped_gap:>12.4f}'
              f'{"yes" if check.inside else "NO":>8}{check.margin:>9.4f}')
    held = [check for check in design.checks if check.worst_inside is not None]
    if held:
        print("\nwhat the data cannot rule out: the worst shaped gap over each fit's 99 % "
              "parameter region, the reduced K's margin there")
        print(f'{"plant":<8}{"worst gap":>11}{"inside":>8}{"margin":>9}')
        for check in held:
            print(f'{check.name:<8}{check.worst_shaped_gap:>11.4f}'
                  f'{"yes" if check.worst_inside else "NO":>8}{check.worst_margin:>9.4f}')
    save_controller_file(args.output, design.reduced,
                         f'ncfsyn on {chosen.name}, W1 = {weight_text}', feedback='positive',
                         input_unit=unit, margins=design.margins)
    print(f'\nwrote {args.output}: run it with  controller --ros-args -p law:={args.output}')
    if rig is not None:
        twin_command.verify_on(args.verify_on, rig, conditions, args.output)
    if design.robust_to_data is False:
        print("not robust to the data: a plant of a fit's 99 % region is outside the ball "
              '(exit status 1)')
    return 0 if design.robust and design.robust_to_data is not False else 1


def _run_step(args):
    from pm_muscle_ident.experiments.valve_step import run_valve_step  # imports rclpy: only here
    if args.step_time >= args.duration:
        raise UsageError('--step-time must come before the end of --duration')
    if args.csv is not None:
        import os
        folder = os.path.dirname(os.path.abspath(args.csv))
        if os.path.isdir(args.csv):
            raise UsageError(f'{args.csv} is a folder')
        if not os.path.isdir(folder):
            raise UsageError(f'{args.csv}: the folder {folder} does not exist')
        check_writable(args.csv, folder)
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
    from pm_muscle_control.core.step_response import step_metrics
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


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Run ``pm-muscle``; return the exit status."""
    from pm_muscle_ident.session.isolation import use_discovery_profile
    use_discovery_profile()   # before anything imports rclpy
    args = build_parser().parse_args(argv)
    # SIGTERM unwinds like SIGINT: node processes stopped, an unfinished bag removed.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        return args.run(args)
    except KeyboardInterrupt:
        print(f'pm-muscle {args.command}: interrupted', file=sys.stderr)
        return 130
    except (ValueError, ArithmeticError) as error:     # bad input: UsageError, files, numbers
        print(f'pm-muscle {args.command}: {error}', file=sys.stderr)
        return EXIT_USAGE
    except BrokenPipeError:
        # The reader of the output went away (``| head``): stop quietly, as Unix tools do.
        import os
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except (RuntimeError, OSError) as error:     # a run that failed; a disk, a permission
        print(f'pm-muscle {args.command}: {error}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
