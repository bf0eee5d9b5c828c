"""A twin held against records beside the first-order linear fit (no ROS).

What ``pm-muscle twin`` prints and the report's twin section shows.
On an estimation record the twin is compared on its held-out last 30 %, simulated from the
record's start, with the first-order ARMAX fit of the record's first 70 % (``pm-muscle
fit``'s default).  On a validation record, the whole record, with the first-order fit of the
estimation records at its condition (merged), when there are some.  Both by MATLAB
``compare``'s fit, 100·(1 − ‖y − ŷ‖/‖y − ȳ‖) [%], and the twin's simulation errors by the
Ljung–Box test of whiteness.
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import multiprocessing
import os
import typing

import numpy as np

from pm_muscle_ident.core.errors import FitError
from pm_muscle_ident.core.fit import fit_pem, nrmse_fit, simulated_output
from pm_muscle_ident.core.residuals import analyse, LEVEL
from pm_muscle_ident.core.twin import ESTIMATION_FRACTION, simulate, TwinFit, TwinRecord
from pm_muscle_ident.reproduction.sweep import PointResult, run_point, SweepTest
from pm_muscle_sim.model import effects as effects_model, units
from pm_muscle_sim.model.effects import RigEffects
from pm_muscle_sim.model.plant import Rig


NO_ESTIMATION_RECORD = 'no estimation record at its condition'


@dataclasses.dataclass(frozen=True)
class RecordCheck:
    """A twin on one record: its fit and the linear fit's [%], its errors' whiteness.

    ``part`` is ``held-out`` (an estimation record's last 30 %) or ``whole`` (a validation
    record); ``linear_fit_percent`` is NaN where no linear fit is at the record's condition
    (``linear_note`` says why).
    """

    name: str
    load_kg: float
    supply_bar: float
    part: str
    samples: int
    twin_fit_percent: float
    linear_fit_percent: float
    whiteness_p: float
    linear_note: str = ''

    @property
    def white(self) -> bool:
        """Whether the twin's simulation errors pass the whiteness test at 1 %."""
        return self.whiteness_p >= LEVEL

    @property
    def gain_points(self) -> float:
        """How many points of fit the twin gains over the linear fit (NaN without one)."""
        return self.twin_fit_percent - self.linear_fit_percent

    def to_document(self) -> dict[str, typing.Any]:
        """Return it as a mapping of plain numbers and text."""
        return {key: (None if isinstance(value, float) and math.isnan(value) else value)
                for key, value in dataclasses.asdict(self).items()}

    @classmethod
    def from_document(cls, document: typing.Mapping[str, typing.Any]) -> RecordCheck:
        """Return the check of a mapping as :meth:`to_document` makes it."""
        def number(key: str) -> float:
            value = document[key]
            return math.nan if value is None else float(value)
        return cls(str(document['name']), number('load_kg'), number('supply_bar'),
                   str(document['part']), int(document['samples']), number('twin_fit_percent'),
                   number('linear_fit_percent'), number('whiteness_p'),
                   str(document.get('linear_note', '')))


def _whiteness(errors: np.ndarray, u: np.ndarray) -> float:
    return float(analyse(errors, u).whiteness_p)


def estimation_check(rig: Rig, record: TwinRecord) -> RecordCheck:
    """Return the twin and the record's own first-order fit on its held-out part."""
    simulated = simulate(rig, record)
    split = record.estimation_samples
    measured = record.y[split:]
    try:
        linear = fit_pem(record.u, record.y, record.sample_time, order=1,
                         validation_fraction=1.0 - ESTIMATION_FRACTION).fit_percent
        note = ''
    except FitError as error:
        linear, note = math.nan, f'no linear fit: {error}'
    return RecordCheck(record.name, record.load_kg, units.pa_to_bar(record.supply_pressure),
                       'held-out', int(measured.size), nrmse_fit(measured, simulated[split:]),
                       float(linear), _whiteness(measured - simulated[split:],
                                                 record.u[split:]), note)


def linear_simulation(record: TwinRecord,
                      estimation: typing.Sequence[TwinRecord]) -> tuple[np.ndarray | None, str]:
    """Return the linear model's simulation of a whole record, or None and why not.

    The linear model is the first-order ARMAX fit of the estimation records of the record's
    load and supply (merged when several), simulated from the record's first sample.
    """
    same = [r for r in estimation
            if (r.load_kg, r.supply_pressure) == (record.load_kg, record.supply_pressure)]
    if not same:
        return None, NO_ESTIMATION_RECORD
    try:
        if len(same) == 1:
            result = fit_pem(same[0].u, same[0].y, record.sample_time, order=1)
        else:
            result = fit_pem([r.u for r in same], [r.y for r in same], record.sample_time,
                             order=1)
    except FitError as error:
        return None, f'no linear fit: {error}'
    return simulated_output(result, record.u, measured=record.y), ''


