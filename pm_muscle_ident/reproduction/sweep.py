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
:func:`~pm_muscle_ident.reproduction.robustness_map.robustness_map` gathers it all into the
:class:`~pm_muscle_ident.reproduction.robustness_map.RobustnessMap` that ``sweep.yaml`` holds
and the report reads.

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
from typing import Any, Callable, Mapping, Optional, Sequence

import numpy as np

from pm_muscle_control.core.closed_loop import LoopRecord, rms_error, settled_mask, simulate_loop
from pm_muscle_control.core.reference import ReferenceGenerator
from pm_muscle_control.files.controller_file import law_from_spec
from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.core.region import Estimate
from pm_muscle_ident.reproduction.guarantee import worst_local_gaps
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

    def update(self, reference: float, measurement: float) -> float:
        """Return the command [V] of the scaled law."""
        return self._law.update(self._factor * reference, self._factor * measurement)


def run_point(spec: Any, load_kg: float, supply_bar: float, test: SweepTest = SweepTest(),
              effects: Any = effects_model.REALISTIC, gain: float = 1.0) -> PointResult:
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
    status, amplitude = judge_record(record, test)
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


class RecordVerdict(typing.NamedTuple):
    """A closed-loop record judged: its status and its hunting."""

    status: str
    """By the criterion of the module's docstring: STABLE, UNSTABLE or OUT_OF_REACH."""
    hunting_m: float
    """The steady windows' largest peak to peak of the detrended contraction [m] (NaN without
    a window, or for a record that is not finite)."""


def judge_record(record: LoopRecord, test: SweepTest) -> RecordVerdict:
    """Return the :class:`RecordVerdict` of a record, in one pass over its steady windows."""
    if not np.all(np.isfinite(record.contraction)):
        return RecordVerdict(UNSTABLE, math.nan)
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
    return RecordVerdict(status, largest)


def local_model(load_kg: float, supply_bar: float, effects: Any = effects_model.REALISTIC
                ) -> Optional[tuple[float, float]]:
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


def local_estimate(load_kg: float, supply_bar: float, effects: Any = effects_model.REALISTIC
                   ) -> Optional[tuple[tuple[float, float], Estimate]]:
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


LocalModels = list[list[Optional[tuple[float, float]]]]
"""The (load, supply) grid of local first-order models (b [cm/V], a [1/s]), None where none."""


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

    loads_kg: tuple[float, ...]
    supplies_bar: tuple[float, ...]
    status: dict[str, np.ndarray]
    rms_settled: dict[str, np.ndarray]
    rms_whole: dict[str, np.ndarray]
    hunting: dict[str, np.ndarray]
    models: LocalModels
    boundary: dict[str, list[tuple[float, float, str]]]
    worst_gaps: Optional[list[Any]] = None

    @property
    def stable(self) -> dict[str, np.ndarray]:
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


