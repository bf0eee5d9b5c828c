"""``pm-muscle reproduce``: the whole paper on the simulator, into a report folder.

Stages, each writing its artefacts into the folder before the next starts:

1. ``identification``: the nine PRBS experiments (the simulator and ``ident_recorder`` nodes in
   lockstep, composed into one process) into ``bags/identification``;
2. ``fits``: first-order fits of the bags (Table 1) into ``models.yaml``, and each fit held
   against its record's empirical frequency response, ``spectral.yaml``;
3. ``gaps``: gap and ν-gap between the nine plants and the nominal plant (Table 2),
   ``gaps.yaml``;
4. ``design``: loop shaping on the nominal plant with the paper's W1, ``design.yaml`` and the
   controller file ``controller_designed.yaml``;
5. ``experiments``: Cases 1-3 with the paper's H∞ law, the designed controller and the PID,
   through the simulator and controller nodes (composed into the run's process), one bag per
   run under ``bags/<case>``;
6. ``disturbances``: Case 4 (``case4``, beyond the paper: the muscle held at 20 mm against a
   force pulse and a load step) with the three laws through the nodes, one bag per run under
   ``bags/case4``; the same runs on the ideal model (plant core) and each law's sensitivity
   peaks Ms and ‖T‖∞ on each fitted model, ``disturbances.yaml``;
7. ``closed_loop_identification``: the paper's H∞ law at the nine conditions through the
   nodes (the case ``closed_loop_identification``), one bag per run under
   ``bags/closed_loop_identification``, fitted as ``pm-muscle fit`` fits them (the direct
   prediction-error method) into ``closed_loop_models.yaml``;
8. ``sweep``: the robustness map over loads and supply pressures on the realistic model
   (plant core, in parallel), with the local model at every point and its ν-gap to the
   nominal plant (and the worst over the local model's 99 % region) against each law's
   stability margin, ``sweep.yaml``;
9. ``twin``: a twin of the rig (``pm-muscle twin``) fitted to the nine PRBS bags alone, from
   the paper's muscle and our valve without any effect; held against the closed-loop
   identification bags beside the Table 1 fits; the robustness map's test run on it at the
   map's grid and at the nine conditions, beside the rig's, ``twin.yaml`` and
   ``twin_rig.yaml`` (its parameters file);
10. ``ideal``: Table 1's experiments and Cases 1-3 replayed on the ideal model (the plant core
   without the rig's effects), for the report's comparison, ``ideal.yaml``;
11. ``weights``: the loop-shaping design with a slower and a faster W1 beside the paper's, their
   b_max and their settled RMS in Cases 1-3 on the realistic model (core), ``weights.yaml``
   and a controller file per weight;
12. ``report``: ``report.md`` and its figures, from the files above (the RMS from the bags).

The simulator is the realistic model (:data:`~pm_muscle_sim.model.effects.REALISTIC`)
everywhere but in the ``ideal`` stage.

``state.yaml`` records the finished stages and their wall times.  Run again on the same folder
and it resumes: finished stages are kept, the experiments stage keeps its finished bags, and
only what an interruption cut short is redone (an interrupted bag is discarded, never used).
"""

import dataclasses
import datetime
import multiprocessing
import os
import pathlib
import time
from typing import Any, NamedTuple, Optional, Sequence

import control
import yaml

from pm_muscle_control.core.laws import paper_pid_transfer_function
from pm_muscle_control.core.robust import gap_matrices, nominal_of
from pm_muscle_control.files.controller_file import load_controller_file, save_controller_file
from pm_muscle_ident.core import calibration
from pm_muscle_ident.core.experiment import CAMPAIGN, campaign_bag_name, PrbsExperiment
from pm_muscle_ident.files.case_file import (BUILTIN_CASES, Case, DISTURBANCE_CASE, load_case, Run,
                                             run_bag_name)
from pm_muscle_ident.files.models_file import load_models_file, save_models_file
from pm_muscle_ident.reproduction import fitting, pipeline, sweep as sweep_core
from pm_muscle_ident.reproduction.documents import (CoreReplays, DesignSummary, GapTable, RmsTable,
                                                    RunRms, SpectralChecks, SpectralSummary,
                                                    StageTime, StageTimes, WeightStudy,
                                                    WeightVariant)
