"""Discrete control laws for the valve: any proper LTI controller, and a PID (no ROS).

Every law maps (reference, measurement) in metres to a valve voltage every sample time Ts,
saturated to the valve's range, with anti-windup, bumpless initialization and reset:

* :class:`LtiLaw` — any proper SISO error-driven controller u = K(s)·(r − y), discretized by
  Tustin (default) or ZOH.  Anti-windup works for any controller with an integrator: the
  controller is run as an observer of itself driven by the *applied* (saturated) output,
  x⁺ = A·x + B·e + L·(u_applied − u), with A − L·C stable and fast, so that while the valve
  saturates its states follow the real input instead of winding up (Åström & Wittenmark,
  *Computer-Controlled Systems*, §9.4).  Unsaturated, the correction is zero and the law is
  exactly the discretized K.
* :class:`Pid` — what control_toolbox's Pid offers: gains, a first-order derivative filter,
  derivative on the measurement, feedforward, output and integral clamps and an anti-windup
  strategy (``none``, ``back_calculation``, ``conditional_integration``).

The paper's laws are presets (:func:`paper_hinf`, :func:`paper_pid`), converted from its V/cm
to SI V/m at this one boundary.

Building and running a law needs numpy alone (:mod:`siso`): the controller node does not load
python-control.  The functions that return python-control systems, for the offline tools,
load it when called.
"""

from __future__ import annotations

import math
from typing import Any, Iterable, Optional, Protocol, TYPE_CHECKING, Union

import numpy as np
import numpy.typing as npt

from pm_muscle_control.core import siso
from pm_muscle_sim.model import paper, units
from pm_muscle_sim.model.checks import check_number
from pm_muscle_sim.model.valve import MAX_VOLTAGE

if TYPE_CHECKING:
    import control

VALVE_LIMITS = (0.0, MAX_VOLTAGE)


class Law(Protocol):
    """What a control law offers: :class:`LtiLaw` and :class:`Pid`."""

    sample_time: float
    saturated: bool
    output: float

    def update(self, reference: float, measurement: float) -> float:
        """Return the voltage for this sample and advance the law's state."""

    @property
    def finite(self) -> bool:
        """True while the law's state and output are all finite numbers."""

    def reset(self) -> None:
        """Zero the law's state."""

    def initialize(self, output: float, reference: float, measurement: float) -> None:
        """Set the state so that the next output is ``output`` (bumpless transfer)."""


def _check_limits(limits: Iterable[float]) -> tuple[float, float]:
    low, high = (check_number('output limit', v) for v in limits)
    if not low < high:
        raise ValueError(f'output limits must have min < max, got {limits!r}')
    return low, high


class LtiLaw:
    """An error-driven LTI controller u = K·(r − y), discrete at ``sample_time``.

    Parameters
    ----------
    controller:
        A proper SISO transfer function (:data:`siso.TransferFunction`) or python-control
        system, continuous (discretized here) or discrete with sample time ``sample_time``;
        input in metres, output in volts.
    sample_time:
        Ts [s].
    method:
        ``'tustin'`` (default) or ``'zoh'``, to discretize a continuous controller.
    limits:
        (min, max) of the output [V]; the valve's 0-10 V by default.
    anti_windup:
        ``'observer'`` (default) or ``'none'``.
    observer_poles:
        Discrete poles of A − L·C for the anti-windup observer; by default spread over
        0.1-0.3 (a few samples).

    """

    def __init__(self, controller: Any, sample_time: float, method: str = 'tustin',
                 limits: Iterable[float] = VALVE_LIMITS, anti_windup: str = 'observer',
                 observer_poles: Optional[npt.ArrayLike] = None) -> None:
        """Discretize ``controller`` and prepare its anti-windup observer."""
        self.sample_time = check_number('sample_time', sample_time, 1e-6, 10.0)
        tf = siso.from_lti(controller, 'the controller')
        _check_lti_options(method, anti_windup)
        self.A, self.B, self.C, self.D = siso.realize(siso.cancel_common_roots(tf),
                                                      self.sample_time, method)
        self.limits = _check_limits(limits)
        self.anti_windup = anti_windup
        self.L = (self._observer_gain(observer_poles) if anti_windup == 'observer'
                  else np.zeros_like(self.B))
        self.x = np.zeros(self.A.shape[0])
        self.saturated = False
        self.output = 0.0

    def _observer_gain(self, poles: Optional[npt.ArrayLike]) -> siso.FloatArray:
        n = self.A.shape[0]
        if n == 0:
            return np.zeros(0)
        placed = (np.linspace(0.1, 0.3, n) if poles is None
                  else np.asarray(poles, dtype=float))
        if placed.shape != (n,) or np.any(np.abs(placed) >= 1.0):
            raise ValueError(f'observer_poles must be {n} values inside the unit circle')
        return siso.observer_gain(self.A, self.C, placed)

    def update(self, reference: float, measurement: float) -> float:
        """Return the voltage for this sample and advance the controller's state."""
        error = reference - measurement
        unsaturated = float(self.C @ self.x) + self.D * error
        low, high = self.limits
        applied = min(max(unsaturated, low), high)
        self.saturated = applied != unsaturated
        self.x = self.A @ self.x + self.B * error + self.L * (applied - unsaturated)
        self.output = applied
        return applied

    @property
    def finite(self) -> bool:
        """True while the controller's state and output are all finite numbers."""
        return bool(np.all(np.isfinite(self.x))) and math.isfinite(self.output)

    def reset(self) -> None:
        """Zero the controller's state."""
        self.x = np.zeros_like(self.x)
        self.saturated = False
        self.output = 0.0

    def initialize(self, output: float, reference: float, measurement: float) -> None:
        """Set the state so that the next output is ``output`` (bumpless transfer).

        Among the states that give that output, the one closest to an equilibrium for the
        present error is chosen, so that the law continues smoothly rather than jumping back.
        """
        error = reference - measurement
        n = self.A.shape[0]
        if n == 0:
            return
        rows = np.vstack([np.eye(n) - self.A, 1e3 * self.C.reshape(1, n)])
        rhs = np.concatenate([self.B * error, [1e3 * (output - self.D * error)]])
        self.x = np.linalg.lstsq(rows, rhs, rcond=None)[0]
        self.output = output


