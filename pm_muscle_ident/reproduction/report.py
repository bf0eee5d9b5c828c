"""The report of ``pm-muscle reproduce``: Markdown tables beside the paper's, and PNG figures.

Everything is read back from the report folder (models, gaps, design, sweep files and the
experiment bags, whose RMS is computed here from the recorded samples), so the report can be
rebuilt at any time from what the stages wrote.
"""
import dataclasses
import datetime
import math
import os
import platform

import control
import numpy as np
import yaml

from pm_muscle_control.core.laws import paper_hinf_controller
from pm_muscle_control.files.controller_file import load_controller_file
from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.files.models_file import load_models_file
from pm_muscle_ident.files.records import closed_loop_data
from pm_muscle_ident.reproduction.formatting import polynomial
from pm_muscle_ident.reproduction.sweep import (OSCILLATION_LIMIT_M, OUT_OF_REACH, STABLE,
                                                UNSTABLE)
from pm_muscle_sim.model import effects as effects_model, paper, units
from pm_muscle_sim.model.sensor import PotentiometerParameters

LAW_COLOURS = {'hinf': 'tab:blue', 'designed': 'tab:green', 'pid': 'tab:red'}
LAW_STYLES = {'hinf': '-', 'designed': '--', 'pid': '-'}   # the two H∞ laws nearly coincide
FACTOR = 2.0
"""A simulated RMS differing from the paper's by more than this factor is explained."""


def _pyplot():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def collect_rms(reproduction, pool=None):
    """Return {case name: {law: {run label: (whole, settled) RMS [mm]}}} and the data read.

    ``pool`` (a ``multiprocessing`` pool) reads the bags in parallel.
    """
    runs = [(case, law, run) for case in reproduction.cases() for law in reproduction.laws
            for run in case.runs]
    jobs = [(reproduction.closed_loop_bag(case, law, run), case.samples)
            for case, law, run in runs]
    records = (pool.map(_read_closed_loop, jobs) if pool is not None
               else map(_read_closed_loop, jobs))
    results, data = {}, {}
    for (case, law, run), record in zip(runs, records):
        data[(case.name, law, run.label)] = record
        results.setdefault(case.name, {}).setdefault(law, {})[run.label] = (
            units.m_to_mm(record.rms()), units.m_to_mm(record.rms(case.settle_s)))
    return results, data


def _read_closed_loop(job):
    bag, samples = job
    return closed_loop_data(bag, samples)