from pm_muscle_ident.reproduction.robustness_map import robustness_map
from pm_muscle_sim.model import effects as effects_model, paper, units
from pm_muscle_sim.model.valve import ValveParameters

FORMAT = 'pm_muscle_reproduce/1'
STAGES = ('identification', 'fits', 'gaps', 'design', 'experiments', 'disturbances',
          'closed_loop_identification', 'sweep', 'twin', 'ideal', 'weights', 'report')
WEIGHT_FACTORS = {'slower': 0.5, 'paper': 1.0, 'faster': 2.0}
"""The weights of the ``weights`` stage: W1 = factor × 49.86/s."""
LAWS = ('hinf', 'designed', 'pid')
LAW_TITLES = {'hinf': "H∞, paper's eq. (14)", 'designed': 'H∞, designed here',
              'pid': "PID, paper's"}


class ReproduceError(RuntimeError):
    """A stage that failed, with the reason."""


@dataclasses.dataclass(frozen=True)
class Profile:
    """How long the experiments are: ``full`` is the paper, ``quick`` a smoke test."""

    name: str
    prbs_duration_s: float
    prbs_settle_s: float
    case_samples: Optional[int] = None      # None: each case's N
    case_runs: Optional[int] = None         # None: every run of each case
    sweep_loads_kg: tuple[float, ...] = sweep_core.LOADS_KG
    sweep_supplies_bar: tuple[float, ...] = sweep_core.SUPPLIES_BAR
    sweep_samples: int = 6000
    closed_loop_samples: Optional[int] = None     # None: the closed-loop identification case's N


PROFILES = {
    'full': Profile('full', 120.0, 10.0),
    'quick': Profile('quick', 20.0, 2.0, case_samples=400, case_runs=1,
                     sweep_loads_kg=(2.0, 8.0), sweep_supplies_bar=(3.0, 6.0),
                     sweep_samples=2000, closed_loop_samples=2000),
}