class Pid:
    """A PID with the options of control_toolbox's Pid, for the valve (SI units).

    u = feedforward + kp·e + I + D, with e = r − y; I integrates ki·e; D = kd·de/dt through a
    first-order filter of time constant ``derivative_filter_s`` (0: a plain difference), of
    e or, with ``derivative_on_measurement``, of −y (no kick on reference steps).

    ``anti_windup``: ``'none'``; ``'back_calculation'`` (the integral is corrected by
    (u_applied − u)/``tracking_time_s``); ``'conditional_integration'`` (the integral stops
    while the output saturates in the direction of the error).  The integral is always clamped
    to ``integral_limits`` [V].
    """

    STRATEGIES = ('none', 'back_calculation', 'conditional_integration')

    def __init__(self, kp: float, ki: float, kd: float, sample_time: float,
                 derivative_filter_s: float = 0.0, derivative_on_measurement: bool = False,
                 feedforward: float = 0.0, limits: Iterable[float] = VALVE_LIMITS,
                 integral_limits: Iterable[float] = (-MAX_VOLTAGE, MAX_VOLTAGE),
                 anti_windup: str = 'back_calculation',
                 tracking_time_s: Optional[float] = None) -> None:
        """Create the PID; gains in V/m, V/(m·s) and V·s/m."""
        self.sample_time = check_number('sample_time', sample_time, 1e-6, 10.0)
        self.kp = check_number('kp', kp)
        self.ki = check_number('ki', ki)
        self.kd = check_number('kd', kd)
        self.derivative_filter_s = check_number('derivative_filter_s', derivative_filter_s,
                                                0.0, 100.0)
        if not isinstance(derivative_on_measurement, bool):
            raise ValueError('derivative_on_measurement must be a boolean')
        self.derivative_on_measurement = derivative_on_measurement
        self.feedforward = check_number('feedforward', feedforward)
        self.limits = _check_limits(limits)
        self.integral_limits = _check_limits(integral_limits)
        if anti_windup not in self.STRATEGIES:
            raise ValueError(f'anti_windup must be one of {self.STRATEGIES}, '
                             f'got {anti_windup!r}')
        self.anti_windup = anti_windup
        if tracking_time_s is None:
            # Åström's rule of thumb: Tt = sqrt(Ti·Td), or Ti without a derivative.
            ti = self.kp / self.ki if self.ki and self.kp else 0.0
            td = self.kd / self.kp if self.kp else 0.0
            tracking_time_s = math.sqrt(ti * td) if ti > 0 and td > 0 else (ti or 1.0)
        self.tracking_time_s = check_number('tracking_time_s', tracking_time_s, 1e-6, 1e6)
        self.reset()

    def reset(self) -> None:
        """Zero the integral and derivative states."""
        self.integral = 0.0
        self.derivative = 0.0
        self._previous: Optional[float] = None
        self.saturated = False
        self.output = 0.0

    def _derivative_input(self, error: float, measurement: float) -> float:
        return -measurement if self.derivative_on_measurement else error

    def update(self, reference: float, measurement: float) -> float:
        """Return the voltage for this sample and advance the PID's state."""
        error = reference - measurement
        signal = self._derivative_input(error, measurement)
        ts = self.sample_time
        if self._previous is not None:
            # Backward Euler on D(s) = kd·s/(Tf·s + 1): stable for any Tf ≥ 0.
            tf = self.derivative_filter_s
            self.derivative = (tf * self.derivative + self.kd * (signal - self._previous)) / (
                tf + ts)
        self._previous = signal
        unsaturated = self.feedforward + self.kp * error + self.integral + self.derivative
        low, high = self.limits
        applied = min(max(unsaturated, low), high)
        self.saturated = applied != unsaturated
        increment = self.ki * ts * error
        if self.anti_windup == 'back_calculation':
            increment += ts * (applied - unsaturated) / self.tracking_time_s
        elif self.anti_windup == 'conditional_integration' and self.saturated \
                and (unsaturated - applied) * increment > 0:
            increment = 0.0
        i_low, i_high = self.integral_limits
        self.integral = min(max(self.integral + increment, i_low), i_high)
        self.output = applied
        return applied

    @property
    def finite(self) -> bool:
        """True while the PID's state and output are all finite numbers."""
        return all(math.isfinite(v) for v in (self.integral, self.derivative, self.output))

    def initialize(self, output: float, reference: float, measurement: float) -> None:
        """Set the integral so that the output continues from ``output`` (bumpless)."""
        error = reference - measurement
        self._previous = self._derivative_input(error, measurement)
        self.derivative = 0.0
        i_low, i_high = self.integral_limits
        self.integral = min(max(output - self.feedforward - self.kp * error, i_low), i_high)
        self.output = output


