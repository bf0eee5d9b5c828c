"""The paper's closed-loop experiments: case files, recorded runs and their RMS (no ROS).

A case file (format ``pm_muscle_case/1``, YAML) defines one of the paper's cases: the number
of samples N, the settling window and, per operating point, the load, the supply pressure, the
reference wave (the controller node's ``reference.*`` parameters), the paper's RMS figures and
the run's external disturbances (``disturbances:``, force steps and pulses and load steps:
:mod:`pm_muscle_sim.model.disturbances`).
The package ships the paper's three cases (:data:`BUILTIN_CASES`) and the closed-loop
identification runs (:data:`SHIPPED_CASES`); a user can write others.
"""

import dataclasses
import importlib.resources
import pathlib
from typing import Optional, Union


from pm_muscle_control.core.reference import MODES, REFERENCE_RANGE_M, ReferenceGenerator
from pm_muscle_control.files.yaml_file import file_name_part, FilePath, read_yaml_mapping
from pm_muscle_sim.model import disturbances as disturbance_model
from pm_muscle_sim.model.checks import check_number

FORMAT = 'pm_muscle_case/1'
BUILTIN_CASES = {'case1': 'case1_steps.yaml', 'case2': 'case2_square.yaml',
                 'case3': 'case3_sine.yaml'}
DISTURBANCE_CASE = 'case4'
SHIPPED_CASES = {**BUILTIN_CASES, DISTURBANCE_CASE: 'case4_disturbance.yaml',
                 'closed_loop_identification': 'closed_loop_identification.yaml'}
"""The case files the package ships: the paper's three, Case 4 (external disturbances at the
nine conditions, beyond the paper) and the closed-loop identification runs of ``pm-muscle
reproduce`` (the nine conditions under one law)."""
_REFERENCE_KEYS = ('mode', 'offset_m', 'amplitude_m', 'period_s', 'start_s')
_RUN_KEYS = ('label', 'load_kg', 'supply_pressure_bar', 'reference', 'paper_rms_mm',
             'disturbances')


class CaseError(ValueError):
    """A case file that cannot be used, with the reason."""


@dataclasses.dataclass(frozen=True)
class ReferenceWave:
    """A run's reference: the controller node's ``reference.*`` parameters."""

    mode: str
    """``step``, ``square`` or ``sine`` (:data:`~pm_muscle_control.core.reference.MODES`)."""
    offset_m: float
    amplitude_m: float
    period_s: float
    start_s: float

    def to_document(self) -> dict[str, Union[str, float]]:
        """Return the reference as a case file writes it."""
        return dataclasses.asdict(self)

    def generator(self) -> ReferenceGenerator:
        """Return the :class:`ReferenceGenerator` of this reference."""
        return ReferenceGenerator(self.mode, self.amplitude_m, self.offset_m, self.period_s,
                                  self.start_s)


@dataclasses.dataclass(frozen=True)
class Run:
    """One operating point of a case."""

    label: str
    load_kg: float
    supply_pressure_bar: float
    reference: ReferenceWave
    paper_rms_mm: dict[str, float]
    disturbances: tuple[disturbance_model.Disturbance, ...] = ()
    """The run's :class:`~pm_muscle_sim.model.disturbances.Disturbance` items, in time order."""

    def reference_generator(self) -> ReferenceGenerator:
        """Return the :class:`ReferenceGenerator` of this run's reference."""
        return self.reference.generator()

    def paper_rms(self, law: str) -> Optional[float]:
        """Return the paper's RMS [mm] for ``law`` (its PID for ``pid``, else its H∞), or None."""
        return self.paper_rms_mm.get('pid' if law == 'pid' else 'hinf')

    def controller_parameters(self) -> dict[str, Union[str, float]]:
        """Return the controller node's ``reference.*`` parameters for this run."""
        return {f'reference.{key}': value for key, value in self.reference.to_document().items()}


@dataclasses.dataclass(frozen=True)
class Case:
    """A closed-loop experiment of several runs (see the module's docstring)."""

    name: str
    title: str
    paper_table: Optional[int]
    samples: int
    sample_time_s: float
    settle_s: float
    runs: tuple[Run, ...]
    path: str

    @property
    def duration_s(self) -> float:
        """The length of each run [s]: N periods."""
        return self.samples * self.sample_time_s

    def shortened(self, samples: int, runs: Optional[int] = None) -> 'Case':
        """Return this case with ``samples`` per run and only the first ``runs`` runs.

        The disturbances keep their place in the shorter run: their times and durations are
        scaled by the ratio of the lengths.
        """
        scale = samples / self.samples
        kept: list[Run] = []
        for run in self.runs[:runs] if runs else self.runs:
            scaled = tuple(dataclasses.replace(
                item, at_s=item.at_s * scale,
                duration_s=None if item.duration_s is None else item.duration_s * scale)
                for item in run.disturbances)
            disturbance_model.check_schedule(scaled, samples * self.sample_time_s,
                                             self.sample_time_s,
                                             f'{self.path}: {run.label} shortened to {samples} '
                                             'samples: disturbances', error=CaseError)
            kept.append(dataclasses.replace(run, disturbances=scaled))
        return dataclasses.replace(self, samples=samples, runs=tuple(kept),
                                   settle_s=min(self.settle_s, 0.5 * samples
                                                * self.sample_time_s))


def slug(text: str) -> str:
    """Return ``text`` as a file-name part: ``4.5 bar`` → ``4p5bar``."""
    return ''.join(c for c in text.replace('.', 'p') if c.isalnum() or c in '-_')


def run_bag_name(law_label: str, run: Run) -> str:
    """Return the name of the bag of ``run`` with the law named ``law_label``."""
    return f'{law_label}_{slug(run.label)}'


