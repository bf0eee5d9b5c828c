"""The report's robustness section: the sweep's map, the laws' own edge and the guarantee."""

import math

import numpy as np

from pm_muscle_ident.reproduction.formatting import heading, markdown_table, mm_range
from pm_muscle_ident.reproduction.robustness_map import GUARANTEE_CLASSES, RobustnessMap
from pm_muscle_ident.reproduction.sweep import OSCILLATION_LIMIT_M, OUT_OF_REACH, STABLE, UNSTABLE
from pm_muscle_sim.model import paper, units


def sweep_section(sweep: RobustnessMap) -> list[str]:
    """Return the robustness map, its boundary and the gap-metric guarantee.

    ``sweep`` is the run's
    :class:`~pm_muscle_ident.reproduction.robustness_map.RobustnessMap`.
    """
    lines = heading('Robustness beyond the paper') + [_criterion_text(sweep), '']
    hunting = _hunting_text(sweep)
    if hunting:
        lines += [hunting, '']
    lines += _outcome_table(sweep) + ['']
    probe = _gain_probe_text(sweep)
    if probe:
        lines += [probe, '']
    lines += ['![Robustness map](figures/sweep.png)', ''] + _guarantee_lines(sweep)
    return lines + ['![Gap-metric guarantee](figures/guarantee.png)', '']


def _criterion_text(sweep):
    """Say what the sweep ran and by which criterion it judged each point."""
    test, loads, supplies = sweep.test, sweep.loads_kg, sweep.supplies_bar
    limit = units.m_to_mm(OSCILLATION_LIMIT_M)
    return (f'Square wave {units.m_to_mm(test.offset_m):g} ± '
            f'{units.m_to_mm(test.amplitude_m):g} mm, period {test.period_s:g} s, '
            f'{test.samples} samples, on the realistic model (plant core) at {len(loads)} '
            f'loads ({loads[0]:g}–{loads[-1]:g} kg) × {len(supplies)} supply pressures '
            f'({supplies[0]:g}–{supplies[-1]:g} bar), and at the midpoints between grid '
            'neighbours of which one is unstable (the boundary). Criterion, over the last 3 s '
            'of every half-period after the first (which starts from the deflated muscle): '
            '**unstable** if the contraction less its linear trend varies by '
            f'{limit:g} mm peak to peak or more (a limit cycle above that amplitude, or a '
            'divergence), or its mean misses the reference by 3 mm or more with the valve not '
            'saturated; **out of reach** if it misses by 3 mm or more with the valve at a '
            'limit for 90 % of the window (the muscle cannot lift the load to the reference: '
            'a static limit, not instability); **stable** otherwise: a bounded hunting under '
            f'{limit:g} mm counts as stable (`pm_muscle_ident/reproduction/sweep.py`).')


def _hunting_text(sweep):
    """Say, from the sweep's measured amplitudes, where the criterion's 1.5 mm lies."""
    loads, supplies = sweep.loads_kg, sweep.supplies_bar
    table_1 = [(loads.index(load), supplies.index(bar)) for load, bar in paper.CONDITIONS
               if load in loads and bar in supplies]
    parts, unstable, highest = [], [], 0.0
    for law, entry in sweep.laws.items():
        at_table_1 = [entry.hunting[i, j] for i, j in table_1
                      if math.isfinite(entry.hunting[i, j])]
        if at_table_1:
            parts.append(f'{law} {mm_range(at_table_1)} mm')
            highest = max(highest, max(at_table_1))
        unstable += [v for v in entry.hunting[entry.status == UNSTABLE]
                     if v >= OSCILLATION_LIMIT_M]
    if not parts:
        return ''
    text = ("No law settles exactly on the realistic rig: with integral action the braid's "
            'friction, whose breakaway force grows with the pressure, makes it hunt, the more '
            "the higher the supply pressure and the load. Peak to peak (the potentiometer's "
            f"noise included), at the {len(table_1)} of Table 1's conditions on the grid: "
            f'{"; ".join(parts)}')
    if unstable:
        where = ("above the hunting at the paper's conditions" if highest < OSCILLATION_LIMIT_M
                 else "which some of the paper's conditions cross")
        text += (f'; at the points the criterion judges unstable {mm_range(unstable)} mm. The '
                 f'{units.m_to_mm(OSCILLATION_LIMIT_M):g} mm is a line drawn on that continuum, '
                 f"{where}, not a gap between two kinds of motion (the ideal model's hunting "
                 'at the points where the guarantee is broken is given below)')
    return text + '.'


