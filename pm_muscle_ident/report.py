"""The report of ``pm-muscle reproduce``: Markdown tables beside the paper's, and PNG figures.

Everything is read back from the report folder (models, gaps, design, sweep files and the
experiment bags, whose RMS is computed here from the recorded samples), so the report can be
rebuilt at any time from what the stages wrote.
"""
import datetime
import math
import os
import platform

import control
import numpy as np
import yaml

from pm_muscle_ident import paper
from pm_muscle_ident.experiments import closed_loop_data
from pm_muscle_ident.fit import first_order_coefficients
from pm_muscle_ident.models_file import load_models_file
from pm_muscle_sim import units

LAW_COLOURS = {'hinf': 'tab:blue', 'designed': 'tab:green', 'pid': 'tab:red'}
LAW_STYLES = {'hinf': '-', 'designed': '--', 'pid': '-'}   # the two H∞ laws nearly coincide
FACTOR = 2.0
"""A simulated RMS differing from the paper's by more than this factor is explained."""


def _pyplot():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _poly(coefficients, digits=4):
    degree = len(coefficients) - 1
    terms = []
    for power, c in zip(range(degree, -1, -1), coefficients):
        if abs(c) < 1e-12:
            continue
        variable = '' if power == 0 else ('s' if power == 1 else f's^{power}')
        terms.append(f'{c:.{digits}g}{" " + variable if variable else ""}')
    text = ' + '.join(terms).replace('+ -', '− ') or '0'
    return '−' + text[1:] if text.startswith('-') else text


def collect_rms(reproduction):
    """Return {case name: {law: {run label: (whole, settled) RMS [mm]}}} and the data read."""
    results, data = {}, {}
    for case in reproduction.cases():
        results[case.name] = {}
        for law in reproduction.laws:
            results[case.name][law] = {}
            for run in case.runs:
                record = closed_loop_data(reproduction.experiment_bag(case, law, run),
                                          case.samples)
                data[(case.name, law, run.label)] = record
                results[case.name][law][run.label] = (
                    units.m_to_mm(record.rms()), units.m_to_mm(record.rms(case.settle_s)))
    return results, data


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


def _figure_sweep(sweep, path):
    plt = _pyplot()
    from matplotlib.colors import LogNorm
    laws = list(sweep['controllers'])
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    fig, axes = plt.subplots(1, len(laws), figsize=(4.5 * len(laws), 4.2), squeeze=False)
    values = [np.array(sweep['controllers'][law]['rms_settled_m'], dtype=float) * 1e3
              for law in laws]
    finite = np.concatenate([v[np.isfinite(v)] for v in values]) if values else np.array([1.0])
    low, high = max(finite.min(), 1e-3), finite.max()
    for ax, law, rms in zip(axes[0], laws, values):
        stable = np.array(sweep['controllers'][law]['stable'], dtype=bool)
        image = ax.imshow(rms, origin='lower', aspect='auto', cmap='magma_r',
                          norm=LogNorm(vmin=low, vmax=max(high, low * 1.01)),
                          extent=(supplies[0] - 0.25, supplies[-1] + 0.25,
                                  loads[0] - 0.5, loads[-1] + 0.5))
        for i, load in enumerate(loads):
            for j, bar in enumerate(supplies):
                if not stable[i, j]:
                    ax.plot(bar, load, 'x', color='cyan', markersize=8, markeredgewidth=2)
        ax.set_title(f'{law}: settled RMS [mm], x = unstable')
        ax.set_xlabel('supply [bar]')
        ax.set_ylabel('load [kg]')
        fig.colorbar(image, ax=ax, shrink=0.85)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


