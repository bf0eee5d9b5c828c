"""The simulated plant: the paper's muscle (1)-(4) driven by our valve and pressure model.

State: contraction y [m], its rate v [m/s] and the muscle's gauge pressure p [Pa]; with the
rig's effects (:mod:`pm_muscle_sim.model.effects`) also the friction elements' deflections,
the valve's play and the commands still in transit.

Integration is a fixed-step implicit-explicit scheme.  The pressure, whose dynamics are slow
(seconds), takes an explicit Euler step.  The mechanics are linear in (y, v) once p is fixed but
stiff (their fast pole is at −B/M ≈ −2500 rad/s with a 2 kg load), so they take a trapezoidal
step, which is A-stable, with the coefficients at the step's mean pressure.  The damping branch
of (4) is chosen each step from the sign of ṗ; the end stop y ≥ 0 is an inelastic contact
(position held at 0, no extending velocity).  The friction force of the Maxwell-slip elements
enters the same trapezoidal step: the elements that stick add their stiffness to K, those that
slide their constant force, and each element's deflection then follows the step's
displacement and is clipped at its slip limit.  At the default 1 kHz, halving the step
changes a 10 s trajectory by a few micrometres (see the tests).
"""

import dataclasses
import math
from typing import Any, Callable, Optional, Sequence

from pm_muscle_sim.model import effects as effects_model, muscle as muscle_model, units
from pm_muscle_sim.model import valve as valve_model
from pm_muscle_sim.model.checks import check_number

Steps = tuple[float, float, float, float, float, float]
"""What the integration steps return: (y, velocity, p, rate, supply_drop, valve_input)."""


def _compiled_steps() -> Optional[Callable[..., Steps]]:
    try:
        from pm_muscle_sim.model._plant_steps import run_steps
    except ImportError:     # not built (a checkout run without its build step)
        return None
    return run_steps


_compiled_run_steps = _compiled_steps()

CORES = ('compiled', 'python')
"""The implementations of the integration steps: the same doubles (tested bit for bit).
``compiled`` is ``_plant_steps.c``, built with the package; ``python`` the reference."""
DEFAULT_CORE = 'compiled' if _compiled_run_steps is not None else 'python'
"""The core a plant uses unless told: the compiled one where it was built."""

_INFINITY = math.inf
MIN_INTERNAL_RATE_HZ = 1000.0
"""The slowest internal integration rate allowed [Hz]."""
MAX_INTEGRATION_RATE_HZ = 1.0e5
"""The fastest the plant integrates [Hz]; parameters whose pressure needs more are refused."""
PRESSURE_STEP_FRACTION = 0.5
"""The integration step is at most this fraction of the pressure's fastest time constant."""

MIN_LOAD_KG = 0.1
MAX_LOAD_KG = 50.0
MIN_SUPPLY_PRESSURE = units.bar_to_pa(1.0)
MAX_SUPPLY_PRESSURE = units.bar_to_pa(7.0)
"""Supply pressure range [Pa gauge]: the paper's 3.0-5.5 bar with margin, kept below the
pressure at which the deflation damping of (4) vanishes."""


@dataclasses.dataclass(frozen=True)
class PlantParameters:
    """Operating condition and physical parameters of the simulated plant (SI).

    Attributes
    ----------
    load_kg:
        Mass hanging on the muscle [kg].
    supply_pressure:
        Supply gauge pressure [Pa].
    valve:
        Valve and volume parameters, shared by all operating conditions.
    effects:
        The rig's imperfections; :data:`~pm_muscle_sim.model.effects.REALISTIC` by default,
        :data:`~pm_muscle_sim.model.effects.IDEAL` for the paper's model and our valve alone.
    muscle:
        The coefficients of eqs. (2)-(4); the paper's by default.

    """

    load_kg: float = 4.0
    supply_pressure: float = units.bar_to_pa(5.0)
    valve: valve_model.ValveParameters = dataclasses.field(
        default_factory=valve_model.ValveParameters)
    effects: effects_model.RigEffects = effects_model.REALISTIC
    muscle: muscle_model.MuscleCoefficients = muscle_model.PAPER

    def __post_init__(self) -> None:
        """Reject operating conditions outside the model's range."""
        check_number('load_kg', self.load_kg, MIN_LOAD_KG, MAX_LOAD_KG)
        check_number('supply_pressure', self.supply_pressure, MIN_SUPPLY_PRESSURE,
                     MAX_SUPPLY_PRESSURE)
        if not isinstance(self.valve, valve_model.ValveParameters):
            raise TypeError('valve must be a ValveParameters')
        if not isinstance(self.effects, effects_model.RigEffects):
            raise TypeError('effects must be a RigEffects')
        if not isinstance(self.muscle, muscle_model.MuscleCoefficients):
            raise TypeError('muscle must be a MuscleCoefficients')
        self.muscle.check_pressure(self.supply_pressure)