def sweep(specs: Mapping[str, Any], loads_kg: Sequence[float] = LOADS_KG,
          supplies_bar: Sequence[float] = SUPPLIES_BAR, test: SweepTest = SweepTest(),
          processes: Optional[int] = None,
          progress: Optional[Callable[[int, int], None]] = None,
          effects: Any = effects_model.REALISTIC, refine: bool = True, pool: Any = None,
          nominal: Any = None, weight: Any = paper.W1,
          local_models: bool = True) -> SweepResult:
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
    models: LocalModels = [[None] * shape[1] for _ in range(shape[0])]
    worst = [[None] * shape[1] for _ in range(shape[0])]
    boundary: dict[str, list[tuple[float, float, str]]] = {name: [] for name in specs}
    jobs: list[Any] = [PointJob(name, spec, load, bar, test, effects, cell=(i, j))
                       for name, spec in specs.items() for i, load in enumerate(loads_kg)
                       for j, bar in enumerate(supplies_bar)]
    if local_models:
        jobs += [ModelJob((i, j), load, bar, effects, nominal, weight)
                 for i, load in enumerate(loads_kg) for j, bar in enumerate(supplies_bar)]
    # Spawned, not forked: the caller may hold ROS contexts and their threads.
    with (contextlib.nullcontext(pool) if pool is not None else
          multiprocessing.get_context('spawn').Pool(processes or os.cpu_count() or 1)) as pool:
        done = 0
        for job, values in pool.imap_unordered(_run_job, jobs):
            i, j = job.cell
            if isinstance(job, ModelJob):
                models[i][j], worst[i][j] = values
            else:
                (status[job.law][i, j], settled[job.law][i, j], whole[job.law][i, j],
                 hunts[job.law][i, j]) = values
            done += 1
            if progress is not None:
                progress(done, len(jobs))
        if refine:
            extra = [PointJob(name, specs[name], load, bar, test, effects) for name in specs
                     for load, bar in _neighbour_midpoints(status[name], loads_kg,
                                                           supplies_bar)]
            for job, values in pool.imap_unordered(_run_job, extra):
                boundary[job.law].append((float(job.load_kg), float(job.supply_bar),
                                          values.status))
                done += 1
                if progress is not None:
                    progress(done, len(jobs) + len(extra))
    for points in boundary.values():
        points.sort()
    return SweepResult(tuple(loads_kg), tuple(supplies_bar), status, settled, whole, hunts,
                       models, boundary, worst)


@dataclasses.dataclass(frozen=True)
class PointJob:
    """One law at one condition: a grid point, a refinement midpoint or a gain probe's."""

    law: str
    spec: Any
    """What :func:`~pm_muscle_control.files.controller_file.law_from_spec` takes."""
    load_kg: float
    supply_bar: float
    test: SweepTest
    effects: Any
    """The rig's effects, or a whole :class:`~pm_muscle_sim.model.plant.Rig`."""
    gain: float = 1.0
    """The law's gain is multiplied by this."""
    cell: Optional[tuple[int, int]] = None
    """The grid point's (load, supply) index; None off the grid."""

    def run(self) -> 'PointResult':
        """Return the :class:`PointResult` of the point."""
        return run_point(self.spec, self.load_kg, self.supply_bar, self.test, self.effects,
                         gain=self.gain)


@dataclasses.dataclass(frozen=True)
class ModelJob:
    """The local model at one grid point, and its worst gaps to the nominal plant."""

    cell: tuple[int, int]
    load_kg: float
    supply_bar: float
    effects: Any
    nominal: Any
    """G0 as (numerator, denominator) in cm/V, or None: no worst gaps."""
    weight: Any

    def run(self) -> tuple[Any, Any]:
        """Return (local (b, a), its worst gaps or None), or (None, None) without a model."""
        found = local_estimate(self.load_kg, self.supply_bar, self.effects)
        if found is None:
            return None, None
        model, estimate = found
        gaps = (worst_local_gaps(estimate, self.nominal, self.weight)
                if self.nominal is not None else None)
        return model, gaps


def _run_job(job):
    """Return (``job``, its result): what a pool of processes hands back."""
    return job, job.run()


def gain_probe(specs: Mapping[str, Any], load_kg: float, supply_bar: float,
               factors: Sequence[float] = GAIN_FACTORS, test: SweepTest = SweepTest(),
               effects: Any = effects_model.REALISTIC,
               pool: Any = None) -> dict[str, list[tuple[float, PointResult]]]:
    """Run every law of ``specs`` with its gain × each of ``factors`` at one condition.

    Where the grid's conditions do not raise the loop gain enough to reach a law's own
    stability edge, this says how far off it is.  Returns {name: [(factor, :class:`PointResult`)]};
    ``pool`` (with ``map``) runs the points in parallel.
    """
    jobs = [PointJob(name, spec, load_kg, supply_bar, test, effects, gain=factor)
            for name, spec in specs.items() for factor in factors]
    done = pool.map(_run_job, jobs) if pool is not None else list(map(_run_job, jobs))
    probe: dict[str, list[tuple[float, Any]]] = {name: [] for name in specs}
    for job, result in done:
        probe[job.law].append((job.gain, result))
    return probe
