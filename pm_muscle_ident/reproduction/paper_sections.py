"""The report's sections on the paper: Table 1, Table 2, the design, Tables 3-5, the targets.

Each returns the Markdown lines of one section, from what the stages wrote.
"""

import dataclasses
import math
import os
from typing import Any, Mapping, Sequence

import numpy as np

from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.core.residuals import independence_text, whiteness_text
from pm_muscle_ident.files.case_file import Case
from pm_muscle_ident.files.models_file import Model
from pm_muscle_ident.reproduction.documents import (CoreReplays, DesignSummary, GapTable, RmsTable,
                                                    SpectralChecks, WeightStudy)
from pm_muscle_ident.reproduction.formatting import (frequency_span, heading, markdown_table,
                                                     polynomial)
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.model.sensor import PotentiometerParameters

FACTOR = 2.0
"""A simulated RMS differing from the paper's by more than this factor is explained."""

_SENSOR = PotentiometerParameters()

REASONS = {
    'whole': ('Whole run, above the paper', 'the paper does not say where its RMS window '
              'starts, but its figures (0.16–0.46 mm) cannot include the transients of its steps: '
              'one sample of a 10 mm error alone gives 0.29 mm over N = 1200. The whole-run '
              'figures here include every transient, from the deflated start and after each '
              'edge, so the settled part is the comparable column.'),
    'slow': ('Settled part, above the paper', 'the loop has not converged when the settled part '
             "starts: the paper's PID leaves a slow closed-loop mode on this plant, which the "
             "rig's effects do not change (docs/calibration.md measures it)."),
    'ideal': ('Settled part, below the paper', "the simulated rig's error settles closer than "
              "the paper's rig's: the effects calibrated in docs/calibration.md (friction, dead "
              'band, delay) make the loop hunt, but not as much as the paper reports at these '
              "points; the floor is the potentiometer's noise "
              f'({units.m_to_mm(_SENSOR.noise_stddev):.2g} mm) and ADC step '
              f'({units.m_to_mm(_SENSOR.resolution):.2g} mm).'),
}
"""Why a simulated RMS differs from the paper's by more than :data:`FACTOR`, by kind."""


def _differences(case, law, label, whole, settled, paper_value):
    """Return [(reason, text)] for the figures of a run over FACTOR from the paper's."""
    found: list[tuple[str, str]] = []
    if paper_value is None:
        return found
    where = f'{case.name} {label} {law}'
    if whole > FACTOR * paper_value:
        found.append(('whole', f'{where} ×{whole / paper_value:.0f}'))
    if settled > FACTOR * paper_value:
        found.append(('slow', f'{where} ×{settled / paper_value:.1f}'))
    elif settled < paper_value / FACTOR:
        found.append(('ideal', f'{where} ×{settled / paper_value:.2f}'))
    return found


def identification_section(profile: Any, models: Sequence[Model],
                           ideal: CoreReplays) -> list[str]:
    """Return Table 1 beside the paper's and the ideal model's."""
    lines = heading('Identification (Table 1)')
    add = lines.append
    add(f'Nine PRBS experiments (0/10 V, clock 1 s, {profile.prbs_duration_s:g} s after '
        f'{profile.prbs_settle_s:g} s at 0 V) recorded by `ident_recorder` from the simulator in '
        'lockstep; first-order prediction-error fits, converted to continuous time (ZOH), '
        'in cm/V; fit = NRMSE on the last 30 % of each record.')
    add('')
    rows = []
    for model in models:
        b, a = first_order_coefficients(model.system)
        ref = paper.TABLE_1.get((model.load_kg, model.supply_pressure_bar))
        b_ideal, a_ideal = ideal.table_1.get(model.name, (math.nan, math.nan))
        rows.append((model.name, f'{model.load_kg:g} kg', f'{model.supply_pressure_bar:g} bar',
                     f'{b:.4f}/(s + {a:.4f})', f'{model.fit_percent:.1f}',
                     f'{ref[0]:.4f}/(s + {ref[1]:.4f})' if ref else '—',
                     f'{b / ref[0] - 1:+.1%}' if ref else '—',
                     f'{a / ref[1] - 1:+.1%}' if ref else '—',
                     f'{b_ideal:.4f}/(s + {a_ideal:.4f})',
                     f'{b_ideal / ref[0] - 1:+.1%}, {a_ideal / ref[1] - 1:+.1%}' if ref else '—'))
    lines += markdown_table(('plant', 'load', 'supply', 'simulator', 'fit %', 'paper',
                             'b error', 'a error', 'ideal model', 'ideal b, a error'), rows)
    add('')
    lines += uncertainty_lines(models)
    add('![Bode plots of the nine models](figures/bode.png)')
    add('')
    return lines


