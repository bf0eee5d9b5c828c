"""The files the reproduction's stages write and the report reads, as typed documents (no ROS).

Each is a dataclass (frozen, but for the stages' times, which a run updates) with
``to_document()``, the YAML's shape key for key (the committed report's files load), and
``from_document()``; :meth:`YamlDocument.load` reads its file and
:meth:`YamlDocument.yaml_text` is what a stage writes.  The report's sections and figures
read these, never the YAML's dicts by key (``test_lint`` holds it): ``gaps.yaml``
(:class:`GapTable`), ``design.yaml`` (:class:`DesignSummary`), ``spectral.yaml`` and
``closed_loop_spectral.yaml`` (:class:`SpectralChecks`), ``ideal.yaml`` (:class:`CoreReplays`),
``weights.yaml`` (:class:`WeightStudy`), ``rms.yaml`` (:class:`RmsTable`) and ``state.yaml``
(:class:`StageTimes`).  The sweep, the twin and the disturbances have theirs beside their
stages (``RobustnessMap``, ``TwinComparison``, ``DisturbanceStudy``).
"""

import dataclasses
import math
import pathlib
from typing import Any, ClassVar, Iterator, Mapping, NamedTuple, Optional, TypeVar

import yaml

from pm_muscle_control.files.yaml_file import FilePath

Document = dict[str, Any]
"""A YAML mapping as yaml.safe_load returns it."""
_Self = TypeVar('_Self', bound='YamlDocument')


class YamlDocument:
    """A stage's result that is one YAML file: ``to_document`` and ``from_document``."""

    ALLOW_UNICODE: ClassVar[bool] = False
    """Whether the file is written with its non-ASCII characters as they are."""

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        raise NotImplementedError

    @classmethod
    def from_document(cls: type[_Self], document: Document) -> _Self:
        """Return the result a file's YAML mapping holds."""
        raise NotImplementedError

    def yaml_text(self) -> str:
        """Return the file's text, keys in the document's order."""
        return yaml.safe_dump(self.to_document(), sort_keys=False,
                              allow_unicode=self.ALLOW_UNICODE)

    @classmethod
    def load(cls: type[_Self], path: FilePath) -> _Self:
        """Read the result from the file at ``path``."""
        return cls.from_document(yaml.safe_load(pathlib.Path(path).read_text()))


def _floats(values: Any) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


def _optional_float(value: Any) -> Optional[float]:
    return None if value is None else float(value)


def _optional_text(value: Any) -> Optional[str]:
    return None if value is None else str(value)


@dataclasses.dataclass(frozen=True)
class GapTable(YamlDocument):
    """The gaps between the fitted models (Table 2) and the nominal plant (``gaps.yaml``)."""

    names: tuple[str, ...]
    gap: tuple[tuple[float, ...], ...]
    """The gap metric δ(Gi, Gj), rounded to six decimals."""
    nugap: tuple[tuple[float, ...], ...]
    """The ν-gap δν(Gi, Gj), rounded to six decimals."""
    nominal: str
    nominal_worst_gap: float
    """The nominal plant's largest gap to the others (eq. 11)."""

    @property
    def nominal_index(self) -> int:
        """Return the nominal plant's place in :attr:`names`."""
        return self.names.index(self.nominal)

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        return {'names': list(self.names), 'gap': [list(row) for row in self.gap],
                'nugap': [list(row) for row in self.nugap], 'nominal': self.nominal,
                'nominal_worst_gap': self.nominal_worst_gap}

    @classmethod
    def from_document(cls, document: Document) -> 'GapTable':
        """Return the table a ``gaps.yaml`` holds."""
        return cls(tuple(str(n) for n in document['names']),
                   tuple(_floats(row) for row in document['gap']),
                   tuple(_floats(row) for row in document['nugap']),
                   str(document['nominal']), float(document['nominal_worst_gap']))


