"""Robustness beyond the paper: closed-loop stability over a grid of conditions (no ROS).

Every grid point runs the same test on the plant core (the realistic model unless told
otherwise): a square wave of 20 ± 5 mm with a 20 s period, with the potentiometer's noise.
The stability criterion looks at the last 3 s of every half-period after the first (the
steady windows; the first half-period starts from the deflated muscle, a start-up transient
rather than the loop's response at its operating point):

* **unstable**: the record holds a non-finite sample, or in a window the contraction less its
  linear trend varies by 1.5 mm peak to peak or more (a limit cycle above that amplitude, or a
  divergence), or its mean misses the reference by 3 mm or more while the valve is not
  saturated.  On the realistic rig a loop with integral action never settles exactly: the
  braid's friction, whose breakaway force grows with the pressure, makes it hunt, and the
  hunting grows with the supply pressure and the load.  1.5 mm is a line drawn on that
  continuum above the hunting at Table 1's conditions, not a gap between two kinds of
  motion; every point's amplitude is kept (:attr:`PointResult.hunting`) and the report
  quotes the measured ones;
* **out of reach**: the mean misses the reference by 3 mm or more with the valve command at
  one of its limits for at least 90 % of the window: the muscle cannot reach the reference
  under that load and supply (a static limit of the rig, not a stability failure);
* **stable** otherwise: a bounded hunting under 1.5 mm peak to peak counts as stable, and a
  slow but stable loop, still creeping towards the reference, passes and shows in its RMS.

The settled RMS skips 6 s after each edge.  Between grid neighbours of which one is unstable
and the other not, the midpoints are run too (one refinement), which places the boundary.

At every grid point the local first-order model is identified by the recorder's PRBS
experiment on the core (:func:`~pm_muscle_ident.core.calibration.identify`), and
:func:`~pm_muscle_ident.reproduction.guarantee.guarantee` holds its ν-gap to the nominal plant
against each law's stability margin b(G0, K): Vinnicombe's theorem promises a stable loop
wherever δν(G0, G) < b(G0, K).  Given the nominal plant, each local model's 99 % parameter
region is held against the same margins too (its worst ν-gaps,
:func:`~pm_muscle_ident.reproduction.guarantee.worst_local_gaps`): the guarantee for every
plant its data allow.  Points run in parallel over the cores;
:func:`robustness_map` gathers it all into the :class:`RobustnessMap` that ``sweep.yaml``
holds and the report reads.

The grid's conditions raise the loop gain little (they lower it far more), so
:func:`gain_probe` runs each law with its gain multiplied at one condition: how far the law's
own edge is, where the grid does not reach it.
"""

import contextlib
import dataclasses
import math
import multiprocessing
import os
import typing
from typing import Any, Optional

import numpy as np
import yaml

from pm_muscle_control.core.closed_loop import rms_error, settled_mask, simulate_loop
from pm_muscle_control.core.reference import ReferenceGenerator
from pm_muscle_control.files.controller_file import law_from_spec
from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.core.region import Estimate
from pm_muscle_ident.reproduction.guarantee import guarantee, law_margins, worst_local_gaps
from pm_muscle_sim.model import effects as effects_model, paper, units, valve
from pm_muscle_sim.model.plant import as_rig
from pm_muscle_sim.model.sensor import PotentiometerParameters

LOADS_KG = (1.0, 2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0)
SUPPLIES_BAR = (1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 7.0)
SAMPLE_TIME = paper.SAMPLE_TIME_S
SETTLE_S = 6.0
STEADY_WINDOW_S = 3.0
OSCILLATION_LIMIT_M = 1.5e-3
OFFSET_LIMIT_M = 3e-3
SATURATED_FRACTION = 0.9
GAIN_FACTORS = (2.0, 4.0, 8.0)
"""The multiples of each law's gain that :func:`gain_probe` runs at one condition."""

STABLE, OUT_OF_REACH, UNSTABLE = 'stable', 'out of reach', 'unstable'
STATUSES = (STABLE, OUT_OF_REACH, UNSTABLE)
"""A point's outcomes, from best to worst."""


@dataclasses.dataclass(frozen=True)
class SweepTest:
    """The test run at every grid point."""

    samples: int = 6000
    offset_m: float = 0.020
    amplitude_m: float = 0.005
    period_s: float = 20.0


def _params(load_kg, supply_bar, effects):
    """Return the plant at a condition: ``effects`` are the default rig's, or a whole Rig."""
    return as_rig(effects).at(load_kg, units.bar_to_pa(supply_bar))