def spectral_lines(spectral: SpectralChecks, what: str = 'fit') -> list[str]:
    """Return the table of the fits held against their :class:`SpectralChecks`."""
    rows, flagged, checked = [], 0, 0
    for name, entry in spectral.entries.items():
        curves = entry.curves
        if curves is None:
            rows.append((name, _crossover(entry), '—', '—', '—',
                         f'not checked: {entry.reason}'))
            continue
        if entry.checked_rad_s is None:
            rows.append((name, _crossover(entry), '—', str(curves.lags), '—',
                         'not checked: the record does not resolve the crossover band'))
            continue
        low, high = entry.checked_rad_s
        outside = curves.outside_rad_s
        checked += 1
        flagged += bool(outside)
        rows.append((name, _crossover(entry), f'{low:.3g}–{high:.3g}', str(curves.lags),
                     f'{len(outside)} of {curves.checked_points}',
                     (f'LEAVES the band, {frequency_span(outside)}'
                      if outside else 'inside the band')))
    instrument = next((entry.curves.instrument for entry in spectral.entries.values()
                       if entry.curves is not None), 'input')
    text = (f"Each {what}'s discrete response (its hold and delay its own) held against its "
            "record's empirical frequency response (MATLAB's `spa`: Blackman–Tukey, Hann lag "
            'window, '
            + ('the reference as instrument, Φyr/Φur, which the feedback does not bias'
               if instrument == 'reference' else 'Φyu/Φu')
            + ') and its 99 % band, simultaneous over the m frequencies checked (each disc at '
            '1 − 0.01/m: one test at the 1 % level), from 0.1× to 10× the crossover of the '
            "shaped loop W1·G (W1 the paper's 49.86/s), from where the window resolves the "
            f'response (2·2π/(M·Ts)) on: {flagged} of {checked} leave the band.')
    lines = [text, ''] + markdown_table(
        ('plant', 'crossover [rad/s]', 'checked [rad/s]', 'lags M',
         'frequencies outside', 'verdict'), rows) + ['']
    if flagged:
        lines += [f'Where a {what} leaves the band, the data show dynamics it misses in the '
                  'band the loop shaping rests on: the margins and ν-gaps computed from it '
                  'are of the model, not of the rig, by as much as the band and the fit '
                  'disagree there.', '']
    return lines


def _crossover(entry):
    value = entry.crossover_rad_s
    return '—' if value is None else f'{value:.3g}'


