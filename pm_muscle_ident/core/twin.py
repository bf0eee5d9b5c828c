"""The twin of a rig: what it is made of, its records and its replays (no ROS).

A twin is a :class:`~pm_muscle_sim.model.plant.Rig` whose physical parameters were fitted to
recorded records (:mod:`~pm_muscle_ident.core.twin_fit`, MATLAB's ``nlgreyest`` on the
simulator's own model).  Here: the parameters a twin can fit (:data:`PARAMETERS`: the rig's
effects, the valve's, and three gains on the muscle's force, stiffness and damping, eqs. 2-4
scaled) with their scales and bounds; a record (:class:`TwinRecord`) and its replay on the
plant core (:func:`simulate`, the C steps) from its recorded valve command and from an
initial state read off its first samples (:func:`initial_state`); the simulation errors a
fit minimizes over each record's first :data:`ESTIMATION_FRACTION`; and what a fit gives
(:class:`TwinFit`, :class:`ParameterEstimate`) and takes (:class:`TwinOptions`).
"""

from __future__ import annotations

import dataclasses
import math
import typing

import numpy as np
import scipy.optimize

from pm_muscle_sim.model import effects as effects_model, muscle as muscle_model, units
from pm_muscle_sim.model import valve as valve_model
from pm_muscle_sim.model.plant import MusclePlant, PlantParameters, PlantState, Rig

ESTIMATION_FRACTION = 0.7
"""The share of each record the fit uses; the rest is held out."""
LOG, LINEAR = 'log', 'linear'
EFFECTS, VALVE, MUSCLE = 'effects', 'valve', 'muscle'
INVALID_ERROR_M = 0.1
"""The simulation error [m] of every sample for parameters the plant cannot run."""
MIN_EXCITATION_V = 0.5
"""A record whose command spans less than this [V] has no excitation to fit to."""


@dataclasses.dataclass(frozen=True)
class TwinParameter:
    """One fitted quantity: where it lives, its unit, its search scale and its bounds.

    ``group`` is :data:`EFFECTS`, :data:`VALVE` or :data:`MUSCLE` (a gain on the base
    muscle's coefficients); ``scale`` :data:`LOG` or :data:`LINEAR` (the value over
    ``typical``); ``bounds`` absolute, or relative to the base value (``relative``).
    """

    name: str
    group: str
    unit: str
    scale: str
    bounds: tuple[float, float]
    relative: bool = False
    typical: float = 1.0
    description: str = ''

    @property
    def is_effect(self) -> bool:
        """Whether it sizes one of the rig's effects, which its zero switches off."""
        return self.group == EFFECTS and self.scale == LINEAR


