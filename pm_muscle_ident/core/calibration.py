"""Calibration of the simulator against the paper's Table 1 and Tables 3-5 (no ROS).

Open loop: the identification experiment of the recorder node is replayed on the plant core:
the plant is reset, held at the PRBS low level for the settling time, then driven by the same
PRBS while the potentiometer is sampled every period; a first-order model is fitted to the
record exactly as ``pm-muscle fit`` fits a bag.  Closed loop: each run of the paper's cases is
replayed on the core (:func:`~pm_muscle_control.core.closed_loop.simulate_loop`, the loop the
nodes run in lockstep) with the paper's laws, and its RMS computed as the report does.

:func:`calibrate` tunes a few scalars shared by all nine conditions (of the valve, or of the
rig's effects) to bring those fits onto Table 1; the rig's effects are tuned against both at
once by ``scripts/calibrate.py``.  The same functions give the calibrated target against which
the recorded experiments are checked.
"""

import dataclasses
import math
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence

import control
import numpy as np
import numpy.typing as npt
import scipy.optimize

from pm_muscle_control.core.closed_loop import (rms_error, settled_mask, settling_times,
                                                simulate_loop)
from pm_muscle_control.core.laws import make_law
from pm_muscle_control.core.robust import select_nominal
from pm_muscle_ident.core.experiment import CAMPAIGN, PrbsExperiment
from pm_muscle_ident.core.fit import first_order_coefficients, fit_pem, FitResult
from pm_muscle_ident.core.predictors import Array
from pm_muscle_sim.model import effects as effects_model, paper, plant as plant_model, units
from pm_muscle_sim.model.sensor import Potentiometer, PotentiometerParameters
from pm_muscle_sim.model.valve import ValveParameters

Condition = tuple[float, float]
"""An operating condition: (load kg, supply bar)."""
Fits = dict[Condition, tuple[float, float]]
"""{condition: (b [cm/V], a [1/s])}: first-order fits, as Table 1 gives them."""
RunKey = tuple[str, str, str]
"""(case, run label, law)."""
Case = Any
"""A :class:`~pm_muscle_ident.files.case_file.Case` (a layer above the cores)."""


def simulate_experiment(params: plant_model.PlantParameters,
                        experiment: Optional[PrbsExperiment] = None,
                        sensor: Optional[PotentiometerParameters] = None,
                        ) -> tuple[Array, Array]:
    """Run ``experiment`` on a plant with ``params``; return (u [V], y [m]) per sample.

    u[k] is the voltage held from sample k to k + 1, y[k] the measured contraction at sample k,
    as the recorder aligns them.
    """
    experiment = experiment or PrbsExperiment()
    potentiometer = Potentiometer(sensor or PotentiometerParameters())
    plant = plant_model.MusclePlant(params)
    ts = experiment.sample_time_s
    settle = int(round(experiment.settle_s / ts))
    for _ in range(settle):
        plant.advance(experiment.low_v, ts)
    u = experiment.sequence()
    y = np.empty(u.size)
    for k, voltage in enumerate(u):
        y[k] = potentiometer.measure(plant.state.contraction, settle + k)
        plant.advance(float(voltage), ts)
    return u, y


def identify_fit(params: plant_model.PlantParameters,
                 experiment: Optional[PrbsExperiment] = None,
                 sensor: Optional[PotentiometerParameters] = None) -> FitResult:
    """Return the first-order :class:`~pm_muscle_ident.core.fit.FitResult` of ``experiment``."""
    experiment = experiment or PrbsExperiment()
    u, y = simulate_experiment(params, experiment, sensor)
    return fit_pem(u, y, experiment.sample_time_s, order=1)


def identify(params: plant_model.PlantParameters, experiment: Optional[PrbsExperiment] = None,
             sensor: Optional[PotentiometerParameters] = None) -> tuple[float, float]:
    """Return the first-order fit (b [cm/V], a [1/s]) of ``experiment`` on ``params``."""
    b, a = first_order_coefficients(identify_fit(params, experiment, sensor).continuous)
    return units.plant_gain_si_to_paper(b), a