def closed_loop_identification_section(closed: Sequence[Model], models: Sequence[Model],
                                       spectral: SpectralChecks, case: Case) -> list[str]:
    """Return the nine conditions identified again from closed-loop runs, beside Table 1.

    ``case`` is the closed-loop identification case the runs were made of.
    """
    lines = heading('Identification from closed-loop runs')
    add = lines.append
    open_loop = {(m.load_kg, m.supply_pressure_bar): m for m in models}
    add("The paper's H∞ law (eq. 14) at the nine conditions, through the nodes, each run "
        'recorded to a bag (`bags/closed_loop_identification`) and fitted as `pm-muscle fit` '
        'fits it: the bag holds the reference, so the fit is the direct prediction-error '
        'method (ARMAX(1): its noise model makes it consistent in closed loop), and the '
        "residuals' cross-correlation with u is tested at lags 1–25 only (where u precedes "
        f'them). The case: {case.title}, {case.samples} samples a run.')
    add('')
    rows = []
    for model in closed:
        b, a = first_order_coefficients(model.system)
        scale = model.system.denominator[0]
        condition = (model.load_kg, model.supply_pressure_bar)
        ref = paper.TABLE_1.get(condition)
        prbs = open_loop.get(condition)
        b_open, a_open = first_order_coefficients(prbs.system) if prbs else (math.nan,) * 2
        verdicts = model.residuals
        rows.append((model.name, f'{model.load_kg:g} kg', f'{model.supply_pressure_bar:g} bar',
                     f'{b:.4f} ± {model.numerator_std[-1] / scale:.4f}',
                     f'{a:.4f} ± {model.denominator_std[-1] / scale:.4f}',
                     f'{b_open:.4f}/(s + {a_open:.4f})',
                     f'{ref[0]:.4f}/(s + {ref[1]:.4f})' if ref else '—',
                     f'{b / ref[0] - 1:+.1%}, {a / ref[1] - 1:+.1%}' if ref else '—',
                     whiteness_text(verdicts.whiteness_passed, verdicts.whiteness_p)
                     if verdicts is not None else '—'))
    for name, entry in spectral.entries.items():
        if entry.fit_error is not None:
            rows.append((name, '', '', f'no model: {entry.fit_error}', '', '', '', '', ''))
    lines += markdown_table(('plant', 'load', 'supply', 'b [cm/(V·s)] ± σ', 'a [1/s] ± σ',
                             'open loop (PRBS, above)', 'paper', 'b, a error', 'residuals'),
                            rows)
    add('')
    differ = [model.name for model in closed
              if _outside_sigma(model, open_loop.get((model.load_kg,
                                                      model.supply_pressure_bar)))]
    add(f'{len(differ)} of {len(closed)} closed-loop fits differ from the open-loop fit at '
        'the same condition by more than 2.58 σ (their own): the two experiments move the '
        'nonlinear muscle differently (a small square wave about one contraction here, the '
        'PRBS over its stroke), and a linear model of a nonlinear muscle is the local model '
        'of its own experiment; σ, which assumes white residuals, bounds neither that '
        'difference nor the bias of a model that misses dynamics.')
    add('')
    return lines + spectral_lines(spectral, 'closed-loop fit')


def _outside_sigma(model, other):
    """Whether a first-order model's b or a lies beyond 2.58 of its σ from ``other``'s."""
    if other is None:
        return False
    b, a = first_order_coefficients(model.system)
    b_other, a_other = first_order_coefficients(other.system)
    scale = model.system.denominator[0]
    return (abs(b - b_other) > 2.58 * model.numerator_std[-1] / scale
            or abs(a - a_other) > 2.58 * model.denominator_std[-1] / scale)


def uncertainty_lines(models: Sequence[Model]) -> list[str]:
    """Return the table of the fits' b and a with their σ and their residual verdicts."""
    rows = []
    for model in models:
        if not model.numerator_std or model.residuals is None:
            continue
        b, a = first_order_coefficients(model.system)
        scale = model.system.denominator[0]
        verdicts = model.residuals
        rows.append((model.name, f'{b:.4f} ± {model.numerator_std[-1] / scale:.4f}',
                     f'{a:.4f} ± {model.denominator_std[-1] / scale:.4f}',
                     whiteness_text(verdicts.whiteness_passed, verdicts.whiteness_p),
                     independence_text(verdicts.cross_correlation_passed,
                                       verdicts.cross_correlation_p)))
    if not rows:
        return []
    white = sum(model.residuals.whiteness_passed for model in models if model.residuals)
    independent = sum(model.residuals.cross_correlation_passed
                      for model in models if model.residuals)
    failing = sum(not (model.residuals.whiteness_passed
                       and model.residuals.cross_correlation_passed)
                  for model in models if model.residuals)
    return ['The same fits with ±1σ (the asymptotic covariance of the prediction-error '
            "estimate, as MATLAB's `present` gives it) and the residual tests of their "
            f'held-out data at the 1 % level (Ljung–Box over lags 1–25; the χ² statistic of '
            f'the cross-correlations with u over lags −25…25): {white} of {len(rows)} white, '
            f'{independent} of {len(rows)} independent of u.', ''] + markdown_table(
        ('plant', 'b [cm/(V·s)] ± σ', 'a [1/s] ± σ', 'residuals', 'against the input'),
        rows) + [''] + _residual_reading(failing, len(rows))