@dataclasses.dataclass(frozen=True)
class Rig:
    """The physical parameters of one rig, which no operating condition changes (SI).

    What :class:`PlantParameters` holds beside the load and the supply: a twin of a rig
    (``pm-muscle twin``) is one, and :meth:`at` puts it at a condition.
    """

    valve: valve_model.ValveParameters = dataclasses.field(
        default_factory=valve_model.ValveParameters)
    effects: effects_model.RigEffects = effects_model.REALISTIC
    muscle: muscle_model.MuscleCoefficients = muscle_model.PAPER

    def at(self, load_kg: float, supply_pressure: float) -> 'PlantParameters':
        """Return the plant parameters of this rig at a load [kg] and supply [Pa gauge]."""
        return PlantParameters(load_kg=load_kg, supply_pressure=supply_pressure,
                               valve=self.valve, effects=self.effects, muscle=self.muscle)


def as_rig(rig_or_effects: 'Rig | effects_model.RigEffects') -> Rig:
    """Return a :class:`Rig`: ``rig_or_effects`` itself, or the default rig with those effects."""
    if isinstance(rig_or_effects, Rig):
        return rig_or_effects
    if isinstance(rig_or_effects, effects_model.RigEffects):
        return Rig(effects=rig_or_effects)
    raise TypeError(f'a Rig or RigEffects was expected, got {type(rig_or_effects).__name__}')


@dataclasses.dataclass
class PlantState:
    """Instantaneous state of the plant (SI).

    Attributes
    ----------
    contraction:
        Muscle contraction y [m], 0 when fully deflated and extended.
    velocity:
        Contraction rate ẏ [m/s].
    pressure:
        Muscle gauge pressure [Pa].
    inflating:
        Whether the last step used the inflation branch of the damping (4).
    valve_command:
        The command acting on the valve [V]: the last one whose transport delay has passed.
    valve_input:
        The command after the valve's play (its hysteresis) [V].
    friction:
        Deflection of each friction element as a fraction of its breakaway limit, in [-1, 1].
    friction_sliding:
        Whether each friction element slides (else it sticks).
    in_transit:
        Commands not yet at the valve: [seconds left, voltage] pairs, oldest first.
    supply_drop:
        How far the valve's inlet pressure has dropped under the fill flow [Pa].

    """

    contraction: float = 0.0
    velocity: float = 0.0
    pressure: float = 0.0
    inflating: bool = False
    valve_command: float = 0.0
    valve_input: float = 0.0
    friction: list[float] = dataclasses.field(default_factory=list)
    friction_sliding: list[bool] = dataclasses.field(default_factory=list)
    in_transit: list[list[float]] = dataclasses.field(default_factory=list)
    supply_drop: float = 0.0


def pressure_time_constant(params: PlantParameters) -> float:
    """Return a lower bound of the pressure's time constants [s] under ``params``.

    The pressure takes an explicit Euler step, stable and without overshoot while the step is
    a fraction of 1/|∂ṗ/∂p|.  The bound is the flow's steepest slope over the valve's
    whole range, where its regulator opens an orifice (a proportional band) and where the ISO
    6358 flow function is steepest (its laminar end), through the smallest air volume.
    """
    v = params.valve
    critical = v.critical_pressure_ratio
    laminar = valve_model.LAMINAR_PRESSURE_RATIO
    x_laminar = (laminar - critical) / (1.0 - critical)
    root = math.sqrt(1.0 - x_laminar * x_laminar)
    steepest = max(x_laminar / (root * (1.0 - critical)), root / (1.0 - laminar))
    supply = units.gauge_to_absolute(params.supply_pressure)
    regulator = supply / v.proportional_band
    density = valve_model.ISO_REFERENCE_DENSITY
    slope = density * max(v.fill_conductance * (regulator + steepest),
                          v.exhaust_conductance * (regulator + 1.0 + steepest))
    flow_gain = v.polytropic_index * valve_model.GAS_CONSTANT_AIR * v.air_temperature
    return v.dead_volume / (flow_gain * slope)