@dataclasses.dataclass(frozen=True)
class PlantCheck:
    """Robustness of the design for one plant: gaps to the nominal, and the reduced loop.

    ``inside``: the estimate's shaped ν-gap is below b_max and the reduced controller
    stabilizes it.  For a model with its estimate's covariance, the same over its 99 %
    parameter region (:func:`~pm_muscle_ident.core.region.worst_nu_gap`): the worst shaped
    ν-gap, the reduced controller's margin on the plant that attains it and the verdict
    (NaN and None without a covariance).
    """

    name: str
    gap: float
    """Its gap to the nominal plant."""
    shaped_gap: float
    """Its ν-gap to the nominal plant, both shaped by the weight."""
    margin: float
    """The reduced controller's stability margin on it."""
    inside: bool
    worst_shaped_gap: float = math.nan
    """The largest shaped ν-gap over its fit's 99 % region (NaN: not computed)."""
    worst_margin: float = math.nan
    """The stability margin on the plant of that region that attains it."""
    worst_inside: Optional[bool] = None
    """Whether every plant of the region is inside (None: not computed)."""

    def to_document(self) -> Document:
        """Return the check as ``design.yaml`` lists it."""
        return dataclasses.asdict(self)

    @classmethod
    def from_document(cls, document: Document) -> 'PlantCheck':
        """Return the check of one ``design.yaml`` entry (an older one without the region)."""
        worst_inside = document.get('worst_inside')
        return cls(str(document['name']), float(document['gap']),
                   float(document['shaped_gap']), float(document['margin']),
                   bool(document['inside']),
                   float(document.get('worst_shaped_gap', math.nan)),
                   float(document.get('worst_margin', math.nan)),
                   None if worst_inside is None else bool(worst_inside))


@dataclasses.dataclass(frozen=True)
class DesignSummary(YamlDocument):
    """The loop-shaping design of the design stage (``design.yaml``)."""

    nominal: str
    b_max: float
    gamma: float
    margins: dict[str, float]
    """As the controller file records them: b_max, γ, the full and the reduced margin."""
    robust: bool
    """Every plant inside the ball with the reduced controller stabilizing it."""
    controller_order: int
    """The full controller's order, before the reduction."""
    reduced_numerator: tuple[float, ...]
    """The reduced controller's numerator [V/cm], positive feedback, descending powers."""
    reduced_denominator: tuple[float, ...]
    checks: tuple[PlantCheck, ...]

    @property
    def reduced_order(self) -> int:
        """Return the reduced controller's order."""
        return len(self.reduced_denominator) - 1

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        return {'nominal': self.nominal, 'b_max': self.b_max, 'gamma': self.gamma,
                'margins': dict(self.margins), 'robust': self.robust,
                'controller_order': self.controller_order,
                'reduced_numerator': list(self.reduced_numerator),
                'reduced_denominator': list(self.reduced_denominator),
                'checks': [check.to_document() for check in self.checks]}

    @classmethod
    def from_document(cls, document: Document) -> 'DesignSummary':
        """Return the design a ``design.yaml`` holds."""
        return cls(str(document['nominal']), float(document['b_max']),
                   float(document['gamma']),
                   {str(k): float(v) for k, v in document['margins'].items()},
                   bool(document['robust']), int(document['controller_order']),
                   _floats(document['reduced_numerator']),
                   _floats(document['reduced_denominator']),
                   tuple(PlantCheck.from_document(c) for c in document['checks']))


@dataclasses.dataclass(frozen=True)
class SpectralCurves:
    """A fit's empirical response, its band and the model over the checked frequencies."""

    lags: int
    """M, the lag window's length."""
    instrument: str
    """``input`` (Φyu/Φu) or ``reference`` (Φyr/Φur, closed loop)."""
    resolved_from_rad_s: float
    """Where the window starts to resolve the response (2·2π/(M·Ts))."""
    outside_rad_s: tuple[float, ...]
    """The checked frequencies where the model leaves the band."""
    checked_points: int
    omega: tuple[float, ...]
    magnitude: tuple[float, ...]
    """The estimate's magnitude [cm/V]."""
    magnitude_low: tuple[float, ...]
    magnitude_high: tuple[float, ...]
    phase_deg: tuple[float, ...]
    phase_low_deg: tuple[float, ...]
    phase_high_deg: tuple[float, ...]
    model_magnitude: tuple[float, ...]
    model_phase_deg: tuple[float, ...]

    _CURVES: ClassVar[tuple[str, ...]] = (
        'omega', 'magnitude', 'magnitude_low', 'magnitude_high', 'phase_deg', 'phase_low_deg',
        'phase_high_deg', 'model_magnitude', 'model_phase_deg')

    def to_document(self) -> Document:
        """Return the curves' entries of a ``spectral.yaml`` entry, in the file's order."""
        return {'lags': self.lags, 'instrument': self.instrument,
                'resolved_from_rad_s': self.resolved_from_rad_s,
                'outside_rad_s': list(self.outside_rad_s),
                'checked_points': self.checked_points,
                **{name: list(getattr(self, name)) for name in self._CURVES}}

    @classmethod
    def from_document(cls, document: Document) -> 'SpectralCurves':
        """Return the curves of a ``spectral.yaml`` entry."""
        return cls(int(document['lags']), str(document['instrument']),
                   float(document['resolved_from_rad_s']), _floats(document['outside_rad_s']),
                   int(document['checked_points']),
                   *(_floats(document[name]) for name in cls._CURVES))