def _residual_reading(failing, count):
    """Return what the residual verdicts of the fits say about their σ, as a paragraph."""
    if not failing:
        return ['Every fit passes both tests: its σ is the uncertainty of its model.', '']
    return [f'{failing} of {count} fits fail a test: a first-order '
            "model does not hold all of the rig's dynamics (the valve, the friction, the "
            'pressure-dependent stiffness), so for those the σ, which assume white residuals '
            'independent of the input, understate the uncertainty; the robust design rests on '
            'the spread between the nine models (the gap metric below), not on σ.', '']


def gap_section(gaps: GapTable) -> list[str]:
    """Return Table 2 and the nominal plant."""
    names = gaps.names
    lines = heading('Gap metric and nominal plant (Table 2, eq. 11)') + markdown_table(
        ('gap', *names), [(name, *(f'{v:.4f}' for v in row))
                          for name, row in zip(names, gaps.gap)])
    add = lines.append
    add('')
    nugap = np.array(gaps.nugap)
    add(f'Nominal plant (min–max gap): **{gaps.nominal}**, largest gap to the others '
        f'**{gaps.nominal_worst_gap:.4f}** (paper: {paper.NOMINAL}, '
        f'{paper.MAX_GAP_OF_NOMINAL}). Largest ν-gap between any two plants: '
        f'{nugap.max():.4f}.')
    add('')
    add('![Gap heat map](figures/gaps.png)')
    add('')
    return lines


def design_section(design: DesignSummary) -> list[str]:
    """Return the loop-shaping design beside the paper's."""
    numerator, denominator = paper.HINF_CONTROLLER
    rows = [
        ('nominal plant', design.nominal, paper.NOMINAL),
        (f'b_max of W1·G0, W1 = {paper.W1[0][0]:g}/s', f'{design.b_max:.4f}',
         f'{paper.B_MAX}'),
        ('γ used', f'{design.gamma:.4f}', '—'),
        ('controller order (full → reduced)',
         f'{design.controller_order} → {design.reduced_order}', '3 → 2'),
        ('K(s), positive feedback [V/cm]',
         f'({polynomial(list(design.reduced_numerator))}) / '
         f'({polynomial(list(design.reduced_denominator))})',
         f'({polynomial(numerator)}) / ({polynomial(denominator)})'),
    ]
    lines = heading('Loop-shaping design (section 3)') + markdown_table(
        ('', 'simulator', 'paper'), rows)
    add = lines.append
    add('')
    add('Every identified plant inside the robustness ball (shaped gap to the nominal < 1/γ) '
        'with the reduced controller stabilizing it: '
        f"**{'yes' if design.robust else 'no'}**.")
    add('')
    lines += markdown_table(('plant', 'gap to G0', 'shaped gap', 'stability margin', 'inside'),
                            [(c.name, f'{c.gap:.4f}', f'{c.shaped_gap:.4f}',
                              f'{c.margin:.4f}', 'yes' if c.inside else 'NO')
                             for c in design.checks])
    add('')
    lines += data_guarantee_lines(design)
    return lines