def integration_rate_hz(params: PlantParameters,
                        internal_rate_hz: float = MIN_INTERNAL_RATE_HZ) -> float:
    """Return the rate [Hz] the plant integrates ``params`` at: ``internal_rate_hz`` or faster.

    Faster where the pressure's time constant (:func:`pressure_time_constant`) needs steps
    shorter than 1/``internal_rate_hz``; raises ValueError, saying why, where it needs more
    than :data:`MAX_INTEGRATION_RATE_HZ` (a valve that fills its volume in microseconds).
    """
    tau = pressure_time_constant(params)
    needed = 1.0 / (PRESSURE_STEP_FRACTION * tau)
    if needed > MAX_INTEGRATION_RATE_HZ:
        raise ValueError(
            f'the valve changes the pressure with a time constant of {tau * 1e6:.3g} µs: too '
            f'fast to integrate (it needs {needed:.3g} Hz, at most '
            f'{MAX_INTEGRATION_RATE_HZ:g} Hz); a larger dead_volume, smaller conductances or '
            'a wider proportional_band make it a valve the model can run')
    return max(float(internal_rate_hz), needed)


def equilibrium_pressure(voltage: float, params: PlantParameters) -> float:
    """Return the gauge pressure [Pa] at which the plant settles under a constant ``voltage``.

    The regulator closes both orifices at its setpoint, so this is the setpoint: supply
    pressure at 10 V, atmosphere at 0 V.
    """
    return valve_model.pressure_setpoint(voltage, params.supply_pressure, params.valve)


def static_contraction(voltage: float, params: PlantParameters,
                       external_force: float = 0.0) -> float:
    """Return the contraction [m] at which the plant settles under a constant ``voltage``.

    ``external_force`` [N] pulls along the muscle's axis, positive extending it (as
    :attr:`MusclePlant.external_force`).
    """
    return muscle_model.static_contraction(equilibrium_pressure(voltage, params),
                                           params.load_kg, params.muscle, external_force)