class PointResult(typing.NamedTuple):
    """One grid point's outcome: its status, settled and whole-run RMS [m], hunting [m].

    ``hunting`` is the largest peak-to-peak variation of the contraction less its linear
    trend over the steady windows (NaN if the record is not finite): the amplitude the
    criterion compares with 1.5 mm.
    """

    status: str
    rms_settled: float
    rms_whole: float
    hunting: float


class ScaledLaw:
    """``law`` with its gain multiplied by ``factor``.

    The laws here are linear in the reference and the measurement up to their output limits
    (the LTI laws act on r − y, the PID without a feedforward on its error and its
    measurement), so feeding one both scaled is the law with ``factor`` times its gain, its
    limits and anti-windup unchanged.
    """

    def __init__(self, law, factor):
        """Wrap ``law`` (anything with ``update(reference, measurement)``)."""
        if not (math.isfinite(factor) and factor > 0.0):
            raise ValueError(f'the gain factor must be positive and finite, got {factor!r}')
        self._law = law
        self._factor = float(factor)

    def update(self, reference, measurement):
        """Return the command [V] of the scaled law."""
        return self._law.update(self._factor * reference, self._factor * measurement)


def run_point(spec, load_kg, supply_bar, test=SweepTest(), effects=effects_model.REALISTIC,
              gain=1.0):
    """Return the :class:`PointResult` of ``spec`` (its gain × ``gain``) at one condition."""
    reference = ReferenceGenerator('square', test.amplitude_m, test.offset_m, test.period_s, 0.0)
    law: Any = law_from_spec(spec, SAMPLE_TIME)
    if gain != 1.0:
        law = ScaledLaw(law, gain)
    record = simulate_loop(law, reference, test.samples,
                           _params(load_kg, supply_bar, effects),
                           sensor=PotentiometerParameters())
    mask = settled_mask(record.reference, SAMPLE_TIME, SETTLE_S)
    finite = np.all(np.isfinite(record.contraction))
    status, amplitude = assess(record, test)
    return PointResult(status,
                       rms_error(record.reference, record.contraction, mask) if finite
                       else math.nan,
                       rms_error(record.reference, record.contraction) if finite else math.nan,
                       amplitude)


def _steady_windows(record, test):
    """Yield (contraction less its linear trend, contraction, reference, voltage) per window."""
    half = int(round(0.5 * test.period_s / SAMPLE_TIME))
    window = int(round(STEADY_WINDOW_S / SAMPLE_TIME))
    t = np.arange(window) * SAMPLE_TIME
    for end in range(2 * half, record.time.size + 1, half):
        y = record.contraction[end - window:end]
        trend = np.polyval(np.polyfit(t, y, 1), t)
        yield (y - trend, y, record.reference[end - window:end],
               record.voltage[end - window:end])


def assess(record, test):
    """Return (status, hunting [m]) of a record, in one pass over its steady windows.

    The status by the criterion of the module's docstring; the hunting is the windows'
    largest peak to peak of the detrended contraction (NaN without a window or for a
    record that is not finite).
    """
    if not np.all(np.isfinite(record.contraction)):
        return UNSTABLE, math.nan
    status, largest = STABLE, math.nan
    for detrended, y, r, u in _steady_windows(record, test):
        swing = float(np.ptp(detrended))
        largest = swing if math.isnan(largest) else max(largest, swing)
        if status == UNSTABLE:
            continue
        if swing >= OSCILLATION_LIMIT_M:
            status = UNSTABLE
        elif abs(float(np.mean(y - r))) >= OFFSET_LIMIT_M:
            at_limit = np.mean((u <= 0.01) | (u >= valve.MAX_VOLTAGE - 0.01))
            status = UNSTABLE if at_limit < SATURATED_FRACTION else OUT_OF_REACH
    return status, largest


def classify(record, test):
    """Return the point's status by the criterion of the module's docstring."""
    return assess(record, test)[0]


def hunting(record, test):
    """Return the largest peak-to-peak of the detrended contraction over the steady windows."""
    return assess(record, test)[1]


def local_model(load_kg, supply_bar, effects=effects_model.REALISTIC):
    """Return the local first-order model (b [cm/V], a [1/s]) at one condition, or None.

    None when the record cannot be fitted (the muscle does not move: a load it cannot lift).
    """
    try:
        return _plant(*calibration.identify(_params(load_kg, supply_bar, effects)))
    except (ValueError, ArithmeticError):
        return None