def validation_check(rig: Rig, record: TwinRecord,
                     estimation: typing.Sequence[TwinRecord]) -> RecordCheck:
    """Return the twin on a whole record beside :func:`linear_simulation`.

    Without an estimation record at the record's condition, the linear model is the
    record's own first-order fit of its first 70 % — a linear model that has seen part of
    the record — and both are compared on its last 30 % (part ``held-out``).
    """
    linear, note = linear_simulation(record, estimation)
    if linear is None and note == NO_ESTIMATION_RECORD:
        own = estimation_check(rig, record)
        return dataclasses.replace(own, linear_note=(
            "no estimation record at its condition: the linear model is the record's own "
            'fit of its first 70 %') if math.isfinite(own.linear_fit_percent)
            else own.linear_note)
    simulated = simulate(rig, record)
    return RecordCheck(record.name, record.load_kg, units.pa_to_bar(record.supply_pressure),
                       'whole', int(record.y.size), nrmse_fit(record.y, simulated),
                       math.nan if linear is None else nrmse_fit(record.y, linear),
                       _whiteness(record.y - simulated, record.u), note)


def twin_figure(rig: Rig, record: TwinRecord, estimation: typing.Sequence[TwinRecord],
                path: str) -> None:
    """Draw the measured contraction of a record, the twin's and the linear model's, to PNG."""
    from pm_muscle_ident.reproduction.figures import pyplot
    plt = pyplot()
    t = np.arange(record.y.size) * record.sample_time
    linear, note = linear_simulation(record, estimation)
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True,
                                         height_ratios=(3, 1))
    top.plot(t, units.m_to_mm(record.y), 'k', lw=0.8, label='measured')
    top.plot(t, units.m_to_mm(simulate(rig, record)), 'C1', lw=1.0, label='twin')
    if linear is not None:
        top.plot(t, units.m_to_mm(linear), 'C0--', lw=1.0, label='first-order linear fit')
    top.set_ylabel('contraction [mm]')
    top.set_title(f'{os.path.basename(record.name.rstrip("/"))}: {record.load_kg:g} kg, '
                  f'{units.pa_to_bar(record.supply_pressure):g} bar'
                  + (f' ({note})' if note else ''))
    top.legend(loc='upper right')
    bottom.step(t, record.u, 'C2', where='post', lw=0.8)
    bottom.set_ylabel('valve [V]')
    bottom.set_xlabel('time [s]')
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def run_points(specs: typing.Mapping[str, str],
               conditions: typing.Sequence[tuple[float, float]],
               effects: Rig | RigEffects = effects_model.REALISTIC,
               test: SweepTest = SweepTest(), processes: int | None = None,
               pool: typing.Any = None) -> dict[str, list[PointResult]]:
    """Return {law: [PointResult per condition]} of every law of ``specs`` at ``conditions``.

    ``conditions`` are (load kg, supply bar) pairs; ``effects`` the default rig's effects or
    a whole :class:`~pm_muscle_sim.model.plant.Rig` (a twin: ``pm-muscle design
    --verify-on``).  The runs are spread over ``pool`` (an open ``multiprocessing`` pool) or
    a pool of ``processes`` (default: one per core).
    """
    conditions = [(float(load), float(bar)) for load, bar in conditions]
    jobs = [(spec, load, bar, test, effects) for spec in specs.values()
            for load, bar in conditions]
    with (contextlib.nullcontext(pool) if pool is not None else
          multiprocessing.get_context('spawn').Pool(processes or os.cpu_count() or 1)) as pool:
        results = pool.starmap(run_point, jobs, chunksize=1)
    count = len(conditions)
    return {name: results[k * count:(k + 1) * count] for k, name in enumerate(specs)}


def parameter_table(fit: TwinFit) -> list[str]:
    """Return the table of every fitted or held parameter: base, twin, ±σ, identifiable."""
    lines = [f'{"parameter":<24}{"default":>12}{"twin":>12}{"±σ":>11}  {"unit":<10}'
             'identifiable']
    for estimate in fit.parameters:
        if estimate.status == 'base':
            continue
        sigma = f'{estimate.sigma:.3g}' if math.isfinite(estimate.sigma) else '—'
        verdict = {'free': 'yes', 'fixed': 'fixed'}.get(
            estimate.status, f'no: {estimate.reason}; held at {estimate.value:.4g}')
        lines.append(f'{estimate.name:<24}{estimate.base:>12.4g}{estimate.value:>12.4g}'
                     f'{sigma:>11}  {estimate.unit:<10}{verdict}')
    return lines


