"""The figures of the report of ``pm-muscle reproduce`` (PNG, matplotlib without a screen)."""

import math
import pathlib
from typing import Any, Mapping, Optional, Sequence

import control
import numpy as np

from pm_muscle_ident.files.case_file import Case
from pm_muscle_ident.files.models_file import Model
from pm_muscle_ident.reproduction.documents import GapTable, SpectralChecks
from pm_muscle_ident.reproduction.robustness_map import GUARANTEE_CLASSES, RobustnessMap
from pm_muscle_ident.reproduction.sweep import OUT_OF_REACH, UNSTABLE
from pm_muscle_sim.model import paper, units

LAW_COLOURS = {'hinf': 'tab:blue', 'designed': 'tab:green', 'pid': 'tab:red'}
LAW_STYLES = {'hinf': '-', 'designed': '--', 'pid': '-'}   # the two H∞ laws nearly coincide


def pyplot() -> Any:
    """Return matplotlib's pyplot on the Agg backend (no screen)."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def _figure_bode(models, path):
    plt = pyplot()
    omega = np.logspace(-2, 2, 400)
    fig, (ax_mag, ax_phase) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for index, model in enumerate(models):
        colour = f'C{index}'
        response = control.frequency_response(model.system.lti(), omega)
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
    plt = pyplot()
    matrix = np.array(gaps.gap)
    names = gaps.names
    fig, ax = plt.subplots(figsize=(6, 5))
    image = ax.imshow(matrix, cmap='viridis')
    ax.set_xticks(range(len(names)), names)
    ax.set_yticks(range(len(names)), names)
    for i in range(len(names)):
        for j in range(len(names)):
            ax.text(j, i, f'{matrix[i, j]:.3f}', ha='center', va='center', fontsize=7,
                    color='white' if matrix[i, j] < 0.6 * matrix.max() else 'black')
    ax.set_title(f'Gap between the identified plants (nominal {gaps.nominal})')
    fig.colorbar(image, ax=ax, shrink=0.8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _figure_case(case, laws, data, path):
    plt = pyplot()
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
    plt = pyplot()
    from matplotlib.colors import LogNorm
    laws = list(sweep.laws)
    loads, supplies = sweep.loads_kg, sweep.supplies_bar
    fig, axes = plt.subplots(1, len(laws), figsize=(4.8 * len(laws), 4.4), squeeze=False)
    values = [units.m_to_mm(sweep.laws[law].rms_settled) for law in laws]
    finite = np.concatenate([v[np.isfinite(v)] for v in values]) if values else np.array([1.0])
    finite = finite if finite.size else np.array([1.0])
    low, high = max(finite.min(), 1e-3), finite.max()
    norm = LogNorm(vmin=low, vmax=max(high, low * 1.01))
    for ax, law, rms in zip(axes[0], laws, values):
        entry = sweep.laws[law]
        image = ax.imshow(rms, origin='lower', aspect='auto', cmap='magma_r', norm=norm)
        for (i, j), value in np.ndenumerate(entry.status):
            if value == UNSTABLE:
                ax.plot(j, i - 0.12, 'x', color='cyan', markersize=6, markeredgewidth=1.5)
            elif value == OUT_OF_REACH:
                ax.plot(j, i - 0.12, 'o', color='grey', markersize=5, fillstyle='none')
            if math.isfinite(entry.hunting[i, j]):
                dark = np.isfinite(rms[i, j]) and norm(rms[i, j]) > 0.55
                ax.text(j, i + 0.3, f'{units.m_to_mm(entry.hunting[i, j]):.1f}', ha='center',
                        va='center', fontsize=5, color='white' if dark else 'black')
        ax.set_title(f'{law}: settled RMS [mm] (colour), hunting p-p [mm] (figures)\n'
                     'x unstable, o out of reach', fontsize=8)
        _grid_axes(ax, loads, supplies)
        fig.colorbar(image, ax=ax, shrink=0.85)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


GUARANTEE_COLOURS = ('#2ca02c', '#ffd54f', '#d0d0d0', '#d62728', '#000000')
"""The colours of :data:`~pm_muscle_ident.reproduction.robustness_map.GUARANTEE_CLASSES`."""


def _figure_guarantee(sweep, path):
    plt = pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch
    laws = list(sweep.laws)
    cmap = ListedColormap(GUARANTEE_COLOURS)
    rows = [(False, sweep.nugap, 'δν(G0, G)')]
    if sweep.worst_nugap is not None:
        rows.append((True, sweep.worst_nugap, "worst δν over G's 99 % region"))
    fig, axes = plt.subplots(len(rows), len(laws), figsize=(4.8 * len(laws), 4.9 * len(rows)),
                             squeeze=False)
    for (worst, gaps, what), axes_row in zip(rows, axes):
        for ax, law in zip(axes_row, laws):
            entry = sweep.laws[law]
            ax.imshow(entry.guarantee_classes(worst=worst), origin='lower', aspect='auto',
                      cmap=cmap, vmin=-0.5, vmax=len(GUARANTEE_CLASSES) - 0.5)
            for (i, j), value in np.ndenumerate(gaps):
                ax.text(j, i, f'{value:.2f}'[1:] if value < 1 else '1', ha='center',
                        va='center', fontsize=5)
            shaped = entry.shaped_margin
            ax.set_title(f'{law}: {what} in each cell, b(G0, K) = {entry.margin:.3f}'
                         + (f'\nor shaped: δν(W1G0, W1G) < b(W1G0, K∞) = {shaped:.3f}'
                            if shaped else ''), fontsize=9)
            _grid_axes(ax, sweep.loads_kg, sweep.supplies_bar)
    fig.legend(handles=[Patch(color=colour, label=label)
                        for label, colour in zip(GUARANTEE_CLASSES, GUARANTEE_COLOURS)],
               loc='lower center', ncol=len(GUARANTEE_CLASSES), fontsize=8)
    fig.tight_layout(rect=(0, 0.07 / len(rows), 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _figure_spectral(spectral, path):
    """Draw each fit against its record's empirical response: a panel per model."""
    plt = pyplot()
    curves = {name: (entry, entry.curves) for name, entry in spectral.entries.items()
              if entry.curves is not None}
    names = list(curves)
    if not names:
        return
    columns = 3
    rows = -(-len(names) // columns)
    fig, axes = plt.subplots(rows, columns, figsize=(12, 3.0 * rows), squeeze=False,
                             sharex=True)
    for ax, name in zip(axes.ravel(), names):
        entry, curve = curves[name]
        omega = np.array(curve.omega)
        magnitude = np.array(curve.magnitude)
        # a band that reaches |G| = 0 is drawn down to 40 dB below the estimate
        low = np.maximum(np.array(curve.magnitude_low), magnitude / 100.0)
        ax.fill_between(omega, 20 * np.log10(low), 20 * np.log10(curve.magnitude_high),
                        color='C1', alpha=0.25, label='spa, simultaneous 99 % band')
        ax.semilogx(omega, 20 * np.log10(magnitude), 'C1--', lw=1, label='spa')
        ax.semilogx(omega, 20 * np.log10(curve.model_magnitude), 'C0', label='the fit')
        if entry.checked_rad_s is not None:
            ax.axvspan(*entry.checked_rad_s, color='0.5', alpha=0.08)
        for frequency in curve.outside_rad_s:
            ax.axvline(frequency, color='C3', alpha=0.3, lw=0.8)
        ax.set_title(f'{name}: {len(curve.outside_rad_s)} of {curve.checked_points} '
                     'outside', fontsize=9)
        ax.grid(True, which='both', alpha=0.3)
    for ax in axes.ravel()[len(names):]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel('dB re 1 cm/V')
    for ax in axes[-1]:
        ax.set_xlabel('frequency [rad/s]')
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Each fit against its record's empirical response (shaded: the range "
                 'checked; red: where the fit leaves the band)', fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def write_figures(folder: pathlib.Path, cases: Sequence[Case], laws: Sequence[str],
                  models: Sequence[Model], gaps: GapTable, sweep: RobustnessMap,
                  data: Mapping[Any, Any], spectral: Optional[SpectralChecks] = None) -> None:
    """Write the report's figures into ``folder``: Bode, gaps, each case, the sweep's maps.

    ``models`` are the fitted models, ``gaps`` the :class:`GapTable`, ``sweep`` the
    :class:`~pm_muscle_ident.reproduction.robustness_map.RobustnessMap`, ``data`` the closed-loop
    records by (case, law, run label), ``spectral`` the :class:`SpectralChecks` of the fits.
    """
    folder.mkdir(exist_ok=True)
    _figure_bode(models, folder / 'bode.png')
    if spectral is not None and spectral.entries:
        _figure_spectral(spectral, folder / 'spa.png')
    _figure_gaps(gaps, folder / 'gaps.png')
    for case in cases:
        _figure_case(case, laws, data, folder / f'{case.name}.png')
    _figure_sweep(sweep, folder / 'sweep.png')
    _figure_guarantee(sweep, folder / 'guarantee.png')
