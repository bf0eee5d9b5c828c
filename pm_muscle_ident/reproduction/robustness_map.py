"""The robustness map of a sweep: each law's outcome, margins and guarantee (no ROS).

:func:`robustness_map` gathers a :class:`~pm_muscle_ident.reproduction.sweep.SweepResult`,
the laws' stability margins and the gap-metric guarantee into the :class:`RobustnessMap`
that ``sweep.yaml`` holds and the report reads; :mod:`~pm_muscle_ident.reproduction.sweep`
says how the points are run and judged.
"""

import dataclasses
import math
import typing
from typing import Any, Callable, Mapping, Optional

import numpy as np
import yaml

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.reproduction.guarantee import guarantee, law_margins
from pm_muscle_ident.reproduction.sweep import (LocalModels, OUT_OF_REACH, run_point, STABLE,
                                                SweepResult, SweepTest, UNSTABLE)
from pm_muscle_sim.model import effects as effects_model, paper


class BrokenPoint(typing.NamedTuple):
    """A grid point unstable inside the guaranteed ball, and the ideal model's outcome there."""

    load_kg: float
    supply_bar: float
    ideal_status: str
    ideal_hunting: float


@dataclasses.dataclass(frozen=True)
class LawMap:
    """One law over the grid: its outcome at every point, its margins and its guarantee.

    The arrays are over (load, supply): ``status`` (:data:`STATUSES`), ``rms_settled``,
    ``rms_whole`` and ``hunting`` [m] (NaN where not finite), ``guaranteed`` (where the
    gap-metric theorem promises stability) and ``guaranteed_worst`` (where it does for every
    plant of the local model's 99 % region; None if not computed); ``boundary`` holds the
    refinement points (load, supply, status), ``broken`` the :class:`BrokenPoint` of the
    guarantee.
    """

    status: np.ndarray
    margin: float
    shaped_margin: typing.Optional[float]
    guaranteed: np.ndarray
    boundary: tuple[tuple[float, float, str], ...]
    broken: tuple[BrokenPoint, ...]
    rms_settled: np.ndarray
    rms_whole: np.ndarray
    hunting: np.ndarray
    guaranteed_worst: Optional[np.ndarray] = None

    @property
    def stable(self) -> np.ndarray:
        """The (load, supply) array of stable points."""
        return self.status == STABLE

    def to_document(self) -> dict[str, Any]:
        """Return the law's entry of ``sweep.yaml``'s ``controllers``."""
        return {'status': self.status.tolist(), 'stable': self.stable.tolist(),
                'margin': _six_digits(self.margin),
                'shaped_margin': (None if self.shaped_margin is None
                                  else _six_digits(self.shaped_margin)),
                'guaranteed': self.guaranteed.tolist(),
                'guaranteed_worst': (None if self.guaranteed_worst is None
                                     else self.guaranteed_worst.tolist()),
                'boundary': [[load, bar, status] for load, bar, status in self.boundary],
                'guarantee_broken': [[float(p.load_kg), float(p.supply_bar), p.ideal_status,
                                      _six_digits(p.ideal_hunting)] for p in self.broken],
                'rms_settled_m': _rounded(self.rms_settled),
                'rms_whole_m': _rounded(self.rms_whole), 'hunting_m': _rounded(self.hunting)}

    @classmethod
    def from_document(cls, entry: Mapping[str, Any]) -> 'LawMap':
        """Return the law of one entry of ``sweep.yaml``'s ``controllers``."""
        return cls(status=np.array(entry['status'], dtype=object), margin=entry['margin'],
                   shaped_margin=entry['shaped_margin'],
                   guaranteed=np.array(entry['guaranteed'], dtype=bool),
                   boundary=tuple(tuple(point) for point in entry['boundary']),
                   broken=tuple(BrokenPoint(load, bar, status, _nan_for_none(hunting))
                                for load, bar, status, hunting in entry['guarantee_broken']),
                   rms_settled=_array(entry['rms_settled_m']),
                   rms_whole=_array(entry['rms_whole_m']), hunting=_array(entry['hunting_m']),
                   guaranteed_worst=(None if entry.get('guaranteed_worst') is None
                                     else np.array(entry['guaranteed_worst'], dtype=bool)))

    def guarantee_classes(self, worst: bool = False) -> np.ndarray:
        """Return the (load, supply) array of :data:`GUARANTEE_CLASSES` indices.

        ``worst``: of the guarantee for every plant of each local model's region.
        """
        guaranteed = self.guaranteed_worst if worst else self.guaranteed
        if guaranteed is None:
            raise ValueError('the map holds no guarantee of the worst plants')
        classes = np.where(self.status == STABLE, np.where(guaranteed, 0, 1),
                           np.where(self.status == OUT_OF_REACH, 2,
                                    np.where(guaranteed, 4, 3)))
        return classes.astype(int)


