"""The report's twin section: the twin against the simulated rig it was fitted to (no ROS)."""

from __future__ import annotations

import math

import numpy as np

from pm_muscle_ident.core.twin import PARAMETERS
from pm_muscle_ident.core.twin_fit import MAX_SPAN
from pm_muscle_ident.reproduction.formatting import heading, markdown_table
from pm_muscle_ident.reproduction.robustness_map import RobustnessMap
from pm_muscle_ident.reproduction.twin_checks import RecordCheck, TwinComparison

RECOVERY_TOLERANCE = 0.10
"""A parameter within this relative distance of its truth counts as recovered."""
HUNTING_FACTOR = 1.3
"""The twin predicts a law's hunting at a condition if it is within this factor of the rig's."""
LAW_TITLES = {'hinf': "H∞, paper's", 'designed': 'H∞, designed', 'pid': "PID, paper's"}


def twin_section(comparison: TwinComparison, sweep: RobustnessMap) -> list[str]:
    """Return the section: parameters beside the truth, held-out fits, the maps compared."""
    fit = comparison.fit
    lines = heading('A twin of the rig from its bags') + [
        "`pm-muscle twin` fitted the simulator's physical parameters to the nine PRBS bags "
        f'alone (the first 70 % of each), from {comparison.base}: a simulation-error fit on '
        f'the plant core from {fit.starts} start{"s" if fit.starts > 1 else ""} and three '
        f'along the friction\'s valley, {fit.rounds} round{"s" if fit.rounds > 1 else ""}, '
        f'{fit.evaluations} record replays in {fit.seconds:.1f} s '
        f'({fit.evaluations / fit.seconds:.0f} replays/s), RMS simulation error '
        f"{fit.rms_error * 1e3:.4f} mm over {fit.samples} samples (the potentiometer's noise "
        'is 0.05 mm). The twin is `twin_rig.yaml`, a parameters file the simulator loads '
        "(`--params-file`). The report knows the simulated rig's true parameters: each "
        'estimate is held against them.', '']
    lines += _parameter_table(comparison) + ['']
    lines += _checks_lines(comparison.checks) + ['']
    lines += ["![The twin and the Table 1 fit on the H∞ law's closed-loop run at 4 kg, 5 bar]"
              '(figures/twin.png)', '']
    lines += _map_lines(comparison, sweep) + ['']
    lines += _hunting_lines(comparison) + ['']
    return lines


def _parameter_table(comparison: TwinComparison) -> list[str]:
    rows, recovered, identifiable, missed = [], 0, 0, []
    for estimate in comparison.fit.parameters:
        if estimate.status == 'base':
            continue
        truth = comparison.truth[estimate.name]
        inside = estimate.low <= truth <= estimate.high if estimate.identifiable else None
        close = (abs(estimate.value - truth) <= RECOVERY_TOLERANCE * abs(truth) if truth
                 else abs(estimate.value) <= 1e-12)
        if estimate.identifiable:
            identifiable += 1
            recovered += bool(inside or close)
            if not (inside or close):
                missed.append(estimate.name)
        interval = (f'{estimate.low:.4g} – {estimate.high:.4g}'
                    if math.isfinite(estimate.low) and math.isfinite(estimate.high) else '—')
        sigma = f' ± {estimate.sigma:.2g}' if math.isfinite(estimate.sigma) else ''
        verdict = ('yes' if estimate.identifiable else
                   f'no ({estimate.reason}): held at {estimate.value:.4g}')
        rows.append((estimate.name, PARAMETERS[estimate.name].unit, f'{estimate.base:.4g}',
                     f'{estimate.value:.4g}{sigma}', f'{truth:.4g}', interval,
                     '—' if inside is None else ('yes' if inside else 'no'),
                     'yes' if close else 'no', verdict))
    text = (f'{recovered} of the {identifiable} identifiable parameters are within '
            f'{RECOVERY_TOLERANCE * 100:g} % of their truth or hold it in their 99 % interval'
            + (f' (not: {", ".join(missed)})' if missed else '') + '. A '
            f'parameter whose 99 % interval spans more than ×{MAX_SPAN:g}, or an effect whose '
            'interval includes 0, is not identifiable from these bags: an effect is then '
            'held at 0, any other at its start, and the fit is redone without it. σ is the '
            'sandwich estimate of correlated simulation errors (batch means over their '
            'correlation time), a local one: a parameter the records barely see (the '
            "valve's hysteresis under a PRBS that drives the valve end to end) can miss its "
            'truth by more than its interval says.')
    return [text, ''] + markdown_table(
        ('parameter', 'unit', 'start', 'twin ± σ', 'truth', '99 % interval',
         'truth inside', f'within {RECOVERY_TOLERANCE * 100:g} %', 'identifiable'), rows)