@dataclasses.dataclass(frozen=True)
class SpectralSummary:
    """One fit held against its record's empirical frequency response (``spa``)."""

    crossover_rad_s: Optional[float]
    """The shaped loop's crossover (None: no model to shape)."""
    checked_rad_s: Optional[tuple[float, float]]
    """The band of frequencies checked (None: the record does not resolve it)."""
    curves: Optional[SpectralCurves] = None
    """None where no estimate was made."""
    reason: Optional[str] = None
    """Why no estimate was made."""
    fit_error: Optional[str] = None
    """Why there is no model at all."""

    def to_document(self) -> Document:
        """Return the entry as ``spectral.yaml`` holds it."""
        document: Document = {
            'crossover_rad_s': self.crossover_rad_s,
            'checked_rad_s': None if self.checked_rad_s is None else list(self.checked_rad_s)}
        if self.curves is not None:
            document.update(self.curves.to_document())
        if self.reason is not None:
            document['reason'] = self.reason
        if self.fit_error is not None:
            document['fit_error'] = self.fit_error
        return document

    @classmethod
    def from_document(cls, document: Document) -> 'SpectralSummary':
        """Return the check of one ``spectral.yaml`` entry."""
        checked = document['checked_rad_s']
        return cls(_optional_float(document['crossover_rad_s']),
                   None if checked is None else (float(checked[0]), float(checked[1])),
                   SpectralCurves.from_document(document) if 'omega' in document else None,
                   _optional_text(document.get('reason')),
                   _optional_text(document.get('fit_error')))


@dataclasses.dataclass(frozen=True)
class SpectralChecks(YamlDocument):
    """Every fit of a stage held against its record (``spectral.yaml``), by model name."""

    entries: dict[str, SpectralSummary]

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        return {name: entry.to_document() for name, entry in self.entries.items()}

    @classmethod
    def from_document(cls, document: Document) -> 'SpectralChecks':
        """Return the checks a ``spectral.yaml`` holds."""
        return cls({str(name): SpectralSummary.from_document(entry)
                    for name, entry in document.items()})


class RunRms(NamedTuple):
    """One run's RMS tracking error (eq. 15) [mm]."""

    whole_mm: float
    settled_mm: float
    """Over the settled part: from ``settle_s`` after each reference jump."""


@dataclasses.dataclass(frozen=True)
class RmsTable(YamlDocument):
    """The RMS of the closed-loop runs: {case: {law: {run label: RunRms}}}."""

    runs: dict[str, dict[str, dict[str, RunRms]]]

    ALLOW_UNICODE: ClassVar[bool] = True

    def of(self, case: str, law: str, label: str) -> RunRms:
        """Return the RMS of one run."""
        return self.runs[case][law][label]

    def __iter__(self) -> Iterator[tuple[str, str, str, RunRms]]:
        """Yield (case, law, run label, RunRms) of every run."""
        for case, laws in self.runs.items():
            for law, runs in laws.items():
                for label, rms in runs.items():
                    yield case, law, label, rms

    def pairs_document(self) -> Document:
        """Return {case: {law: {label: [whole, settled]}}}, as a stage's file embeds it."""
        return {case: {law: {label: [rms.whole_mm, rms.settled_mm]
                             for label, rms in runs.items()} for law, runs in laws.items()}
                for case, laws in self.runs.items()}

    @classmethod
    def from_pairs(cls, document: Document) -> 'RmsTable':
        """Return the table of a stage's embedded {case: {law: {label: [whole, settled]}}}."""
        return cls({str(case): {str(law): {str(label): RunRms(float(v[0]), float(v[1]))
                                           for label, v in runs.items()}
                                for law, runs in laws.items()}
                    for case, laws in document.items()})

    def to_document(self) -> Document:
        """Return ``rms.yaml``'s mapping: the figures rounded to 0.1 µm."""
        return {case: {law: {label: {'whole_mm': round(rms.whole_mm, 4),
                                     'settled_mm': round(rms.settled_mm, 4)}
                             for label, rms in runs.items()} for law, runs in laws.items()}
                for case, laws in self.runs.items()}

    @classmethod
    def from_document(cls, document: Document) -> 'RmsTable':
        """Return the table an ``rms.yaml`` holds."""
        return cls({str(case): {str(law): {
            str(label): RunRms(float(v['whole_mm']), float(v['settled_mm']))
            for label, v in runs.items()} for law, runs in laws.items()}
            for case, laws in document.items()})


