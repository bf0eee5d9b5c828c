"""What a real muscle rig has and the paper's model leaves out (ours, not the paper's; no ROS).

Each effect is a few physical scalars of :class:`RigEffects`, and each is off when its size is
zero; :data:`IDEAL` turns them all off, which is the paper's model with our valve exactly.

* **Braid and sleeve friction: a Maxwell-slip element.**  The braid's fibres rub on each other
  and on the bladder with a force that grows with the pressure pressing them together, which
  makes the length/pressure characteristic of a McKibben muscle hysteretic and independent of
  the rate (Tondu & Lopez, IEEE Control Systems 20(2), 2000; Liu et al., Strojniški vestnik 63,
  2017: length/pressure hysteresis; Capace et al., Actuators 8(2):49, 2019: a multi-state
  friction model of it; Lampaert et al., IEEE Trans. Automatic Control 47(4), 2002: the
  generalized Maxwell-slip model).  Here M elastoplastic elements act in parallel on the
  contraction: element i is a spring that breaks away once deflected by δᵢ = δ·i/M, carrying
  1/M of the breakaway force F(p) = F₀ + c·p then, and slides at a fraction r of it (static
  above sliding friction, the Stribeck drop) until the motion reverses.  Below δ the muscle
  deforms elastically against the elements (pre-sliding); a reversal must first undo about
  2·r·F(p) of force before the muscle moves again: the hysteresis, whose loop width in length
  is about 2·r·F(p)/K(p) (K the stiffness of eq. 3).  The drop r < 1 is what makes an
  integrating controller hunt (stick-slip).
* **Valve dead band and hysteresis.**  A spool valve's lands overlap its ports, so neither
  orifice opens until the pressure error exceeds the dead band; and the proportional
  solenoid's magnetic hysteresis makes the setpoint lag a reversing command by a play of the
  given width in volts (a backlash operator on the command).
* **Supply droop.**  The supply line and its regulator have a resistance: while the valve
  fills, the pressure at its inlet falls in proportion to the flow, by ``supply_droop`` at the
  fill orifice's full choked flow from the nominal supply (evaluated from the flow of the
  previous integration step, far faster than the line).
* **Transport delay.**  The DAQ's sample-and-hold and the PC's computation: a command acts on
  the valve ``transport_delay`` after the period starts, rounded to the integration step; up
  to one control period is what a lab PC with a DAQ card has.
"""

import dataclasses

from pm_muscle_sim.model.checks import check_number

MAX_TRANSPORT_DELAY_S = 0.1
"""The longest transport delay the model accepts [s] (ten of the paper's periods)."""


@dataclasses.dataclass(frozen=True)
class RigEffects:
    """Sizes of the rig's imperfections (SI); zero switches an effect off.

    Attributes
    ----------
    friction_force:
        Breakaway force F₀ of the braid friction at atmospheric pressure [N].
    friction_per_pressure:
        Growth c of the breakaway force with the muscle's gauge pressure [N/Pa].
    friction_presliding:
        Pre-sliding displacement δ: the deflection at which the stiffest-held element slips
        [m]; must be positive when there is friction.
    friction_elements:
        Number M of Maxwell-slip elements (≥ 1); more give smoother minor loops.
    friction_sliding_ratio:
        Sliding over breakaway force r, in (0, 1] [-]: 1 is no Stribeck drop.
    valve_dead_band:
        Pressure error within which both orifices stay shut [Pa].
    valve_hysteresis:
        Width of the play between the command and the setpoint's input [V].
    supply_droop:
        Drop of the valve's inlet pressure at its full fill flow [Pa].
    transport_delay:
        Time from the start of a control period to the command reaching the valve [s].

    """

    friction_force: float = 0.0
    friction_per_pressure: float = 0.0
    friction_presliding: float = 2.0e-4
    friction_elements: int = 4
    friction_sliding_ratio: float = 1.0
    valve_dead_band: float = 0.0
    valve_hysteresis: float = 0.0
    supply_droop: float = 0.0
    transport_delay: float = 0.0

    def __post_init__(self) -> None:
        """Reject values that are not finite or outside their physical range."""
        for name, (low, high) in RANGES.items():
            check_number(f'rig effect {name}', getattr(self, name), low, high,
                         integer=name == 'friction_elements')

    @property
    def has_friction(self) -> bool:
        """Whether the braid friction is on."""
        return self.friction_force > 0.0 or self.friction_per_pressure > 0.0

    def breakaway_force(self, pressure: float) -> float:
        """Return the breakaway force F(p) [N] at gauge pressure ``pressure`` [Pa]."""
        return self.friction_force + self.friction_per_pressure * max(pressure, 0.0)

    @property
    def is_ideal(self) -> bool:
        """Whether every effect is off."""
        return not (self.has_friction or self.valve_dead_band or self.valve_hysteresis
                    or self.supply_droop or self.transport_delay)


RANGES: dict[str, tuple[float, float]] = {
    'friction_force': (0.0, 1000.0),
    'friction_per_pressure': (0.0, 1e-3),
    'friction_presliding': (1e-7, 0.01),
    'friction_elements': (1, 32),
    'friction_sliding_ratio': (1e-3, 1.0),
    'valve_dead_band': (0.0, 1e5),
    'valve_hysteresis': (0.0, 2.0),
    'supply_droop': (0.0, 2e5),
    'transport_delay': (0.0, MAX_TRANSPORT_DELAY_S),
}
"""Each effect's accepted range (low, high), inclusive: the core's and the node's."""

IDEAL = RigEffects()
"""No effect: the paper's muscle with our valve, as calibrated against Table 1 alone."""

REALISTIC = RigEffects(
    friction_force=7.6,
    friction_per_pressure=3.2e-5,
    friction_presliding=2.0e-4,
    friction_elements=4,
    friction_sliding_ratio=0.315,
    valve_dead_band=6.5e3,
    valve_hysteresis=0.06,
    supply_droop=1.0e4,
    transport_delay=0.001,
)
"""The rig calibrated against Table 1 and Tables 3-5 at once (``make calibrate``,
docs/calibration.md)."""

MODELS: dict[str, RigEffects] = {'ideal': IDEAL, 'realistic': REALISTIC}
"""The named plant models of the simulator node's ``model`` parameter."""