_R = effects_model.REALISTIC
PARAMETERS: dict[str, TwinParameter] = {p.name: p for p in (
    TwinParameter('friction_force', EFFECTS, 'N', LINEAR, (0.0, 100.0), typical=_R.friction_force,
                  description='braid friction breakaway at atmosphere'),
    TwinParameter('friction_per_pressure', EFFECTS, 'N/Pa', LINEAR, (0.0, 3e-4),
                  typical=_R.friction_per_pressure, description='its growth with pressure'),
    TwinParameter('friction_presliding', EFFECTS, 'm', LOG, (1e-5, 5e-3),
                  description='pre-sliding displacement'),
    TwinParameter('friction_sliding_ratio', EFFECTS, '-', LOG, (0.02, 1.0),
                  description='sliding over breakaway friction'),
    TwinParameter('valve_dead_band', EFFECTS, 'Pa', LINEAR, (0.0, 5e4),
                  typical=_R.valve_dead_band, description='valve dead band'),
    TwinParameter('valve_hysteresis', EFFECTS, 'V', LINEAR, (0.0, 1.0),
                  typical=_R.valve_hysteresis, description='valve hysteresis (play)'),
    TwinParameter('supply_droop', EFFECTS, 'Pa', LINEAR, (0.0, 1e5), typical=_R.supply_droop,
                  description='supply droop at full fill flow'),
    TwinParameter('transport_delay', EFFECTS, 's', LINEAR, (0.0, 0.05),
                  typical=_R.transport_delay, description='command transport delay'),
    TwinParameter('proportional_band', VALVE, 'Pa', LOG, (0.1, 10.0), relative=True,
                  description="valve's proportional band"),
    TwinParameter('fill_conductance', VALVE, 'm³/(s·Pa)', LOG, (0.1, 10.0), relative=True,
                  description='fill orifice conductance'),
    TwinParameter('exhaust_conductance', VALVE, 'm³/(s·Pa)', LOG, (0.1, 10.0), relative=True,
                  description='exhaust orifice conductance'),
    TwinParameter('characteristic_exponent', VALVE, '-', LOG, (1.0, 4.0),
                  description='valve characteristic exponent'),
    TwinParameter('dead_volume', VALVE, 'm³', LOG, (0.1, 10.0), relative=True,
                  description='air volume at zero contraction'),
    TwinParameter('volume_per_contraction', VALVE, 'm³/m', LOG, (0.1, 10.0), relative=True,
                  description='volume growth per contraction'),
    TwinParameter('force_gain', MUSCLE, '-', LOG, (0.5, 2.0),
                  description="gain on the muscle's force Fc (eq. 2)"),
    TwinParameter('stiffness_gain', MUSCLE, '-', LOG, (0.5, 2.0),
                  description="gain on the muscle's stiffness K (eq. 3)"),
    TwinParameter('damping_gain', MUSCLE, '-', LOG, (0.2, 5.0),
                  description="gain on the muscle's damping B (eq. 4)"),
)}
"""Every parameter a twin can fit, by name."""

DEFAULT_FREE: tuple[str, ...] = (
    'friction_force', 'friction_per_pressure', 'friction_presliding', 'friction_sliding_ratio',
    'valve_dead_band', 'valve_hysteresis', 'supply_droop', 'transport_delay',
    'proportional_band', 'fill_conductance', 'exhaust_conductance',
    'force_gain', 'stiffness_gain', 'damping_gain')
"""The parameters a twin fits unless told otherwise."""


def base_value(rig: Rig, name: str) -> float:
    """Return the value of parameter ``name`` in ``rig`` (a gain is 1 on its own muscle)."""
    spec = _spec(name)
    if spec.group == MUSCLE:
        return 1.0
    return float(getattr(rig.effects if spec.group == EFFECTS else rig.valve, name))


def value_bounds(rig: Rig, name: str) -> tuple[float, float]:
    """Return the (low, high) a parameter is searched within, inside the model's range."""
    spec = _spec(name)
    low, high = spec.bounds
    if spec.relative:
        value = base_value(rig, name)
        low, high = low * value, high * value
    if spec.group != MUSCLE:
        ranges = effects_model.RANGES if spec.group == EFFECTS else valve_model.RANGES
        low, high = max(low, ranges[name][0]), min(high, ranges[name][1])
    return float(low), float(high)


def _spec(name: str) -> TwinParameter:
    if name not in PARAMETERS:
        raise ValueError(f'unknown twin parameter {name!r}: one of {", ".join(PARAMETERS)}')
    return PARAMETERS[name]


def rig_with(base: Rig, values: typing.Mapping[str, float]) -> Rig:
    """Return ``base`` with the parameters of ``values`` set (gains scale its muscle).

    Raises ValueError (from the model's checks) for values the model refuses.
    """
    groups: dict[str, dict[str, typing.Any]] = {EFFECTS: {}, VALVE: {}, MUSCLE: {}}
    for name, value in values.items():
        groups[_spec(name).group][name] = float(value)
    gains = groups[MUSCLE]
    muscle = base.muscle
    if gains:
        muscle = muscle.scaled(gains.get('force_gain', 1.0), gains.get('stiffness_gain', 1.0),
                               gains.get('damping_gain', 1.0))
    return Rig(valve=dataclasses.replace(base.valve, **groups[VALVE]),
               effects=dataclasses.replace(base.effects, **groups[EFFECTS]), muscle=muscle)