def data_guarantee_lines(design: DesignSummary) -> list[str]:
    """Return the design held against every plant each fit's 99 % region allows."""
    checks = [c for c in design.checks if c.worst_inside is not None]
    if not checks:
        return []
    nominal = next((c for c in checks if c.name == design.nominal), None)
    held = all(c.worst_inside for c in checks)
    lines = ['The same check on what the data cannot rule out: for each plant, the largest '
             "shaped ν-gap δν(W1·G0, W1·G) to the nominal estimate G0 over the plant's 99 % "
             "parameter region (the ellipsoid of its fit's covariance, 192 plants on its "
             'boundary and on two shells inside), against b_max, and the reduced '
             "controller's stability margin on the plant that attains it.  Every plant the "
             f"data allow inside: **{'yes' if held else 'no'}**."]
    if nominal is not None:
        lines.append('')
        lines.append(f"The nominal's own uncertainty: its region reaches a shaped ν-gap of "
                     f'{nominal.worst_shaped_gap:.4f} from its estimate, '
                     f'{100 * nominal.worst_shaped_gap / design.b_max:.0f} % of b_max.')
    lines.append('')
    lines += markdown_table(
        ('plant', 'shaped ν-gap of the estimate', 'worst in its 99 % region', 'b_max',
         'margin at the worst', 'inside'),
        [(c.name, f'{c.shaped_gap:.4f}', f'{c.worst_shaped_gap:.4f}',
          f'{design.b_max:.4f}', f'{c.worst_margin:.4f}',
          'yes' if c.worst_inside else 'NO') for c in checks])
    lines.append('')
    lines.append('This guarantee covers the linear models the data allow.  It does not cover '
                 "friction's limit cycles, which no linear model has: the sweep below shows "
                 'them separately.')
    lines.append('')
    return lines


def rig_evaluation(models: Sequence[Model], cases: Sequence[Case], rms: RmsTable,
                   data: Mapping[Any, Any]) -> calibration.RigEvaluation:
    """Return the run as a :class:`~pm_muscle_ident.core.calibration.RigEvaluation`.

    The fits of Table 1's conditions, the settled RMS of every law and the settling times of
    the paper's laws in the step cases, from what the nodes recorded: the targets are checked
    by the calibration's own tests.
    """
    identified = {(model.load_kg, model.supply_pressure_bar): first_order_coefficients(
        model.system) for model in models
        if (model.load_kg, model.supply_pressure_bar) in paper.TABLE_1}
    settled, paper_rms, settling = {}, {}, {}
    for case in cases:
        for run in case.runs:
            for law, runs in rms.runs[case.name].items():
                key = (case.name, run.label, law)
                settled[key] = runs[run.label].settled_mm
                paper_value = run.paper_rms(law)
                if law in calibration.PAPER_LAWS and paper_value:
                    paper_rms[key] = paper_value
                if law in calibration.PAPER_LAWS and case.name in calibration.STEP_CASES:
                    record = data[(case.name, law, run.label)]
                    settling[key] = calibration.median_settling_time(
                        record.reference, record.contraction,
                        float(np.median(np.diff(record.time))))
    return calibration.RigEvaluation(None, identified, settled, paper_rms, settling)


def targets_section(models: Sequence[Model], cases: Sequence[Case], rms: RmsTable,
                    data: Mapping[Any, Any], law_systems: Mapping[str, Any]) -> list[str]:
    """Return the realistic rig's calibration targets, met or not, as measured on this run.

    ``law_systems`` maps an H∞ law's name to its controller (error-driven, SI), with which
    each run it loses to the PID is replayed at a slightly lower and higher gain.
    """
    lines = heading("The realistic rig's targets, from this run")
    add = lines.append
    add('The calibration of the rig (`docs/calibration.md`, on the plant core) aimed at these; '
        'here they are measured on what the nodes recorded. Why each miss: '
        '`docs/calibration.md`.')
    add('')
    targets = rig_evaluation(models, cases, rms, data).targets()
    lines += markdown_table(('target', 'this run'), [(t.target, t.value) for t in targets])
    add('')
    titles = {'hinf': "the paper's H∞", 'designed': 'the H∞ designed here'}
    for target in targets:
        for miss in target.misses if target.name.startswith('below_pid_') else ():
            case, label, law = miss.where
            if law in law_systems:
                add(gain_sensitivity(titles[law], law_systems[law], cases, case, label,
                                     rms.of(case, law, label).settled_mm,
                                     rms.of(case, 'pid', label).settled_mm))
                add('')
    return lines


