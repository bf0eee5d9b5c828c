"""``pm-muscle twin`` and ``design --verify-on``: their arguments, checks and output.

Imports on demand, as :mod:`~pm_muscle_ident.tool.cli` does: the help and the
argument checks need the standard library alone.
"""

import argparse
from typing import Any, Sequence

from pm_muscle_ident.core.model_choices import LOAD_RANGE_KG, SUPPLY_RANGE_BAR
from pm_muscle_ident.tool.arguments import (add_bag_selection, check_output, check_output_folder,
                                            finite, UsageError)
from pm_muscle_sim.model import plant, units


def add_parser(sub: Any) -> None:
    """Add the ``twin`` command to the subcommands ``sub``."""
    twin = sub.add_parser('twin', help="fit the simulator's physical parameters to bags: a "
                          'twin of the rig')
    twin.add_argument('bags', nargs='+', help='rosbag2 bags of PRBS or closed-loop runs, at '
                      'any conditions')
    twin.add_argument('--output', metavar='RIG.yaml',
                      help='write the twin as a simulator parameters file (never overwritten)')
    twin.add_argument('--validate', action='append', default=[], metavar='BAG',
                      help='a bag to hold the twin against (not fitted); repeat for several')
    twin.add_argument('--free', metavar='NAME,...',
                      help="the parameters to fit (default: the effects, the valve's "
                           "proportional band and conductances, and the muscle's gains)")
    twin.add_argument('--fix', action='append', default=[], metavar='NAME=VALUE',
                      help='hold a parameter at a value (SI); repeat for several')
    twin.add_argument('--bounds', action='append', default=[], metavar='NAME=LOW:HIGH',
                      help='search a free parameter within [LOW, HIGH] (SI); repeat')
    twin.add_argument('--base', metavar='PARAMS',
                      help='start from the rig of a simulator parameters file (default: the '
                           "simulator's defaults)")
    twin.add_argument('--starts', type=finite(int, 1, 50), default=1,
                      help='starts of the first search: the base rig, then drawn ones '
                           '(default 1); with friction free, three more along its valley')
    twin.add_argument('--max-iterations', type=finite(int, 1, 10000), default=40,
                      help='iterations of the search from its best start (default 40)')
    twin.add_argument('--seed', type=finite(int, 0, 2 ** 31 - 1), default=0,
                      help='seed of the extra starts')
    twin.add_argument('--jobs', type=finite(int, 1, 256),
                      help='processes (default: one per core)')
    twin.add_argument('--plot', metavar='DIR',
                      help='write DIR/twin_<record>.png: measured, twin and linear model on '
                           'each validation record (the first estimation record without one)')
    twin.add_argument('--sample-time', type=finite(float, 1e-4, 1.0), default=0.01,
                      help='sample time of the records [s] (default 0.01)')
    twin.add_argument('--load-kg', type=finite(float, *LOAD_RANGE_KG),
                      help='load of the records [kg], for bags that record none')
    twin.add_argument('--supply-bar', type=finite(float, *SUPPLY_RANGE_BAR),
                      help='supply pressure of the records [bar], for bags that record none')
    add_bag_selection(twin)
    twin.set_defaults(run=run)


def _named_values(items, option, parse_value):
    """Return {name: value} of ``NAME=VALUE`` arguments, or raise UsageError."""
    from pm_muscle_ident.core.twin import PARAMETERS
    values = {}
    for item in items:
        name, equals, text = item.partition('=')
        name = name.strip()
        if not equals:
            raise UsageError(f'{option} {item!r}: expected NAME=VALUE')
        if name not in PARAMETERS:
            raise UsageError(f'{option}: unknown parameter {name!r} (one of '
                             f'{", ".join(PARAMETERS)})')
        if name in values:
            raise UsageError(f'{option}: {name} given twice')
        values[name] = parse_value(text, f'{option} {name}')
    return values


def _number(text, where):
    try:
        value = float(text)
    except ValueError:
        raise UsageError(f'{where}: {text!r} is not a number') from None
    if value != value or value in (float('inf'), float('-inf')):
        raise UsageError(f'{where}: {text!r} is not a finite number')
    return value


def _interval(text, where):
    low, colon, high = text.partition(':')
    if not colon:
        raise UsageError(f'{where}: expected LOW:HIGH, got {text!r}')
    low, high = _number(low, where), _number(high, where)
    if not low < high:
        raise UsageError(f'{where}: LOW must be below HIGH, got {text!r}')
    return low, high