def paper_hinf_transfer_function() -> siso.TransferFunction:
    """Return the paper's H∞ controller, eq. (14), error-driven and in SI (V/m), as ours."""
    numerator, denominator = paper.HINF_CONTROLLER
    # Eq. (14) is for positive feedback, u = K·y: the error-driven law is −K.
    return siso.transfer_function([-units.controller_gain_paper_to_si(c) for c in numerator],
                                  denominator)


def paper_hinf_controller() -> control.TransferFunction:
    """Return the paper's H∞ controller, eq. (14), error-driven, SI, as a python-control tf."""
    import control      # for the offline tools: the law itself does not need it
    numerator, denominator, _ = paper_hinf_transfer_function()
    return control.tf(numerator, denominator)


def paper_hinf(sample_time: float, **options: Any) -> LtiLaw:
    """Return the paper's H∞ law, eq. (14), as an :class:`LtiLaw`."""
    return LtiLaw(paper_hinf_transfer_function(), sample_time, **options)


def paper_pid_gains() -> tuple[float, float, float]:
    """Return the paper's Ziegler–Nichols PID gains (kp, ki, kd) in SI."""
    kp, ki, kd = (units.controller_gain_paper_to_si(g) for g in paper.PID_GAINS)
    return kp, ki, kd


def paper_pid(sample_time: float, derivative_filter_s: float = 0.01, **options: Any) -> Pid:
    """Return the paper's PID, (0.216 s² + 21.73 s + 7.326)/s in V/cm, as a :class:`Pid`.

    The paper's derivative is improper; it is filtered with ``derivative_filter_s``.
    """
    kp, ki, kd = paper_pid_gains()
    return Pid(kp, ki, kd, sample_time, derivative_filter_s=derivative_filter_s, **options)


def paper_pid_transfer_function(derivative_filter_s: float = 0.01) -> control.TransferFunction:
    """Return the paper's PID as a continuous transfer function in V/cm, error-driven.

    kp + ki/s + kd·s/(τ·s + 1): the law :func:`paper_pid` runs, for the stability margins.
    """
    import control      # for the offline tools: the law itself does not need it
    kp, ki, kd = paper.PID_GAINS
    tau = derivative_filter_s
    return control.tf([kp * tau + kd, kp + ki * tau, ki], [tau, 1.0, 0.0])


LAW_NAMES = ('hinf', 'pid')
"""The preset laws :func:`make_law` knows by name."""


def _check_lti_options(method: str, anti_windup: str) -> None:
    """Refuse an LTI law's discretization or anti-windup that is not one it offers."""
    if method not in ('tustin', 'zoh'):
        raise ValueError(f"method must be 'tustin' or 'zoh', got {method!r}")
    if anti_windup not in ('observer', 'none'):
        raise ValueError(f"anti_windup must be 'observer' or 'none', got {anti_windup!r}")


def make_law(law: Union[str, Any], sample_time: float,
             limits: Iterable[float] = VALVE_LIMITS, lti_method: str = 'tustin',
             lti_anti_windup: str = 'observer',
             pid: Optional[dict[str, Any]] = None) -> Union[LtiLaw, Pid]:
    """Return a fresh law: ``'hinf'`` (eq. 14), ``'pid'`` or an LTI controller (V/m, error-driven).

    ``limits``, ``lti_method`` and ``lti_anti_windup`` set an LTI law (the H∞ preset or a
    controller); ``pid`` maps :class:`Pid`'s keyword arguments (``kp``, ``ki``, ``kd``, ...)
    and defaults to the paper's PID.  The options of the law not chosen are checked too, so
    that a bad one is refused when it is given, not when a later switch of law uses it.
    The one factory of the nodes, the sweep and the tools.
    """
    pid_law = Pid(sample_time=sample_time, limits=limits, **pid) if pid is not None else None
    _check_lti_options(lti_method, lti_anti_windup)
    if isinstance(law, str) and law == 'pid':
        return pid_law if pid_law is not None else paper_pid(sample_time, limits=limits)
    if isinstance(law, str):
        if law != 'hinf':
            raise ValueError(f'law must be one of {LAW_NAMES} or a controller, got {law!r}')
        law = paper_hinf_transfer_function()
    return LtiLaw(law, sample_time, method=lti_method, limits=limits,
                  anti_windup=lti_anti_windup)