GAIN_STEPS = (0.99, 1.01)
"""The gain changes of a law whose settled RMS the report measures where it loses to the PID."""


def gain_sensitivity(title: str, system: Any, cases: Sequence[Case], case_name: str,
                     label: str, settled_mm: float, pid_settled_mm: float) -> str:
    """Say how the law's settled RMS at one run moves with its gain (plant core, realistic).

    ``settled_mm`` and ``pid_settled_mm`` are the run's settled RMS of the law and the PID
    [mm], as the rig's evaluation gives them.
    """
    case = next(c for c in cases if c.name == case_name)
    case = dataclasses.replace(case, runs=tuple(r for r in case.runs if r.label == label))
    moved = [units.m_to_mm(calibration.case_rms(case, system * gain)[label].settled)
             for gain in GAIN_STEPS]
    steps = ' and '.join(f'{value:.3f} mm with its gain ×{gain:g}'
                         for gain, value in zip(GAIN_STEPS, moved))
    turns = min(moved) < pid_settled_mm < max(moved)
    return (f'At {case_name} {label}, {title} settles to {settled_mm:.3f} mm RMS '
            f"against the PID's {pid_settled_mm:.3f} mm; replayed on the plant "
            f'core, {steps}: '
            + ("the rig's hunting makes the settled error steep in the law's gain there, and "
               'the comparison turns within ±1 % of it.' if turns else
               'the comparison holds over ±1 % of its gain.'))


def weights_section(weights: WeightStudy, cases: Sequence[Case],
                    rms: RmsTable) -> list[str]:
    """Return the design story: how W1 was chosen, and a slower and a faster one."""
    lines = heading("The weight W1: the paper's choice and two others")
    add = lines.append
    (gain,), _ = paper.W1
    add(f'The paper shapes the nominal plant with W1 = {gain:g}/s (W2 = 1) and gives no other '
        'reason for the number than its procedure (section 3.3): the integrator gives zero '
        'steady error, and the gain sets the crossover of the shaped loop |W1·G0(jω)| = 1 — '
        "about 2.7 rad/s on G2 — as high as the procedure's second step allows, which asks "
        'for b_max not much below 1 (the usual rule: above 0.25–0.3); the paper gets 0.41. '
        'Below: the same design with half and twice the gain, each run through Cases 1–3 '
        'on the realistic model (plant core), settled RMS in mm.')
    add('')
    variants = weights.variants
    runs = [(case, run) for case in cases for run in case.runs]
    rows = []
    for name, variant in variants.items():
        values = [weights.rms.of(case.name, name, run.label).settled_mm for case, run in runs]
        rows.append((f'{name}: W1 = {variant.w1_gain:g}/s', f'{variant.b_max:.4f}',
                     f'{variant.gamma:.3f}', str(variant.order),
                     'yes' if variant.robust else 'no',
                     *(f'{v:.3f}' for v in values)))
    pid = [rms.of(case.name, 'pid', run.label).settled_mm for case, run in runs]
    rows.append(("paper's PID (nodes)", '—', '—', '—', '—', *(f'{v:.3f}' for v in pid)))
    lines += markdown_table(('weight', 'b_max', 'γ', 'order', 'all plants inside',
                             *(f'{case.name} {run.label}' for case, run in runs)), rows)
    add('')
    beats = {name: sum(weights.rms.of(case.name, name, run.label).settled_mm < p
                       for (case, run), p in zip(runs, pid)) for name in variants}
    add("Settled RMS below the PID's: " + ', '.join(
        f'{name} {count}/{len(runs)}' for name, count in beats.items()) + '.')
    add('')
    return lines