def _plant(b, a):
    """Return (b, a) if they are a plant's (finite, b > 0), else None."""
    return (b, a) if math.isfinite(b) and math.isfinite(a) and b > 0.0 else None


def local_estimate(load_kg, supply_bar, effects=effects_model.REALISTIC):
    """Return the local model (b, a) and its :class:`~pm_muscle_ident.core.region.Estimate`.

    The estimate is in cm/V, as the model; None where :func:`local_model` has none.
    """
    try:
        fit = calibration.identify_fit(_params(load_kg, supply_bar, effects))
        b, a = first_order_coefficients(fit.continuous)
    except (ValueError, ArithmeticError):
        return None
    model = _plant(units.plant_gain_si_to_paper(b), a)
    if model is None:
        return None
    return model, Estimate.of_fit(fit, scale=units.plant_gain_si_to_paper(1.0))


@dataclasses.dataclass(frozen=True)
class SweepResult:
    """The grid's outcome.

    ``status``, ``rms_settled``, ``rms_whole`` and ``hunting`` map a controller to arrays over
    (load, supply); ``models`` is the (load, supply) array of local (b, a) or None;
    ``boundary`` maps a controller to the refinement points [(load, supply, status)];
    ``worst_gaps`` the (load, supply) array of
    :func:`~pm_muscle_ident.reproduction.guarantee.worst_local_gaps` or None (no model, or no
    nominal plant given).
    """

    loads_kg: tuple
    supplies_bar: tuple
    status: dict
    rms_settled: dict
    rms_whole: dict
    hunting: dict
    models: list
    boundary: dict
    worst_gaps: Optional[list[Any]] = None

    @property
    def stable(self):
        """Per controller, the (load, supply) array of stable points."""
        return {name: status == STABLE for name, status in self.status.items()}


def _neighbour_midpoints(status, loads, supplies):
    """Midpoints between grid neighbours of which exactly one is unstable."""
    points = []
    rows, columns = status.shape
    for i in range(rows):
        for j in range(columns):
            for di, dj in ((1, 0), (0, 1)):
                k, m = i + di, j + dj
                if k < rows and m < columns and \
                        (status[i, j] == UNSTABLE) != (status[k, m] == UNSTABLE):
                    points.append((0.5 * (loads[i] + loads[k]),
                                   0.5 * (supplies[j] + supplies[m])))
    return points


def sweep(specs, loads_kg=LOADS_KG, supplies_bar=SUPPLIES_BAR, test=SweepTest(),
          processes=None, progress=None, effects=effects_model.REALISTIC, refine=True,
          pool=None, nominal=None, weight=paper.W1, local_models=True):
    """Run every controller of ``specs`` (name → spec) at every grid point, in parallel.

    ``effects`` are the default rig's effects, or a whole
    :class:`~pm_muscle_sim.model.plant.Rig` (a twin).  With ``local_models`` it also
    identifies the local model at every point (with ``nominal``, G0 as (numerator,
    denominator) in cm/V, its worst ν-gaps to G0 over its 99 % region, shaped by ``weight``
    too) and, with ``refine``, runs the midpoints next to the unstable region.  ``progress``
    is called with (points done, points known).  The points run on ``pool`` (an open
    ``multiprocessing`` pool) if given, else on a pool of ``processes`` (default: one per
    core) started for the sweep.
    """
    shape = (len(loads_kg), len(supplies_bar))
    status = {name: np.full(shape, STABLE, dtype=object) for name in specs}
    settled = {name: np.full(shape, np.nan) for name in specs}
    whole = {name: np.full(shape, np.nan) for name in specs}
    hunts = {name: np.full(shape, np.nan) for name in specs}
    models = [[None] * shape[1] for _ in range(shape[0])]
    worst = [[None] * shape[1] for _ in range(shape[0])]
    boundary: dict[str, list[tuple[float, float, str]]] = {name: [] for name in specs}
    jobs = [('run', name, i, j, spec, load, bar, test, effects)
            for name, spec in specs.items()
            for i, load in enumerate(loads_kg) for j, bar in enumerate(supplies_bar)]
    if local_models:
        jobs += [('model', None, i, j, (nominal, weight), load, bar, None, effects)
                 for i, load in enumerate(loads_kg) for j, bar in enumerate(supplies_bar)]
    # Spawned, not forked: the caller may hold ROS contexts and their threads.
    with (contextlib.nullcontext(pool) if pool is not None else
          multiprocessing.get_context('spawn').Pool(processes or os.cpu_count() or 1)) as pool:
        done = 0
        for kind, name, i, j, values in pool.imap_unordered(_job, jobs):
            if kind == 'model':
                models[i][j], worst[i][j] = values
            else:
                (status[name][i, j], settled[name][i, j], whole[name][i, j],
                 hunts[name][i, j]) = values
            done += 1
            if progress is not None:
                progress(done, len(jobs))
        if refine:
            extra = [('run', name, load, bar, specs[name], load, bar, test, effects)
                     for name in specs
                     for load, bar in _neighbour_midpoints(status[name], loads_kg,
                                                           supplies_bar)]
            for _, name, load, bar, values in pool.imap_unordered(_job, extra):
                boundary[name].append((float(load), float(bar), values.status))
                done += 1
                if progress is not None:
                    progress(done, len(jobs) + len(extra))
    for points in boundary.values():
        points.sort()
    return SweepResult(tuple(loads_kg), tuple(supplies_bar), status, settled, whole, hunts,
                       models, boundary, worst)