def _twin_options(args):
    from pm_muscle_ident.core.twin import DEFAULT_FREE, PARAMETERS, TwinOptions
    free = DEFAULT_FREE
    if args.free is not None:
        free = tuple(name.strip() for name in args.free.split(',') if name.strip())
        unknown = [name for name in free if name not in PARAMETERS]
        if unknown:
            raise UsageError(f'--free: unknown parameter {unknown[0]!r} (one of '
                             f'{", ".join(PARAMETERS)})')
    fixed = _named_values(args.fix, '--fix', _number)
    if args.free is None:
        free = tuple(name for name in free if name not in fixed)
    bounds = _named_values(args.bounds, '--bounds', _interval)
    try:
        return TwinOptions(free=free, fixed=fixed, bounds=bounds, starts=args.starts,
                           max_iterations=args.max_iterations, seed=args.seed)
    except ValueError as error:
        raise UsageError(str(error)) from None


def run(args: argparse.Namespace) -> int:
    """Run ``pm-muscle twin``."""
    import time

    from pm_muscle_ident.core.twin_fit import check_options, fit_twin
    from pm_muscle_ident.files.twin_file import bag_record, check_distinct, read_rig
    from pm_muscle_ident.reproduction import twin_checks
    from pm_muscle_ident.reproduction.fitting import model_names
    from pm_muscle_sim.model.plant import Rig
    check_output(args.output)
    if args.plot is not None:
        check_output_folder(args.plot)
    options = _twin_options(args)
    base = read_rig(args.base) if args.base is not None else Rig()
    check_options(base, options)
    model_names(list(args.bags) + list(args.validate))     # each bag once
    selection = {'command_topic': args.command_topic, 'joint': args.joint, 'time': args.time,
                 'measurement_topic': args.measurement_topic, 'source': args.source}

    def read(path, role):
        try:
            return bag_record(path, args.sample_time, args.load_kg,
                              args.supply_bar, **selection)
        except ValueError as error:
            text = str(error)
            raise type(error)(text if role == 'estimation' else f'--validate {text}') from None

    estimation = [read(path, 'estimation') for path in args.bags]
    validation = [read(path, 'validation') for path in args.validate]
    check_distinct(estimation + validation)
    print(f'{len(estimation)} record(s) to fit, {len(validation)} to validate on; '
          f'{len(options.free)} free parameters, {options.starts} start(s)', flush=True)
    for item in estimation + validation:
        kind = 'closed loop' if item.closed_loop else 'open loop'
        print(f'  {item.path}: {item.record.u.size} samples, {item.record.load_kg:g} kg, '
              f'{item.record.supply_pressure / 1e5:g} bar, {kind}; {item.timing_summary}')
    records = [item.record for item in estimation]
    started = time.perf_counter()
    fit = fit_twin(records, base, options, processes=args.jobs,
                   log=lambda line: print(line, flush=True))
    seconds = time.perf_counter() - started
    print(f'\nfitted in {seconds:.1f} s: {fit.evaluations} record replays '
          f'({fit.evaluations / seconds:.0f}/s), {fit.rounds} round(s); RMS simulation error '
          f'{fit.rms_error * 1e3:.4f} mm over {fit.samples} samples')
    print('\n'.join(twin_checks.parameter_table(fit)))
    print('\n'.join(twin_checks.correlation_lines(fit)))
    if fit.dropped:
        print(f'not identifiable from these bags, held (an effect that 0 is within the 99 % '
              f'interval of at 0, any other at its default) and fitted again without them: '
              f'{", ".join(fit.dropped)}')
    print('\nsimulation fit (MATLAB compare), the twin beside the first-order linear fit:')
    checks = [twin_checks.estimation_check(fit.rig, r) for r in records]
    checks += [twin_checks.validation_check(fit.rig, item.record, records)
               for item in validation]
    print('\n'.join(twin_checks.check_table(checks)))
    if args.plot is not None:
        _figures(args.plot, fit, [item.record for item in validation] or records[:1], records)
    if args.output:
        _write(args.output, args.bags, fit, options)
    return 0


def _figures(folder, fit, shown, records):
    """Draw the twin on each record of ``shown`` into ``folder``."""
    import os

    from pm_muscle_ident.reproduction import twin_checks
    from pm_muscle_ident.reproduction.fitting import model_names
    os.makedirs(folder, exist_ok=True)
    for name, record in zip(model_names([r.name for r in shown]), shown):
        path = os.path.join(folder, f'twin_{name}.png')
        twin_checks.twin_figure(fit.rig, record, records, path)
        print(f'wrote {path}')


