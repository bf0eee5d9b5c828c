"""The offline steps of the paper, as functions: fit bags, gap table, loop-shaping design.

``pm-muscle fit``, ``gap`` and ``design`` print what these return, and ``pm-muscle reproduce``
chains them; no ROS import.
"""

import dataclasses
import math
import os
import pathlib

import control
import numpy as np

from pm_muscle_control.core.robust import (gapmetric, ncfmargin, ncfsyn, reduce_controller,
                                           select_nominal)
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.core.region import response_of, worst_nu_gap
from pm_muscle_ident.core.selection import fit_auto
from pm_muscle_ident.core.spectral import check_model
from pm_muscle_ident.core.uncertainty import continuous_std
from pm_muscle_ident.files.models_file import Model
from pm_muscle_ident.files.records import bag_condition, identification_data
from pm_muscle_sim.model import paper, units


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
    first_order: tuple
    paper: tuple
    timing: object = None
    first_order_std: tuple = None
    result: object = None
    delay: object = None
    orders: tuple = ()
    records: tuple = ()
    spectral: tuple = ()


def model_names(paths):
    """Return a distinct model name for each bag path: its folder's name, or more of its path.

    Two bags of the same name in different folders (``rig1/bag``, ``rig2/bag``) are named by
    as many trailing parts of their paths as tell them apart (``rig1_bag``, ``rig2_bag``).
    Raises ValueError for the same bag given twice, by another name or through a link (one
    record merged with itself would halve its σ by √2).
    """
    seen = {}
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
    order: object = 1
    delay: object = 1
    criterion: str = 'aic'
    weight: tuple = paper.W1


def fit_bags(paths, options=FitOptions(), sample_time=0.01, load_kg=None, supply_bar=None,
             pool=None, merge=False, **selection):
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
        return [_fit_records(paths, f'{names[0]}_merged{len(paths)}', options, sample_time,
                             load_kg, supply_bar, selection)]
    jobs = [(path, name, options, sample_time, load_kg, supply_bar, selection)
            for path, name in zip(paths, names)]
    return list(pool.map(_fit_bag, jobs) if pool is not None else map(_fit_bag, jobs))


def _fit_bag(job):
    path, name, options, sample_time, load_kg, supply_bar, selection = job
    return _fit_records([path], name, options, sample_time, load_kg, supply_bar, selection)


def _fit_records(paths, name, options, sample_time, load_kg, supply_bar, selection):
    records = [identification_data(path, sample_time, **selection) for path in paths]
    conditions = [bag_condition(path, data.condition, load_kg, supply_bar)
                  for path, data in zip(paths, records)]
    if len(set(conditions)) > 1:
        listing = ', '.join(f'{path} {load:g} kg {supply:g} bar'
                            for path, (load, supply) in zip(paths, conditions))
        raise ValueError(f'--merge fits the records of one condition; these differ: {listing}')
    load, supply = conditions[0]
    where = paths[0] if len(paths) == 1 else ' + '.join(str(path) for path in paths)
    u = [data.u for data in records]
    y = [data.y for data in records]
    loops = {data.closed_loop for data in records}
    if len(loops) > 1:
        raise ValueError(f'{where}: --merge fits records of one kind; some are closed-loop '
                         '(they record a reference), some open-loop')
    _check_excited(where, records, options.structure)
    try:
        result, delay, orders = fit_auto(u if len(paths) > 1 else u[0],
                                         y if len(paths) > 1 else y[0], sample_time,
                                         options.structure, options.order, options.delay,
                                         criterion=options.criterion,
                                         feedback=loops.pop())
    except ValueError as error:
        raise ValueError(f'{where}: {error}') from error
    to_paper = units.plant_gain_si_to_paper(1.0)
    numerator_std, denominator_std = continuous_std(result)
    n = result.order
    # the covariance of (a, b) with b in cm/V
    scale = np.r_[np.ones(n), np.full(n, to_paper)]
    estimate = {'sample_time_s': float(sample_time),
                'denominator': tuple(float(v) for v in result.plant_denominator),
                'numerator': tuple(float(to_paper * v) for v in result.b),
                'covariance': tuple(tuple(float(v) for v in row)
                                    for row in result.covariance * np.outer(scale, scale))}
    model = Model(name, load, supply, control.tf(to_paper * result.continuous),
                  result.fit_percent, structure=result.structure,
                  numerator_std=tuple(float(v) for v in to_paper * numerator_std),
                  denominator_std=tuple(float(v) for v in denominator_std),
                  delay_samples=result.delay, delay_s=result.delay_s,
                  residuals=result.residuals.summary(), records=result.records,
                  closed_loop=result.feedback, estimate=estimate, noise=_noise_model(result))
    first_order = first_order_std = None
    if result.order == 1:
        b, a = first_order_coefficients(result.continuous)
        first_order = (units.plant_gain_si_to_paper(b), a)
        # b/(s + a) with the denominator monic: σ of b is the numerator's, σ of a the last
        first_order_std = (model.numerator_std[-1], model.denominator_std[-1])
    model_of = result.discrete_response      # what spa estimates: the sampled plant
    loop_of = response_of(to_paper * result.continuous * control.tf(*options.weight),
                          result.delay_s)
    checks = tuple(check_model(data.u, data.y, sample_time, model_of, loop_of, data.reference)
                   for data in records)
    return FittedBag(str(where), model, result.order, first_order,
                     paper.TABLE_1.get((load, supply)), records[0].timing, first_order_std,
                     result, delay, orders, tuple(records), checks)