@dataclasses.dataclass(frozen=True)
class CoreReplays(YamlDocument):
    """The ideal model's Table 1 and closed-loop runs on the plant core (``ideal.yaml``)."""

    model: str
    """The effects model the replays ran on (``ideal``)."""
    table_1: dict[str, tuple[float, float]]
    """{plant name: (b [cm/(V·s)], a [1/s])} of the first-order fits."""
    rms: RmsTable

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        return {'model': self.model,
                'table_1': {name: list(fit) for name, fit in self.table_1.items()},
                'rms_mm': self.rms.pairs_document()}

    @classmethod
    def from_document(cls, document: Document) -> 'CoreReplays':
        """Return the replays an ``ideal.yaml`` holds."""
        return cls(str(document['model']),
                   {str(name): (float(b), float(a))
                    for name, (b, a) in document['table_1'].items()},
                   RmsTable.from_pairs(document['rms_mm']))


@dataclasses.dataclass(frozen=True)
class WeightVariant:
    """The design with one weight W1 = gain/s."""

    w1_gain: float
    b_max: float
    gamma: float
    order: int
    """The reduced controller's order."""
    robust: bool
    controller_file: str
    """Its controller file's name, beside ``weights.yaml``."""

    def to_document(self) -> Document:
        """Return the variant as ``weights.yaml`` lists it."""
        return dataclasses.asdict(self)

    @classmethod
    def from_document(cls, document: Document) -> 'WeightVariant':
        """Return the variant of one ``weights.yaml`` entry."""
        return cls(float(document['w1_gain']), float(document['b_max']),
                   float(document['gamma']), int(document['order']), bool(document['robust']),
                   str(document['controller_file']))


@dataclasses.dataclass(frozen=True)
class WeightStudy(YamlDocument):
    """The design with other weights, run through Cases 1-3 on the core (``weights.yaml``)."""

    model: str
    variants: dict[str, WeightVariant]
    rms: RmsTable
    """Its laws are the variants' names."""

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        return {'model': self.model,
                'variants': {name: v.to_document() for name, v in self.variants.items()},
                'rms_mm': self.rms.pairs_document()}

    @classmethod
    def from_document(cls, document: Document) -> 'WeightStudy':
        """Return the study a ``weights.yaml`` holds."""
        return cls(str(document['model']),
                   {str(name): WeightVariant.from_document(v)
                    for name, v in document['variants'].items()},
                   RmsTable.from_pairs(document['rms_mm']))


@dataclasses.dataclass
class StageTime:
    """One stage's record in ``state.yaml``."""

    wall_s: float = 0.0
    """Its wall time, summed over the runs that worked on it."""
    done: bool = False
    finished: Optional[str] = None
    """When it finished (ISO 8601, UTC)."""

    def to_document(self) -> Document:
        """Return the stage's entry."""
        document: Document = {'wall_s': self.wall_s, 'done': self.done}
        if self.finished is not None:
            document['finished'] = self.finished
        return document

    @classmethod
    def from_document(cls, document: Mapping[str, Any]) -> 'StageTime':
        """Return the stage of one entry."""
        return cls(float(document.get('wall_s', 0.0)), bool(document.get('done', False)),
                   _optional_text(document.get('finished')))


@dataclasses.dataclass
class StageTimes(YamlDocument):
    """The finished stages of a reproduction and their wall times (``state.yaml``)."""

    file_format: Optional[str]
    """The file's ``format`` (``pm_muscle_reproduce/1``; None in a file that is not one)."""
    profile: Optional[str]
    """The profile the folder was made with: a later run must use the same."""
    stages: dict[str, StageTime] = dataclasses.field(default_factory=dict)

    def to_document(self) -> Document:
        """Return the file's YAML mapping."""
        return {'format': self.file_format, 'profile': self.profile,
                'stages': {name: stage.to_document() for name, stage in self.stages.items()}}

    @classmethod
    def from_document(cls, document: Document) -> 'StageTimes':
        """Return the state a ``state.yaml`` holds (an empty file: nothing done)."""
        document = document or {}
        return cls(_optional_text(document.get('format')),
                   _optional_text(document.get('profile')),
                   {str(name): StageTime.from_document(entry)
                    for name, entry in (document.get('stages') or {}).items()})