def identify_conditions(valve: ValveParameters, conditions: Optional[Iterable[Condition]] = None,
                        experiment: Optional[PrbsExperiment] = None,
                        sensor: Optional[PotentiometerParameters] = None, pool: Any = None,
                        effects: effects_model.RigEffects = effects_model.REALISTIC) -> Fits:
    """Return {(load kg, supply bar): (b, a)} of the experiments at ``conditions``.

    ``conditions`` defaults to Table 1's nine; ``pool`` (a ``multiprocessing`` pool or any
    object with ``starmap``) runs them in parallel; ``effects`` are the rig's.
    """
    chosen = list(conditions or CAMPAIGN)
    jobs = [(plant_model.PlantParameters(load_kg=load, supply_pressure=units.bar_to_pa(bar),
                                         valve=valve, effects=effects), experiment, sensor)
            for load, bar in chosen]
    results = pool.starmap(identify, jobs) if pool is not None else [identify(*j) for j in jobs]
    return dict(zip(chosen, results))


def relative_errors(identified: Fits) -> Fits:
    """Return {(load, supply): (b error, a error)} relative to Table 1."""
    errors: Fits = {}
    for condition, (b, a) in identified.items():
        b_paper, a_paper = paper.TABLE_1[condition]
        errors[condition] = (b / b_paper - 1.0, a / a_paper - 1.0)
    return errors


def worst_error(errors: Fits) -> float:
    """Return the largest relative error on b or a in ``errors`` (of :func:`relative_errors`)."""
    return max(max(abs(b), abs(a)) for b, a in errors.values())


@dataclasses.dataclass(frozen=True)
class CalibrationResult:
    """The outcome of :func:`calibrate`.

    Attributes
    ----------
    valve:
        The calibrated valve parameters.
    identified:
        {(load, supply): (b, a)} of the calibrated simulator.
    evaluations:
        Simulated campaigns the search took.

    """

    valve: ValveParameters
    identified: Fits
    evaluations: int

    @property
    def errors(self) -> Fits:
        """{(load, supply): (b error, a error)} relative to Table 1."""
        return relative_errors(self.identified)

    @property
    def worst_error(self) -> float:
        """The largest relative error on b or a over all conditions."""
        return worst_error(self.errors)