class Reproduction:
    """One report folder and the stages that fill it (see the module's docstring)."""

    laws = LAWS
    """The controllers of the closed-loop experiments and the sweep."""

    def __init__(self, folder, profile='full', log=print):
        """Open ``folder`` (created if missing); refuse one made with another profile."""
        if profile not in PROFILES:
            raise ValueError(f'profile must be one of {sorted(PROFILES)}, got {profile!r}')
        self.folder = pathlib.Path(folder)
        if self.folder.exists() and not self.folder.is_dir():
            raise ValueError(f'{self.folder} is not a folder')
        self.profile = PROFILES[profile]
        self.log = log
        self._pool = None
        self.folder.mkdir(parents=True, exist_ok=True)
        self.state_path = self.folder / 'state.yaml'
        self.state = StageTimes(FORMAT, profile)
        if self.state_path.exists():
            state = StageTimes.load(self.state_path)
            if state.file_format != FORMAT:
                raise ValueError(f'{self.state_path}: not a pm-muscle reproduce state file')
            if state.profile != profile:
                raise ValueError(f'{self.folder} holds a {state.profile!r} run; use '
                                 f'another folder for {profile!r}')
            self.state = state
        elif any(self.folder.iterdir()):
            raise ValueError(f'{self.folder} is not empty and holds no reproduce run: refusing '
                             'to write into it')

    # Bookkeeping --------------------------------------------------------------------------

    def _save_state(self):
        text = self.state.yaml_text()
        temporary = self.state_path.with_suffix('.tmp')
        temporary.write_text(text)
        os.replace(temporary, self.state_path)

    def _add_time(self, stage, seconds, done):
        entry = self.state.stages.setdefault(stage, StageTime())
        entry.wall_s = round(entry.wall_s + seconds, 2)
        entry.done = bool(done)
        if done:
            entry.finished = datetime.datetime.now(datetime.timezone.utc).isoformat(
                timespec='seconds')
        self._save_state()

    def is_done(self, stage: str) -> bool:
        """Whether ``stage`` finished in this folder."""
        entry = self.state.stages.get(stage)
        return entry is not None and entry.done

    def pool(self) -> Any:
        """Return the run's pool of worker processes, one per core (started on first use).

        Spawned, not forked (a stage may hold ROS contexts and their threads), and shared by
        the stages, so that its workers import the cores once.
        """
        if self._pool is None:
            self._pool = multiprocessing.get_context('spawn').Pool(os.cpu_count() or 1)
        return self._pool

    def run(self, stages: Sequence[str] = STAGES) -> pathlib.Path:
        """Run the ``stages`` not yet done, in order; return the report's path."""
        try:
            self._run(stages)
        finally:
            if self._pool is not None:
                self._pool.terminate()
                self._pool.join()
                self._pool = None
        return self.folder / 'report.md'

    def _run(self, stages):
        for number, stage in enumerate(stages, 1):
            prefix = f'[{number}/{len(stages)} {stage}]'
            if self.is_done(stage) and stage != 'report':
                self.log(f'{prefix} done earlier '
                         f'({self.state.stages[stage].wall_s:.1f} s): kept')
                continue
            self.log(f'{prefix} ...')
            if stage == 'report':   # rebuilt on every run: its time is the last build's
                self.state.stages.pop(stage, None)
            started = time.monotonic()
            done = False
            try:
                getattr(self, f'_stage_{stage}')(prefix)
                done = True
            finally:
                self._add_time(stage, time.monotonic() - started, done)
            self.log(f'{prefix} finished in {time.monotonic() - started:.1f} s')

    # Paths --------------------------------------------------------------------------------

    @property
    def identification_folder(self) -> pathlib.Path:
        """Folder of the nine PRBS bags."""
        return self.folder / 'bags' / 'identification'

    @property
    def models_path(self) -> pathlib.Path:
        """The models file of the fits (cm/V)."""
        return self.folder / 'models.yaml'

    @property
    def designed_controller_path(self) -> pathlib.Path:
        """The controller file of the design stage."""
        return self.folder / 'controller_designed.yaml'

    def cases(self) -> list[Case]:
        """Return the three cases, shortened as the profile says."""
        cases = []
        for name in BUILTIN_CASES:
            case = load_case(name)
            if self.profile.case_samples or self.profile.case_runs:
                case = case.shortened(self.profile.case_samples or case.samples,
                                      self.profile.case_runs)
            cases.append(case)
        return cases

    def closed_loop_bag(self, case: Case, law: str, run: Run) -> pathlib.Path:
        """Return the bag of one closed-loop run."""
        return self.folder / 'bags' / case.name / run_bag_name(law, run)

    def law_parameter(self, law: str) -> str:
        """Return the controller node's ``law`` parameter for ``law``."""
        return str(self.designed_controller_path.resolve()) if law == 'designed' else law

    # Stages -------------------------------------------------------------------------------

    def experiment(self) -> PrbsExperiment:
        """Return the identification experiment of the profile."""
        return PrbsExperiment(duration_s=self.profile.prbs_duration_s,
                              settle_s=self.profile.prbs_settle_s)

    def _stage_identification(self, prefix):
        from pm_muscle_ident.experiments.campaign import run_campaign
        run_campaign(self.identification_folder, self.experiment(), self.folder / 'logs',
                     log=lambda text: self.log(f'{prefix} {text}'), error=ReproduceError,
                     workers=None)

    def _stage_fits(self, prefix):
        fitted = fitting.fit_bags([self.identification_folder / campaign_bag_name(*c)
                                   for c in CAMPAIGN], pool=self.pool())
        models = [dataclasses.replace(item.model, name=paper.PLANT_NAMES[c])
                  for item, c in zip(fitted, CAMPAIGN)]
        for model, item in zip(models, fitted):
            assert item.first_order is not None     # the campaign's fits are first order
            b, a = item.first_order
            self.log(f'{prefix} {model.name}: {b:.4f}/(s + {a:.4f}), fit '
                     f'{model.fit_percent:.1f} %')
        _replace(self.models_path, lambda path: save_models_file(
            path, models, 'cm', 'pm-muscle reproduce: first-order fits of '
            + str(self.identification_folder.relative_to(self.folder))))
        self._write_spectral(self.folder / 'spectral.yaml', models, fitted)

    def _write_spectral(self, path, models, fitted, failures=None):
        entries = {model.name: fitting.spectral_summary(item.spectral[0])
                   for model, item in zip(models, fitted)}
        entries.update({name: SpectralSummary(None, None, reason='no model', fit_error=error)
                        for name, error in (failures or {}).items()})
        _write(path, SpectralChecks(entries))

    def _models(self):
        models, _, _ = load_models_file(self.models_path)
        return models

    def _models_and_nominal(self):
        """Return the fitted models, the index of the nominal one and its name (gaps stage)."""
        models = self._models()
        gaps = GapTable.load(self.folder / 'gaps.yaml')
        return models, gaps.nominal_index, gaps.nominal

    def _stage_gaps(self, prefix):
        models = self._models()
        gaps, nugaps = gap_matrices([m.with_pade_delay for m in models])
        nominal, worst = nominal_of(gaps)
        self.log(f'{prefix} nominal plant {models[nominal].name}, largest gap '
                 f'{worst:.4f} (paper: {paper.NOMINAL}, {paper.MAX_GAP_OF_NOMINAL})')
        _write(self.folder / 'gaps.yaml', GapTable(
            tuple(m.name for m in models), tuple(map(tuple, gaps.round(6).tolist())),
            tuple(map(tuple, nugaps.round(6).tolist())), models[nominal].name, float(worst)))

    def _stage_design(self, prefix):
        models, nominal, nominal_name = self._models_and_nominal()
        weight = control.tf(*paper.W1)
        design = pipeline.loop_shaping_design(models, weight, nominal=nominal)
        reduced = control.tf(design.reduced)
        self.log(f'{prefix} b_max {design.b_max:.4f} (paper {paper.B_MAX}), gamma '
                 f'{design.gamma:.4f}, controller order {design.reduced.nstates}, every plant '
                 f'inside: {design.robust}')
        _replace(self.designed_controller_path, lambda path: save_controller_file(
            path, design.reduced, f'ncfsyn on {nominal_name}, W1 = {paper.W1[0][0]:g}/s '
            '(pm-muscle reproduce)', feedback='positive', input_unit='cm', margins=design.margins))
        _write(self.folder / 'design.yaml', DesignSummary(
            nominal_name, design.b_max, design.gamma, design.margins, design.robust,
            int(design.controller.nstates), tuple(float(c) for c in reduced.num[0][0]),
            tuple(float(c) for c in reduced.den[0][0]), design.checks))

    def _stage_experiments(self, prefix):
        cases = self.cases()
        runs = [(case, law, run) for case in cases for law in self.laws for run in case.runs]
        self._run_closed_loops([
            (f'{prefix} {number}/{len(runs)} {case.name} {law} {run.label}', case, law, run)
            for number, (case, law, run) in enumerate(runs, start=1)])

    def _run_closed_loops(self, items):
        """Run each (where, case, law, run) not recorded earlier, side by side; log each."""
        from pm_muscle_ident.experiments.closed_loop_run import run_closed_loop
        from pm_muscle_ident.experiments.side_by_side import run_side_by_side
        pending = {}
        for where, case, law, run in items:
            bag = self.closed_loop_bag(case, law, run)
            if bag.exists():
                self.log(f'{where}: recorded earlier')
            else:
                pending[where] = (case, run, law, self.law_parameter(law), bag,
                                  self.folder / 'logs')
        run_side_by_side(run_closed_loop, pending,
                         finished=lambda where, wall: self.log(f'{where}: {wall:.1f} s'))

    def disturbance_case(self) -> Case:
        """Return Case 4, shortened as the profile says (its disturbances keep their place)."""
        case = load_case(DISTURBANCE_CASE)
        if self.profile.case_samples or self.profile.case_runs:
            case = case.shortened(self.profile.case_samples or case.samples,
                                  self.profile.case_runs)
        return case

    def _stage_disturbances(self, prefix):
        from pm_muscle_ident.reproduction import disturbance_sections
        case = self.disturbance_case()
        runs = [(law, run) for law in self.laws for run in case.runs]
        self._run_closed_loops([(f'{prefix} {number}/{len(runs)} {law} {run.label}', case, law,
                                 run) for number, (law, run) in enumerate(runs, start=1)])
        jobs = [disturbance_sections.IdealRunJob(case, run, law, self._core_law(law))
                for law in self.laws for run in case.runs]
        ideal = {(law, label): responses for law, label, responses in
                 self.pool().map(disturbance_sections.ideal_responses_job, jobs)}
        peaks = disturbance_sections.sensitivity_peaks(self._models(), self._loop_controllers())
        study = disturbance_sections.DisturbanceStudy(case.name, ideal, peaks)
        _replace(self.folder / 'disturbances.yaml', lambda path: path.write_text(
            yaml.safe_dump(study.to_document(), sort_keys=False, allow_unicode=True)))

    def identification_case(self) -> Case:
        """Return the closed-loop identification case, shortened as the profile says."""
        case = load_case('closed_loop_identification')
        if self.profile.closed_loop_samples:
            case = case.shortened(self.profile.closed_loop_samples)
        return case

    @property
    def closed_loop_models_path(self) -> pathlib.Path:
        """The models file of the closed-loop identification."""
        return self.folder / 'closed_loop_models.yaml'

    def _stage_closed_loop_identification(self, prefix):
        case = self.identification_case()
        self._run_closed_loops([(f'{prefix} {number}/{len(case.runs)} hinf {run.label}', case,
                                 'hinf', run) for number, run in enumerate(case.runs, start=1)])
        bags = [self.closed_loop_bag(case, 'hinf', run) for run in case.runs]
        # a record that gives no model is reported as such, not the end of the run
        outcomes = self.pool().map(_fit_or_error, bags)
        models, fitted, failures = [], [], {}
        for outcome, run in zip(outcomes, case.runs):
            name = paper.PLANT_NAMES[(run.load_kg, run.supply_pressure_bar)]
            if isinstance(outcome, str):
                failures[name] = outcome
                self.log(f'{prefix} {name} from closed loop: no model: {outcome}')
                continue
            models.append(dataclasses.replace(outcome.model, name=name))
            fitted.append(outcome)
            b, a = outcome.first_order
            self.log(f'{prefix} {name} from closed loop: {b:.4f}/(s + {a:.4f})')
        if not models:
            raise ReproduceError('no closed-loop record gave a model: '
                                 + '; '.join(f'{k}: {v}' for k, v in failures.items()))
        _replace(self.closed_loop_models_path, lambda path: save_models_file(
            path, models, 'cm', 'pm-muscle reproduce: first-order fits (direct prediction '
            "error) of the H∞ law's closed-loop runs in "
            + str(bags[0].parent.relative_to(self.folder))))
        self._write_spectral(self.folder / 'closed_loop_spectral.yaml', models, fitted,
                             failures)

    def _stage_sweep(self, prefix):
        specs = {law: self.law_parameter(law) for law in self.laws}
        profile = self.profile

        def progress(done, total):
            if done % 25 == 0 or done == total:
                self.log(f'{prefix} {done}/{total} points')
        test = sweep_core.SweepTest(samples=profile.sweep_samples)
        models, nominal_index, nominal_name = self._models_and_nominal()
        system = models[nominal_index].system
        result = sweep_core.sweep(specs, profile.sweep_loads_kg, profile.sweep_supplies_bar,
                                  test, progress=progress, pool=self.pool(),
                                  nominal=(system.numerator, system.denominator))
        # The grid raises the loop gain little: the laws' own edge, at the nominal's condition.
        at = (models[nominal_index].load_kg, models[nominal_index].supply_pressure_bar)
        probe = sweep_core.gain_probe(specs, *at, test=test, pool=self.pool())
        robustness = robustness_map(
            specs, result, (*at, probe), (nominal_name, system.lti()),
            self._loop_controllers(), test, log=lambda text: self.log(f'{prefix} {text}'))
        _replace(self.folder / 'sweep.yaml', robustness.save)

    def _stage_twin(self, prefix):
        from pm_muscle_ident.core import twin, twin_fit
        from pm_muscle_ident.files.twin_file import bag_record, write_parameters
        from pm_muscle_ident.reproduction import twin_checks
        from pm_muscle_sim.model.plant import Rig

        def records(paths):
            # Named by their place in the report folder: twin.yaml reads the same wherever
            # the folder is.
            return [dataclasses.replace(bag_record(str(path), paper.SAMPLE_TIME_S).record,
                                        name=str(path.relative_to(self.folder)))
                    for path in paths]
        estimation = records(self.identification_folder / campaign_bag_name(*c)
                             for c in CAMPAIGN)
        case = self.identification_case()
        validation = records(self.closed_loop_bag(case, 'hinf', run) for run in case.runs)
        base = Rig(effects=effects_model.IDEAL)
        fit = twin_fit.fit_twin(estimation, base, twin.TwinOptions(),
                                log=lambda text: self.log(f'{prefix} {text}'))
        self.log(f'{prefix} fitted in {fit.seconds:.1f} s, {fit.evaluations} replays; not '
                 f'identifiable: {", ".join(fit.dropped) or "none"}')
        checks = [twin_checks.estimation_check(fit.rig, r) for r in estimation]
        checks += [twin_checks.validation_check(fit.rig, r, estimation) for r in validation]
        specs = {law: self.law_parameter(law) for law in self.laws}
        test = sweep_core.SweepTest(samples=self.profile.sweep_samples)
        grid = sweep_core.sweep(specs, self.profile.sweep_loads_kg,
                                self.profile.sweep_supplies_bar, test, pool=self.pool(),
                                effects=fit.rig, refine=False, local_models=False)
        conditions = list(CAMPAIGN)
        on_twin = twin_checks.run_points(specs, conditions, fit.rig, test, pool=self.pool())
        on_rig = twin_checks.run_points(specs, conditions, effects_model.REALISTIC, test,
                                        pool=self.pool())
        truth = Rig()
        comparison = twin_checks.TwinComparison(
            base="the paper's muscle and our valve, no effect (model: ideal)", fit=fit,
            truth={name: twin.base_value(truth, name) for name in twin.PARAMETERS},
            checks=tuple(checks),
            twin_map={law: [[str(v) for v in row] for row in grid.status[law]]
                      for law in self.laws},
            conditions=tuple((float(load), float(bar)) for load, bar in conditions),
            rig_hunting={law: [p.hunting for p in on_rig[law]] for law in self.laws},
            twin_hunting={law: [p.hunting for p in on_twin[law]] for law in self.laws},
            rig_status={law: [p.status for p in on_rig[law]] for law in self.laws},
            twin_status={law: [p.status for p in on_twin[law]] for law in self.laws})
        _replace(self.folder / 'twin.yaml', lambda path: comparison.save(str(path)))
        rig_file = self.folder / 'twin_rig.yaml'
        if rig_file.exists():
            rig_file.unlink()      # a rerun of an interrupted stage
        write_parameters(str(rig_file), fit, [
            'pm-muscle reproduce: a twin of the simulated rig from the nine PRBS bags in '
            + str(self.identification_folder.relative_to(self.folder))])

    def _loop_controllers(self):
        """Return {law: (controller in V/cm, feedback sign)} for the stability margins."""
        design = DesignSummary.load(self.folder / 'design.yaml')
        return {'hinf': (control.tf(*paper.HINF_CONTROLLER), +1),
                'designed': (control.tf(list(design.reduced_numerator),
                                        list(design.reduced_denominator)), +1),
                'pid': (paper_pid_transfer_function(), -1)}

    def _core_law(self, law):
        """Return the law ``law`` as :func:`calibration.case_rms` takes it."""
        if law == 'designed':
            return load_controller_file(self.designed_controller_path)[0]
        return law

    def _core_rms(self, laws, effects, pool):
        """Return the RMS of the cases replayed on the core, to six significant digits."""
        jobs = [CoreRunJob(name, dataclasses.replace(case, runs=(run,)), law, effects)
                for case in self.cases() for run in case.runs for name, law in laws.items()]
        results: dict[str, dict[str, dict[str, RunRms]]] = {}
        for job, values in pool.map(_core_run, jobs):
            for label, run in values.items():
                results.setdefault(job.case.name, {}).setdefault(job.name, {})[label] = RunRms(
                    float(f'{units.m_to_mm(run.whole):.6g}'),
                    float(f'{units.m_to_mm(run.settled):.6g}'))
        return RmsTable(results)

    def _stage_ideal(self, prefix):
        laws = {law: self._core_law(law) for law in self.laws}
        identified = calibration.identify_conditions(
            ValveParameters(), experiment=self.experiment(), pool=self.pool(),
            effects=effects_model.IDEAL)
        rms = self._core_rms(laws, effects_model.IDEAL, self.pool())
        table_1 = {paper.PLANT_NAMES[c]: (float(f'{identified[c][0]:.6g}'),
                                          float(f'{identified[c][1]:.6g}')) for c in CAMPAIGN}
        self.log(f'{prefix} {len(identified)} fits and {len(list(rms))} runs on the core')
        _write(self.folder / 'ideal.yaml', CoreReplays('ideal', table_1, rms))

    def _stage_weights(self, prefix):
        models, nominal, nominal_name = self._models_and_nominal()
        (gain,), _ = paper.W1
        variants, laws = {}, {}
        for name, factor in WEIGHT_FACTORS.items():
            weight = control.tf([factor * gain], [1.0, 0.0])
            design = pipeline.loop_shaping_design(models, weight, nominal=nominal)
            path = self.folder / f'controller_w1_{name}.yaml'
            _replace(path, lambda p: save_controller_file(
                p, design.reduced, f'ncfsyn on {nominal_name}, W1 = {factor * gain:g}/s '
                '(pm-muscle reproduce, weights stage)', feedback='positive', input_unit='cm',
                margins=design.margins))
            laws[name] = load_controller_file(path)[0]
            variants[name] = WeightVariant(float(factor * gain), design.b_max, design.gamma,
                                           int(design.reduced.nstates), design.robust,
                                           path.name)
            self.log(f'{prefix} W1 = {factor * gain:g}/s: b_max {design.b_max:.4f}')
        rms = self._core_rms(laws, effects_model.REALISTIC, self.pool())
        _write(self.folder / 'weights.yaml', WeightStudy('realistic', variants, rms))

    def _stage_report(self, prefix):
        from pm_muscle_ident.reproduction import report
        report.write_report(self, self.log, prefix)


def _fit_or_error(bag):
    """Return the fit (a :class:`~pm_muscle_ident.reproduction.fitting.FittedBag`), or why not."""
    try:
        return fitting.fit_bags([bag])[0]
    except ValueError as error:
        return str(error)


class CoreRunJob(NamedTuple):
    """One run of a case replayed on the plant core with one law."""

    name: str
    """The law's name in the stage's file."""
    case: Case
    """The case, with the one run."""
    law: Any
    """What :func:`~pm_muscle_ident.core.calibration.case_rms` takes."""
    effects: Any


def _core_run(job):
    """Return (``job``, {run label: its RMS}): what the pool hands back."""
    return job, calibration.case_rms(job.case, job.law, job.effects)


def _write(path, document):
    """Write a stage's typed ``document`` as its YAML file at ``path`` (:func:`_replace`)."""
    _replace(path, lambda out: out.write_text(document.yaml_text()))


def _replace(path, write):
    """Write ``path`` through ``write(temporary path)`` and rename it: never a half file."""
    path = pathlib.Path(path)
    temporary = path.with_name(path.name + '.tmp')
    if temporary.exists():
        temporary.unlink()
    write(temporary)
    os.replace(temporary, path)