def _check_excited(where, records, structure):
    """Refuse closed-loop records whose reference is constant for all structures but BJ.

    Without an external excitation the noise alone drives the loop, the input is a filtered
    copy of it, and the direct method is consistent only when the noise model is
    parametrized apart from the plant (BJ); ARMAX's C/A and OE's lack of one bias the
    plant by several times its σ.
    """
    if structure == 'bj' or not all(data.closed_loop for data in records):
        return
    references = [data.reference[np.isfinite(data.reference)] for data in records]
    if all(np.ptp(r) == 0.0 for r in references if r.size) or not any(r.size for r in references):
        raise ValueError(f'{where}: a closed-loop record whose reference is constant: only the '
                         'noise drives the loop, and the direct method is then consistent '
                         f'only with a noise model of its own: fit it with --structure bj '
                         f'(not {structure}), or record with a moving reference')


def _noise_model(result):
    """Return the models file's ``noise`` of a fit: C (and D) with their σ; None without."""
    n = result.order
    if result.structure == 'armax':
        return {'c': result.c, 'c_std': result.noise_std[:n]}
    if result.structure == 'bj':
        return {'c': result.c, 'c_std': result.noise_std[:n], 'd': result.d,
                'd_std': result.noise_std[n:]}
    return None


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
    shaped_gap: float
    margin: float
    inside: bool
    worst_shaped_gap: float = math.nan
    worst_margin: float = math.nan
    worst_inside: bool = None


@dataclasses.dataclass(frozen=True)
class Design:
    """A loop-shaping design on a nominal plant (positive feedback, u = K·y)."""

    nominal: int
    nominal_worst_gap: float
    weight: control.TransferFunction
    controller: control.StateSpace
    reduced: control.StateSpace
    gamma: float
    b_max: float
    margins: dict
    checks: tuple

    @property
    def robust(self):
        """Whether every plant lies inside the robustness ball with a stable loop."""
        return all(check.inside for check in self.checks)

    @property
    def robust_to_data(self):
        """Whether every plant the data allow (each 99 % region) lies inside: None if unknown."""
        verdicts = [check.worst_inside for check in self.checks]
        return None if None in verdicts else all(verdicts)


def loop_shaping_design(models, weight, nominal=None, order=None, tol=1e-3):
    """Design the Glover–McFarlane controller for ``models`` with the weight W1 ``weight``.

    ``nominal`` is the index of the nominal plant (default: eq. 11, the min–max gap);
    ``order`` the reduced controller's (default: the unstable part and the stable states with
    Hankel singular values of at least 1 % of the largest).
    """
    systems = [m.rational for m in models]
    worst = float('nan')
    if nominal is None:
        if len(systems) < 2:
            nominal = 0
        else:
            nominal, worst, _ = select_nominal(systems, tol=1e-3)
    plant = systems[nominal]
    K, _, gamma, info = ncfsyn(plant, weight, tol=tol)
    full_margin, _ = ncfmargin(plant, K, +1)
    if order is None:
        # Keep the kept poles and the stable states whose Hankel singular values reach 1 % of
        # the largest: the rest hardly carry any of the controller's input-output energy.
        _, details = reduce_controller(K, K.nstates)
        largest = max(details.hsv, default=0.0)
        order = details.unstable_order + sum(h >= 0.01 * largest for h in details.hsv)
    reduced, _ = reduce_controller(K, order, plant=plant, sign=+1)
    radius = 1.0 / gamma
    checks = []
    for model in models:
        plain, _ = gapmetric(model.rational, plant)
        shaped, _ = gapmetric(control.minreal(model.rational * weight, verbose=False), info.Gs)
        margin, _ = ncfmargin(model.rational, reduced, +1)
        region = _worst_case(model, models[nominal], weight, reduced, radius)
        checks.append(PlantCheck(model.name, float(plain), float(shaped), float(margin),
                                 inside_ball(shaped, radius, margin), *region))
    margins = {'b_max': float(info.emax), 'gamma': float(gamma),
               'margin_full': float(full_margin),
               'margin_reduced': float(ncfmargin(plant, reduced, +1)[0])}
    return Design(nominal, float(worst), weight, K, reduced, float(gamma), float(info.emax),
                  margins, tuple(checks))