class MusclePlant:
    """Fixed-step simulation of the pneumatic muscle.

    Parameters
    ----------
    params:
        The operating condition and physical parameters; replace them at any time through
        :attr:`params` (the state carries over, as when a real load or supply changes).
    internal_rate_hz:
        Integration rate [Hz], at least :data:`MIN_INTERNAL_RATE_HZ`.
    state:
        Initial state; deflated and at rest by default.
    core:
        One of :data:`CORES`; :data:`DEFAULT_CORE` by default.

    An external force (:attr:`external_force`, 0 N at creation) acts beside the load's weight.
    """

    def __init__(self, params: Optional[PlantParameters] = None,
                 internal_rate_hz: float = MIN_INTERNAL_RATE_HZ,
                 state: Optional[PlantState] = None, core: Optional[str] = None) -> None:
        """Create the plant at ``state`` (deflated and at rest by default)."""
        check_number('internal_rate_hz', internal_rate_hz, MIN_INTERNAL_RATE_HZ, 1.0e7)
        core = DEFAULT_CORE if core is None else core
        if core not in CORES:
            raise ValueError(f'core must be one of {CORES}, got {core!r}')
        if core == 'compiled' and _compiled_run_steps is None:
            raise ValueError('the compiled core is not built (pm_muscle_sim/model/'
                             '_plant_steps.c: build the package, or `make`)')
        self.core = core
        self._run_steps: Callable[..., Steps] = _python_run_steps
        if core == 'compiled' and _compiled_run_steps is not None:
            self._run_steps = _compiled_run_steps
        self._internal_rate_hz = float(internal_rate_hz)
        self._external_force = 0.0
        self.params = params if params is not None else PlantParameters()
        self.state = state if state is not None else PlantState()

    @property
    def internal_rate_hz(self) -> float:
        """The integration rate asked for [Hz] (fixed at creation)."""
        return self._internal_rate_hz

    @property
    def integration_rate_hz(self) -> float:
        """The rate it integrates at [Hz]: faster than asked where the valve needs it."""
        return self._integration_rate_hz

    @property
    def params(self) -> PlantParameters:
        """The plant's :class:`PlantParameters`."""
        return self._params

    @params.setter
    def params(self, params: PlantParameters) -> None:
        if not isinstance(params, PlantParameters):
            raise TypeError('params must be a PlantParameters')
        rate = integration_rate_hz(params, self._internal_rate_hz)
        self._params, self._integration_rate_hz = params, rate
        self._constants = _integration_constants(params, self._external_force)
        self._duration: Optional[float] = None     # the last duration's split
        self._steps, self._h = 1, 0.0

    @property
    def external_force(self) -> float:
        """The external force on the muscle [N], along its axis, positive extending it.

        It adds to the load's weight M·g in eq. (1) (the mass stays the load's) and acts from
        the next :meth:`advance` until it is set again; a non-finite one is an error.
        """
        return self._external_force

    @external_force.setter
    def external_force(self, force: float) -> None:
        force = float(check_number('external force', force))
        if force != self._external_force:
            self._external_force = force
            self._constants = _integration_constants(self._params, force)

    def reset(self, state: Optional[PlantState] = None) -> None:
        """Return to ``state`` (deflated and at rest by default)."""
        self.state = state if state is not None else PlantState()

    def steps_for(self, duration: float) -> int:
        """Return the number of internal steps that :meth:`advance` takes over ``duration``."""
        return max(1, math.ceil(duration * self._integration_rate_hz - 1e-9))

    def advance(self, voltage: float, duration: float) -> PlantState:
        """Hold the valve at ``voltage`` [V] for ``duration`` [s] and return the new state.

        The duration is split into equal steps no longer than 1/:attr:`integration_rate_hz`.  The
        voltage saturates at the valve's 0-10 V; a non-finite one is an error.  With a
        transport delay the previous command acts until the delay has passed.
        """
        # check_number's checks, the common case first: this runs once per control period.
        if type(voltage) is not float or not -_INFINITY < voltage < _INFINITY:
            voltage = check_number('valve voltage', voltage)
        if duration != self._duration:
            check_number('duration', duration, above=0.0)
            steps = self.steps_for(duration)
            self._duration, self._steps, self._h = duration, steps, duration / steps
        steps, h = self._steps, self._h
        voltage = min(max(voltage, 0.0), valve_model.MAX_VOLTAGE)
        s = self.state
        delay = self._params.effects.transport_delay
        if not delay and not s.in_transit:
            self._integrate(((voltage, steps),), h)
            s.valve_command = voltage
            return s
        # Commands in transit reach the valve in order; between arrivals the valve holds.
        transit = s.in_transit
        transit.append([delay, voltage])
        segments: list[tuple[float, int]] = []
        remaining = steps
        arrived = 0.5 * h
        command = s.valve_command
        while True:
            # A command acts from the step nearest to its arrival (a tie goes to the later
            # one): until then the valve holds, a whole number of steps, at least one.
            while transit and transit[0][0] < arrived:
                command = transit.pop(0)[1]
            if not remaining:
                break
            chunk = remaining
            if transit:
                chunk = min(remaining, math.floor(transit[0][0] / h + 0.5))
            segments.append((command, chunk))
            elapsed = chunk * h
            for pending in transit:
                pending[0] -= elapsed
            remaining -= chunk
        s.valve_command = command
        self._integrate(segments, h)
        return s

    def _integrate(self, segments: Sequence[tuple[float, int]], h: float) -> None:
        # ``segments`` are (voltage sent to the valve, steps) in order.
        s = self.state
        elements = self._params.effects.friction_elements
        if self._params.effects.has_friction and len(s.friction) != elements:
            s.friction = [0.0] * elements
            s.friction_sliding = [False] * elements
        (s.contraction, s.velocity, s.pressure, rate, s.supply_drop,
         s.valve_input) = self._run_steps(
            self._constants, segments, h, s.contraction, s.velocity, s.pressure,
            s.supply_drop, s.valve_input, s.friction, s.friction_sliding)
        s.inflating = rate >= 0.0