def hinf_vs_pid_tally(rms: RmsTable, h_infinity_laws: Sequence[str] = ('hinf', 'designed'),
                      pid: str = 'pid') -> tuple[int, int]:
    """Return (wins, comparisons): how often an H∞ law's RMS is below the PID's.

    ``rms`` is an :class:`RmsTable` (:func:`collect_rms`'s); each H∞ law is compared with
    the PID on the whole and the settled RMS of every run.
    """
    wins = comparisons = 0
    for laws in rms.runs.values():
        for label, pid_values in laws[pid].items():
            for law in h_infinity_laws:
                for value, pid_value in zip(laws[law][label], pid_values):
                    comparisons += 1
                    wins += value < pid_value
    return wins, comparisons


def _case_section(case, laws, rms, ideal):
    """Return one case's table and figure, and the notes on its differences from the paper."""
    lines: list[str] = []
    notes: list[str] = []
    add = lines.append
    reference = case.runs[0].reference
    add(f'### {case.title}')
    add('')
    add(f'Case file `{os.path.basename(case.path)}`: N = {case.samples} at '
        f'{case.sample_time_s:g} s; reference {reference.mode}, offset '
        f'{units.m_to_mm(reference.offset_m):g} mm, amplitude '
        f'{units.m_to_mm(reference.amplitude_m):g} mm'
        + (f', period {reference.period_s:g} s' if reference.mode != 'step' else '')
        + f'; settled part from {case.settle_s:g} s after each jump.')
    add('')
    rows = []
    for run in case.runs:
        cells = [run.label]
        for law in laws:
            whole, settled = rms.of(case.name, law, run.label)
            cells += [f'{whole:.3f}', f'{settled:.3f}']
            notes += _differences(case, law, run.label, whole, settled, run.paper_rms(law))
        cells += [f'{ideal.rms.of(case.name, law, run.label).settled_mm:.3f}' for law in laws]
        rows.append(cells + [f"{run.paper_rms_mm.get('hinf', math.nan):.2f}",
                             f"{run.paper_rms_mm.get('pid', math.nan):.2f}"])
    header = ['run'] + [f'{law} {part}' for law in laws for part in ('whole', 'settled')]
    header += [f'ideal {law} settled' for law in laws]
    lines += markdown_table(header + ['paper H∞', 'paper PID'], rows)
    add('')
    add(f'![{case.title}](figures/{case.name}.png)')
    add('')
    return lines, notes


def experiments_section(cases: Sequence[Case], laws: Sequence[str], rms: RmsTable,
                        ideal: CoreReplays) -> list[str]:
    """Return Tables 3–5 beside the paper's, the H∞-against-PID tally and the notes."""
    lines: list[str] = []
    add = lines.append
    lines += heading('Closed-loop experiments (Tables 3–5)')
    add('Each run: simulator (realistic model, lockstep) and controller (`trigger:=measurement`) '
        "nodes, composed into the run's process, recorded to a bag; RMS = eq. (15), computed "
        'from the bag, over the whole run and over its settled part (from `settle_s` after '
        "each reference jump). Controllers: `hinf` the paper's eq. (14), `designed` the "
        "controller of the design above, `pid` the paper's Ziegler–Nichols PID. The `ideal` "
        'columns: the same runs on the ideal model (plant core).')
    add('')
    notes = []
    for case in cases:
        case_lines, case_notes = _case_section(case, laws, rms, ideal)
        lines += case_lines
        notes += case_notes
    wins, comparisons = hinf_vs_pid_tally(rms)
    add(f'**H∞ against PID:** an H∞ controller has the lower RMS in {wins} of {comparisons} '
        'comparisons (two H∞ controllers × whole and settled × every operating point)'
        + (', as in Tables 3–5.' if wins == comparisons else '.'))
    add('')
    if notes:
        add(f'**Where the simulator differs from the paper by more than a factor of {FACTOR:g}** '
            '(simulated / paper):')
        add('')
        for reason, (title, why) in REASONS.items():
            items = [text for kind, text in notes if kind == reason]
            if items:
                add(f'- *{title}* ({len(items)}: {", ".join(items)}). Why: {why}')
        add('')
    return lines