def inside_ball(shaped_gap, radius, margin):
    """Whether a plant is covered: its shaped gap strictly inside 1/γ, its loop stable.

    A plant on the ball's boundary is not covered (the guarantee of b > δ is strict), nor
    is one with a margin of 0 (a loop on its stability boundary).
    """
    return bool(shaped_gap < radius and margin > 0.0)


def _worst_case(model, nominal, weight, reduced, radius):
    """Return (worst shaped ν-gap, margin there, inside) of a model's region, or NaN, None."""
    estimate = model.region_estimate
    if estimate is None:
        return math.nan, math.nan, None
    worst = worst_nu_gap(estimate, response_of(nominal.system, nominal.delay_s),
                         response_of(weight), count=64)
    if worst.unstable:
        return 1.0, -1.0, False
    num, den = estimate.continuous(worst.theta)
    plant = dataclasses.replace(model, system=control.tf(num, den)).rational
    margin, _ = ncfmargin(plant, reduced, +1)
    return worst.gap, float(margin), inside_ball(worst.gap, radius, margin)


def error_driven_controller(spec: str):
    """Return the law ``spec`` names (``hinf``, ``pid`` or a controller file) in V/cm.

    Error-driven (u = C·(r − y): negative feedback) and continuous, as the models of a models
    file in cm/V take it; None for a discrete controller file.  Raises ValueError (a
    ControllerFileError) for a bad file.
    """
    from pm_muscle_control.core.laws import paper_hinf_controller, paper_pid_transfer_function
    from pm_muscle_control.files.controller_file import read_controller_file
    if spec == 'pid':
        return paper_pid_transfer_function()
    if spec == 'hinf':
        controller = paper_hinf_controller()
    else:
        (numerator, denominator, dt), _ = read_controller_file(spec)
        if dt:
            return None
        controller = control.tf(numerator, denominator)
    return controller * units.M_PER_CM       # V/m to V/cm


def spectral_summary(check):
    """Return a :class:`~pm_muscle_ident.core.spectral.SpectralCheck` as YAML-ready data.

    Its crossover, checked range, lags, the frequencies outside the band, and the curves of
    the estimate, its band and the model (magnitudes in cm/V, phases in degrees).
    """
    estimate = check.estimate
    if estimate is None:
        return {'crossover_rad_s': check.crossover, 'checked_rad_s': None, 'reason': check.reason}
    low, high, phase_low, phase_high = estimate.band()
    to_cm = units.plant_gain_si_to_paper(1.0)

    def rounded(values, scale=1.0):
        return [float(f'{scale * v:.6g}') for v in values]
    return {'crossover_rad_s': None if check.crossover is None else float(check.crossover),
            'checked_rad_s': None if check.checked is None else [float(v)
                                                                 for v in check.checked],
            'lags': estimate.lags, 'instrument': estimate.instrument,
            'resolved_from_rad_s': float(estimate.resolved_from),
            'outside_rad_s': rounded(check.outside),
            'checked_points': int(np.sum((estimate.omega >= check.checked[0])
                                         & (estimate.omega <= check.checked[1])))
            if check.checked is not None else 0,
            'omega': rounded(estimate.omega),
            'magnitude': rounded(np.abs(estimate.response), to_cm),
            'magnitude_low': rounded(low, to_cm), 'magnitude_high': rounded(high, to_cm),
            'phase_deg': rounded(np.degrees(np.unwrap(np.angle(estimate.response)))),
            'phase_low_deg': rounded(phase_low), 'phase_high_deg': rounded(phase_high),
            'model_magnitude': rounded(np.abs(check.model), to_cm),
            'model_phase_deg': rounded(np.degrees(np.unwrap(np.angle(check.model))))}