def _python_run_steps(constants: tuple[Any, ...], segments: Sequence[tuple[float, int]],
                      h: float, y: float, velocity: float, p: float, supply_drop: float,
                      valve_input: float, deflections: list[float],
                      sliding: list[bool]) -> Steps:
    """Integrate over ``segments`` of (voltage [V], steps): the reference implementation.

    Returns (y, velocity, p, rate, supply_drop, valve_input); the friction elements'
    ``deflections`` and ``sliding`` lists are updated in place.  ``_plant_steps.run_steps``
    is this function in C.
    """
    # The hot loop of every simulation: constants are hoisted into locals and the model's
    # functions written out, in the same arithmetic as muscle.py and valve.py, which the
    # tests check; the pressure is advanced by one Euler step (explicit in the flow, and in
    # the compression of the air; implicit in its expansion) whose mean over the step sets
    # the mechanics' coefficients, consistent with the trapezoidal rule.
    (band, dead_band, fill_conductance, exhaust_conductance, density, critical, span,
     laminar, laminar_root, supply, atmosphere, droop, flow_gain, expansion_gain,
     dead_volume, volume_per_contraction, fc_linear, fc_quadratic, k_constant, k_slope,
     b_inflate, b_inflate_slope, b_deflate, b_deflate_slope, mass, weight, min_pressure,
     friction, friction_force, friction_slope, sliding_ratio, share, supply_pressure,
     exponent, max_voltage, play, pairs) = constants
    sqrt = math.sqrt
    half = 0.5 * h
    if friction:
        # While every element slides one way (gross sliding, most of any large motion) the
        # friction is a constant force and the elements need no update.
        gross = (1.0 if deflections[0] > 0.0 else -1.0) if all(sliding) else 0.0
        gross_total = sliding_ratio * len(pairs)
    rate = 0.0
    for voltage, steps in segments:
        # The valve's play (its hysteresis) acts on the command, then its setpoint follows:
        # valve.pressure_setpoint.
        if play:
            valve_input = min(max(valve_input, voltage - play), voltage + play)
        else:
            valve_input = voltage
        setpoint = supply_pressure * min(max(valve_input / max_voltage, 0.0), 1.0) ** exponent
        for _ in range(steps):
            absolute = p + atmosphere
            error = setpoint - p
            if dead_band:
                error = error - dead_band if error > dead_band else (
                    error + dead_band if error < -dead_band else 0.0)
            # valve.regulator_openings and valve.orifice_mass_flow: at most one orifice is
            # open, and only its flow is computed.
            if error > 0.0:
                opening = error / band
                if opening > 1.0:
                    opening = 1.0
                upstream = supply - supply_drop
                downstream = absolute
                gain = opening * fill_conductance
                sign = 1.0
            elif error < 0.0:
                opening = -error / band
                if opening > 1.0:
                    opening = 1.0
                upstream = absolute
                downstream = atmosphere
                gain = opening * exhaust_conductance
                sign = -1.0
            else:
                gain = 0.0
            if gain:
                if upstream < downstream:
                    upstream, downstream = downstream, upstream
                    sign = -sign
                ratio = downstream / upstream
                if ratio <= critical:
                    phi = 1.0
                elif ratio < laminar:
                    x = (ratio - critical) / span
                    phi = sqrt(1.0 - x * x)
                else:
                    phi = laminar_root * (1.0 - ratio) / (1.0 - laminar)
                net_flow = sign * (gain * density * upstream * phi)
            else:
                net_flow = 0.0
            if droop:
                supply_drop = droop * net_flow if net_flow > 0.0 else 0.0
            volume = dead_volume + volume_per_contraction * y
            expansion = expansion_gain * velocity / volume
            if expansion > 0.0:
                # The air expanding as the muscle contracts, implicit: stable at any step,
                # and the absolute pressure stays positive however fast the volume grows.
                p_new = ((absolute + h * flow_gain * net_flow / volume) / (1.0 + h * expansion)
                         - atmosphere)
                rate = (p_new - p) / h
                p_mean = 0.5 * (p + p_new)
            else:
                rate = (flow_gain * net_flow - expansion_gain * absolute * velocity) / volume
                p_new = p + h * rate
                p_mean = p + half * rate
            if rate >= 0.0:
                b = b_inflate + b_inflate_slope * p_mean
            else:
                b = b_deflate + b_deflate_slope * p_mean
            k_half = (k_constant + k_slope * p_mean) * half
            force = fc_linear * p_mean + fc_quadratic * p_mean * p_mean - weight
            if friction:
                # Sticking elements act as springs (implicit), sliding ones as constant forces.
                breakaway = share * (friction_force
                                     + friction_slope * (p_mean if p_mean > 0.0 else 0.0))
                if gross and gross * velocity > 0.0:
                    force -= breakaway * gross * gross_total
                    stiffness_half = k_half
                else:
                    held = 0.0
                    total = 0.0
                    for i, inverse_limit in pairs:
                        d = deflections[i]
                        total += d
                        if not (sliding[i] and d * velocity > 0.0):
                            held += inverse_limit
                    force -= breakaway * total
                    stiffness_half = k_half + breakaway * held * half
            else:
                stiffness_half = k_half
            # Trapezoidal rule on M·v' = Fc − M·g − B·v − K·y (− friction), y' = v, solved for
            # the new v.
            kk = stiffness_half * half
            v_new = ((h * force - 2.0 * k_half * y + (mass - half * b - kk) * velocity)
                     / (mass + half * b + kk))
            y_old = y
            y += half * (velocity + v_new)
            velocity = v_new
            if y <= 0.0:
                y = 0.0
                if velocity < 0.0:
                    velocity = 0.0
            if friction:
                # An element breaks away at ±1 and then slides at ±ratio (the Stribeck drop
                # from static to sliding friction); it sticks again when the motion reverses.
                moved = y - y_old
                if not (gross and gross * moved >= 0.0):
                    for i, inverse_limit in pairs:
                        d = deflections[i] + moved * inverse_limit
                        if sliding[i]:
                            if d > sliding_ratio:
                                d = sliding_ratio
                            elif d < -sliding_ratio:
                                d = -sliding_ratio
                            else:
                                sliding[i] = False
                        elif d > 1.0:
                            d = sliding_ratio
                            sliding[i] = True
                        elif d < -1.0:
                            d = -sliding_ratio
                            sliding[i] = True
                        deflections[i] = d
                    gross = ((1.0 if deflections[0] > 0.0 else -1.0) if all(sliding)
                             else 0.0)
            p = p_new
            if p < min_pressure:
                p = min_pressure
    return y, velocity, p, rate, supply_drop, valve_input