def _write(output, bags, fit, options):
    """Write the twin's parameters file, headed by the bags and the fit."""
    import os

    from pm_muscle_ident.files.twin_file import write_parameters
    folder = os.path.dirname(os.path.abspath(output))
    sources = ', '.join(os.path.relpath(os.path.abspath(bag), folder) for bag in bags)
    header = [f'pm-muscle twin of the rig that recorded {sources}',
              f'free: {", ".join(fit.correlation_names)}',
              f'not identifiable, held: {", ".join(fit.dropped) or "none"}',
              f'RMS simulation error {fit.rms_error * 1e3:.4f} mm over {fit.samples} samples, '
              f'{fit.rounds} round(s), {options.starts} start(s)']
    write_parameters(output, fit, header)
    print(f'wrote {output}: run it with  simulator --ros-args --params-file {output}')


def verification(args: argparse.Namespace) -> Any:
    """Return (rig, conditions) of --verify-on and --verify-at, or (None, None)."""
    if args.verify_on is None:
        if args.verify_at:
            raise UsageError('--verify-at names conditions for --verify-on: give it too')
        return None, None
    from pm_muscle_ident.files.twin_file import read_rig
    from pm_muscle_ident.reproduction.sweep import LOADS_KG, SUPPLIES_BAR
    rig = read_rig(args.verify_on)
    conditions = []
    for item in args.verify_at:
        load, colon, supply = item.partition(':')
        if not colon:
            raise UsageError(f'--verify-at {item!r}: expected LOAD:SUPPLY, in kg:bar')
        try:
            load = finite(float, plant.MIN_LOAD_KG, plant.MAX_LOAD_KG)(load)
            supply = finite(float, units.pa_to_bar(plant.MIN_SUPPLY_PRESSURE),
                            units.pa_to_bar(plant.MAX_SUPPLY_PRESSURE))(supply)
        except argparse.ArgumentTypeError as error:
            raise UsageError(f'--verify-at {item!r}: {error}') from None
        conditions.append((load, supply))
    if not conditions:
        conditions = [(load, supply) for load in LOADS_KG for supply in SUPPLIES_BAR]
    return rig, conditions


def verify_on(path: str, rig: Any, conditions: Sequence[tuple[float, float]],
              controller: Any) -> Any:
    """Print the robustness map's verdict for the designed law and the paper's on ``rig``."""
    from pm_muscle_ident.reproduction.sweep import OSCILLATION_LIMIT_M, STATUSES, UNSTABLE
    from pm_muscle_ident.reproduction.twin_checks import run_points
    specs = {'designed': controller, 'hinf': 'hinf', 'pid': 'pid'}
    print(f"\non {path}: the robustness map's test (a 20 ± 5 mm square wave, hunting under "
          f'{OSCILLATION_LIMIT_M * 1e3:g} mm peak to peak) at {len(conditions)} condition(s)',
          flush=True)
    results = run_points(specs, conditions, rig)
    print(f'{"law":<10}' + ''.join(f'{status:>14}' for status in STATUSES) +
          f'{"worst hunting":>15}')
    for law, points in results.items():
        counts = [sum(p.status == status for p in points) for status in STATUSES]
        hunting = [p.hunting for p in points if p.hunting == p.hunting]
        worst = f'{max(hunting) * 1e3:.2f} mm' if hunting else '—'
        print(f'{law:<10}' + ''.join(f'{count:>14}' for count in counts) + f'{worst:>15}')
    for law, points in results.items():
        bad = [(c, p) for c, p in zip(conditions, points) if p.status == UNSTABLE]
        if bad:
            listed = ', '.join(f'{load:g} kg {bar:g} bar ({p.hunting * 1e3:.2f} mm)'
                               for (load, bar), p in bad[:12])
            more = f' and {len(bad) - 12} more' if len(bad) > 12 else ''
            print(f'{law} hunts or fails at: {listed}{more}')
    if len(conditions) <= 12:
        print(f'\n{"load":>6}{"supply":>8}' + ''.join(f'{law:>22}' for law in specs))
        for index, (load, bar) in enumerate(conditions):
            cells = ''.join(f'{results[law][index].status:>13}'
                            f'{results[law][index].hunting * 1e3:>7.2f}mm' for law in specs)
            print(f'{load:>6g}{bar:>8g}{cells}')