@dataclasses.dataclass(frozen=True)
class TwinRecord:
    """One record to fit or to check a twin on: u [V] held from sample k to k + 1, y [m] at k.

    ``load_kg`` and ``supply_pressure`` [Pa gauge] are its condition, ``sample_time`` [s] its
    period; ``name`` says which record it is in messages.
    """

    name: str
    u: np.ndarray
    y: np.ndarray
    load_kg: float
    supply_pressure: float
    sample_time: float

    def __post_init__(self) -> None:
        """Refuse records that cannot be replayed or that nothing excites."""
        u, y = np.asarray(self.u, dtype=float), np.asarray(self.y, dtype=float)
        if u.ndim != 1 or u.shape != y.shape or u.size < 20:
            raise ValueError(f'{self.name}: u and y must be 1-D, of one length, at least 20 '
                             f'samples (got {u.shape} and {y.shape})')
        if not (np.all(np.isfinite(u)) and np.all(np.isfinite(y))):
            raise ValueError(f'{self.name}: NaN or infinite samples')
        if float(np.ptp(u)) < MIN_EXCITATION_V:
            raise ValueError(f'{self.name}: no excitation: its valve command spans '
                             f'{np.ptp(u):.3g} V (at least {MIN_EXCITATION_V:g} V is needed to '
                             'fit a twin to it)')
        if not (self.sample_time > 0.0 and math.isfinite(self.sample_time)):
            raise ValueError(f'{self.name}: the sample time must be positive')
        object.__setattr__(self, 'u', u)
        object.__setattr__(self, 'y', y)

    @property
    def estimation_samples(self) -> int:
        """Samples of the record's first part, the one a fit uses."""
        return int(round(self.u.size * ESTIMATION_FRACTION))

    def plant_parameters(self, rig: Rig) -> PlantParameters:
        """Return ``rig`` at this record's condition."""
        return rig.at(self.load_kg, self.supply_pressure)


def initial_state(record: TwinRecord, params: PlantParameters) -> PlantState:
    """Return the plant state at a record's first sample, from its first samples.

    The contraction is the mean of the first three measurements and the muscle at rest.  Off
    the end stop, the pressure is the one that holds that contraction statically under the
    load, and the valve held the first command before the record.  On the end stop (under a
    tenth of a millimetre) the pressure is unseen: it is the setpoint of the record's lowest
    command, the level a recording settles at before it starts (the recorder's PRBS low
    level, a vented muscle before a closed-loop run), at most the pressure that lifts the
    load; the valve held that command.  Friction starts relaxed.
    """
    contraction = max(0.0, float(np.mean(record.y[:3])))
    on_stop = contraction < 1e-4
    command = float(np.min(record.u) if on_stop else record.u[0])
    weight = params.load_kg * units.STANDARD_GRAVITY
    supply = params.supply_pressure
    setpoint = valve_model.pressure_setpoint(command, supply, params.valve)
    coefficients = params.muscle

    def held(pressure: float) -> float:
        return muscle_model.static_contraction(pressure, params.load_kg,
                                               coefficients) - contraction

    if on_stop:
        pressure = setpoint
        if muscle_model.contractile_force(supply, coefficients) > weight:
            lift = scipy.optimize.brentq(
                lambda p: muscle_model.contractile_force(p, coefficients) - weight, 0.0, supply)
            pressure = min(setpoint, lift)
    elif held(supply) <= 0.0:       # more than the supply can hold: the supply's pressure
        pressure = supply
    else:                           # held(0) = −contraction < 0: a root between
        pressure = float(scipy.optimize.brentq(held, 0.0, supply))
    return PlantState(contraction=contraction, pressure=float(pressure), valve_command=command,
                      valve_input=command)