def _integration_constants(params: PlantParameters,
                           external_force: float = 0.0) -> tuple[Any, ...]:
    """Return the constants of :meth:`MusclePlant._integrate` for ``params``, in its order.

    The external force [N, extending] joins the load's weight, which is all the steps see of
    either.
    """
    v = params.valve
    rig = params.effects
    m = params.muscle
    critical = v.critical_pressure_ratio
    span = 1.0 - critical
    laminar = valve_model.LAMINAR_PRESSURE_RATIO
    x_laminar = (laminar - critical) / span
    supply = units.gauge_to_absolute(params.supply_pressure)
    density = valve_model.ISO_REFERENCE_DENSITY
    droop = (rig.supply_droop / (v.fill_conductance * density * supply)
             if rig.supply_droop else 0.0)
    elements = rig.friction_elements
    # Element i (from 1) slips at a deflection of δ·i/M: its inverse, per metre.
    pairs = tuple((i, elements / (rig.friction_presliding * (i + 1))) for i in range(elements))
    return (v.proportional_band, rig.valve_dead_band, v.fill_conductance,
            v.exhaust_conductance, density, critical, span, laminar,
            math.sqrt(1.0 - x_laminar * x_laminar), supply, units.ATMOSPHERIC_PRESSURE, droop,
            v.polytropic_index * valve_model.GAS_CONSTANT_AIR * v.air_temperature,
            v.polytropic_index * v.volume_per_contraction, v.dead_volume,
            v.volume_per_contraction, m.fc_linear, m.fc_quadratic, m.k_constant, m.k_slope,
            m.b_inflate_constant, m.b_inflate_slope, m.b_deflate_constant, m.b_deflate_slope,
            params.load_kg, params.load_kg * units.STANDARD_GRAVITY + external_force,
            1.0 - units.ATMOSPHERIC_PRESSURE,   # keeps the absolute pressure positive
            rig.has_friction, rig.friction_force, rig.friction_per_pressure,
            rig.friction_sliding_ratio, 1.0 / elements, params.supply_pressure,
            v.characteristic_exponent, valve_model.MAX_VOLTAGE, 0.5 * rig.valve_hysteresis,
            pairs)