def _outcome_table(sweep):
    """Return the table of each law's stable, out-of-reach and unstable points."""
    rows = []
    for law, entry in sweep.laws.items():
        values = units.m_to_mm(entry.rms_settled)
        stable = entry.stable
        rows.append((law, f'{int(stable.sum())}/{entry.status.size}',
                     str(int((entry.status == OUT_OF_REACH).sum())),
                     str(int((entry.status == UNSTABLE).sum())),
                     f'{np.nanmedian(values[stable]):.3f}' if stable.any() else '—',
                     f'{np.nanmax(values[stable]):.3f}' if stable.any() else '—',
                     str(len(entry.boundary))))
    return markdown_table(('controller', 'stable', 'out of reach', 'unstable',
                           'median settled RMS of the stable [mm]', 'worst [mm]',
                           'boundary points'), rows)


def _gain_probe_text(sweep):
    """Say where each law's own stability edge is: its gain multiplied at the nominal's point."""
    load, supply, probe = sweep.gain_probe
    swing_mm = 2.0 * units.m_to_mm(sweep.test.amplitude_m)
    parts, largest = [], 0.0
    for law, points in probe.items():
        parts.append(f'{law} ' + ', '.join(
            f'×{factor:g} {status} ({units.m_to_mm(hunting):.2f} mm)'
            for factor, status, hunting in points))
        largest = max([largest] + [units.m_to_mm(h) for _, _, h in points])
    calm = [law for law, entry in sweep.laws.items() if UNSTABLE not in entry.status]
    # Where the muscle can reach the reference for some law: elsewhere it hardly moves.
    reachable = np.any([entry.status != OUT_OF_REACH for entry in sweep.laws.values()], axis=0)
    fitted = [model for row, keep in zip(sweep.local_models, reachable)
              for model, kept in zip(row, keep) if model and kept]
    b = [model[0] for model in fitted]
    a = [model[1] for model in fitted]
    loads, supplies = sweep.loads_kg, sweep.supplies_bar
    nominal = (sweep.local_models[loads.index(load)][supplies.index(supply)]
               if load in loads and supply in supplies else None)
    raised = (f' — at most ×{max(b) / nominal[0]:.2f} the {nominal[0]:.3f} cm/V at the '
              "nominal plant's condition" if nominal else '')
    text = ("**Where the loops' own edge is.** Where the reference is within reach the local "
            f"models' b spans {min(b):.3f}–{max(b):.3f} cm/V{raised} — and a "
            f'{min(a):.2f}–{max(a):.2f} 1/s: the conditions lower the loop gain far more '
            "than they raise it. So at the nominal plant's condition "
            f'({load:g} kg, {supply:g} bar) each law ran with its '
            'gain multiplied (peak-to-peak hunting): ' + '; '.join(parts) + '. ')
    if math.isfinite(largest) and largest < swing_mm:
        text += ('None of them diverges: the largest hunting, '
                 f"{largest:.2f} mm, is under the test's own {swing_mm:g} mm swing. "
                 "The valve's regulator and the muscle's slow pressure dynamics turn a higher "
                 'gain into a faster, bounded hunting, not into a growing oscillation: on this '
                 "rig the only stability edge is the hunting's amplitude, which is what the "
                 'unstable regions of the map are (the criterion above)')
        if calm:
            text += (f', and {", ".join(calm)} never reaches it: it has no unstable region '
                     "over the whole grid, whose supply range ends at the model's limit (the "
                     "paper's deflation damping, eq. 4, vanishes at 7.47 bar), nor at its gain "
                     f'×{max(f for f, _, _ in probe[calm[0]]):g}')
        text += '.'
    return text