REASONS = {
    'whole': ('Whole run, above the paper', 'the paper does not say where its RMS window '
              'starts, but its figures (0.16–0.46 mm) cannot include the transients of its steps: '
              'one sample of a 10 mm error alone gives 0.29 mm over N = 1200. The whole-run '
              'figures here include every transient, from the deflated start and after each '
              'edge, so the settled part is the comparable column.'),
    'slow': ('Settled part, above the paper', 'the loop has not converged when the settled part '
             "starts: the PID's integral action is slow on this plant (8 s after a 10 mm step it "
             'is still 0.4 mm short).'),
    'ideal': ('Settled part, below the paper', "the simulator is the paper's muscle model "
              '(eqs. 1–4) and our valve: it has no friction, hysteresis, valve dead band or '
              "supply fluctuation, which keep a real rig's error from settling, so its floor is "
              "the potentiometer's noise (0.05 mm) and ADC step (0.024 mm)."),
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


def write_report(reproduction, log, prefix):
    """Write ``report.md`` and ``figures/`` in the reproduction's folder."""
    folder = reproduction.folder
    figures = folder / 'figures'
    figures.mkdir(exist_ok=True)
    models, unit, _ = load_models_file(reproduction.models_path)
    gaps = yaml.safe_load((folder / 'gaps.yaml').read_text())
    design = yaml.safe_load((folder / 'design.yaml').read_text())
    sweep = yaml.safe_load((folder / 'sweep.yaml').read_text())
    log(f'{prefix} RMS from the bags ...')
    rms, data = collect_rms(reproduction)
    (folder / 'rms.yaml').write_text(yaml.safe_dump(
        {case: {law: {label: {'whole_mm': round(v[0], 4), 'settled_mm': round(v[1], 4)}
                      for label, v in runs.items()} for law, runs in laws.items()}
         for case, laws in rms.items()}, sort_keys=False, allow_unicode=True))
    log(f'{prefix} figures ...')
    _figure_bode(models, figures / 'bode.png')
    _figure_gaps(gaps, figures / 'gaps.png')
    cases = reproduction.cases()
    for case in cases:
        _figure_case(case, reproduction.laws, data, figures / f'{case.name}.png')
    _figure_sweep(sweep, figures / 'sweep.png')

    lines = []
    add = lines.append
    profile = reproduction.profile
    add('# pm_muscle: the paper reproduced on the simulator')
    add('')
    add(f'Generated by `pm-muscle reproduce` (profile `{profile.name}`) on '
        f'{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, '
        f'{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}. '
        'Every figure below was computed by this run: the fits from the identification bags, '
        'the RMS from the closed-loop bags in `bags/`.')
    add('')
    add('## Stages')
    add('')
    add('| stage | wall time [s] |')
    add('|---|---|')
    stages = reproduction.state['stages']
    for stage, entry in stages.items():
        if stage != 'report':
            add(f'| {stage} | {entry["wall_s"]:.1f} |')
    add(f'| total (without the report) | '
        f'{sum(e["wall_s"] for s, e in stages.items() if s != "report"):.1f} |')
    add('')

    add('## Identification (Table 1)')
    add('')
    add(f'Nine PRBS experiments (0/10 V, clock 1 s, {profile.prbs_duration_s:g} s after '
        f'{profile.prbs_settle_s:g} s at 0 V) recorded by `ident_recorder` from the simulator in '
        'lockstep; first-order prediction-error fits, converted to continuous time (ZOH), '
        'in cm/V; fit = NRMSE on the last 30 % of each record.')
    add('')
    add('| plant | load | supply | simulator | fit % | paper | b error | a error |')
    add('|---|---|---|---|---|---|---|---|')
    for model in models:
        b, a = first_order_coefficients(model.system)
        ref = paper.TABLE_1.get((model.load_kg, model.supply_pressure_bar))
        paper_text = f'{ref[0]:.4f}/(s + {ref[1]:.4f})' if ref else '—'
        errors = (f'{b / ref[0] - 1:+.1%} | {a / ref[1] - 1:+.1%}' if ref else '— | —')
        add(f'| {model.name} | {model.load_kg:g} kg | {model.supply_pressure_bar:g} bar | '
            f'{b:.4f}/(s + {a:.4f}) | {model.fit_percent:.1f} | {paper_text} | {errors} |')
    add('')
    add('![Bode plots of the nine models](figures/bode.png)')
    add('')

    add('## Gap metric and nominal plant (Table 2, eq. 11)')
    add('')
    names = gaps['names']
    add('| gap | ' + ' | '.join(names) + ' |')
    add('|---|' + '---|' * len(names))
    for name, row in zip(names, gaps['gap']):
        add(f'| {name} | ' + ' | '.join(f'{v:.4f}' for v in row) + ' |')
    add('')
    nugap = np.array(gaps['nugap'])
    add(f"Nominal plant (min–max gap): **{gaps['nominal']}**, largest gap to the others "
        f"**{gaps['nominal_worst_gap']:.4f}** (paper: {paper.NOMINAL}, "
        f'{paper.MAX_GAP_OF_NOMINAL}). Largest ν-gap between any two plants: '
        f'{nugap.max():.4f}.')
    add('')
    add('![Gap heat map](figures/gaps.png)')
    add('')

    add('## Loop-shaping design (section 3)')
    add('')
    add('| | simulator | paper |')
    add('|---|---|---|')
    add(f"| nominal plant | {design['nominal']} | {paper.NOMINAL} |")
    add(f"| b_max of W1·G0, W1 = 49.86/s | {design['b_max']:.4f} | {paper.B_MAX} |")
    add(f"| γ used | {design['gamma']:.4f} | — |")
    add(f"| controller order (full → reduced) | {design['controller_order']} → "
        f"{len(design['reduced_denominator']) - 1} | 3 → 2 |")
    add(f"| K(s), positive feedback [V/cm] | ({_poly(design['reduced_numerator'])}) / "
        f"({_poly(design['reduced_denominator'])}) | ({_poly(paper.HINF_CONTROLLER[0])}) / "
        f'({_poly(paper.HINF_CONTROLLER[1])}) |')
    add('')
    add('Every identified plant inside the robustness ball (shaped gap to the nominal < 1/γ) '
        'with the reduced controller stabilizing it: '
        f"**{'yes' if design['robust'] else 'no'}**.")
    add('')
    add('| plant | gap to G0 | shaped gap | stability margin | inside |')
    add('|---|---|---|---|---|')
    for check in design['checks']:
        add(f"| {check['name']} | {check['gap']:.4f} | {check['shaped_gap']:.4f} | "
            f"{check['margin']:.4f} | {'yes' if check['inside'] else 'NO'} |")
    add('')

    add('## Closed-loop experiments (Tables 3–5)')
    add('')
    add('Each run: simulator (lockstep) and controller (`trigger:=measurement`) in their own '
        'processes, recorded to a bag; RMS = eq. (15), computed from the bag, over the whole '
        'run and over its settled part (from `settle_s` after each reference jump). '
        "Controllers: `hinf` the paper's eq. (14), `designed` the controller of the design "
        "above, `pid` the paper's Ziegler–Nichols PID.")
    add('')
    notes, wins, comparisons = [], 0, 0
    for case in cases:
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
        laws = reproduction.laws
        header = '| run | ' + ' | '.join(f'{law} whole | {law} settled' for law in laws)
        add(header + ' | paper H∞ | paper PID |')
        add('|---|' + '---|---|' * len(laws) + '---|---|')
        for run in case.runs:
            cells = []
            for law in laws:
                whole, settled = rms[case.name][law][run.label]
                cells.append(f'{whole:.3f} | {settled:.3f}')
                notes += _differences(case, law, run.label, whole, settled,
                                      run.paper_rms(law))
            for law in ('hinf', 'designed'):
                for column in (0, 1):
                    comparisons += 1
                    wins += (rms[case.name][law][run.label][column]
                             < rms[case.name]['pid'][run.label][column])
            add(f'| {run.label} | ' + ' | '.join(cells) + ' | '
                f"{run.paper_rms_mm.get('hinf', math.nan):.2f} | "
                f"{run.paper_rms_mm.get('pid', math.nan):.2f} |")
        add('')
        add(f'![{case.title}](figures/{case.name}.png)')
        add('')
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

    add('## Robustness beyond the paper')
    add('')
    test = sweep['test']
    loads, supplies = sweep['loads_kg'], sweep['supplies_bar']
    add(f'Square wave {units.m_to_mm(test["offset_m"]):g} ± '
        f'{units.m_to_mm(test["amplitude_m"]):g} mm, period {test["period_s"]:g} s, '
        f'{test["samples"]} samples, on the plant core at {len(loads)} loads '
        f'({loads[0]:g}–{loads[-1]:g} kg) × {len(supplies)} supply pressures '
        f'({supplies[0]:g}–{supplies[-1]:g} bar), in parallel. Stable = over the last 3 s of '
        'every half-period, the contraction less its linear trend under 1 mm peak to peak (no '
        'limit cycle) and its mean within 3 mm of the reference (not diverged).')
    add('')
    add('| controller | stable points | median settled RMS [mm] | worst settled RMS [mm] |')
    add('|---|---|---|---|')
    for law, entry in sweep['controllers'].items():
        stable = np.array(entry['stable'], dtype=bool)
        values = np.array(entry['rms_settled_m'], dtype=float) * 1e3
        add(f'| {law} | {int(stable.sum())}/{stable.size} | {np.nanmedian(values):.3f} | '
            f'{np.nanmax(values):.3f} |')
    add('')
    add('![Robustness map](figures/sweep.png)')
    add('')
    add('## Files')
    add('')
    add('`models.yaml` (Table 1 models, cm/V), `gaps.yaml`, `design.yaml`, '
        '`controller_designed.yaml` (load it with `controller --ros-args -p law:=<file>`), '
        "`rms.yaml`, `sweep.yaml`, `bags/` (every experiment), `logs/` (the nodes' logs), "
        '`state.yaml` (stages and wall times).')
    (folder / 'report.md').write_text('\n'.join(lines) + '\n', encoding='utf-8')
    log(f'{prefix} wrote {folder / "report.md"}')
