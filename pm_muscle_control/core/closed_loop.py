"""Closed-loop simulation of a control law on the plant core, and the paper's RMS (no ROS).

The loop is the one the nodes run in lockstep: at sample k the law reads the measurement y_k
and the reference r_k and its output u_k is held for one period, which yields y_{k+1}.  This
core serves the offline robustness sweep and the tests; the experiments of the report run the
same loop through the real nodes.
"""

import dataclasses
import math
from typing import Any, Callable, Optional, Sequence

import numpy as np
import numpy.typing as npt

from pm_muscle_control.core.laws import Law
from pm_muscle_sim.model import disturbances as disturbance_model
from pm_muscle_sim.model.plant import MusclePlant, PlantParameters
from pm_muscle_sim.model.sensor import Potentiometer, PotentiometerParameters

FloatArray = npt.NDArray[np.floating[Any]]

RECOVERY_BAND_M = 0.5e-3
"""The band a disturbance's recovery time is measured into: ±0.5 mm of the reference."""


@dataclasses.dataclass(frozen=True)
class LoopRecord:
    """One closed-loop run, a sample per period.

    Time [s], reference and contraction [m], valve command [V].
    """

    time: FloatArray
    reference: FloatArray
    contraction: FloatArray
    voltage: FloatArray


def simulate_loop(law: Law, reference: Callable[[float], float], samples: int,
                  plant_params: PlantParameters, sample_time: float = 0.01,
                  sensor: Optional[PotentiometerParameters] = None,
                  changes: Sequence[disturbance_model.Change] = ()) -> LoopRecord:
    """Run ``law`` against the plant for ``samples`` periods; return a :class:`LoopRecord`.

    ``reference`` maps the time [s] to the reference [m]; ``sensor`` (a
    :class:`~pm_muscle_sim.model.sensor.PotentiometerParameters`) adds the potentiometer's noise
    and quantization to what the law sees, else it sees the true contraction.  ``changes``
    (:class:`~pm_muscle_sim.model.disturbances.Change`) are made at the start of their
    periods, after that period's measurement, as the simulator node makes them.
    """
    if samples < 2:
        raise ValueError(f'samples must be at least 2, got {samples!r}')
    plant = MusclePlant(plant_params)
    potentiometer = Potentiometer(sensor) if sensor is not None else None
    pending: dict[int, list[disturbance_model.Change]] = {}
    for change in changes:
        pending.setdefault(change.period, []).append(change)
    t = np.arange(samples) * sample_time
    r, y, u = np.empty(samples), np.empty(samples), np.empty(samples)
    for k in range(samples):
        true = plant.state.contraction
        y[k] = potentiometer.measure(true, k) if potentiometer is not None else true
        r[k] = reference(float(t[k]))
        u[k] = law.update(float(r[k]), float(y[k]))
        for change in pending.get(k, ()):
            disturbance_model.apply(plant, change)
        plant.advance(float(u[k]), sample_time)
    return LoopRecord(t, r, y, u)


def rms_error(reference: npt.ArrayLike, contraction: npt.ArrayLike,
              mask: Optional[npt.ArrayLike] = None) -> float:
    """Return the paper's eq. (15): sqrt(Σ_{i=1}^{N−1} (y_{i+1} − r_i)² / (N − 1)).

    ``reference`` and ``contraction`` are sampled together (r_i and y_i at sample i); the
    error pairs each reference with the measurement one period later, the first the command
    computed from it can affect.  ``mask`` (N − 1 booleans, one per pair i) restricts the sum
    to a window, e.g. the settled part; the mean is then over the pairs it keeps.
    """
    r = np.asarray(reference, dtype=float)
    y = np.asarray(contraction, dtype=float)
    if r.shape != y.shape or r.ndim != 1 or r.size < 2:
        raise ValueError('reference and contraction must be 1-D arrays of the same length >= 2')
    errors = y[1:] - r[:-1]
    if mask is not None:
        kept = np.asarray(mask, dtype=bool)
        if kept.shape != errors.shape:
            raise ValueError(f'mask must have {errors.size} elements, got {kept.size}')
        errors = errors[kept]
        if errors.size == 0:
            raise ValueError('the window keeps no sample')
    if not np.all(np.isfinite(errors)):
        raise ValueError('non-finite samples in the RMS window')
    return math.sqrt(float(np.mean(errors ** 2)))


