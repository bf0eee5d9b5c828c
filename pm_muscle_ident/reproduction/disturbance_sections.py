"""Case 4 in the report: each law against a force pulse and a load step (no ROS).

The realistic rig's responses are measured from the bags of the runs through the nodes, at the
periods the bags say each change acted from; the ideal model's come from the same runs on the
plant core (:func:`ideal_responses_job`), with the scheduled changes.  Beside them, each law's
peak sensitivity Ms = ‖S‖∞ and ‖T‖∞ on each identified model (the toolkit's
:func:`~pm_muscle_control.core.robust.loopsens`): the linear reading of how much a disturbance
at the output is amplified.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from typing import Any, Mapping, NamedTuple, Sequence

from pm_muscle_control.core.closed_loop import (disturbance_responses, DisturbanceResponse,
                                                RECOVERY_BAND_M, simulate_loop)
from pm_muscle_control.core.laws import make_law
from pm_muscle_ident.files.case_file import Case, Run
from pm_muscle_ident.files.records import ClosedLoopData
from pm_muscle_ident.reproduction.formatting import heading, markdown_table
from pm_muscle_sim.model import disturbances as disturbance_model, effects, units
from pm_muscle_sim.model.plant import PlantParameters
from pm_muscle_sim.model.sensor import PotentiometerParameters

LAW_TITLES = {'hinf': "H∞, paper's", 'designed': 'H∞, designed', 'pid': "PID, paper's"}
FIGURE = 'case4.png'
FIGURE_RUN = '4 kg 5 bar'
"""The run the figure draws."""


@dataclasses.dataclass(frozen=True)
class SensitivityPeaks:
    """One law on one identified model: Ms = ‖S‖∞ and Mt = ‖T‖∞ (inf: the loop is unstable)."""

    law: str
    model: str
    ms: float
    mt: float


@dataclasses.dataclass(frozen=True)
class DisturbanceStudy:
    """What the ``disturbances`` stage computes beside its bags (``disturbances.yaml``).

    ``ideal`` maps (law, run label) to the ideal model's responses; ``peaks`` holds the
    sensitivity peaks of every law on every identified model.
    """

    case: str
    ideal: Mapping[tuple[str, str], tuple[DisturbanceResponse, ...]]
    peaks: tuple[SensitivityPeaks, ...]

    def to_document(self) -> dict[str, Any]:
        """Return the YAML mapping of the study."""
        ideal: dict[str, dict[str, list[dict[str, Any]]]] = {}
        for (law, label), responses in self.ideal.items():
            ideal.setdefault(law, {})[label] = [
                {key: (float(value) if isinstance(value, float) else value)
                 for key, value in dataclasses.asdict(item).items()} for item in responses]
        return {'case': self.case, 'ideal': ideal,
                'peaks': [dataclasses.asdict(item) for item in self.peaks]}

    @classmethod
    def from_document(cls, document: Mapping[str, Any]) -> 'DisturbanceStudy':
        """Return the study a :meth:`to_document` mapping holds."""
        ideal = {(law, label): tuple(DisturbanceResponse(**item) for item in responses)
                 for law, runs in document['ideal'].items()
                 for label, responses in runs.items()}
        peaks = tuple(SensitivityPeaks(**item) for item in document['peaks'])
        return cls(str(document['case']), ideal, peaks)


class IdealRunJob(NamedTuple):
    """One run of a disturbance case with one law, to replay on the ideal core."""

    case: Case
    run: Run
    name: str
    """The law's name in the study."""
    law: Any
    """The law as :func:`make_law` takes it."""


def ideal_responses_job(job: IdealRunJob) -> tuple[str, str, tuple]:
    """Run one run of a disturbance case on the ideal core; return (law, label, responses).

    The potentiometer is the simulator's, the changes the run's schedule.
    """
    case, run, name, law = job
    ts = case.sample_time_s
    changes = disturbance_model.changes(run.disturbances, ts)
    params = PlantParameters(load_kg=run.load_kg,
                             supply_pressure=units.bar_to_pa(run.supply_pressure_bar),
                             effects=effects.IDEAL)
    record = simulate_loop(make_law(law, ts), run.reference_generator(), case.samples, params,
                           ts, sensor=PotentiometerParameters(), changes=changes)
    events = [(change.label, change.period * ts) for change in changes]
    return name, run.label, disturbance_responses(record.time, record.reference,
                                                  record.contraction, events)


def sensitivity_peaks(models: Sequence[Any], controllers: Mapping[str, tuple]) -> tuple:
    """Return the :class:`SensitivityPeaks` of each law (controller, sign) on each model."""
    from pm_muscle_control.core.robust import loopsens
    return tuple(SensitivityPeaks(law, model.name, *_peaks(loopsens(model.with_pade_delay, *loop)))
                 for law, loop in controllers.items() for model in models)