def correlation_lines(fit: TwinFit, threshold: float = 0.8) -> list[str]:
    """Return the pairs of free parameters whose estimates correlate by ``threshold`` or more."""
    names = fit.correlation_names
    pairs = []
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            value = float(fit.correlation[i, j])
            if math.isfinite(value) and abs(value) >= threshold:
                pairs.append((abs(value), f'{names[i]} and {names[j]}: {value:+.3f}'))
    if not pairs:
        return [f'no two free parameters correlate by {threshold:g} or more']
    return [f'correlated by {threshold:g} or more (the data trade them against each other):'] + \
        [f'  {text}' for _, text in sorted(pairs, reverse=True)]


def check_table(checks: typing.Sequence[RecordCheck]) -> list[str]:
    """Return the table of fits, twin beside linear, and the whiteness of the twin's errors."""
    lines = [f'{"record":<34}{"load":>6}{"supply":>8}  {"part":<9}{"twin %":>8}{"linear %":>10}'
             f'{"gain":>7}  twin errors white (1 %)']
    for check in checks:
        linear = (f'{check.linear_fit_percent:>10.1f}{check.gain_points:>+7.1f}'
                  if math.isfinite(check.linear_fit_percent) else f'{"—":>10}{"—":>7}')
        white = f'{"yes" if check.white else "no"} (p = {check.whiteness_p:.2g})'
        lines.append(f'{_short(check.name, 33):<34}{check.load_kg:>6g}{check.supply_bar:>8g}  '
                     f'{check.part:<9}{check.twin_fit_percent:>8.1f}{linear}  {white}')
        if check.linear_note:
            lines.append(f'    {check.linear_note}')
    return lines


def _short(text: str, width: int) -> str:
    return text if len(text) <= width else '…' + text[-(width - 1):]


@dataclasses.dataclass(frozen=True)
class TwinComparison:
    """The reproduction's twin stage: the fit, the truth it is held to, and both maps.

    ``truth`` maps each twin parameter to the simulated rig's value; ``checks`` are the
    estimation records' held-out checks then the validation records'; ``twin_map`` maps a
    law to its (load, supply) status grid on the twin (the rig's is in ``sweep.yaml``);
    at each of ``conditions`` (load kg, supply bar), ``rig_hunting``/``twin_hunting`` [m]
    and ``rig_status``/``twin_status`` per law.
    """

    base: str
    fit: TwinFit
    truth: dict[str, float]
    checks: tuple[RecordCheck, ...]
    twin_map: dict[str, list[list[str]]]
    conditions: tuple[tuple[float, float], ...]
    rig_hunting: dict[str, list[float]]
    twin_hunting: dict[str, list[float]]
    rig_status: dict[str, list[str]]
    twin_status: dict[str, list[str]]

    def to_document(self) -> dict[str, typing.Any]:
        """Return it as a mapping of plain numbers, lists and text."""
        def plain(values: typing.Sequence[float]) -> list[float | None]:
            return [None if math.isnan(v) else float(v) for v in values]
        return {'base': self.base, 'fit': self.fit.to_document(), 'truth': dict(self.truth),
                'checks': [check.to_document() for check in self.checks],
                'twin_map': self.twin_map,
                'conditions': [list(c) for c in self.conditions],
                'rig_hunting_m': {k: plain(v) for k, v in self.rig_hunting.items()},
                'twin_hunting_m': {k: plain(v) for k, v in self.twin_hunting.items()},
                'rig_status': self.rig_status, 'twin_status': self.twin_status}

    @classmethod
    def from_document(cls, document: typing.Mapping[str, typing.Any]) -> TwinComparison:
        """Return the comparison of a mapping as :meth:`to_document` makes it."""
        def numbers(values: typing.Sequence[float | None]) -> list[float]:
            return [math.nan if v is None else float(v) for v in values]
        return cls(str(document['base']), TwinFit.from_document(document['fit']),
                   {str(k): float(v) for k, v in document['truth'].items()},
                   tuple(RecordCheck.from_document(c) for c in document['checks']),
                   {str(k): [[str(s) for s in row] for row in v]
                    for k, v in document['twin_map'].items()},
                   tuple((float(a), float(b)) for a, b in document['conditions']),
                   {k: numbers(v) for k, v in document['rig_hunting_m'].items()},
                   {k: numbers(v) for k, v in document['twin_hunting_m'].items()},
                   {k: [str(s) for s in v] for k, v in document['rig_status'].items()},
                   {k: [str(s) for s in v] for k, v in document['twin_status'].items()})

    def save(self, path: str) -> None:
        """Write it as YAML."""
        import yaml
        with open(path, 'w', encoding='utf-8') as handle:
            yaml.safe_dump(self.to_document(), handle, sort_keys=False, allow_unicode=True)

    @classmethod
    def load(cls, path: str) -> TwinComparison:
        """Read it back from :meth:`save`'s file."""
        import yaml
        with open(path, encoding='utf-8') as handle:
            return cls.from_document(yaml.safe_load(handle))