GUARANTEE_CLASSES = ('guaranteed and stable', 'stable, not guaranteed', 'out of reach',
                     'unstable', 'guaranteed but unstable')
"""How a point's outcome stands against the guarantee (:meth:`LawMap.guarantee_classes`)."""


@dataclasses.dataclass(frozen=True)
class RobustnessMap:
    """The sweep's result as the report reads it: the grid, the local models, each law's map.

    ``local_models`` is the (load, supply) nested list of local (b, a) [cm/V, 1/s] or None;
    ``nugap`` and ``shaped_nugap`` their ν-gaps to the nominal plant, unshaped and shaped
    by ``weight`` (W1 as numerator and denominator), and ``worst_nugap`` and
    ``worst_shaped_nugap`` the largest over each local model's 99 % parameter region
    (:func:`~pm_muscle_ident.reproduction.guarantee.worst_local_gaps`; 1 without a model,
    None if not computed); ``gain_probe`` is (load, supply, {law: [(factor, status,
    hunting)]}) of :func:`gain_probe`; ``laws`` maps a law to its :class:`LawMap`.
    :meth:`save` and :meth:`load` write and read ``sweep.yaml``.
    """

    effects: dict[str, Any]
    loads_kg: tuple[float, ...]
    supplies_bar: tuple[float, ...]
    test: SweepTest
    nominal: str
    local_models: LocalModels
    nugap: np.ndarray
    shaped_nugap: np.ndarray
    weight: tuple[tuple[float, ...], tuple[float, ...]]
    gain_probe: tuple[float, float, dict[str, list[tuple[float, str, float]]]]
    laws: dict[str, LawMap]
    worst_nugap: Optional[np.ndarray] = None
    worst_shaped_nugap: Optional[np.ndarray] = None

    def to_document(self) -> dict[str, Any]:
        """Return the map as the mapping ``sweep.yaml`` holds (six significant digits)."""
        load, supply, probe = self.gain_probe
        return {'model': 'realistic', 'effects': dict(self.effects),
                'loads_kg': list(self.loads_kg), 'supplies_bar': list(self.supplies_bar),
                'test': dataclasses.asdict(self.test), 'nominal': self.nominal,
                'local_models': [[None if m is None else [_six_digits(v) for v in m] for m in row]
                                 for row in self.local_models],
                'nugap': _rounded(self.nugap), 'shaped_nugap': _rounded(self.shaped_nugap),
                'weight': [list(self.weight[0]), list(self.weight[1])],
                'gain_probe': {'load_kg': float(load), 'supply_bar': float(supply),
                               'laws': {law: [[float(factor), status, _six_digits(hunting)]
                                              for factor, status, hunting in points]
                                        for law, points in probe.items()}},
                'controllers': {law: entry.to_document() for law, entry in self.laws.items()},
                'worst_nugap': _optional_rows(self.worst_nugap),
                'worst_shaped_nugap': _optional_rows(self.worst_shaped_nugap)}

    def save(self, path: FilePath) -> None:
        """Write the map to ``path`` (YAML)."""
        with open(path, 'w') as handle:
            yaml.safe_dump(self.to_document(), handle, sort_keys=False)

    @classmethod
    def from_document(cls, document: Mapping[str, Any]) -> 'RobustnessMap':
        """Return the map of a mapping as :meth:`to_document` makes it."""
        probe = document['gain_probe']
        return cls(
            effects=document['effects'], loads_kg=tuple(document['loads_kg']),
            supplies_bar=tuple(document['supplies_bar']), test=SweepTest(**document['test']),
            nominal=document['nominal'],
            local_models=[[None if m is None else tuple(m) for m in row]
                          for row in document['local_models']],
            nugap=_array(document['nugap']), shaped_nugap=_array(document['shaped_nugap']),
            weight=(tuple(document['weight'][0]), tuple(document['weight'][1])),
            gain_probe=(probe['load_kg'], probe['supply_bar'],
                        {law: [(factor, status, _nan_for_none(hunting))
                               for factor, status, hunting in points]
                         for law, points in probe['laws'].items()}),
            laws={law: LawMap.from_document(entry)
                  for law, entry in document['controllers'].items()},
            worst_nugap=_optional_array(document.get('worst_nugap')),
            worst_shaped_nugap=_optional_array(document.get('worst_shaped_nugap')))

    @classmethod
    def load(cls, path: FilePath) -> 'RobustnessMap':
        """Read the map that :meth:`save` wrote to ``path``."""
        with open(path) as handle:
            return cls.from_document(yaml.safe_load(handle))