def _job(item):
    kind, name, i, j, spec, load, bar, test, effects = item
    if kind == 'model':
        nominal, weight = spec
        found = local_estimate(load, bar, effects)
        if found is None:
            return kind, name, i, j, (None, None)
        model, estimate = found
        gaps = worst_local_gaps(estimate, nominal, weight) if nominal is not None else None
        return kind, name, i, j, (model, gaps)
    return kind, name, i, j, run_point(spec, load, bar, test, effects)


def gain_probe(specs, load_kg, supply_bar, factors=GAIN_FACTORS, test=SweepTest(),
               effects=effects_model.REALISTIC, pool=None):
    """Run every law of ``specs`` with its gain × each of ``factors`` at one condition.

    Where the grid's conditions do not raise the loop gain enough to reach a law's own
    stability edge, this says how far off it is.  Returns {name: [(factor, :class:`PointResult`)]};
    ``pool`` (with ``map``) runs the points in parallel.
    """
    jobs = [(name, spec, load_kg, supply_bar, test, effects, factor)
            for name, spec in specs.items() for factor in factors]
    results = pool.map(_gain_job, jobs) if pool is not None else list(map(_gain_job, jobs))
    probe: dict[str, list[tuple[float, Any]]] = {name: [] for name in specs}
    for (name, *_, factor), result in zip(jobs, results):
        probe[name].append((factor, result))
    return probe


def _gain_job(item):
    name, spec, load, bar, test, effects, factor = item
    return run_point(spec, load, bar, test, effects, gain=factor)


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
    boundary: tuple
    broken: tuple
    rms_settled: np.ndarray
    rms_whole: np.ndarray
    hunting: np.ndarray
    guaranteed_worst: Optional[np.ndarray] = None

    @property
    def stable(self):
        """The (load, supply) array of stable points."""
        return self.status == STABLE

    def guarantee_classes(self, worst=False):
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

    effects: dict
    loads_kg: tuple
    supplies_bar: tuple
    test: SweepTest
    nominal: str
    local_models: list
    nugap: np.ndarray
    shaped_nugap: np.ndarray
    weight: tuple
    gain_probe: tuple
    laws: dict
    worst_nugap: Optional[np.ndarray] = None
    worst_shaped_nugap: Optional[np.ndarray] = None

    def to_document(self):
        """Return the map as the mapping ``sweep.yaml`` holds (six significant digits)."""
        load, supply, probe = self.gain_probe
        return {'model': 'realistic', 'effects': dict(self.effects),
                'loads_kg': list(self.loads_kg), 'supplies_bar': list(self.supplies_bar),
                'test': dataclasses.asdict(self.test), 'nominal': self.nominal,
                'local_models': [[None if m is None else [_six(v) for v in m] for m in row]
                                 for row in self.local_models],
                'nugap': _rounded(self.nugap), 'shaped_nugap': _rounded(self.shaped_nugap),
                'weight': [list(self.weight[0]), list(self.weight[1])],
                'gain_probe': {'load_kg': float(load), 'supply_bar': float(supply),
                               'laws': {law: [[float(factor), status, _six(hunting)]
                                              for factor, status, hunting in points]
                                        for law, points in probe.items()}},
                'controllers': {law: _law_document(entry) for law, entry in self.laws.items()},
                'worst_nugap': _optional_rows(self.worst_nugap),
                'worst_shaped_nugap': _optional_rows(self.worst_shaped_nugap)}

    def save(self, path):
        """Write the map to ``path`` (YAML)."""
        with open(path, 'w') as handle:
            yaml.safe_dump(self.to_document(), handle, sort_keys=False)

    @classmethod
    def from_document(cls, document):
        """Return the map of a mapping as :meth:`to_document` makes it."""
        probe = document['gain_probe']
        return cls(
            effects=document['effects'], loads_kg=tuple(document['loads_kg']),
            supplies_bar=tuple(document['supplies_bar']), test=SweepTest(**document['test']),
            nominal=document['nominal'],
            local_models=[[None if m is None else tuple(m) for m in row]
                          for row in document['local_models']],
            nugap=_array(document['nugap']), shaped_nugap=_array(document['shaped_nugap']),
            weight=tuple(tuple(p) for p in document['weight']),
            gain_probe=(probe['load_kg'], probe['supply_bar'],
                        {law: [(factor, status, _nan(hunting))
                               for factor, status, hunting in points]
                         for law, points in probe['laws'].items()}),
            laws={law: _law_map(entry) for law, entry in document['controllers'].items()},
            worst_nugap=_optional_array(document.get('worst_nugap')),
            worst_shaped_nugap=_optional_array(document.get('worst_shaped_nugap')))

    @classmethod
    def load(cls, path):
        """Read the map that :meth:`save` wrote to ``path``."""
        with open(path) as handle:
            return cls.from_document(yaml.safe_load(handle))