def jump_indices(reference: npt.ArrayLike) -> npt.NDArray[np.intp]:
    """Return the samples at which the reference jumps (see :func:`settled_mask`)."""
    r = np.asarray(reference, dtype=float)
    changes = np.abs(np.diff(r))
    changes[~np.isfinite(changes)] = 0.0   # the last sample of a record has no reference
    threshold = max(1e-6, 10.0 * float(np.median(changes))) if changes.size else 1e-6
    return np.flatnonzero(changes > threshold) + 1


def settled_mask(reference: npt.ArrayLike, sample_time: float,
                 settle_time: float) -> npt.NDArray[np.bool_]:
    """Return the pairs of :func:`rms_error` at least ``settle_time`` after a reference jump.

    A jump is a change between consecutive references larger than 1 µm and than ten times
    their median change (a step or a square wave's edge, not the steady slope of a sine); the
    run's start counts as one, so a sine is settled ``settle_time`` after its start.
    """
    r = np.asarray(reference, dtype=float)
    last_jump = np.zeros(r.size)
    for index in jump_indices(r):
        last_jump[index:] = index
    since = (np.arange(r.size) - last_jump) * sample_time
    return since[:-1] >= settle_time - 1e-9


def settling_times(reference: npt.ArrayLike, contraction: npt.ArrayLike, sample_time: float,
                   band: float) -> FloatArray:
    """Return the settling time [s] after the start and after each reference jump.

    The settling time is how long after the jump the error y − r enters the ``band`` [m] for
    good, until the next jump or the end of the record; NaN where it never does.  For a step
    or a square wave (Figures 7 and 8: which law settles faster).
    """
    r = np.asarray(reference, dtype=float)
    y = np.asarray(contraction, dtype=float)
    if r.shape != y.shape or r.ndim != 1:
        raise ValueError('reference and contraction must be 1-D arrays of the same length')
    starts = [0, *jump_indices(r)]
    ends = starts[1:] + [r.size]
    times: list[float] = []
    for start, end in zip(starts, ends):
        outside = np.flatnonzero(~(np.abs(y[start:end] - r[start:end]) < band))
        if outside.size == 0:
            times.append(0.0)
        elif outside[-1] == end - start - 1:
            times.append(math.nan)
        else:
            times.append((outside[-1] + 1) * sample_time)
    return np.array(times)


@dataclasses.dataclass(frozen=True)
class DisturbanceResponse:
    """How a loop answered one disturbance (SI).

    ``peak_deviation`` is the largest |y − r| [m] from the disturbance to the next one (or the
    record's end), ``recovery_s`` how long after it |y − r| enters ±``band`` for good within
    that window (0 if it never leaves, NaN if it is not back by the window's end), ``iae``
    the integral of |y − r| over the window [m·s].
    """

    label: str
    at_s: float
    peak_deviation: float
    recovery_s: float
    iae: float
    window_s: float


def disturbance_responses(time: npt.ArrayLike, reference: npt.ArrayLike,
                          contraction: npt.ArrayLike, events: Sequence[tuple[str, float]],
                          band: float = RECOVERY_BAND_M) -> tuple[DisturbanceResponse, ...]:
    """Return a :class:`DisturbanceResponse` for each of ``events``, (label, time [s]) pairs.

    ``time``, ``reference`` and ``contraction`` are sampled together on a regular grid; the
    sample at an event's time is the last before it acts (a change acts from the start of its
    period), so each window starts at the sample after it.
    """
    t = np.asarray(time, dtype=float)
    error = np.abs(np.asarray(contraction, dtype=float) - np.asarray(reference, dtype=float))
    if t.ndim != 1 or t.size < 2 or error.shape != t.shape:
        raise ValueError('time, reference and contraction must be 1-D arrays of one length')
    ts = float(np.median(np.diff(t)))
    starts = [int(np.searchsorted(t, at - 0.5 * ts)) for _, at in events]
    if any(b < a for a, b in zip(starts, starts[1:])):
        raise ValueError('the events must be in time order')
    responses: list[DisturbanceResponse] = []
    for (label, at), start, end in zip(events, starts, starts[1:] + [t.size - 1]):
        window = error[start + 1:end + 1]       # the samples the change can move
        if window.size < 1 or not np.all(np.isfinite(window)):
            raise ValueError(f'{label} at {at:g} s: no finite samples after it')
        outside = np.flatnonzero(~(window < band))
        if outside.size == 0:
            recovery = 0.0
        elif outside[-1] == window.size - 1:
            recovery = math.nan
        else:
            recovery = float(outside[-1] + 2) * ts   # the first sample back, after t_k
        responses.append(DisturbanceResponse(label, float(at), float(window.max()), recovery,
                                             float(window.sum()) * ts, window.size * ts))
    return tuple(responses)
