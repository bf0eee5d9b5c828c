"""The offline steps of the paper, as functions: fit bags, gap table, loop-shaping design.

``pm-muscle fit``, ``gap`` and ``design`` print what these return, and ``pm-muscle reproduce``
chains them; no ROS import.
"""

import dataclasses
import os
import pathlib

import control

from pm_muscle_control.core.robust import (gapmetric, ncfmargin, ncfsyn, reduce_controller,
                                           select_nominal)
from pm_muscle_ident.core.fit import first_order_coefficients
from pm_muscle_ident.core.selection import fit_auto
from pm_muscle_ident.core.uncertainty import continuous_std
from pm_muscle_ident.files.models_file import LOAD_RANGE_KG, Model, SUPPLY_RANGE_BAR
from pm_muscle_ident.files.records import identification_data
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.model.checks import check_number


@dataclasses.dataclass(frozen=True)
class FittedBag:
    """The fit of one bag.

    The model (in cm/V) and its fit; for order 1 its (b, a) and their standard deviations,
    and the paper's (b, a) at the same condition if Table 1 has it; how the record was
    aligned on its grid (:class:`~pm_muscle_ident.files.records.Timing`); the fit itself
    (:class:`~pm_muscle_ident.core.fit.FitResult`, in SI), the delay search
    (:class:`~pm_muscle_ident.core.selection.DelayEstimate`, None for a given delay) and
    the order search (:class:`~pm_muscle_ident.core.selection.OrderCandidate`, empty for a
    given order).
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


def bag_condition(path, condition, load_kg=None, supply_bar=None):
    """Return (load kg, supply bar) of a bag: given, else its recorded condition.

    Raises ValueError naming the bag if neither says, or if the recorded one is not a number
    in the range ``--load-kg`` and ``--supply-bar`` take, so that a models file never holds
    a condition that ``gap`` and ``design`` refuse.
    """
    load = condition.get('load_kg') if load_kg is None else load_kg
    supply = condition.get('supply_pressure_bar') if supply_bar is None else supply_bar
    if load is None or supply is None:
        raise ValueError(f'{path}: the bag records no operating condition; give it with '
                         '--load-kg and --supply-bar')
    checked = []
    for what, value, (low, high) in (('load_kg', load, LOAD_RANGE_KG),
                                     ('supply_pressure_bar', supply, SUPPLY_RANGE_BAR)):
        checked.append(check_number(f"{path}: the bag's condition {what}", value, low, high,
                                    error=ValueError))
    return tuple(checked)


def model_names(paths):
    """Return a distinct model name for each bag path: its folder's name, or more of its path.

    Two bags of the same name in different folders (``rig1/bag``, ``rig2/bag``) are named by
    as many trailing parts of their paths as tell them apart (``rig1_bag``, ``rig2_bag``).
    Raises ValueError for the same bag given twice.
    """
    parts = [pathlib.Path(os.path.abspath(str(path))).parts for path in paths]
    if len(set(parts)) != len(parts):
        twice = next(p for p in paths if parts.count(pathlib.Path(os.path.abspath(
            str(p))).parts) > 1)
        raise ValueError(f'{twice}: the same bag twice')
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
    an order search.
    """

    structure: str = 'armax'
    order: object = 1
    delay: object = 1
    criterion: str = 'aic'


def fit_bags(paths, options=FitOptions(), sample_time=0.01, load_kg=None, supply_bar=None,
             pool=None, **selection):
    """Fit a model to each bag as ``options`` say; return a :class:`FittedBag` per bag.

    ``load_kg`` and ``supply_bar`` give the condition of bags that record none (or override
    it); ``selection`` (``command_topic``, ``measurement_topic``, ``joint``, ``time``) goes to
    :func:`~pm_muscle_ident.files.records.identification_data`; ``pool`` (a
    ``multiprocessing`` pool) reads and fits the bags in parallel.  Raises
    :class:`~pm_muscle_ident.files.bags.BagError` or a ValueError naming the bag.
    """
    jobs = [(path, name, options, sample_time, load_kg, supply_bar, selection)
            for path, name in zip(paths, model_names(paths))]
    return list(pool.map(_fit_bag, jobs) if pool is not None else map(_fit_bag, jobs))


def _fit_bag(job):
    path, name, options, sample_time, load_kg, supply_bar, selection = job
    data = identification_data(path, sample_time, **selection)
    load, supply = bag_condition(path, data.condition, load_kg, supply_bar)
    try:
        result, delay, orders = fit_auto(data.u, data.y, sample_time, options.structure,
                                         options.order, options.delay,
                                         criterion=options.criterion)
    except ValueError as error:
        raise ValueError(f'{path}: {error}') from error
    to_paper = units.plant_gain_si_to_paper(1.0)
    numerator_std, denominator_std = continuous_std(result)
    model = Model(name, load, supply, control.tf(to_paper * result.continuous),
                  result.fit_percent, structure=result.structure,
                  numerator_std=tuple(float(v) for v in to_paper * numerator_std),
                  denominator_std=tuple(float(v) for v in denominator_std),
                  delay_samples=result.delay, delay_s=result.delay_s,
                  residuals=result.residuals.summary())
    first_order = first_order_std = None
    if result.order == 1:
        b, a = first_order_coefficients(result.continuous)
        first_order = (units.plant_gain_si_to_paper(b), a)
        # b/(s + a) with the denominator monic: σ of b is the numerator's, σ of a the last
        first_order_std = (model.numerator_std[-1], model.denominator_std[-1])
    return FittedBag(str(path), model, result.order, first_order,
                     paper.TABLE_1.get((load, supply)), data.timing, first_order_std,
                     result, delay, orders)


@dataclasses.dataclass(frozen=True)
class PlantCheck:
    """Robustness of the design for one plant: gaps to the nominal, and the reduced loop."""

    name: str
    gap: float
    shaped_gap: float
    margin: float
    inside: bool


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
        checks.append(PlantCheck(model.name, float(plain), float(shaped), float(margin),
                                 bool(shaped < radius and margin > 0.0)))
    margins = {'b_max': float(info.emax), 'gamma': float(gamma),
               'margin_full': float(full_margin),
               'margin_reduced': float(ncfmargin(plant, reduced, +1)[0])}
    return Design(nominal, float(worst), weight, K, reduced, float(gamma), float(info.emax),
                  margins, tuple(checks))