def _number(path: str, where: str, value: object, low: Optional[float] = None,
            high: Optional[float] = None, *, above: Optional[float] = None) -> float:
    return check_number(f'{path}: {where}', value, low, high, above=above, error=CaseError)


def load_case(name_or_path: FilePath) -> Case:
    """Read a case: a shipped name (:data:`SHIPPED_CASES`) or a case file's path.

    Raises :class:`CaseError` naming the problem for a missing file, invalid YAML or a wrong
    field.
    """
    if isinstance(name_or_path, str) and name_or_path in SHIPPED_CASES:
        resource = importlib.resources.files(__package__) / 'cases' \
            / SHIPPED_CASES[name_or_path]
        with importlib.resources.as_file(resource) as file:
            return load_case(str(file))
    path = str(name_or_path)
    if not pathlib.Path(path).is_file():
        raise CaseError(f'{path}: no such case file (shipped cases: '
                        f'{", ".join(SHIPPED_CASES)})')
    document = read_yaml_mapping(path, CaseError)
    if document.get('format') != FORMAT:
        raise CaseError(f'{path}: format must be {FORMAT!r}, got {document.get("format")!r}')
    for key in ('name', 'title', 'samples', 'sample_time_s', 'settle_s', 'runs'):
        if key not in document:
            raise CaseError(f'{path}: missing field {key!r}')
    samples = check_number(f'{path}: samples', document['samples'], 10, 10 ** 7, integer=True,
                           error=CaseError)
    ts = _number(path, 'sample_time_s', document['sample_time_s'], 1e-3, 1.0)
    settle = _number(path, 'settle_s', document['settle_s'], 0.0, samples * ts)
    if not isinstance(document['runs'], list) or not document['runs']:
        raise CaseError(f'{path}: runs must be a non-empty list')
    runs = tuple(_load_run(path, index, item, samples * ts, ts)
                 for index, item in enumerate(document['runs']))
    # The labels name the bags, as slugs: they must stay distinct as slugs.
    slugs = [slug(run.label) for run in runs]
    repeated = sorted({run.label for run, name in zip(runs, slugs) if slugs.count(name) > 1})
    if repeated or not all(any(c.isalnum() for c in run.label) for run in runs):
        raise CaseError(f'{path}: run labels must be unique and name files (they name the '
                        f'bags, as {", ".join(map(repr, slugs))}): '
                        + (f'{", ".join(map(repr, repeated))} repeated' if repeated else
                           'one has no letter or digit'))
    name = file_name_part(document['name'], f'{path}: name', CaseError)
    return Case(name=name, title=str(document['title']),
                paper_table=document.get('paper_table'), samples=samples, sample_time_s=ts,
                settle_s=settle, runs=runs, path=path)


def _load_run(path: str, index: int, item: object, duration_s: float, sample_time: float) -> Run:
    where = f'runs[{index}]'
    if not isinstance(item, dict):
        raise CaseError(f'{path}: {where} must be a mapping')
    unknown = sorted(set(map(str, item)) - set(_RUN_KEYS))
    if unknown:
        raise CaseError(f'{path}: {where}: unknown key(s) {", ".join(unknown)} (known: '
                        f'{", ".join(_RUN_KEYS)})')
    listed = item.get('disturbances', [])
    if not isinstance(listed, list):
        raise CaseError(f'{path}: {where}.disturbances must be a list')
    schedule = tuple(disturbance_model.parse_disturbance(
        entry, f'{path}: {where}.disturbances[{number}]', error=CaseError)
        for number, entry in enumerate(listed))
    disturbance_model.check_schedule(schedule, duration_s, sample_time,
                                     f'{path}: {where}.disturbances', error=CaseError)
    reference = item.get('reference')
    if not isinstance(reference, dict) or set(reference) != set(_REFERENCE_KEYS):
        raise CaseError(f'{path}: {where}.reference must have exactly the keys '
                        f'{", ".join(_REFERENCE_KEYS)}')
    if reference['mode'] not in MODES[1:]:
        raise CaseError(f'{path}: {where}.reference.mode must be one of {MODES[1:]}')
    wave = ReferenceWave(
        str(reference['mode']),
        _number(path, f'{where}.reference.offset_m', reference['offset_m'], -1.0, 1e6),
        _number(path, f'{where}.reference.amplitude_m', reference['amplitude_m'], 0.0, 1e6),
        _number(path, f'{where}.reference.period_s', reference['period_s'], above=0.0),
        _number(path, f'{where}.reference.start_s', reference['start_s'], 0.0, 1e6))
    low, high = REFERENCE_RANGE_M
    lowest, highest = wave.generator().extremes
    if not low <= lowest <= highest <= high:
        raise CaseError(f'{path}: {where}.reference spans {lowest:g} to {highest:g} m, outside '
                        f'the controller range, {low:g} to {high:g} m')
    paper_rms = item.get('paper_rms_mm', {})
    if not isinstance(paper_rms, dict):
        raise CaseError(f'{path}: {where}.paper_rms_mm must be a mapping')
    return Run(
        label=str(item.get('label', f'run {index + 1}')),
        load_kg=_number(path, f'{where}.load_kg', item.get('load_kg'), 0.1, 50.0),
        supply_pressure_bar=_number(path, f'{where}.supply_pressure_bar',
                                    item.get('supply_pressure_bar'), 1.0, 7.0),
        reference=wave,
        paper_rms_mm={str(k): _number(path, f'{where}.paper_rms_mm.{k}', v, 0.0, 1e3)
                      for k, v in paper_rms.items()},
        disturbances=schedule)