def _figure_bode(models, path):
    plt = _pyplot()
    omega = np.logspace(-2, 2, 400)
    fig, (ax_mag, ax_phase) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for index, model in enumerate(models):
        colour = f'C{index}'
        response = control.frequency_response(model.system, omega)
        ax_mag.semilogx(omega, 20 * np.log10(np.abs(response.complex).ravel()), colour,
                        label=model.name)
        ax_phase.semilogx(omega, np.degrees(np.unwrap(np.angle(response.complex).ravel())),
                          colour)
        reference = paper.TABLE_1.get((model.load_kg, model.supply_pressure_bar))
        if reference:
            paper_model = control.tf([reference[0]], [1.0, reference[1]])
            response = control.frequency_response(paper_model, omega)
            ax_mag.semilogx(omega, 20 * np.log10(np.abs(response.complex).ravel()),
                            colour, linestyle=':', linewidth=1)
    ax_mag.set_ylabel('magnitude [dB re 1 cm/V]')
    ax_phase.set_ylabel('phase [deg]')
    ax_phase.set_xlabel('frequency [rad/s]')
    ax_mag.set_title('Identified models (solid) and Table 1 (dotted)')
    ax_mag.legend(ncol=3, fontsize=8)
    for ax in (ax_mag, ax_phase):
        ax.grid(True, which='both', alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _figure_gaps(gaps, path):
    plt = _pyplot()
    matrix = np.array(gaps['gap'])
    names = gaps['names']
    fig, ax = plt.subplots(figsize=(6, 5))
    image = ax.imshow(matrix, cmap='viridis')
    ax.set_xticks(range(len(names)), names)
    ax.set_yticks(range(len(names)), names)
    for i in range(len(names)):
        for j in range(len(names)):
            ax.text(j, i, f'{matrix[i, j]:.3f}', ha='center', va='center', fontsize=7,
                    color='white' if matrix[i, j] < 0.6 * matrix.max() else 'black')
    ax.set_title(f'Gap between the identified plants (nominal {gaps["nominal"]})')
    fig.colorbar(image, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _figure_case(case, laws, data, path):
    plt = _pyplot()
    runs = case.runs
    fig, axes = plt.subplots(2, len(runs), figsize=(4.5 * len(runs), 6), squeeze=False,
                             sharex='col')
    for column, run in enumerate(runs):
        top, bottom = axes[0][column], axes[1][column]
        first = data[(case.name, laws[0], run.label)]
        top.plot(first.time, units.m_to_mm(first.reference), 'k--', linewidth=1,
                 label='reference')
        for law in laws:
            record = data[(case.name, law, run.label)]
            style = {'color': LAW_COLOURS[law], 'linestyle': LAW_STYLES[law],
                     'linewidth': 1, 'label': law}
            top.plot(record.time, units.m_to_mm(record.contraction), **style)
            bottom.plot(record.time[:-1], record.voltage[:-1], **style)
        top.set_title(run.label)
        top.set_ylabel('contraction [mm]')
        bottom.set_ylabel('valve voltage [V]')
        bottom.set_xlabel('time [s]')
        for ax in (top, bottom):
            ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.suptitle(case.title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _grid_axes(ax, loads, supplies):
    ax.set_xticks(range(len(supplies)), [f'{v:g}' for v in supplies], fontsize=7)
    ax.set_yticks(range(len(loads)), [f'{v:g}' for v in loads], fontsize=7)
    ax.set_xlabel('supply [bar]')
    ax.set_ylabel('load [kg]')


def _figure_sweep(sweep, path):
    plt = _pyplot()
    from matplotlib.colors import LogNorm
    laws = list(sweep['controllers'])
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    fig, axes = plt.subplots(1, len(laws), figsize=(4.8 * len(laws), 4.4), squeeze=False)
    values = [units.m_to_mm(np.array(sweep['controllers'][law]['rms_settled_m'], dtype=float))
              for law in laws]
    finite = np.concatenate([v[np.isfinite(v)] for v in values]) if values else np.array([1.0])
    finite = finite if finite.size else np.array([1.0])
    low, high = max(finite.min(), 1e-3), finite.max()
    norm = LogNorm(vmin=low, vmax=max(high, low * 1.01))
    for ax, law, rms in zip(axes[0], laws, values):
        status = np.array(sweep['controllers'][law]['status'], dtype=object)
        image = ax.imshow(rms, origin='lower', aspect='auto', cmap='magma_r', norm=norm)
        hunting = sweep['controllers'][law].get('hunting_m')
        for (i, j), value in np.ndenumerate(status):
            if value == UNSTABLE:
                ax.plot(j, i - 0.12, 'x', color='cyan', markersize=6, markeredgewidth=1.5)
            elif value == OUT_OF_REACH:
                ax.plot(j, i - 0.12, 'o', color='grey', markersize=5, fillstyle='none')
            if hunting is not None and hunting[i][j] is not None:
                dark = np.isfinite(rms[i, j]) and norm(rms[i, j]) > 0.55
                ax.text(j, i + 0.3, f'{units.m_to_mm(hunting[i][j]):.1f}', ha='center',
                        va='center', fontsize=5, color='white' if dark else 'black')
        ax.set_title(f'{law}: settled RMS [mm] (colour), hunting p-p [mm] (figures)\n'
                     'x unstable, o out of reach', fontsize=8)
        _grid_axes(ax, loads, supplies)
        fig.colorbar(image, ax=ax, shrink=0.85)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


GUARANTEE_CLASSES = (
    ('guaranteed and stable', '#2ca02c'),
    ('stable, not guaranteed', '#ffd54f'),
    ('out of reach', '#d0d0d0'),
    ('unstable', '#d62728'),
    ('guaranteed but unstable', '#000000'),
)


def _mm_range(values):
    low, high = units.m_to_mm(min(values)), units.m_to_mm(max(values))
    return f'{low:.2f}' if f'{low:.2f}' == f'{high:.2f}' else f'{low:.2f}–{high:.2f}'


def _hunting_text(sweep):
    """Say, from the sweep's measured amplitudes, where the criterion's 1.5 mm lies."""
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    table_1 = [(loads.index(load), supplies.index(bar)) for load, bar in paper.CONDITIONS
               if load in loads and bar in supplies]
    parts, unstable, highest = [], [], 0.0
    for law, entry in sweep['controllers'].items():
        if 'hunting_m' not in entry:
            return ''
        hunting = np.array([[math.nan if v is None else v for v in row]
                            for row in entry['hunting_m']], dtype=float)
        status = np.array(entry['status'], dtype=object)
        at_table_1 = [hunting[i, j] for i, j in table_1 if math.isfinite(hunting[i, j])]
        if at_table_1:
            parts.append(f'{law} {_mm_range(at_table_1)} mm')
            highest = max(highest, max(at_table_1))
        unstable += [v for v in hunting[status == UNSTABLE] if v >= OSCILLATION_LIMIT_M]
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
        text += (f'; at the points the criterion judges unstable {_mm_range(unstable)} mm. The '
                 f'{units.m_to_mm(OSCILLATION_LIMIT_M):g} mm is a line drawn on that continuum, '
                 f"{where}, not a gap between two kinds of motion (the ideal model's hunting "
                 'at the points where the guarantee is broken is given below)')
    return text + '.'


def guarantee_classes(sweep, law):
    """Return the (load, supply) array of :data:`GUARANTEE_CLASSES` indices of ``law``."""
    entry = sweep['controllers'][law]
    status = np.array(entry['status'], dtype=object)
    inside = np.array(entry['guaranteed'], dtype=bool)
    classes = np.where(status == STABLE, np.where(inside, 0, 1),
                       np.where(status == OUT_OF_REACH, 2, np.where(inside, 4, 3)))
    return classes.astype(int)


def _figure_guarantee(sweep, path):
    plt = _pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    laws = list(sweep['controllers'])
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    nugap = np.array(sweep['nugap'], dtype=float)
    cmap = ListedColormap([colour for _, colour in GUARANTEE_CLASSES])
    fig, axes = plt.subplots(1, len(laws), figsize=(4.8 * len(laws), 4.9), squeeze=False)
    for ax, law in zip(axes[0], laws):
        ax.imshow(guarantee_classes(sweep, law), origin='lower', aspect='auto', cmap=cmap,
                  vmin=-0.5, vmax=len(GUARANTEE_CLASSES) - 0.5)
        for (i, j), value in np.ndenumerate(nugap):
            ax.text(j, i, f'{value:.2f}'[1:] if value < 1 else '1', ha='center',
                    va='center', fontsize=5)
        entry = sweep['controllers'][law]
        shaped = entry.get('shaped_margin')
        ax.set_title(f'{law}: δν(G0, G) in each cell, b(G0, K) = {entry["margin"]:.3f}'
                     + (f'\nor shaped: δν(W1G0, W1G) < b(W1G0, K∞) = {shaped:.3f}'
                        if shaped else ''), fontsize=9)
        _grid_axes(ax, loads, supplies)
    fig.legend(handles=[Patch(color=colour, label=label)
                        for label, colour in GUARANTEE_CLASSES],
               loc='lower center', ncol=len(GUARANTEE_CLASSES), fontsize=8)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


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
    found = []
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


def _row(cells):
    """Return one Markdown table row of ``cells`` (strings)."""
    return '| ' + ' | '.join(cells) + ' |' if cells[0] else '| | ' + ' | '.join(cells[1:]) + ' |'


def _table(header, rows):
    """Return the lines of a Markdown table: the header, its rule, one line per row."""
    return [_row(header), '|' + '---|' * len(header)] + [_row(row) for row in rows]


def _heading(title):
    """Return the lines that open a section."""
    return [f'## {title}', '']


def _header_section(profile):
    """Return the title and what made the report."""
    lines = []
    add = lines.append
    add('# pm_muscle: the paper reproduced on the simulator')
    add('')
    add(f'Generated by `pm-muscle reproduce` (profile `{profile.name}`) on '
        f'{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, '
        f'{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}. '
        'Every figure below was computed by this run: the fits from the identification bags, '
        'the RMS from the closed-loop bags in `bags/`.')
    add('')
    return lines


def _stages_section(stages):
    """Return the stages' wall times."""
    timed = {stage: entry['wall_s'] for stage, entry in stages.items() if stage != 'report'}
    rows = [(stage, f'{wall:.1f}') for stage, wall in timed.items()]
    rows.append(('total (without the report)', f'{sum(timed.values()):.1f}'))
    return _heading('Stages') + _table(('stage', 'wall time [s]'), rows) + ['']


def _model_section():
    """Return what the simulator simulates: the realistic model and its effects."""
    rig = effects_model.REALISTIC
    lines = _heading('The simulated rig')
    lines.append(
        "Every experiment below ran on the realistic model: the paper's muscle (eqs. 1–4), our "
        'valve (calibrated against Table 1) and the imperfections of a real rig, each a few '
        'physical scalars shared by every condition (`pm_muscle_sim/model/effects.py`; their '
        'calibration against Table 1 and Tables 3–5 at once is `docs/calibration.md`). The '
        'ideal model (the same without the effects, `model: ideal`) is shown beside it: its '
        'Table 1 and closed-loop figures are replays of the same experiments on the plant core '
        '(the loop the nodes run in lockstep; the tests check that they agree sample by '
        'sample).')
    lines.append('')
    rows = [('braid friction (Maxwell-slip)',
             f'breakaway {rig.friction_force:g} N + {rig.friction_per_pressure * 1e5:.3g} N/bar, '
             f'sliding at {rig.friction_sliding_ratio:.0%} of it, pre-sliding '
             f'{rig.friction_presliding * 1e3:g} mm, {rig.friction_elements} elements'),
            ('valve dead band', f'{rig.valve_dead_band:.4g} Pa'),
            ('valve hysteresis', f'{rig.valve_hysteresis:.3g} V'),
            ('supply droop at full fill flow', f'{rig.supply_droop:.4g} Pa'),
            ('transport delay', f'{rig.transport_delay * 1e3:.3g} ms')]
    return lines + _table(('effect', 'size'), rows) + ['']


def _identification_section(profile, models, ideal):
    """Return Table 1 beside the paper's and the ideal model's."""
    lines = _heading('Identification (Table 1)')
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
        b_ideal, a_ideal = ideal['table_1'].get(model.name, (math.nan, math.nan))
        rows.append((model.name, f'{model.load_kg:g} kg', f'{model.supply_pressure_bar:g} bar',
                     f'{b:.4f}/(s + {a:.4f})', f'{model.fit_percent:.1f}',
                     f'{ref[0]:.4f}/(s + {ref[1]:.4f})' if ref else '—',
                     f'{b / ref[0] - 1:+.1%}' if ref else '—',
                     f'{a / ref[1] - 1:+.1%}' if ref else '—',
                     f'{b_ideal:.4f}/(s + {a_ideal:.4f})',
                     f'{b_ideal / ref[0] - 1:+.1%}, {a_ideal / ref[1] - 1:+.1%}' if ref else '—'))
    lines += _table(('plant', 'load', 'supply', 'simulator', 'fit %', 'paper', 'b error',
                     'a error', 'ideal model', 'ideal b, a error'), rows)
    add('')
    add('![Bode plots of the nine models](figures/bode.png)')
    add('')
    return lines


def _gap_section(gaps):
    """Return Table 2 and the nominal plant."""
    names = gaps['names']
    lines = _heading('Gap metric and nominal plant (Table 2, eq. 11)') + _table(
        ('gap', *names), [(name, *(f'{v:.4f}' for v in row))
                          for name, row in zip(names, gaps['gap'])])
    add = lines.append
    add('')
    nugap = np.array(gaps['nugap'])
    add(f"Nominal plant (min–max gap): **{gaps['nominal']}**, largest gap to the others "
        f"**{gaps['nominal_worst_gap']:.4f}** (paper: {paper.NOMINAL}, "
        f'{paper.MAX_GAP_OF_NOMINAL}). Largest ν-gap between any two plants: '
        f'{nugap.max():.4f}.')
    add('')
    add('![Gap heat map](figures/gaps.png)')
    add('')
    return lines


def _design_section(design):
    """Return the loop-shaping design beside the paper's."""
    numerator, denominator = paper.HINF_CONTROLLER
    rows = [
        ('nominal plant', design['nominal'], paper.NOMINAL),
        (f'b_max of W1·G0, W1 = {paper.W1[0][0]:g}/s', f'{design["b_max"]:.4f}',
         f'{paper.B_MAX}'),
        ('γ used', f'{design["gamma"]:.4f}', '—'),
        ('controller order (full → reduced)',
         f'{design["controller_order"]} → {len(design["reduced_denominator"]) - 1}', '3 → 2'),
        ('K(s), positive feedback [V/cm]',
         f'({polynomial(design["reduced_numerator"])}) / '
         f'({polynomial(design["reduced_denominator"])})',
         f'({polynomial(numerator)}) / ({polynomial(denominator)})'),
    ]
    lines = _heading('Loop-shaping design (section 3)') + _table(('', 'simulator', 'paper'),
                                                                 rows)
    add = lines.append
    add('')
    add('Every identified plant inside the robustness ball (shaped gap to the nominal < 1/γ) '
        'with the reduced controller stabilizing it: '
        f"**{'yes' if design['robust'] else 'no'}**.")
    add('')
    lines += _table(('plant', 'gap to G0', 'shaped gap', 'stability margin', 'inside'),
                    [(c['name'], f'{c["gap"]:.4f}', f'{c["shaped_gap"]:.4f}',
                      f'{c["margin"]:.4f}', 'yes' if c['inside'] else 'NO')
                     for c in design['checks']])
    add('')
    return lines


def rig_evaluation(models, cases, rms, data):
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
            for law, runs in rms[case.name].items():
                key = (case.name, run.label, law)
                settled[key] = runs[run.label][1]
                if law in calibration.PAPER_LAWS and run.paper_rms(law):
                    paper_rms[key] = run.paper_rms(law)
                if law in calibration.PAPER_LAWS and case.name in calibration.STEP_CASES:
                    record = data[(case.name, law, run.label)]
                    settling[key] = calibration.median_settling_time(
                        record.reference, record.contraction,
                        float(np.median(np.diff(record.time))))
    return calibration.RigEvaluation(None, identified, settled, paper_rms, settling)


def _seconds(time):
    return 'never' if math.isnan(time) else f'{time:.1f} s'


def _targets_section(models, cases, rms, data, law_systems):
    """Return the realistic rig's calibration targets, met or not, as measured on this run.

    ``law_systems`` maps an H∞ law's name to its controller (error-driven, SI), with which
    each run it loses to the PID is replayed at a slightly lower and higher gain.
    """
    lines = _heading("The realistic rig's targets, from this run")
    add = lines.append
    add('The calibration of the rig (`docs/calibration.md`, on the plant core) aimed at these; '
        'here they are measured on what the nodes recorded. Why each miss: '
        '`docs/calibration.md`.')
    add('')
    rig = rig_evaluation(models, cases, rms, data)
    rows = []
    tolerance = calibration.TABLE_1_TOLERANCE
    errors = [(paper.PLANT_NAMES[condition], eb, ea)
              for condition, (eb, ea) in rig.table_1_errors.items()]
    off = [f'{name} b {eb:+.1%}' for name, eb, _ in errors if abs(eb) > tolerance]
    off += [f'{name} a {ea:+.1%}' for name, _, ea in errors if abs(ea) > tolerance]
    rows.append((f'Table 1: b and a within {tolerance * 100:g} % at all nine',
                 'met' if not off else 'missed: ' + ', '.join(off)))
    nominal, worst = rig.nominal()
    nominal_met = (nominal == paper.NOMINAL
                   and abs(worst / paper.MAX_GAP_OF_NOMINAL - 1.0)
                   <= calibration.NOMINAL_GAP_TOLERANCE)
    rows.append((f'eq. (11): {paper.NOMINAL} nominal, largest gap within '
                 f'{calibration.NOMINAL_GAP_TOLERANCE * 100:g} % of '
                 f'{paper.MAX_GAP_OF_NOMINAL}',
                 ('met: ' if nominal_met else 'missed: ') + f'{nominal}, {worst:.4f}'))
    for law, title in (('hinf', "paper's H∞"), ('pid', "paper's PID")):
        ratios = [(f'{case} {label}', ratio)
                  for (case, label, name), ratio in rig.rms_ratios.items() if name == law]
        out = [f'{where} ×{ratio:.2f}' for where, ratio in ratios
               if not 1 / calibration.RMS_FACTOR <= ratio <= calibration.RMS_FACTOR]
        rows.append((f'Tables 3–5: settled RMS of the {title} within '
                     f"×{calibration.RMS_FACTOR:g} of the paper's",
                     f'{len(ratios) - len(out)} of {len(ratios)}'
                     + (f'; missed: {", ".join(out)}' if out else '')))
    for law, title in (('hinf', "the paper's H∞"), ('designed', 'the H∞ designed here')):
        worse = [f'{case} {label}' for (case, label), better
                 in rig.better_than_pid(law).items() if not better]
        rows.append((f"{title} below the paper's PID (settled) at every point",
                     'met' if not worse else 'missed: ' + ', '.join(worse)))
    compared = rig.pid_slower()
    slower = [f'{case} {label} {_seconds(rig.settling[case, label, "hinf"])} / '
              f'{_seconds(rig.settling[case, label, "pid"])}'
              for (case, label), pid_slower in compared.items() if pid_slower]
    band = units.m_to_mm(calibration.SETTLING_BAND_M)
    rows.append((f'Figs. 7–8: the PID settles (into ±{band:g} mm) more slowly than the H∞ law',
                 f'{len(slower)} of {len(compared)} runs (H∞ / PID: '
                 f'{"; ".join(slower)})'))
    lines += _table(('target', 'this run'), rows)
    add('')
    for law, title in (('hinf', "the paper's H∞"), ('designed', 'the H∞ designed here')):
        for (case, label), better in rig.better_than_pid(law).items():
            if not better and law in law_systems:
                add(_gain_sensitivity(title, law_systems[law], cases, case, label,
                                      rig.settled[case, label, law],
                                      rig.settled[case, label, 'pid']))
                add('')
    return lines


GAIN_STEPS = (0.99, 1.01)
"""The gain changes of a law whose settled RMS the report measures where it loses to the PID."""


def _gain_sensitivity(title, system, cases, case_name, label, settled_mm, pid_settled_mm):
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


def _weights_section(weights, cases, rms):
    """Return the design story: how W1 was chosen, and a slower and a faster one."""
    lines = _heading("The weight W1: the paper's choice and two others")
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
    variants = weights['variants']
    runs = [(case, run) for case in cases for run in case.runs]
    rows = []
    for name, variant in variants.items():
        values = [weights['rms_mm'][case.name][name][run.label][1] for case, run in runs]
        rows.append((f'{name}: W1 = {variant["w1_gain"]:g}/s', f'{variant["b_max"]:.4f}',
                     f'{variant["gamma"]:.3f}', str(variant['order']),
                     'yes' if variant['robust'] else 'no',
                     *(f'{v:.3f}' for v in values)))
    pid = [rms[case.name]['pid'][run.label][1] for case, run in runs]
    rows.append(("paper's PID (nodes)", '—', '—', '—', '—', *(f'{v:.3f}' for v in pid)))
    lines += _table(('weight', 'b_max', 'γ', 'order', 'all plants inside',
                     *(f'{case.name} {run.label}' for case, run in runs)), rows)
    add('')
    beats = {name: sum(weights['rms_mm'][case.name][name][run.label][1] < p
                       for (case, run), p in zip(runs, pid)) for name in variants}
    add("Settled RMS below the PID's: " + ', '.join(
        f'{name} {count}/{len(runs)}' for name, count in beats.items()) + '.')
    add('')
    return lines


def _sweep_section(sweep):
    """Return the robustness map, its boundary and the gap-metric guarantee."""
    lines = _heading('Robustness beyond the paper')
    add = lines.append
    test = sweep['test']
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    add(f'Square wave {units.m_to_mm(test["offset_m"]):g} ± '
        f'{units.m_to_mm(test["amplitude_m"]):g} mm, period {test["period_s"]:g} s, '
        f'{test["samples"]} samples, on the realistic model (plant core) at {len(loads)} '
        f'loads ({loads[0]:g}–{loads[-1]:g} kg) × {len(supplies)} supply pressures '
        f'({supplies[0]:g}–{supplies[-1]:g} bar), and at the midpoints between grid '
        'neighbours of which one is unstable (the boundary). Criterion, over the last 3 s of '
        'every half-period after the first (which starts from the deflated muscle): **unstable** '
        'if the contraction less its linear trend varies by '
        f'{units.m_to_mm(OSCILLATION_LIMIT_M):g} mm peak to peak or more (a limit '
        'cycle above that amplitude, or a divergence), or its mean misses the reference by 3 mm '
        'or more with the valve not saturated; **out of reach** if it misses by 3 mm or more '
        'with the valve at a limit for 90 % of the window (the muscle cannot lift the load to '
        'the reference: a static limit, not instability); **stable** otherwise: a bounded '
        f'hunting under {units.m_to_mm(OSCILLATION_LIMIT_M):g} mm counts as stable '
        '(`pm_muscle_ident/reproduction/sweep.py`).')
    add('')
    hunting = _hunting_text(sweep)
    if hunting:
        add(hunting)
        add('')
    rows = []
    for law, entry in sweep['controllers'].items():
        status = np.array(entry['status'], dtype=object)
        values = units.m_to_mm(np.array(entry['rms_settled_m'], dtype=float))
        stable = status == STABLE
        rows.append((law, f'{int(stable.sum())}/{status.size}',
                     str(int((status == OUT_OF_REACH).sum())),
                     str(int((status == UNSTABLE).sum())),
                     f'{np.nanmedian(values[stable]):.3f}' if stable.any() else '—',
                     f'{np.nanmax(values[stable]):.3f}' if stable.any() else '—',
                     str(len(entry['boundary']))))
    lines += _table(('controller', 'stable', 'out of reach', 'unstable',
                     'median settled RMS of the stable [mm]', 'worst [mm]', 'boundary points'),
                    rows)
    add('')
    probe = _gain_probe_text(sweep)
    if probe:
        add(probe)
        add('')
    add('![Robustness map](figures/sweep.png)')
    add('')
    add("**The gap-metric guarantee.** At every grid point the recorder's PRBS experiment "
        'identifies the local first-order model G (on the plant core, fitted as `pm-muscle '
        f'fit` fits a bag), and its ν-gap to the nominal plant {sweep["nominal"]} is held '
        "against each law's stability margin b(G0, K): Vinnicombe's theorem guarantees a "
        'stable loop wherever δν(G0, G) < b(G0, K) — for the linear model. A loop-shaping law '
        'K = W1·K∞ has a second guarantee on the shaped plants, δν(W1·G0, W1·G) < b(W1·G0, K∞) '
        "(the paper's b_max), where K∞ = K/W1 is proper (the paper's eq. 14; not the reduced "
        "design's, whose K is biproper). How it held on the nonlinear rig:")
    add('')
    rows = []
    for law, entry in sweep['controllers'].items():
        classes = guarantee_classes(sweep, law)
        counts = [int((classes == k).sum()) for k in range(len(GUARANTEE_CLASSES))]
        inside = counts[0] + counts[4]
        shaped = entry.get('shaped_margin')
        rows.append((law, f'{entry["margin"]:.4f}', f'{shaped:.4f}' if shaped else '—',
                     str(inside), str(counts[4]),
                     str(counts[1]), str(counts[3]), str(counts[2])))
    lines += _table(('controller', 'b(G0, K)', 'b(W1·G0, K∞)', 'points guaranteed',
                     'of which unstable', 'stable, not guaranteed', 'unstable',
                     'out of reach'), rows)
    add('')
    add('The guarantee is sufficient, not necessary: the loop is stable far outside the ball '
        '(the yellow cells), because b(G0, K) bounds the worst perturbation of any kind at '
        "any frequency, while the rig's conditions only move b and a. Where it is broken (black "
        'cells), the same point on the ideal model tells the linear theory from the rig:')
    add('')
    for law, entry in sweep['controllers'].items():
        broken = entry.get('guarantee_broken') or []
        if not broken:
            add(f'- {law}: no point inside the ball is unstable.')
            continue
        linear = [f'{load:g} kg {bar:g} bar' for load, bar, status, *_ in broken
                  if status != STABLE]
        ideal_hunting = [point[3] for point in broken
                         if point[2] == STABLE and len(point) > 3 and point[3] is not None]
        add(f'- {law}: unstable inside the ball at '
            + ', '.join(f'{load:g} kg {bar:g} bar' for load, bar, *_ in broken)
            + f'; the ideal model is stable at {len(broken) - len(linear)} of {len(broken)}'
            + (f' (hunting {_mm_range(ideal_hunting)} mm there)' if ideal_hunting else '')
            + (": there the rig's friction, not the linear loop, makes the law hunt above "
               f'the {units.m_to_mm(OSCILLATION_LIMIT_M):g} mm of the criterion (a stick-slip '
               'limit cycle, which a linear '
               'guarantee does not cover)' if len(linear) < len(broken) else '')
            + (f'; at {", ".join(linear)} the ideal model oscillates too: there the guarantee '
               'itself fails on the nonlinear plant, whose first-order local model does not '
               'capture what makes the loop oscillate' if linear else '') + '.')
    add('')
    add('![Gap-metric guarantee](figures/guarantee.png)')
    add('')
    return lines


def _gain_probe_text(sweep):
    """Say where each law's own stability edge is: its gain multiplied at the nominal's point."""
    probe = sweep.get('gain_probe')
    if not probe:
        return ''
    test = sweep['test']
    swing_mm = 2.0 * units.m_to_mm(test['amplitude_m'])
    parts, largest = [], 0.0
    for law, points in probe['laws'].items():
        parts.append(f'{law} ' + ', '.join(
            f'×{factor:g} {status} ({units.m_to_mm(hunting):.2f} mm)'
            for factor, status, hunting in points))
        largest = max([largest] + [units.m_to_mm(h) for _, _, h in points])
    calm = [law for law, entry in sweep['controllers'].items()
            if UNSTABLE not in np.array(entry['status'], dtype=object)]
    # Where the muscle can reach the reference for some law: elsewhere it hardly moves.
    reachable = np.any([np.array(entry['status'], dtype=object) != OUT_OF_REACH
                        for entry in sweep['controllers'].values()], axis=0)
    fitted = [model for row, keep in zip(sweep['local_models'], reachable)
              for model, kept in zip(row, keep) if model and kept]
    b = [model[0] for model in fitted]
    a = [model[1] for model in fitted]
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    nominal = None
    if probe['load_kg'] in loads and probe['supply_bar'] in supplies:
        nominal = sweep['local_models'][loads.index(probe['load_kg'])][
            supplies.index(probe['supply_bar'])]
    raised = (f' — at most ×{max(b) / nominal[0]:.2f} the {nominal[0]:.3f} cm/V at the '
              "nominal plant's condition" if nominal else '')
    text = ("**Where the loops' own edge is.** Where the reference is within reach the local "
            f"models' b spans {min(b):.3f}–{max(b):.3f} cm/V{raised} — and a "
            f'{min(a):.2f}–{max(a):.2f} 1/s: the conditions lower the loop gain far more '
            "than they raise it. So at the nominal plant's condition "
            f"({probe['load_kg']:g} kg, {probe['supply_bar']:g} bar) each law ran with its "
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
                     f'×{max(f for f, _, _ in probe["laws"][calm[0]]):g}')
        text += '.'
    return text


def _files_section():
    """Return the list of the folder's files."""
    return _heading('Files') + [
        '`models.yaml` (Table 1 models, cm/V), `gaps.yaml`, `design.yaml`, '
        '`controller_designed.yaml` (load it with `controller --ros-args -p law:=<file>`), '
        "`rms.yaml`, `sweep.yaml`, `ideal.yaml` (the ideal model's replays), `weights.yaml` "
        'and `controller_w1_*.yaml` (the design with other weights), `bags/` (every '
        "experiment), `logs/` (the nodes' logs), "
        '`state.yaml` (stages and wall times).']


def hinf_vs_pid_tally(rms, h_infinity_laws=('hinf', 'designed'), pid='pid'):
    """Return (wins, comparisons): how often an H∞ law's RMS is below the PID's.

    ``rms`` is {case: {law: {run label: (whole, settled)}}} (:func:`collect_rms`); each H∞
    law is compared with the PID on the whole and the settled RMS of every run.
    """
    wins = comparisons = 0
    for laws in rms.values():
        for label, pid_values in laws[pid].items():
            for law in h_infinity_laws:
                for value, pid_value in zip(laws[law][label], pid_values):
                    comparisons += 1
                    wins += value < pid_value
    return wins, comparisons


def _case_section(case, laws, rms, ideal):
    """Return one case's table and figure, and the notes on its differences from the paper."""
    lines, notes = [], []
    add = lines.append
    reference = case.runs[0].reference
    add(f'### {case.title}')
    add('')
    add(f'Case file `{os.path.basename(case.path)}`: N = {case.samples} at '
        f'{case.sample_time_s:g} s; reference {reference["mode"]}, offset '
        f'{units.m_to_mm(reference["offset_m"]):g} mm, amplitude '
        f'{units.m_to_mm(reference["amplitude_m"]):g} mm'
        + (f', period {reference["period_s"]:g} s' if reference['mode'] != 'step' else '')
        + f'; settled part from {case.settle_s:g} s after each jump.')
    add('')
    rows = []
    for run in case.runs:
        cells = [run.label]
        for law in laws:
            whole, settled = rms[case.name][law][run.label]
            cells += [f'{whole:.3f}', f'{settled:.3f}']
            notes += _differences(case, law, run.label, whole, settled, run.paper_rms(law))
        cells += [f'{ideal["rms_mm"][case.name][law][run.label][1]:.3f}' for law in laws]
        rows.append(cells + [f"{run.paper_rms_mm.get('hinf', math.nan):.2f}",
                             f"{run.paper_rms_mm.get('pid', math.nan):.2f}"])
    header = ['run'] + [f'{law} {part}' for law in laws for part in ('whole', 'settled')]
    header += [f'ideal {law} settled' for law in laws]
    lines += _table(header + ['paper H∞', 'paper PID'], rows)
    add('')
    add(f'![{case.title}](figures/{case.name}.png)')
    add('')
    return lines, notes


def _experiments_section(cases, laws, rms, ideal):
    """Return Tables 3–5 beside the paper's, the H∞-against-PID tally and the notes."""
    lines = []
    add = lines.append
    lines += _heading('Closed-loop experiments (Tables 3–5)')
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


def _write_figures(reproduction, models, gaps, sweep, data):
    figures = reproduction.folder / 'figures'
    figures.mkdir(exist_ok=True)
    _figure_bode(models, figures / 'bode.png')
    _figure_gaps(gaps, figures / 'gaps.png')
    for case in reproduction.cases():
        _figure_case(case, reproduction.laws, data, figures / f'{case.name}.png')
    _figure_sweep(sweep, figures / 'sweep.png')
    _figure_guarantee(sweep, figures / 'guarantee.png')


def _law_systems(reproduction):
    """Return {H∞ law: its controller, error-driven, SI} of the reproduction's laws."""
    systems = {'hinf': paper_hinf_controller()}
    if 'designed' in reproduction.laws:
        systems['designed'] = load_controller_file(reproduction.designed_controller_path)[0]
    return systems


def write_report(reproduction, log, prefix):
    """Write ``report.md``, ``rms.yaml`` and ``figures/`` in the reproduction's folder."""
    folder = reproduction.folder
    models, _, _ = load_models_file(reproduction.models_path)
    gaps = yaml.safe_load((folder / 'gaps.yaml').read_text())
    design = yaml.safe_load((folder / 'design.yaml').read_text())
    sweep = yaml.safe_load((folder / 'sweep.yaml').read_text())
    ideal = yaml.safe_load((folder / 'ideal.yaml').read_text())
    weights = yaml.safe_load((folder / 'weights.yaml').read_text())
    log(f'{prefix} RMS from the bags ...')
    rms, data = collect_rms(reproduction, reproduction.pool())
    (folder / 'rms.yaml').write_text(yaml.safe_dump(
        {case: {law: {label: {'whole_mm': round(v[0], 4), 'settled_mm': round(v[1], 4)}
                      for label, v in runs.items()} for law, runs in laws.items()}
         for case, laws in rms.items()}, sort_keys=False, allow_unicode=True))
    log(f'{prefix} figures ...')
    _write_figures(reproduction, models, gaps, sweep, data)
    profile = reproduction.profile
    cases = reproduction.cases()
    lines = (_header_section(profile) + _stages_section(reproduction.state['stages'])
             + _model_section() + _identification_section(profile, models, ideal)
             + _gap_section(gaps) + _design_section(design)
             + _experiments_section(cases, reproduction.laws, rms, ideal)
             + _targets_section(models, cases, rms, data, _law_systems(reproduction))
             + _weights_section(weights, cases, rms) + _sweep_section(sweep)
             + _files_section())
    (folder / 'report.md').write_text('\n'.join(lines) + '\n', encoding='utf-8')
    log(f'{prefix} wrote {folder / "report.md"}')