def _checks_lines(checks: tuple[RecordCheck, ...]) -> list[str]:
    rows = []
    for check in checks:
        linear = (f'{check.linear_fit_percent:.1f}' if math.isfinite(check.linear_fit_percent)
                  else '—')
        gain = f'{check.gain_points:+.1f}' if math.isfinite(check.gain_points) else '—'
        name = check.name.rstrip('/').split('/')[-1]
        rows.append((name, f'{check.load_kg:g}', f'{check.supply_bar:g}', check.part,
                     f'{check.twin_fit_percent:.1f}', linear, gain,
                     f'{"yes" if check.white else "no"} (p = {check.whiteness_p:.2g})'))
    gains = [c.gain_points for c in checks if c.part == 'whole' and math.isfinite(c.gain_points)]
    held = [c.gain_points for c in checks
            if c.part == 'held-out' and math.isfinite(c.gain_points)]
    text = ("The simulation fit (MATLAB `compare`'s, 100·(1 − ‖y − ŷ‖/‖y − ȳ‖)) of the twin "
            "beside the first-order linear fit: on each PRBS bag's held-out last 30 % (its own "
            'ARMAX fit of the first 70 %), and on the held-out closed-loop identification bags '
            '(whole, both models from the PRBS bags alone: the Table 1 fit at the condition).')
    if held:
        text += (f' The twin gains {min(held):+.1f} to {max(held):+.1f} points on the '
                 'held-out PRBS parts')
        text += (f' and {min(gains):+.1f} to {max(gains):+.1f} on the closed-loop bags.'
                 if gains else '.')
    return [text, ''] + markdown_table(
        ('record', 'load [kg]', 'supply [bar]', 'part', 'twin [%]', 'linear [%]', 'gain',
         'twin errors white (1 %)'), rows)


def _map_lines(comparison: TwinComparison, sweep: RobustnessMap) -> list[str]:
    rows = []
    for law, twin_status in comparison.twin_map.items():
        rig_status = np.asarray(sweep.laws[law].status, dtype=object)
        twin_array = np.asarray(twin_status, dtype=object)
        same = float(np.mean(rig_status == twin_array))
        differ = [f'{sweep.loads_kg[i]:g} kg {sweep.supplies_bar[j]:g} bar '
                  f'({rig_status[i, j]} → {twin_array[i, j]})'
                  for i, j in zip(*np.nonzero(rig_status != twin_array))]
        rows.append((LAW_TITLES.get(law, law), f'{same:.1%}',
                     f'{int(np.sum(rig_status == "unstable"))} / '
                     f'{int(np.sum(twin_array == "unstable"))}',
                     '; '.join(differ[:6]) + (f' and {len(differ) - 6} more'
                                              if len(differ) > 6 else '') or '—'))
    return ["The robustness map's test run on the twin over the same grid "
            f'({len(sweep.loads_kg)} loads × {len(sweep.supplies_bar)} supplies): the share of '
            'points the twin classifies as the rig does (stable / out of reach / unstable).',
            ''] + markdown_table(('law', 'classified as on the rig', 'unstable: rig / twin',
                                  'points that differ (rig → twin)'), rows)


def _hunting_lines(comparison: TwinComparison) -> list[str]:
    rows, predicted, total = [], 0, 0
    for index, (load, bar) in enumerate(comparison.conditions):
        cells = []
        for law in comparison.rig_hunting:
            rig = comparison.rig_hunting[law][index]
            twin = comparison.twin_hunting[law][index]
            ratio = twin / rig if rig > 0 and math.isfinite(twin) else math.nan
            total += 1
            predicted += bool(math.isfinite(ratio) and
                              1.0 / HUNTING_FACTOR <= ratio <= HUNTING_FACTOR)
            cells.append(f'{rig * 1e3:.2f} / {twin * 1e3:.2f} (×{ratio:.2f})')
        rows.append((f'{load:g}', f'{bar:g}', *cells))
    laws = [LAW_TITLES.get(law, law) for law in comparison.rig_hunting]
    return [f'The hunting (the largest peak to peak of the detrended contraction in the '
            f"test's steady windows) at the nine Table 1 conditions, rig / twin [mm]: "
            f"{predicted} of {total} within ×{HUNTING_FACTOR:g} of the rig's.", ''] + \
        markdown_table(('load [kg]', 'supply [bar]', *laws), rows)