def calibrate(start: ValveParameters, names: Iterable[str],
              experiment: Optional[PrbsExperiment] = None,
              sensor: Optional[PotentiometerParameters] = None, pool: Any = None,
              max_evaluations: int = 200, power: float = 2,
              bounds: Optional[Mapping[str, tuple[float, float]]] = None,
              log: Optional[Callable[[int, ValveParameters, float], None]] = None,
              effects: effects_model.RigEffects = effects_model.REALISTIC,
              ) -> CalibrationResult:
    """Tune the valve parameters ``names`` from ``start`` so the fits match Table 1.

    The search varies the logarithms of the parameters (all positive scalars) to minimize the
    sum of the relative errors on b and a at the nine conditions raised to ``power``: 2 is
    least squares, a larger even power approaches the minimax (the worst error), within about
    ``max_evaluations`` simulated campaigns.  ``bounds``
    maps a name to the (low, high) it must stay within (the start must be inside); ``log`` is
    called with (evaluation, parameters, worst error) after each campaign; ``effects`` are the
    rig's, held fixed.
    """
    if power < 2:
        raise ValueError(f'power must be at least 2, got {power!r}')
    tuned = tuple(names)
    x0 = np.log([getattr(start, name) for name in tuned])
    low, high = _log_bounds(tuned, bounds or {}, x0)
    evaluations = [0]
    cache: dict[tuple[float, ...], tuple[ValveParameters, Fits]] = {}

    def campaign(x: Array) -> tuple[ValveParameters, Fits]:
        key = tuple(np.round(x, 12))
        if key not in cache:
            valve = dataclasses.replace(start, **dict(zip(tuned, map(float, np.exp(x)))))
            identified = identify_conditions(valve, experiment=experiment, sensor=sensor,
                                             pool=pool, effects=effects)
            cache[key] = (valve, identified)
            evaluations[0] += 1
            if log is not None:
                log(evaluations[0], valve, worst_error(relative_errors(identified)))
        return cache[key]

    def residuals(x: Array) -> Array:
        try:
            _, identified = campaign(x)
        except (ValueError, ArithmeticError):
            return np.full(2 * len(paper.TABLE_1), 10.0)
        errors = np.array([e for pair in relative_errors(identified).values() for e in pair])
        powered: Array = np.sign(errors) * np.abs(errors) ** (power / 2.0)
        return powered

    # Each iteration costs one campaign plus one per parameter for the finite differences.
    iterations = max(1, max_evaluations // (len(tuned) + 1))
    solution = scipy.optimize.least_squares(residuals, x0, diff_step=0.05, x_scale=1.0,
                                            max_nfev=iterations, method='trf',
                                            bounds=(low, high))
    valve, identified = campaign(solution.x)
    return CalibrationResult(valve=valve, identified=identified, evaluations=evaluations[0])


def _log_bounds(tuned: Sequence[str], bounds: Mapping[str, tuple[float, float]],
                x0: Array) -> tuple[Array, Array]:
    """Return the logarithms of the (low, high) bounds of ``tuned``; refuse bad bounds."""
    unknown = set(bounds) - set(tuned)
    if unknown:
        raise ValueError(f'bounds for parameters that are not tuned: {sorted(unknown)}')
    low = np.log([bounds.get(name, (0.0, math.inf))[0] or 1e-300 for name in tuned])
    high = np.log([bounds.get(name, (0.0, math.inf))[1] for name in tuned])
    if np.any(x0 < low) or np.any(x0 > high):
        raise ValueError('the start lies outside the bounds')
    return low, high


SETTLING_BAND_M = 1e-3
"""The band of :func:`~pm_muscle_control.core.closed_loop.settling_times`: ±1 mm."""


@dataclasses.dataclass(frozen=True)
class RunResult:
    """One replayed closed-loop run: RMS (eq. 15) whole and settled [m], median settling [s]."""

    whole: float
    settled: float
    settling: float


def case_rms(case: Case, law: Any, effects: effects_model.RigEffects = effects_model.REALISTIC,
             valve: Optional[ValveParameters] = None,
             sensor: Optional[PotentiometerParameters] = None) -> dict[str, RunResult]:
    """Return {run label: :class:`RunResult`} of ``law`` on every run of ``case``.

    ``law`` is what :func:`~pm_muscle_control.core.laws.make_law` takes (``hinf``, ``pid`` or
    a controller), built as the controller node builds it; each run's load and supply with
    the rig's ``effects`` and ``valve`` (default: the calibrated one) make the plant;
    ``sensor`` is the potentiometer's (default: the simulator's).  RMS as in the report:
    eq. (15), whole run and settled part; the settling time is the median over the
    reference's jumps, into ±1 mm (NaN: never).
    """
    sensor = sensor or PotentiometerParameters()
    valve = valve or ValveParameters()
    ts = case.sample_time_s
    results: dict[str, RunResult] = {}
    for run in case.runs:
        params = plant_model.PlantParameters(
            load_kg=run.load_kg, supply_pressure=units.bar_to_pa(run.supply_pressure_bar),
            valve=valve, effects=effects)
        record = simulate_loop(make_law(law, ts), run.reference_generator(), case.samples,
                               params, ts, sensor=sensor)
        mask = settled_mask(record.reference, ts, case.settle_s)
        results[run.label] = RunResult(
            rms_error(record.reference, record.contraction),
            rms_error(record.reference, record.contraction, mask),
            median_settling_time(record.reference, record.contraction, ts))
    return results


def median_settling_time(reference: npt.ArrayLike, contraction: npt.ArrayLike,
                         ts: float) -> float:
    """Return the median time [s] to settle into ±1 mm after the reference's jumps (NaN: never).

    NaN also when the loop never settles after one of them.
    """
    times = settling_times(reference, contraction, ts, SETTLING_BAND_M)
    return float(np.median(times)) if not np.any(np.isnan(times)) else math.nan


TABLE_1_TOLERANCE = 0.10
"""Table 1's target: b and a within 10 % at every condition."""

RMS_FACTOR = 1.5
"""Tables 3-5's target: each settled RMS within this factor of the paper's."""

PAPER_LAWS = ('hinf', 'pid')
"""The paper's two laws, whose settled RMS Tables 3-5 give."""

DESIGNED = 'designed'
"""The name, in a :class:`RigEvaluation`, of the law a ``designer`` makes from the fits."""

NOMINAL_GAP_TOLERANCE = 0.20
"""Eq. (11)'s target: G2 the nominal plant, its largest gap within 20 % of the paper's."""

STEP_CASES = ('case1', 'case2')
"""The cases of steps and square waves, whose settling Figures 7 and 8 show."""


@dataclasses.dataclass(frozen=True)
class RigEvaluation:
    """The rig's open and closed loop beside the paper's.

    Attributes
    ----------
    effects:
        The rig's effects evaluated.
    identified:
        {(load, supply): (b, a)} of the replayed identification experiments.
    settled:
        {(case, run label, law): settled RMS [mm]} of the closed-loop runs (the paper's laws,
        and any other).
    paper:
        {(case, run label, law): the paper's RMS [mm]} for the paper's laws.
    settling:
        {(case, run label, law): median settling time into ±1 mm [s]} (NaN: never) of the
        paper's laws; :meth:`pid_slower` compares those of the step cases (:data:`STEP_CASES`).

    """

    effects: Optional[effects_model.RigEffects]
    identified: Fits
    settled: dict[RunKey, float]
    paper: dict[RunKey, float]
    settling: dict[RunKey, float]

    def nominal(self) -> tuple[str, float]:
        """Return (name, largest gap) of the min–max nominal plant of the fits (eq. 11)."""
        name, worst, _ = self.nominal_and_gaps()
        return name, worst

    def nominal_and_gaps(self) -> tuple[str, float, dict[str, float]]:
        """Return (nominal name, its largest gap, {plant name: its largest gap to the rest})."""
        names = [paper.PLANT_NAMES[c] for c in self.identified]
        plants = [control.tf([b], [1.0, a]) for b, a in self.identified.values()]
        index, worst, distances = select_nominal(plants)
        return names[index], float(worst), {name: float(max(row))
                                            for name, row in zip(names, distances)}

    def pid_slower(self) -> dict[tuple[str, str], bool]:
        """{(case, run label): whether the PID settles later than the H∞ law} (steps, squares)."""
        found: dict[tuple[str, str], bool] = {}
        for (case, label, law), time in self.settling.items():
            if law == 'hinf' and case in STEP_CASES:
                pid = self.settling[case, label, 'pid']
                found[case, label] = bool(np.isnan(pid) and not np.isnan(time)) or pid > time
        return found

    @property
    def table_1_errors(self) -> Fits:
        """{(load, supply): (b error, a error)} relative to Table 1."""
        return relative_errors(self.identified)

    @property
    def rms_ratios(self) -> dict[RunKey, float]:
        """{(case, run label, law): settled RMS / the paper's}, for the paper's laws."""
        return {key: self.settled[key] / value for key, value in self.paper.items()}

    def better_than_pid(self, law: str = 'hinf') -> dict[tuple[str, str], bool]:
        """{(case, run label): whether ``law``'s settled RMS is below the PID's}."""
        return {(case, label): value < self.settled[case, label, 'pid']
                for (case, label, name), value in self.settled.items() if name == law}

    def targets(self) -> tuple['TargetResult', ...]:
        """Return the rig's targets as measured: a :class:`TargetResult` each, in report order.

        Table 1, eq. (11), the settled RMS of the paper's H∞ law and PID, each H∞ law below
        the PID, and the PID settling more slowly (:data:`TARGETS` names them).
        """
        return (self._table_1_target(), self._nominal_target(),
                *(self._rms_target(law, title) for law, title in
                  (('hinf', "paper's H∞"), ('pid', "paper's PID"))),
                *(self._below_pid_target(law, title, short) for law, title, short in
                  (('hinf', "the paper's H∞", "the paper's H∞"),
                   (DESIGNED, 'the H∞ designed here', 'the designed H∞'))),
                self._pid_slower_target())

    def misses(self) -> list['Miss']:
        """Return every :class:`Miss` of the targets (empty when every target is met)."""
        return [miss for target in self.targets() for miss in target.misses]

    def _table_1_target(self) -> 'TargetResult':
        errors = [(condition, paper.PLANT_NAMES[condition], eb, ea)
                  for condition, (eb, ea) in self.table_1_errors.items()]
        misses = tuple(Miss('table_1', (condition, name), f'Table 1 {plant} {name} {error:+.1%}')
                       for condition, plant, eb, ea in errors
                       for name, error in (('b', eb), ('a', ea))
                       if abs(error) > TABLE_1_TOLERANCE)
        # The value lists the b misses first, then the a misses.
        off = [miss.text.removeprefix('Table 1 ') for parameter in ('b', 'a')
               for miss in misses if miss.where[1] == parameter]
        return TargetResult('table_1', f'Table 1: b and a within {TABLE_1_TOLERANCE * 100:g} % '
                            'at all nine', 'missed: ' + ', '.join(off) if off else 'met', misses)

    def _nominal_target(self) -> 'TargetResult':
        name, worst = self.nominal()
        misses: list[Miss] = []
        if name != paper.NOMINAL:
            misses.append(Miss('nominal', ('nominal',),
                               f'nominal plant {name}, not {paper.NOMINAL}'))
        if abs(worst / paper.MAX_GAP_OF_NOMINAL - 1.0) > NOMINAL_GAP_TOLERANCE:
            misses.append(Miss('nominal', ('largest gap',), 'largest gap of the nominal '
                               f'{worst:.4f} (paper {paper.MAX_GAP_OF_NOMINAL})'))
        return TargetResult(
            'nominal', f'eq. (11): {paper.NOMINAL} nominal, largest gap within '
            f'{NOMINAL_GAP_TOLERANCE * 100:g} % of {paper.MAX_GAP_OF_NOMINAL}',
            ('missed: ' if misses else 'met: ') + f'{name}, {worst:.4f}', tuple(misses))

    def _rms_target(self, law: str, title: str) -> 'TargetResult':
        ratios = {key: ratio for key, ratio in self.rms_ratios.items() if key[2] == law}
        misses = tuple(Miss(f'rms_{law}', key,
                            f"{key[0]} {key[1]} {law} settled RMS ×{ratio:.2f} the paper's")
                       for key, ratio in ratios.items()
                       if not 1.0 / RMS_FACTOR <= ratio <= RMS_FACTOR)
        out = [f'{miss.where[0]} {miss.where[1]} ×{ratios[miss.where]:.2f}' for miss in misses]
        return TargetResult(
            f'rms_{law}', f'Tables 3–5: settled RMS of the {title} within ×{RMS_FACTOR:g} of '
            "the paper's", f'{len(ratios) - len(out)} of {len(ratios)}'
            + (f'; missed: {", ".join(out)}' if out else ''), misses)

    def _below_pid_target(self, law: str, title: str, short: str) -> 'TargetResult':
        misses = tuple(Miss(f'below_pid_{law}', (case, label, law),
                            f'{case} {label}: {short} not below the PID')
                       for (case, label), better in self.better_than_pid(law).items()
                       if not better)
        worse = [f'{miss.where[0]} {miss.where[1]}' for miss in misses]
        return TargetResult(f'below_pid_{law}',
                            f"{title} below the paper's PID (settled) at every point",
                            'missed: ' + ', '.join(worse) if worse else 'met', misses)

    def _pid_slower_target(self) -> 'TargetResult':
        compared = self.pid_slower()
        misses = tuple(Miss('pid_slower', key,
                            f'{key[0]} {key[1]}: the PID does not settle more slowly than H∞')
                       for key, slower in compared.items() if not slower)
        slower = [f'{case} {label} {_seconds(self.settling[case, label, "hinf"])} / '
                  f'{_seconds(self.settling[case, label, "pid"])}'
                  for (case, label), pid_slower in compared.items() if pid_slower]
        band = units.m_to_mm(SETTLING_BAND_M)
        return TargetResult(
            'pid_slower', f'Figs. 7–8: the PID settles (into ±{band:g} mm) more slowly than '
            'the H∞ law', f'{len(slower)} of {len(compared)} runs (H∞ / PID: '
            f'{"; ".join(slower)})', misses)


TARGETS = ('table_1', 'nominal', 'rms_hinf', 'rms_pid', 'below_pid_hinf',
           f'below_pid_{DESIGNED}', 'pid_slower')
"""The names of :meth:`RigEvaluation.targets`, in their order."""


@dataclasses.dataclass(frozen=True)
class Miss:
    """One way a target is missed: the target's name, where, and the line that says so.

    ``target`` is one of :data:`TARGETS`; ``where`` is ((load, supply), 'b' or 'a') for
    Table 1, ('nominal',) or ('largest gap',) for eq. (11), (case, run label, law) for an RMS
    or an H∞ law not below the PID, and (case, run label) for the PID not settling more
    slowly.
    """

    target: str
    where: tuple[Any, ...]
    text: str


@dataclasses.dataclass(frozen=True)
class TargetResult:
    """One target of the rig as measured: what it asks, the value found, and its misses."""

    name: str
    target: str
    value: str
    misses: tuple[Miss, ...] = ()

    @property
    def met(self) -> bool:
        """True when the target has no miss."""
        return not self.misses


def _seconds(time: float) -> str:
    return 'never' if math.isnan(time) else f'{time:.1f} s'


def _case_job(item: tuple[Case, str, Any, effects_model.RigEffects, ValveParameters],
              ) -> tuple[str, str, dict[str, RunResult]]:
    case, law_name, law, effects, valve = item
    return case.name, law_name, case_rms(case, law, effects, valve)


def evaluate_rig(effects: effects_model.RigEffects, cases: Sequence[Case], pool: Any = None,
                 valve: Optional[ValveParameters] = None,
                 experiment: Optional[PrbsExperiment] = None,
                 designer: Optional[Callable[[Fits], Any]] = None) -> RigEvaluation:
    """Replay Table 1's experiments and ``cases``' runs with the paper's laws on ``effects``.

    ``cases`` are :class:`~pm_muscle_ident.files.case_file.Case` objects (Tables 3-5: the
    built-in three); ``pool`` (with ``map`` and ``starmap``) runs the replays in parallel.
    ``designer``, if given,
    maps the fits ({(load, supply): (b, a)}) to a controller (error-driven, SI; what
    :func:`~pm_muscle_control.core.laws.make_law` takes), which is run as the law
    :data:`DESIGNED` beside the paper's: the design procedure's law on the rig it identified.
    Returns a :class:`RigEvaluation`.
    """
    valve = valve or ValveParameters()
    identified = identify_conditions(valve, experiment=experiment, pool=pool, effects=effects)
    laws: dict[str, Any] = {name: name for name in PAPER_LAWS}
    if designer is not None:
        laws[DESIGNED] = designer(identified)
    # One job per run, so that the long runs of Cases 2 and 3 spread over the pool.
    jobs = [(dataclasses.replace(case, runs=(run,)), name, law, effects, valve)
            for case in cases for run in case.runs for name, law in laws.items()]
    results = pool.map(_case_job, jobs) if pool is not None else [_case_job(j) for j in jobs]
    settled: dict[RunKey, float] = {}
    paper_rms: dict[RunKey, float] = {}
    settling: dict[RunKey, float] = {}
    runs = {(case.name, run.label): run for case in cases for run in case.runs}
    for case_name, law, values in results:
        for label, value in values.items():
            settled[case_name, label, law] = units.m_to_mm(value.settled)
            if law in PAPER_LAWS:
                settling[case_name, label, law] = value.settling
                paper_rms[case_name, label, law] = runs[case_name, label].paper_rms(law)
    return RigEvaluation(effects, identified, settled, paper_rms, settling)
