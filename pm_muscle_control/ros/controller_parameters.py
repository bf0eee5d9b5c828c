"""The controller node's parameters: its table, and the law and reference they build.

The node declares :data:`PARAMETERS`; :func:`build_law` and :func:`build_reference` turn its
values into the core's law and reference generator, at configuration and on every change.
"""

from typing import Any, Callable, Mapping, Optional

from pm_muscle_control.core import laws
from pm_muscle_control.core.laws import Law
from pm_muscle_control.core.reference import MODES, REFERENCE_RANGE_M, ReferenceGenerator
from pm_muscle_control.files.controller_file import law_from_spec
from pm_muscle_sim.ros.parameters import group_names, ParameterSpec

_KP, _KI, _KD = laws.paper_pid_gains()
LAW = 'law'
REFERENCE = 'reference'

PARAMETERS = (
    ParameterSpec('law', 'hinf', "control law: 'hinf' (paper eq. 14), 'pid' or a controller file",
                  group=LAW),
    ParameterSpec('rate_hz', 100.0, 'control rate on the node clock', 1.0, 1000.0, 'Hz',
                  read_only=True),
    ParameterSpec('trigger', 'timer', "run the law on the 'timer' (rate_hz, node clock) or on "
                  "each 'measurement' (the timer then only watches for missing ones)",
                  read_only=True),
    ParameterSpec('watchdog_periods', 3, 'periods without muscle_state before venting', 1, 1000,
                  read_only=True),
    ParameterSpec('output_min_v', 0.0, 'lowest valve command', 0.0, 10.0, 'V', group=LAW),
    ParameterSpec('output_max_v', 10.0, 'highest valve command', 0.0, 10.0, 'V', group=LAW),
    ParameterSpec('lti.method', 'tustin', "discretization of an LTI law: 'tustin' or 'zoh'",
                  group=LAW),
    ParameterSpec('lti.anti_windup', 'observer', "anti-windup of an LTI law: 'observer' or 'none'",
                  group=LAW),
    ParameterSpec('pid.kp', _KP, 'PID proportional gain', 0.0, 1e6, 'V/m', group=LAW),
    ParameterSpec('pid.ki', _KI, 'PID integral gain', 0.0, 1e6, 'V/(m*s)', group=LAW),
    ParameterSpec('pid.kd', _KD, 'PID derivative gain', 0.0, 1e6, 'V*s/m', group=LAW),
    ParameterSpec('pid.derivative_filter_s', 0.01, 'PID derivative filter time constant (0: none)',
                  0.0, 10.0, 's', group=LAW),
    ParameterSpec('pid.derivative_on_measurement', False,
                  'PID derivative of -measurement instead of the error', group=LAW),
    ParameterSpec('pid.feedforward_v', 0.0, 'PID constant feedforward', 0.0, 10.0, 'V', group=LAW),
    ParameterSpec('pid.anti_windup', 'back_calculation',
                  "PID anti-windup: 'none', 'back_calculation' or 'conditional_integration'",
                  group=LAW),
    ParameterSpec('reference.mode', 'topic', "reference: 'topic', 'step', 'square' or 'sine'",
                  group=REFERENCE),
    ParameterSpec('reference.amplitude_m', 0.01, 'step size, or half the peak-to-peak of a wave',
                  -0.1, 0.1, 'm', group=REFERENCE),
    ParameterSpec('reference.offset_m', 0.0, 'reference before the start, or centre of a wave',
                  0.0, 0.1, 'm', group=REFERENCE),
    ParameterSpec('reference.period_s', 10.0, 'period of a wave', 0.01, 3600.0, 's',
                  group=REFERENCE),
    ParameterSpec('reference.start_s', 0.0, 'start of the step or wave, after the first control '
                  'period', 0.0, 1e6, 's', group=REFERENCE),
    ParameterSpec('reference.min_m', REFERENCE_RANGE_M[0], 'lowest reference accepted (topic '
                  'or wave)', -1.0, 1.0, 'm', group=REFERENCE),
    ParameterSpec('reference.max_m', REFERENCE_RANGE_M[1], 'highest reference accepted (topic '
                  'or wave)', -1.0, 1.0, 'm', group=REFERENCE),
    ParameterSpec('realtime', False, 'run the control loop with a SCHED_FIFO priority and locked '
                  'memory where the OS permits (a warning where it does not)', read_only=True),
    ParameterSpec('realtime_priority', 80, 'SCHED_FIFO priority of the control loop (the '
                  "process's other threads, the middleware's, one below)", 2, 98,
                  read_only=True),
    ParameterSpec('autostart', True, 'configure and activate at start-up (false: start '
                  'unconfigured, disarmed, for a lifecycle manager or ros2 lifecycle set)',
                  read_only=True),
)
"""The controller's parameters, declared from this table."""

LAW_PARAMETERS = group_names(PARAMETERS, LAW)
REFERENCE_PARAMETERS = group_names(PARAMETERS, REFERENCE)


def build_law(values: Mapping[str, Any], sample_time: float,
              warn: Optional[Callable[[str], None]] = None) -> Law:
    """Return the control law that the parameter ``values`` (a name → value mapping) select.

    ``law`` is ``hinf`` (the paper's eq. 14), ``pid`` (the PID with ``pid.*``, by default the
    paper's Ziegler–Nichols gains) or the path of a controller file, whose suspicious traits
    (unstable, ill-conditioned) go to ``warn``.  Raises ValueError with the reason if they do
    not make a valid law.
    """
    pid = {'kp': values['pid.kp'], 'ki': values['pid.ki'], 'kd': values['pid.kd'],
           'derivative_filter_s': values['pid.derivative_filter_s'],
           'derivative_on_measurement': values['pid.derivative_on_measurement'],
           'feedforward': values['pid.feedforward_v'], 'anti_windup': values['pid.anti_windup']}
    return law_from_spec(values['law'], sample_time, warn=warn,
                         limits=(values['output_min_v'], values['output_max_v']),
                         lti_method=values['lti.method'],
                         lti_anti_windup=values['lti.anti_windup'], pid=pid)


def build_reference(values: Mapping[str, Any]
                    ) -> tuple[Optional[ReferenceGenerator], tuple[float, float]]:
    """Return (the reference generator of ``values`` or None for the topic, the range).

    The range (``reference.min_m``, ``reference.max_m``) bounds every reference: a generated
    wave must lie inside it (else ValueError), a reference from the topic outside it is held.
    """
    mode = values['reference.mode']
    if mode not in MODES:
        raise ValueError(f'reference.mode must be one of {MODES}, got {mode!r}')
    low, high = values['reference.min_m'], values['reference.max_m']
    if not low < high:
        raise ValueError(f'reference.min_m must be below reference.max_m, got {low} and {high}')
    if mode == 'topic':
        return None, (low, high)
    generator = ReferenceGenerator(mode, values['reference.amplitude_m'],
                                   values['reference.offset_m'], values['reference.period_s'],
                                   values['reference.start_s'])
    lowest, highest = generator.extremes
    if not low <= lowest <= highest <= high:
        raise ValueError(f'the {mode} reference spans {lowest:g} to {highest:g} m, outside '
                         f'reference.min_m..max_m ({low:g} to {high:g} m)')
    return generator, (low, high)