def _guarantee_lines(sweep):
    """Return the gap-metric guarantee: what it says, its table, and where it is broken."""
    lines = ["**The gap-metric guarantee.** At every grid point the recorder's PRBS experiment "
             'identifies the local first-order model G (on the plant core, fitted as '
             '`pm-muscle fit` fits a bag), and its ν-gap to the nominal plant '
             f"{sweep.nominal} is held against each law's stability margin b(G0, K): "
             "Vinnicombe's theorem guarantees a stable loop wherever δν(G0, G) < b(G0, K) — "
             'for the linear model. A loop-shaping law K = W1·K∞ has a second guarantee on the '
             "shaped plants, δν(W1·G0, W1·G) < b(W1·G0, K∞) (the paper's b_max), where "
             "K∞ = K/W1 is proper (the paper's eq. 14; not the reduced design's, whose K is "
             'biproper). How it held on the nonlinear rig:', '']
    rows = []
    worst = sweep.worst_nugap is not None
    for law, entry in sweep.laws.items():
        classes = entry.guarantee_classes()
        counts = [int((classes == k).sum()) for k in range(len(GUARANTEE_CLASSES))]
        shaped = entry.shaped_margin
        row = [law, f'{entry.margin:.4f}', f'{shaped:.4f}' if shaped else '—',
               str(counts[0] + counts[4]), str(counts[4])]
        if worst:
            held = entry.guarantee_classes(worst=True)
            row += [str(int(((held == 0) | (held == 4)).sum())), str(int((held == 4).sum()))]
        rows.append(tuple(row + [str(counts[1]), str(counts[3]), str(counts[2])]))
    lines += markdown_table(('controller', 'b(G0, K)', 'b(W1·G0, K∞)', 'points guaranteed',
                             'of which unstable')
                            + (('guaranteed for every plant its data allow',
                                'of which unstable') if worst else ())
                            + ('stable, not guaranteed', 'unstable', 'out of reach'), rows)
    if worst:
        lines += ['', _worst_case_text(sweep)]
    lines += ['', 'The guarantee is sufficient, not necessary: the loop is stable far outside '
              'the ball (the yellow cells), because b(G0, K) bounds the worst perturbation of '
              "any kind at any frequency, while the rig's conditions only move b and a. Where "
              'it is broken (black cells), the same point on the ideal model tells the linear '
              'theory from the rig:', '']
    lines += [_broken_line(law, entry.broken) for law, entry in sweep.laws.items()]
    return lines + ['']


def _worst_case_text(sweep):
    """Say what holding each local model's 99 % region against the margins changed."""
    plain = sweep.worst_nugap - sweep.nugap
    shaped = sweep.worst_shaped_nugap - sweep.shaped_nugap
    modelled = np.array([[model is not None for model in row] for row in sweep.local_models])
    lost = {law: int((entry.guaranteed & ~entry.guaranteed_worst).sum())
            for law, entry in sweep.laws.items()}
    return ('**What the data cannot rule out.** Each local model is itself an estimate: its '
            "fit's covariance gives a 99 % parameter region, and the guarantee above is held "
            'again against the worst plant of each region (96 plants on its boundary and on '
            "two shells inside; `pm_muscle_ident/core/region.py`). Over the grid's "
            f'{int(modelled.sum())} local models the region adds '
            f'{_median_and_largest(plain[modelled])} to δν(G0, G) and '
            f'{_median_and_largest(shaped[modelled])} to δν(W1·G0, W1·G) (median, largest). '
            'Points guaranteed for the estimate but not for every plant its data allow: '
            + ', '.join(f'{law} {count}' for law, count in lost.items())
            + ". The regions rest on the fits' covariances, which assume white residuals: "
            'where the residual tests fail (Identification above) they understate what the '
            "data cannot rule out. And they hold linear models only: friction's limit cycles "
            'are not among them (the points unstable inside the ball, below).')


def _median_and_largest(values):
    """Return 'median, largest' of ``values`` to four decimals."""
    return f'{float(np.median(values)):.4f}, {float(np.max(values)):.4f}'


def _broken_line(law, broken):
    """Return the bullet of one law's points unstable inside its guaranteed ball."""
    if not broken:
        return f'- {law}: no point inside the ball is unstable.'
    linear = [f'{p.load_kg:g} kg {p.supply_bar:g} bar' for p in broken
              if p.ideal_status != STABLE]
    ideal_hunting = [p.ideal_hunting for p in broken
                     if p.ideal_status == STABLE and math.isfinite(p.ideal_hunting)]
    return (f'- {law}: unstable inside the ball at '
            + ', '.join(f'{p.load_kg:g} kg {p.supply_bar:g} bar' for p in broken)
            + f'; the ideal model is stable at {len(broken) - len(linear)} of {len(broken)}'
            + (f' (hunting {mm_range(ideal_hunting)} mm there)' if ideal_hunting else '')
            + (": there the rig's friction, not the linear loop, makes the law hunt above "
               f'the {units.m_to_mm(OSCILLATION_LIMIT_M):g} mm of the criterion (a stick-slip '
               'limit cycle, which a linear guarantee does not cover)'
               if len(linear) < len(broken) else '')
            + (f'; at {", ".join(linear)} the ideal model oscillates too: there the guarantee '
               'itself fails on the nonlinear plant, whose first-order local model does not '
               'capture what makes the loop oscillate' if linear else '') + '.')