def _peaks(sensitivities: Any) -> tuple[float, float]:
    return float(sensitivities.peak_sensitivity), float(sensitivities.peak_complementary)


def _cell(values: Sequence[float], scale: float = 1.0, digits: int = 2) -> str:
    """Return the median and the range of ``values`` as text: ``1.20 (0.61–1.30)``."""
    finite = [v * scale for v in values if math.isfinite(v)]
    if not finite:
        return 'never'
    text = f'{statistics.median(finite):.{digits}f} ({min(finite):.{digits}f}–' \
           f'{max(finite):.{digits}f})'
    missing = len(values) - len(finite)
    return text + (f', {missing} never' if missing else '')


def disturbance_section(case: Any, laws: Sequence[str],
                        data: Mapping[tuple[str, str], ClosedLoopData],
                        study: DisturbanceStudy) -> list[str]:
    """Return the report's Case 4 section: the responses, the sensitivity peaks, a figure."""
    first = case.runs[0]
    lines = heading('External disturbances (Case 4, beyond the paper)') + [
        'The paper claims robust performance "for varying system conditions and external '
        f'disturbances"; this measures the second half. Case file `{case.name}`: at the '
        f'{len(case.runs)} conditions the reference is held at '
        f'{units.m_to_mm(first.reference.offset_m + first.reference.amplitude_m):g} mm, '
        'and ' + '; '.join(_schedule_text(case)) + '. The force enters the simulator on '
        '`external_force` and the load through its `load_kg` parameter, while the '
        'controller holds the muscle; each response is measured from the period the bag '
        'says the change acted from, until the next change: the peak |y − r|, the time to '
        f'return into ±{units.m_to_mm(RECOVERY_BAND_M):g} mm for good, and the IAE. '
        'Median over the conditions, range in brackets; realistic rig from the bags, ideal '
        'model on the plant core.', '']
    events = _event_names(case, laws, data)
    rows = []
    for index, event in enumerate(events):
        for law in laws:
            rig = [data[(law, run.label)].responses()[index] for run in case.runs]
            ideal = [study.ideal[(law, run.label)][index] for run in case.runs]
            rows.append([event if law == laws[0] else '', LAW_TITLES.get(law, law),
                         _cell([r.peak_deviation for r in rig], 1e3),
                         _cell([r.recovery_s for r in rig]),
                         _cell([r.iae for r in rig], 1e3),
                         _cell([r.peak_deviation for r in ideal], 1e3),
                         _cell([r.recovery_s for r in ideal])])
    lines += markdown_table(['disturbance', 'law', 'peak [mm]', 'recovery [s]', 'IAE [mm·s]',
                             'ideal: peak [mm]', 'ideal: recovery [s]'], rows)
    lines += [''] + _settled_lines(case, laws, data) + _peaks_lines(laws, study.peaks)
    lines += _worst_lines(case, laws, data)
    lines += [f'![Case 4 at {FIGURE_RUN}](figures/{FIGURE})', '']
    return lines


def _settled_lines(case: Any, laws: Sequence[str],
                   data: Mapping[tuple[str, str], ClosedLoopData]) -> list[str]:
    """Return how far each law strays undisturbed: the peak |y − r| just before the first change.

    Over the last quarter of the time before it, when every law has settled from the start.
    """
    strays = {}
    for law in laws:
        peaks = []
        for run in case.runs:
            record = data[(law, run.label)]
            at = record.events[0][1] if record.events else record.time[-1]
            window = (record.time >= 0.75 * at) & (record.time <= at)
            peaks.append(float(abs(record.contraction - record.reference)[window].max()))
        strays[law] = statistics.median(peaks)
    return ['Undisturbed, over the last quarter of the time before the first change, |y − r| '
            'peaks at '
            + ', '.join(f'{units.m_to_mm(value):.2f} mm ({LAW_TITLES.get(law, law)})'
                        for law, value in strays.items())
            + ' (median over the conditions): the noise, and the hunting of a law the '
            "rig's friction sets in a limit cycle. A law that strays near the "
            f'±{units.m_to_mm(RECOVERY_BAND_M):g} mm band undisturbed is back in it for good '
            'only as its hunting allows: its recovery time says that too.', '']


def _schedule_text(case: Any) -> list[str]:
    """Return the disturbances of the case's runs as text, a load step by its change."""
    texts = []
    for index, item in enumerate(case.runs[0].disturbances):
        if item.is_force:
            texts.append(item.describe())
            continue
        steps = {run.disturbances[index].load_kg - run.load_kg for run in case.runs}
        texts.append(f'the load {next(iter(steps)):+g} kg at {item.at_s:g} s' if len(steps) == 1
                     else f'a load step at {item.at_s:g} s')
    return texts