def simulate(rig: Rig, record: TwinRecord, samples: int | None = None) -> np.ndarray:
    """Return the twin's contraction [m] at each of the record's first ``samples`` samples.

    The plant starts at :func:`initial_state` and is driven by the recorded commands.
    Raises ValueError for a rig the plant cannot integrate.
    """
    count = record.u.size if samples is None else samples
    params = record.plant_parameters(rig)
    plant = MusclePlant(params, state=initial_state(record, params))
    out = np.empty(count)
    ts = record.sample_time
    for k in range(count):
        out[k] = plant.state.contraction
        plant.advance(float(record.u[k]), ts)
    return out


@dataclasses.dataclass(frozen=True)
class ParameterEstimate:
    """One parameter of a twin: its base value, its estimate, σ and 99 % interval.

    ``status`` is ``free`` (fitted and identifiable), ``fixed`` (held by the user),
    ``not identifiable`` (fitted, then held: at 0 for an effect whose interval includes 0,
    else at its base value) or
    ``base`` (not fitted).  ``sigma``, ``low``, ``high`` are those of the last fit that freed
    it (NaN if none): for a ``not identifiable`` one, the interval that made it so.
    """

    name: str
    unit: str
    base: float
    value: float
    sigma: float
    low: float
    high: float
    status: str
    reason: str = ''

    @property
    def identifiable(self) -> bool:
        """Whether the records determine it (it was fitted and kept)."""
        return self.status == 'free'

    def to_document(self) -> dict[str, typing.Any]:
        """Return it as a mapping of plain numbers and text."""
        return {'name': self.name, 'unit': self.unit, 'base': self.base, 'value': self.value,
                'sigma': _finite_or_none(self.sigma), 'low': _finite_or_none(self.low),
                'high': _finite_or_none(self.high), 'status': self.status,
                'reason': self.reason}

    @classmethod
    def from_document(cls, document: typing.Mapping[str, typing.Any]) -> ParameterEstimate:
        """Return the estimate of a mapping as :meth:`to_document` makes it."""
        return cls(name=str(document['name']), unit=str(document['unit']),
                   base=float(document['base']), value=float(document['value']),
                   sigma=_nan_if_none(document['sigma']), low=_nan_if_none(document['low']),
                   high=_nan_if_none(document['high']), status=str(document['status']),
                   reason=str(document.get('reason', '')))


