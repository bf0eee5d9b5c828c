"""``pm-muscle fit`` as a function: bags to models, each with the evidence of its fit (no ROS).

:func:`fit_bags` reads each bag's identification record, fits it as :class:`FitOptions`
say (:func:`~pm_muscle_ident.core.selection.fit_auto`), converts the model to the paper's
cm/V and holds it against the record's empirical frequency response; ``pm-muscle fit``
prints and draws what it returns and ``pm-muscle reproduce`` writes it into the report.
The path needs numpy and scipy only: python-control is not imported.
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
from typing import Any, Optional, Sequence, Union

import numpy as np

from pm_muscle_control.core.rational import Rational
from pm_muscle_ident.core.fit import first_order_coefficients, FitResult
from pm_muscle_ident.core.region import response_of
from pm_muscle_ident.core.selection import DelayEstimate, fit_auto, OrderCandidate
from pm_muscle_ident.core.spectral import check_model, SpectralCheck
from pm_muscle_ident.core.uncertainty import continuous_std
from pm_muscle_ident.files.models_file import DiscreteEstimate, Model, NoiseModel
from pm_muscle_ident.files.records import (bag_condition, identification_data,
                                           IdentificationData, Timing)
from pm_muscle_ident.reproduction.documents import SpectralCurves, SpectralSummary
from pm_muscle_sim.model import paper, units

PathLike = Union[str, os.PathLike]


@dataclasses.dataclass(frozen=True)
class FittedBag:
    """The fit of one bag.

    The model (in cm/V) and its fit; for order 1 its (b, a) and their standard deviations,
    and the paper's (b, a) at the same condition if Table 1 has it; how the record was
    aligned on its grid (:class:`~pm_muscle_ident.files.records.Timing`); the fit itself
    (:class:`~pm_muscle_ident.core.fit.FitResult`, in SI), the delay search
    (:class:`~pm_muscle_ident.core.selection.DelayEstimate`, None for a given delay) and
    the order search (:class:`~pm_muscle_ident.core.selection.OrderCandidate`, empty for a
    given order); the records fitted
    (:class:`~pm_muscle_ident.files.records.IdentificationData`, several when merged) and
    the fit held against each one's empirical frequency response
    (:class:`~pm_muscle_ident.core.spectral.SpectralCheck`).
    """

    path: str
    model: Model
    order: int
    first_order: Optional[tuple[float, float]]
    paper: Optional[tuple[float, float]]
    timing: Timing
    first_order_std: Optional[tuple[float, float]]
    result: FitResult
    delay: Optional[DelayEstimate]
    orders: tuple[OrderCandidate, ...]
    records: tuple[IdentificationData, ...]
    spectral: tuple[SpectralCheck, ...]


def model_names(paths: Sequence[PathLike]) -> list[str]:
    """Return a distinct model name for each bag path: its folder's name, or more of its path.

    Two bags of the same name in different folders (``rig1/bag``, ``rig2/bag``) are named by
    as many trailing parts of their paths as tell them apart (``rig1_bag``, ``rig2_bag``).
    Raises ValueError for the same bag given twice, by another name or through a link (one
    record merged with itself would halve its σ by √2).
    """
    seen: dict[str, PathLike] = {}
    for path in paths:
        real = os.path.realpath(str(path))
        if real in seen:
            raise ValueError(f'{path} and {seen[real]}: the same bag twice ({real}): give each '
                             'record once')
        seen[real] = path
    parts = [pathlib.Path(os.path.abspath(str(path))).parts for path in paths]
    names = []
    for own in parts:
        depth = 1
        while any(other != own and other[-depth:] == own[-depth:] for other in parts):
            depth += 1
        names.append('_'.join(own[-depth:]).lstrip('/_.-') or 'bag')
    return names


@dataclasses.dataclass(frozen=True)
class FitOptions:
    """How ``fit`` fits (:func:`~pm_muscle_ident.core.selection.fit_auto`).

    The structure, the order and the delay (each a number or 'auto') and the criterion of
    an order search; ``weight``, W1 as (numerator, denominator) in V/cm per cm/V, sets the
    shaped loop whose crossover the nonparametric check is centred on.
    """

    structure: str = 'armax'
    order: Union[int, str] = 1
    delay: Union[int, str] = 1
    criterion: str = 'aic'
    weight: tuple[tuple[float, ...], tuple[float, ...]] = paper.W1


@dataclasses.dataclass(frozen=True)
class FitJob:
    """One model to fit: its records (several when merged), its name and how to fit it.

    ``load_kg`` and ``supply_bar`` override the recorded condition (None: the bag's own);
    ``selection`` goes to :func:`~pm_muscle_ident.files.records.identification_data`.
    """

    paths: tuple[PathLike, ...]
    name: str
    options: FitOptions
    sample_time: float
    load_kg: Optional[float]
    supply_bar: Optional[float]
    selection: dict[str, Any]


def fit_bags(paths: Sequence[PathLike], options: FitOptions = FitOptions(),
             sample_time: float = 0.01, load_kg: Optional[float] = None,
             supply_bar: Optional[float] = None, pool: Any = None, merge: bool = False,
             **selection: Any) -> list[FittedBag]:
    """Fit a model to each bag as ``options`` say; return a :class:`FittedBag` per bag.

    ``load_kg`` and ``supply_bar`` give the condition of bags that record none (or override
    it); ``selection`` (``command_topic``, ``measurement_topic``, ``joint``, ``time``,
    ``source``) goes to
    :func:`~pm_muscle_ident.files.records.identification_data`; ``pool`` (a
    ``multiprocessing`` pool) reads and fits the bags in parallel.  With ``merge``, the bags
    are records of one condition fitted together: one FittedBag, named after the first.
    Raises :class:`~pm_muscle_ident.files.bags.BagError` or a ValueError naming the bag.
    """
    names = model_names(paths)
    if merge:
        return [fit_job(FitJob(tuple(paths), f'{names[0]}_merged{len(paths)}', options,
                               sample_time, load_kg, supply_bar, selection))]
    jobs = [FitJob((path,), name, options, sample_time, load_kg, supply_bar, selection)
            for path, name in zip(paths, names)]
    return list(pool.map(fit_job, jobs) if pool is not None else map(fit_job, jobs))


def fit_job(job: FitJob) -> FittedBag:
    """Read and fit the records of ``job``; return its :class:`FittedBag`."""
    paths = job.paths
    records = [identification_data(path, job.sample_time, **job.selection) for path in paths]
    conditions = [bag_condition(path, data.condition, job.load_kg, job.supply_bar)
                  for path, data in zip(paths, records)]
    if len(set(conditions)) > 1:
        listing = ', '.join(f'{path} {load:g} kg {supply:g} bar'
                            for path, (load, supply) in zip(paths, conditions))
        raise ValueError(f'--merge fits the records of one condition; these differ: {listing}')
    load, supply = conditions[0]
    where = str(paths[0]) if len(paths) == 1 else ' + '.join(str(path) for path in paths)
    loops = {data.closed_loop for data in records}
    if len(loops) > 1:
        raise ValueError(f'{where}: --merge fits records of one kind; some are closed-loop '
                         '(they record a reference), some open-loop')
    options = job.options
    _check_excited(where, records, options.structure)
    u = [data.u for data in records]
    y = [data.y for data in records]
    try:
        result, delay, orders = fit_auto(u if len(paths) > 1 else u[0],
                                         y if len(paths) > 1 else y[0], job.sample_time,
                                         options.structure, options.order, options.delay,
                                         criterion=options.criterion,
                                         feedback=loops.pop())
    except ValueError as error:
        raise ValueError(f'{where}: {error}') from error
    model = _model(job.name, load, supply, result)
    first_order = first_order_std = None
    if result.order == 1:
        b, a = first_order_coefficients(result.continuous)
        first_order = (units.plant_gain_si_to_paper(b), a)
        # b/(s + a) with the denominator monic: σ of b is the numerator's, σ of a the last
        first_order_std = (model.numerator_std[-1], model.denominator_std[-1])
    model_of = result.discrete_response      # what spa estimates: the sampled plant
    loop_of = response_of(model.system.times(Rational(*options.weight)), result.delay_s)
    checks = tuple(check_model(data.u, data.y, job.sample_time, model_of, loop_of,
                               data.reference) for data in records)
    return FittedBag(path=where, model=model, order=result.order, first_order=first_order,
                     paper=paper.TABLE_1.get((load, supply)), timing=records[0].timing,
                     first_order_std=first_order_std, result=result, delay=delay,
                     orders=tuple(orders), records=tuple(records), spectral=checks)


def _model(name: str, load: float, supply: float, result: FitResult) -> Model:
    """Return the models file's :class:`Model` of a fit, in cm/V."""
    to_paper = units.plant_gain_si_to_paper(1.0)
    numerator_std, denominator_std = continuous_std(result)
    n = result.order
    # the covariance of (a, b) with b in cm/V
    scale = np.r_[np.ones(n), np.full(n, to_paper)]
    covariance = result.covariance
    assert covariance is not None       # continuous_std above has refused a fit without one
    estimate = DiscreteEstimate(
        float(result.sample_time), tuple(float(v) for v in result.plant_denominator),
        tuple(float(to_paper * v) for v in result.b),
        tuple(tuple(float(v) for v in row) for row in covariance * np.outer(scale, scale)))
    return Model(name, load, supply, result.continuous.scaled(to_paper),
                 result.fit_percent, structure=result.structure,
                 numerator_std=tuple(float(v) for v in to_paper * numerator_std),
                 denominator_std=tuple(float(v) for v in denominator_std),
                 delay_samples=result.delay, delay_s=result.delay_s,
                 residuals=result.residuals.summary() if result.residuals else None,
                 records=result.records,
                 closed_loop=result.feedback, estimate=estimate, noise=_noise_model(result))


def _check_excited(where: str, records: Sequence[IdentificationData], structure: str) -> None:
    """Refuse closed-loop records whose reference is constant for all structures but BJ.

    Without an external excitation the noise alone drives the loop, the input is a filtered
    copy of it, and the direct method is consistent only when the noise model is
    parametrized apart from the plant (BJ); ARMAX's C/A and OE's lack of one bias the
    plant by several times its σ.
    """
    if structure == 'bj' or not all(data.closed_loop for data in records):
        return
    references = [data.reference[np.isfinite(data.reference)] for data in records
                  if data.reference is not None]
    if all(np.ptp(r) == 0.0 for r in references if r.size) or not any(r.size for r in references):
        raise ValueError(f'{where}: a closed-loop record whose reference is constant: only the '
                         'noise drives the loop, and the direct method is then consistent '
                         f'only with a noise model of its own: fit it with --structure bj '
                         f'(not {structure}), or record with a moving reference')


def _noise_model(result: FitResult) -> Optional[NoiseModel]:
    """Return the models file's ``noise`` of a fit: C (and D) with their σ; None without."""
    n = result.order
    if result.structure == 'armax':
        return NoiseModel(result.c, result.noise_std[:n])
    if result.structure == 'bj':
        return NoiseModel(result.c, result.noise_std[:n], result.d, result.noise_std[n:])
    return None


def spectral_summary(check: SpectralCheck) -> SpectralSummary:
    """Return a :class:`~pm_muscle_ident.core.spectral.SpectralCheck` as its file's entry.

    Its crossover, checked range, lags, the frequencies outside the band, and the curves of
    the estimate, its band and the model (magnitudes in cm/V, phases in degrees).
    """
    estimate = check.estimate
    if estimate is None:
        return SpectralSummary(check.crossover, None, reason=check.reason)
    low, high, phase_low, phase_high = estimate.band()
    to_cm = units.plant_gain_si_to_paper(1.0)

    def rounded(values: Any, scale: float = 1.0) -> tuple[float, ...]:
        return tuple(float(f'{scale * v:.6g}') for v in values)
    checked = None if check.checked is None else (float(check.checked[0]),
                                                  float(check.checked[1]))
    curves = SpectralCurves(
        estimate.lags, estimate.instrument, float(estimate.resolved_from),
        rounded(check.outside),
        int(np.sum((estimate.omega >= checked[0]) & (estimate.omega <= checked[1])))
        if checked is not None else 0,
        rounded(estimate.omega), rounded(np.abs(estimate.response), to_cm),
        rounded(low, to_cm), rounded(high, to_cm),
        rounded(np.degrees(np.unwrap(np.angle(estimate.response)))),
        rounded(phase_low), rounded(phase_high), rounded(np.abs(check.model), to_cm),
        rounded(np.degrees(np.unwrap(np.angle(check.model)))))
    return SpectralSummary(None if check.crossover is None else float(check.crossover),
                           checked, curves)