def _event_names(case: Any, laws: Sequence[str],
                 data: Mapping[tuple[str, str], ClosedLoopData]) -> list[str]:
    """Return a name for each recorded change, the same at every condition (a load by its step)."""
    names = []
    records = [data[(laws[0], run.label)] for run in case.runs]
    for index, change in enumerate(records[0].changes):
        labels = {record.changes[index].label for record in records}
        if len(labels) == 1:
            names.append(change.label)
            continue
        steps = {float(load_kg) - float(record.load[0]) for record in records
                 if (load_kg := record.changes[index].load_kg) is not None
                 and record.load is not None}
        names.append(f'load {next(iter(steps)):+g} kg' if len(steps) == 1 else change.label)
    return names


def _peaks_lines(laws: Sequence[str], peaks: Sequence[SensitivityPeaks]) -> list[str]:
    models = list(dict.fromkeys(item.model for item in peaks))
    found = {(item.law, item.model): item for item in peaks}
    rows = [[model] + [f'{value:.2f}' for law in laws
                       for value in (found[(law, model)].ms, found[(law, model)].mt)]
            for model in models]
    medians = {law: statistics.median(found[(law, model)].ms for model in models)
               for law in laws}
    lowest = min(medians, key=medians.__getitem__)
    return ['Each law on each identified model (Table 1, with its delay as a Padé '
            'approximation): Ms = ‖S‖∞, the most a disturbance at the output is amplified, and '
            '‖T‖∞; the linear reading of the table above.', ''] + markdown_table(
        ['model'] + [f'{LAW_TITLES.get(law, law)} {what}' for law in laws
                     for what in ('Ms', '‖T‖∞')], rows) + [
        '', f'**Lowest median Ms:** {LAW_TITLES.get(lowest, lowest)} '
        f'({medians[lowest]:.2f}; ' + ', '.join(
            f'{LAW_TITLES.get(law, law)} {value:.2f}' for law, value in medians.items()
            if law != lowest) + ').', '']


def _worst_lines(case: Any, laws: Sequence[str],
                 data: Mapping[tuple[str, str], ClosedLoopData]) -> list[str]:
    """Return which law has the lowest median IAE after each change on the rig."""
    lines = []
    for index, name in enumerate(_event_names(case, laws, data)):
        medians = {law: statistics.median(data[(law, run.label)].responses()[index].iae
                                          for run in case.runs) for law in laws}
        best = min(medians, key=medians.__getitem__)
        lines.append(f'{name}: {LAW_TITLES.get(best, best)} '
                     f'({units.m_to_mm(medians[best]):.2f} mm·s)')
    return ['**Lowest median IAE on the rig:** ' + '; '.join(lines) + '.', '']


def disturbance_figure(case: Any, laws: Sequence[str],
                       data: Mapping[tuple[str, str], ClosedLoopData], path: str) -> None:
    """Draw y − r of each law at :data:`FIGURE_RUN` from the bags, the changes marked.

    From half the time before the first change: the settled loop, then each response.
    """
    from pm_muscle_ident.reproduction.figures import LAW_COLOURS, LAW_STYLES, pyplot
    plt = pyplot()
    label = FIGURE_RUN if any(run.label == FIGURE_RUN for run in case.runs) \
        else case.runs[0].label
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    events = data[(laws[0], label)].events
    start = 0.5 * events[0][1] if events else 0.0
    for law in laws:
        record = data[(law, label)]
        shown = record.time >= start
        record = dataclasses.replace(record, time=record.time[shown],
                                     reference=record.reference[shown],
                                     contraction=record.contraction[shown],
                                     voltage=record.voltage[shown])
        style = {'color': LAW_COLOURS.get(law), 'linestyle': LAW_STYLES.get(law, '-'),
                 'linewidth': 1, 'label': LAW_TITLES.get(law, law)}
        top.plot(record.time, units.m_to_mm(record.contraction - record.reference), **style)
        bottom.plot(record.time[:-1], record.voltage[:-1], **style)
    for name, at in events:
        for ax in (top, bottom):
            ax.axvline(at, color='grey', linewidth=0.8, linestyle=':')
        top.annotate(name, (at, 0), fontsize=8, rotation=90, va='bottom')
    band = units.m_to_mm(RECOVERY_BAND_M)
    top.axhspan(-band, band, color='grey', alpha=0.15)
    top.set_ylabel('y − r [mm]')
    bottom.set_ylabel('valve voltage [V]')
    bottom.set_xlabel('time [s]')
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    top.legend(fontsize=8)
    fig.suptitle(f'{case.title}: {label}', fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