def _finite_or_none(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def _nan_if_none(value: typing.Any) -> float:
    return math.nan if value is None else float(value)


@dataclasses.dataclass(frozen=True)
class TwinFit:
    """A fitted twin: the rig, every parameter's estimate, and how the fit went.

    ``correlation`` is the correlation matrix of the ``free`` parameters in
    ``correlation_names`` (scaled coordinates); ``rms_error`` the RMS simulation error over
    the estimation samples [m]; ``rounds`` how many fits the identifiability check took;
    ``evaluations`` the record replays the whole search took.
    """

    rig: Rig
    parameters: tuple[ParameterEstimate, ...]
    correlation_names: tuple[str, ...]
    correlation: np.ndarray
    rms_error: float
    samples: int
    rounds: int
    starts: int
    evaluations: int
    seconds: float

    def estimate(self, name: str) -> ParameterEstimate:
        """Return the estimate of parameter ``name``."""
        for estimate in self.parameters:
            if estimate.name == name:
                return estimate
        raise KeyError(name)

    def to_document(self) -> dict[str, typing.Any]:
        """Return it as a mapping of plain numbers, lists and text."""
        return {
            'rig': {group: dataclasses.asdict(getattr(self.rig, group))
                    for group in (VALVE, EFFECTS, MUSCLE)},
            'parameters': [p.to_document() for p in self.parameters],
            'correlation_names': list(self.correlation_names),
            'correlation': [[_finite_or_none(float(v)) for v in row]
                            for row in np.asarray(self.correlation)],
            'rms_error_m': self.rms_error, 'samples': self.samples, 'rounds': self.rounds,
            'starts': self.starts, 'evaluations': self.evaluations, 'seconds': self.seconds}

    @classmethod
    def from_document(cls, document: typing.Mapping[str, typing.Any]) -> TwinFit:
        """Return the fit of a mapping as :meth:`to_document` makes it."""
        rig = document['rig']
        return cls(
            rig=Rig(valve=valve_model.ValveParameters(**rig[VALVE]),
                    effects=effects_model.RigEffects(**rig[EFFECTS]),
                    muscle=muscle_model.MuscleCoefficients(**rig[MUSCLE])),
            parameters=tuple(ParameterEstimate.from_document(p)
                             for p in document['parameters']),
            correlation_names=tuple(document['correlation_names']),
            correlation=np.array([[_nan_if_none(v) for v in row]
                                  for row in document['correlation']], dtype=float),
            rms_error=float(document['rms_error_m']), samples=int(document['samples']),
            rounds=int(document['rounds']), starts=int(document['starts']),
            evaluations=int(document['evaluations']), seconds=float(document['seconds']))

    @property
    def dropped(self) -> tuple[str, ...]:
        """The parameters found not identifiable, held as the module says."""
        return tuple(p.name for p in self.parameters if p.status == 'not identifiable')


@dataclasses.dataclass(frozen=True)
class TwinOptions:
    """What a twin fit frees, fixes and bounds, and how hard it searches.

    ``free`` names the fitted parameters; ``fixed`` holds others at values; ``bounds``
    narrows a free one's search (low, high), which must hold its start; ``starts`` is the
    number of starts of the first search (the base rig's first, the others drawn with
    ``seed``), to which the friction's valley adds three (:func:`_friction_valley`);
    ``max_iterations`` bounds each start's iterations (a start that reaches it did not
    converge).
    """

    free: tuple[str, ...] = DEFAULT_FREE
    fixed: typing.Mapping[str, float] = dataclasses.field(default_factory=dict)
    bounds: typing.Mapping[str, tuple[float, float]] = dataclasses.field(default_factory=dict)
    starts: int = 1
    max_iterations: int = 40
    seed: int = 0

    def __post_init__(self) -> None:
        """Refuse unknown names, a name both free and fixed, and bad counts."""
        for name in (*self.free, *self.fixed, *self.bounds):
            _spec(name)
        if len(set(self.free)) != len(self.free):
            raise ValueError('a parameter is freed twice')
        both = sorted(set(self.free) & set(self.fixed))
        if both:
            raise ValueError(f'{", ".join(both)}: both free and fixed')
        loose = sorted(set(self.bounds) - set(self.free))
        if loose:
            raise ValueError(f'bounds for {", ".join(loose)}, which the fit does not free')
        if not (isinstance(self.starts, int) and 1 <= self.starts <= 50):
            raise ValueError(f'starts must be an integer in [1, 50], got {self.starts!r}')
        if not (isinstance(self.max_iterations, int) and 1 <= self.max_iterations <= 10000):
            raise ValueError('max_iterations must be an integer in [1, 10000], got '
                             f'{self.max_iterations!r}')


def simulation_errors(rig: Rig | None, record: TwinRecord, samples: int) -> np.ndarray:
    """Return the simulated less the measured contraction [m] at samples 1 … ``samples`` − 1.

    Parameters the plant refuses (or None) give :data:`INVALID_ERROR_M` at every sample.
    """
    try:
        if rig is None:
            raise ValueError('parameters the model refuses')
        simulated = simulate(rig, record, samples)
    except (ValueError, ArithmeticError):
        return np.full(samples - 1, INVALID_ERROR_M)
    errors: np.ndarray = simulated[1:] - record.y[1:samples]
    if not np.all(np.isfinite(errors)):
        return np.full(samples - 1, INVALID_ERROR_M)
    return errors