def _six(value):
    """Return ``value`` to six significant digits, or None where it is not finite."""
    return float(f'{value:.6g}') if math.isfinite(value) else None


def _nan(value):
    return math.nan if value is None else float(value)


def _rounded(array):
    return [[_six(v) for v in row] for row in np.asarray(array, dtype=float)]


def _array(rows):
    return np.array([[_nan(v) for v in row] for row in rows], dtype=float)


def _optional_rows(array):
    return None if array is None else _rounded(array)


def _optional_array(rows):
    return None if rows is None else _array(rows)


def _law_document(entry):
    return {'status': entry.status.tolist(), 'stable': entry.stable.tolist(),
            'margin': _six(entry.margin),
            'shaped_margin': None if entry.shaped_margin is None else _six(entry.shaped_margin),
            'guaranteed': entry.guaranteed.tolist(),
            'guaranteed_worst': (None if entry.guaranteed_worst is None
                                 else entry.guaranteed_worst.tolist()),
            'boundary': [[load, bar, status] for load, bar, status in entry.boundary],
            'guarantee_broken': [[float(p.load_kg), float(p.supply_bar), p.ideal_status,
                                  _six(p.ideal_hunting)] for p in entry.broken],
            'rms_settled_m': _rounded(entry.rms_settled),
            'rms_whole_m': _rounded(entry.rms_whole), 'hunting_m': _rounded(entry.hunting)}


def _law_map(entry):
    return LawMap(status=np.array(entry['status'], dtype=object), margin=entry['margin'],
                  shaped_margin=entry['shaped_margin'],
                  guaranteed=np.array(entry['guaranteed'], dtype=bool),
                  boundary=tuple(tuple(point) for point in entry['boundary']),
                  broken=tuple(BrokenPoint(load, bar, status, _nan(hunting))
                               for load, bar, status, hunting in entry['guarantee_broken']),
                  rms_settled=_array(entry['rms_settled_m']),
                  rms_whole=_array(entry['rms_whole_m']), hunting=_array(entry['hunting_m']),
                  guaranteed_worst=(None if entry.get('guaranteed_worst') is None
                                    else np.array(entry['guaranteed_worst'], dtype=bool)))


def robustness_map(specs, result, probe, nominal, controllers, test=SweepTest(),
                   weight=paper.W1, log=None):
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
    return RobustnessMap(
        effects=dataclasses.asdict(effects_model.REALISTIC), loads_kg=result.loads_kg,
        supplies_bar=result.supplies_bar, test=test, nominal=name,
        local_models=result.models, nugap=nugaps, shaped_nugap=shaped_nugaps,
        weight=weight, gain_probe=(load, supply, {
            law: [(factor, point.status, point.hunting) for factor, point in points]
            for law, points in points_of.items()}), laws=laws, worst_nugap=worst,
        worst_shaped_nugap=worst_shaped)