def _six_digits(value):
    """Return ``value`` to six significant digits, or None where it is not finite."""
    return float(f'{value:.6g}') if math.isfinite(value) else None


def _nan_for_none(value):
    return math.nan if value is None else float(value)


def _rounded(array):
    return [[_six_digits(v) for v in row] for row in np.asarray(array, dtype=float)]


def _array(rows):
    return np.array([[_nan_for_none(v) for v in row] for row in rows], dtype=float)


def _optional_rows(array):
    return None if array is None else _rounded(array)


def _optional_array(rows):
    return None if rows is None else _array(rows)


def robustness_map(specs: Mapping[str, Any], result: SweepResult, probe: tuple[float, float, Any],
                   nominal: tuple[str, Any], controllers: Mapping[str, tuple[Any, int]],
                   test: SweepTest = SweepTest(), weight: Any = paper.W1,
                   log: Optional[Callable[[str], None]] = None) -> 'RobustnessMap':
    """Return the :class:`RobustnessMap` of a sweep: margins, guarantee, its broken points.

    ``specs`` are the laws swept (name → spec), ``result`` the :class:`SweepResult` of
    :func:`sweep`, ``probe`` is (load, supply, what :func:`gain_probe` returned there);
    ``nominal`` is (name, G0 [cm/V])
    and ``controllers`` maps a law to (controller [V/cm], feedback sign).  Where a law is
    unstable inside its guaranteed ball, the same point is run on the ideal model, which
    tells whether the linear theory or the rig's effects failed; ``log`` is told of each.
    """
    name, system = nominal
    margins, shaped_margins = law_margins(system, controllers, weight)
    nugaps, shaped_nugaps, guaranteed = guarantee(result.models, system, margins, weight,
                                                  shaped_margins)
    worst = worst_shaped = None
    guaranteed_worst = {}
    if result.worst_gaps is not None and any(g is not None for row in result.worst_gaps
                                             for g in row):
        # no local model: the largest ν-gap, as the estimates' own map has it
        worst, worst_shaped = (np.array([[1.0 if g is None else g[k] for g in row]
                                         for row in result.worst_gaps]) for k in (0, 1))
        for law, margin in margins.items():
            guaranteed_worst[law] = worst < margin
            if law in shaped_margins:
                guaranteed_worst[law] |= worst_shaped < shaped_margins[law]
    laws = {}
    for law, spec in specs.items():
        broken = []
        for i, j in zip(*np.nonzero(guaranteed[law] & (result.status[law] == UNSTABLE))):
            load, bar = result.loads_kg[i], result.supplies_bar[j]
            ideal = run_point(spec, load, bar, test, effects_model.IDEAL)
            broken.append(BrokenPoint(float(load), float(bar), ideal.status, ideal.hunting))
            if log is not None:
                log(f'{law} unstable inside the guaranteed ball at {load:g} kg {bar:g} bar; on '
                    f'the ideal model: {ideal.status}')
        laws[law] = LawMap(result.status[law], margins[law], shaped_margins.get(law),
                           guaranteed[law], tuple(result.boundary[law]), tuple(broken),
                           result.rms_settled[law], result.rms_whole[law], result.hunting[law],
                           guaranteed_worst.get(law))
    load, supply, points_of = probe
    if shaped_nugaps is None:
        raise ValueError('a robustness map needs the loop-shaping weight')
    return RobustnessMap(
        effects=dataclasses.asdict(effects_model.REALISTIC), loads_kg=result.loads_kg,
        supplies_bar=result.supplies_bar, test=test, nominal=name,
        local_models=result.models, nugap=nugaps, shaped_nugap=shaped_nugaps,
        weight=weight, gain_probe=(load, supply, {
            law: [(factor, point.status, point.hunting) for factor, point in points]
            for law, points in points_of.items()}), laws=laws, worst_nugap=worst,
        worst_shaped_nugap=worst_shaped)
