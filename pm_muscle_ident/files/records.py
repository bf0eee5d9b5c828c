"""The records of recorded experiments: bags read back as arrays on the sample grid (no ROS).

:func:`identification_data` gives a PRBS experiment's input and output for a fit;
:func:`closed_loop_data` a closed-loop run's reference, measurement and command for eq. (15).
"""

import dataclasses
import math
from typing import Any, Iterable, Mapping, Optional, Sequence

import numpy as np
import numpy.typing as npt

from pm_muscle_control.core.closed_loop import (disturbance_responses, DisturbanceResponse,
                                                RECOVERY_BAND_M, rms_error, settled_mask)
from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.core.model_choices import LOAD_RANGE_KG, SUPPLY_RANGE_BAR
from pm_muscle_ident.files.bags import (bag_topics, BagError, read_bag, read_serialized,
                                        resolve_topic, typestore)
from pm_muscle_ident.files.recorded_disturbances import acting_in_periods
from pm_muscle_sim.interface import cdr
from pm_muscle_sim.interface.names import (JOINT_NAME, MUSCLE_STATE, TRACKED_REFERENCE,
                                           VALVE_VOLTAGE)
from pm_muscle_sim.interface.stamps import cdr_byte_order, NS_PER_S, stamp_ns
from pm_muscle_sim.model.checks import check_number
from pm_muscle_sim.model.disturbances import Change


Array = npt.NDArray[Any]
Source = tuple[Optional[str], tuple[str, ...]]
"""A JointState's source: (its header frame id, its joints sorted)."""

MAX_MISSING_FRACTION = 0.05
"""The largest share of missing measurements a fit accepts (they are bridged)."""
MAX_GAP_S = 0.1
"""The longest gap in the measurements that is bridged [s]; a longer one is refused."""
MAX_JITTER_PERIODS = 0.35
"""The largest p99 stamp jitter accepted, in sample periods (beyond it samples get confused)."""
MAX_DUPLICATE_FRACTION = 0.05
"""The largest share of measurements dropped for sharing a grid instant with another: beyond
it the topic carries more measurements than periods (two sources), and a fit is refused."""

COMMAND_TYPES = ('std_msgs/msg/Float64',)
MEASUREMENT_TYPES = ('sensor_msgs/msg/JointState', 'std_msgs/msg/Float64')
MEASUREMENT_NAMES = (MUSCLE_STATE, 'muscle_length')
"""Where a measurement is looked for: the package's JointState, or a DAQ's Float64 [m]."""
REFERENCE_TOPICS = ((TRACKED_REFERENCE, ('sensor_msgs/msg/JointState',)),
                    ('reference', ('std_msgs/msg/Float64',)))
"""Where a closed-loop record's reference is looked for: the controller's tracked reference
(stamped with the measurement it answered), else the reference it was sent [m]."""


@dataclasses.dataclass(frozen=True)
class Timing:
    """What aligning a record on its sample grid did.

    Attributes
    ----------
    jitter_p99_s:
        p99 of |stamp − grid instant| over the measurements [s].
    bridged:
        Grid instants without a measurement, filled by linear interpolation.
    duplicates:
        Measurements dropped because another one had the same grid instant.
    longest_gap_s:
        The longest time between two kept measurements [s].

    """

    jitter_p99_s: float
    bridged: int
    duplicates: int
    longest_gap_s: float

    def summary(self) -> str:
        """Return the alignment as one line of text."""
        return (f'jitter p99 {self.jitter_p99_s * 1e3:.2f} ms, {self.bridged} samples '
                f'bridged, {self.duplicates} duplicates dropped, longest gap '
                f'{self.longest_gap_s * 1e3:.0f} ms')


@dataclasses.dataclass(frozen=True)
class IdentificationData:
    """A PRBS experiment on its sample grid: u [V] held from sample k to k + 1, y [m] at k.

    ``condition`` is the bag's (or the one given), ``topics`` the bag topics read and
    ``timing`` what the alignment did.  ``reference`` is a closed-loop record's reference
    r [m] on the grid (NaN before the first), None for an open-loop record.
    """

    u: Array
    y: Array
    condition: dict[str, Any]
    topics: tuple[str, str]
    timing: Timing
    reference: Optional[Array] = None

    @property
    def closed_loop(self) -> bool:
        """Whether a controller closed the loop: the record has its reference."""
        return self.reference is not None


def _measurements(path: FilePath, topic: str, msgtype: str,
                  serialized: tuple[npt.NDArray[np.int64], list[bytes]], joint: Optional[str],
                  time: str, source: Optional[str] = None,
                  sample_time: float = 0.01) -> tuple[npt.NDArray[np.int64], Array]:
    """Return (stamps [ns], values) of the measurement ``topic``, read from its CDR bytes.

    A JointState topic must carry one source (one header frame id and one set of joints):
    with several, ``source`` names the one to read (:func:`_one_source`).
    """
    received, messages = serialized
    if msgtype == 'std_msgs/msg/Float64':
        if source is not None:
            raise BagError(f'{path}: {topic} is a std_msgs/Float64, which has no frame id or '
                           'joints to name a source by: drop --source')
        # No header: a Float64 is timed by when it was recorded.
        return received, _float64_values(path, topic, messages)
    try:
        layout = cdr.joint_state_layout(messages[0])
    except ValueError as error:
        raise BagError(f'{path}: {topic}: message 0: {error}') from None
    columns = None if layout is None else _uniform_rows(messages, layout[1])
    if layout is None or columns is None:
        stamps, values, sources = _joint_states_one_by_one(path, topic, msgtype, messages,
                                                           joint)
        chosen, keep = _one_source(path, topic, sources, source,
                                   stamps if time == 'header' else received, sample_time)
        if keep is not None:
            stamps, values, received = stamps[keep], values[keep], received[keep]
        for key in (sources if chosen is None else (chosen,)):
            _joint_index(path, topic, joint, key[1], len(key[1]))
    else:
        order, start, count, names = layout
        _one_source(path, topic, {_source_of(messages[0], names): np.arange(len(messages))},
                    source)
        index = _joint_index(path, topic, joint, names, count)
        stamps = (columns[:, 4:8].copy().view(order + 'i4').ravel().astype(np.int64) * NS_PER_S
                  + columns[:, 8:12].copy().view(order + 'u4').ravel())
        offset = start + 8 * index
        values = columns[:, offset:offset + 8].copy().view(order + 'f8').ravel().astype(float)
    return (stamps if time == 'header' else received), values


def _source_of(data: bytes, names: Iterable[str]) -> Source:
    """Return the source of a serialized JointState: (its header frame id, its joints sorted).

    The order of the joints may change from message to message (one publisher's dict).
    """
    try:
        frame_id = cdr.header_frame_id(data)
    except ValueError:
        frame_id = None
    return frame_id, tuple(sorted(names))


def _one_source(path: FilePath, topic: str, sources: Mapping[Source, npt.NDArray[np.intp]],
                chosen: Optional[str], stamps: Optional[npt.NDArray[np.int64]] = None,
                sample_time: Optional[float] = None,
                ) -> tuple[Optional[Source], Optional[npt.NDArray[np.intp]]]:
    """Return the source to read and the indexes of its messages (None: all of them).

    ``sources`` maps (frame id, joints) to the indexes of their messages.  A second source
    on the topic (another publisher, another sensor) takes sample slots of the first and
    gives a wrong record: sources with messages in one period (``stamps`` [ns] on periods
    of ``sample_time``), however few, are refused unless ``chosen`` names one by its frame
    id or one of its joints.  (One DAQ whose joints vary from message to message, one
    message a period, is one source.)  A ``chosen`` that matches no source is refused too.
    """
    listing = '; '.join(f'frame_id {frame_id!r} with joints {list(names)}: {len(where)} messages'
                        for (frame_id, names), where in sorted(sources.items(), key=str))
    if chosen is not None:
        matches = [key for key in sources if key[0] == chosen] or \
            [key for key in sources if chosen in key[1]]
        if len(matches) != 1:
            raise BagError(f'{path}: {topic}: {"no" if not matches else "more than one"} '
                           f'source is {chosen!r} (the sources: {listing})')
        return matches[0], None if len(sources) == 1 else np.sort(sources[matches[0]])
    if len(sources) > 1 and stamps is not None and sample_time is not None:
        period = np.rint((stamps - stamps.min()) / (sample_time * NS_PER_S)).astype(np.int64)
        source = np.empty(stamps.size, dtype=np.int64)
        for number, where in enumerate(sources.values()):
            source[where] = number
        periods, owners = np.unique(np.unique(np.c_[period, source], axis=0)[:, 0],
                                    return_counts=True)
        shared = int(np.sum(owners > 1))
        if shared:
            raise BagError(f'{path}: {topic} has messages from {len(sources)} sources in '
                           f'{shared} of its {periods.size} periods ({listing}): name the '
                           'one to fit with --source FRAME_ID or --source JOINT')
    return None, None


def _uniform_rows(messages: Sequence[bytes], prefix: int) -> Optional[npt.NDArray[np.uint8]]:
    """Return the messages as the rows of a byte matrix if they share one layout, else None.

    One layout: the same length, and the same bytes but for the stamp up to ``prefix`` (the
    encapsulation, frame id, joint names and the count of positions).
    """
    size = len(messages[0])
    if any(len(data) != size for data in messages):
        return None
    rows = np.frombuffer(b''.join(messages), dtype=np.uint8).reshape(len(messages), size)
    fixed = rows[:, np.r_[0:4, 12:prefix]]
    return rows if np.all(fixed == fixed[0]) else None


def _joint_index(path: FilePath, topic: str, joint: Optional[str], names: Sequence[str],
                 count: int) -> int:
    """Return the index of the joint to read in ``names``; refuse names without it."""
    name = joint or default_joint(names)
    if name not in names or count != len(names):
        raise BagError(f'{path}: {topic} has no position of joint {name!r} (joints '
                       f'{list(names)}); choose one with --joint')
    return names.index(name)


def _joint_states_one_by_one(path: FilePath, topic: str, msgtype: str, messages: Sequence[bytes],
                             joint: Optional[str],
                             ) -> tuple[npt.NDArray[np.int64], Array,
                                        dict[Source, npt.NDArray[np.intp]]]:
    """Return (stamps, values, {source: indexes}) of JointStates of different layouts.

    A message without ``joint`` has the value NaN.
    """
    stamps = np.empty(len(messages), dtype=np.int64)
    values = np.full(len(messages), math.nan)
    sources: dict[Source, list[int]] = {}
    # the joint's index by the joint names (None: it has not the joint)
    known: dict[tuple[str, ...], Optional[int]] = {}
    for k, data in enumerate(messages):
        try:
            reading = cdr.joint_state(data, names=True)
        except ValueError as error:
            raise BagError(f'{path}: {topic}: message {k}: {error}') from None
        if reading is None:
            message = typestore().deserialize_cdr(bytes(data), msgtype)
            sec, nanosec = message.header.stamp.sec, message.header.stamp.nanosec
            position, names = tuple(message.position), tuple(message.name)
            source = (message.header.frame_id, tuple(sorted(names)))
        else:
            sec, nanosec, position, names = reading
            source = _source_of(data, names)
        sources.setdefault(source, []).append(k)
        if len(position) != len(names):
            raise BagError(f'{path}: {topic}: message {k} has {len(position)} positions for '
                           f'{len(names)} joints')
        stamps[k] = sec * NS_PER_S + nanosec
        if names not in known:
            name = joint or default_joint(names)
            known[names] = names.index(name) if name in names else None
        index = known[names]
        if index is not None:
            values[k] = position[index]
    return stamps, values, {key: np.array(where) for key, where in sources.items()}


def _float64_values(path: FilePath, topic: str, messages: Sequence[bytes]) -> Array:
    """Return the values of serialized std_msgs/Float64 messages as an array."""
    if all(len(data) == 12 for data in messages):
        rows = np.frombuffer(b''.join(messages), dtype=np.uint8).reshape(len(messages), 12)
        order = cdr_byte_order(messages[0])
        if order is not None and np.all(rows[:, :4] == rows[0, :4]):
            return rows[:, 4:].copy().view(order + 'f8').ravel().astype(float)
    values = np.empty(len(messages))
    for k, data in enumerate(messages):
        try:
            value = cdr.float64(data)
        except ValueError as error:
            raise BagError(f'{path}: {topic}: message {k}: {error}') from None
        values[k] = (typestore().deserialize_cdr(bytes(data), 'std_msgs/msg/Float64').data
                     if value is None else value)
    return values


def default_joint(names: Sequence[str]) -> str:
    """Return the joint a JointState's position is read from: the package's, or the only one."""
    if JOINT_NAME in names or len(names) != 1:
        return JOINT_NAME
    return names[0]


def align_on_grid(path: FilePath, times_ns: npt.NDArray[np.int64], values: Array,
                  sample_time: float) -> tuple[Array, Array, Timing]:
    """Return (grid times [s], values on the grid, :class:`Timing`) of stamped samples.

    Each sample is taken at the nearest instant of a grid that starts at the first sample and
    is phased by the stamps' median offset; a second sample at the same instant is dropped,
    instants without one are bridged linearly.
    Raises :class:`BagError` for a record too broken to fit, saying why.
    """
    order = np.argsort(times_ns, kind='stable')
    seconds = (times_ns[order] - times_ns[order][0]) / NS_PER_S
    values = values[order]
    # The grid's phase is the stamps' median offset, not the first stamp's own jitter.
    phase = float(np.median(seconds - np.rint(seconds / sample_time) * sample_time))
    seconds = seconds - phase
    index = np.rint(seconds / sample_time).astype(np.int64)
    shift = int(index[0])
    seconds -= shift * sample_time
    index -= shift
    first = np.ones(index.size, dtype=bool)
    first[1:] = index[1:] != index[:-1]
    duplicates = int(index.size - first.sum())
    _check_the_period(path, seconds, sample_time)
    index, seconds, values = index[first], seconds[first], values[first]
    jitter = np.abs(seconds - index * sample_time)
    jitter_p99 = float(np.percentile(jitter, 99)) if jitter.size else 0.0
    if jitter_p99 > MAX_JITTER_PERIODS * sample_time + 1e-9:      # a ns of rounding spared
        raise BagError(f'{path}: the stamps jitter by {jitter_p99 * 1e3:.2f} ms (p99), more than '
                       f'{MAX_JITTER_PERIODS:g} of the {sample_time:g} s period')
    if duplicates > MAX_DUPLICATE_FRACTION * first.size:
        raise BagError(f'{path}: {duplicates} of {first.size} measurements share their '
                       f'{sample_time:g} s period with another (at most '
                       f'{MAX_DUPLICATE_FRACTION:.0%}): more measurements than periods, as from '
                       'two sources on one topic that the messages do not tell apart (one frame '
                       'id, one set of joints): record one source')
    grid = np.arange(index[-1] + 1)
    gaps = np.diff(index) * sample_time if index.size > 1 else np.zeros(1)
    longest = float(gaps.max()) if gaps.size else 0.0
    missing = int(grid.size - index.size)
    if longest > MAX_GAP_S + 1e-9 or missing > MAX_MISSING_FRACTION * grid.size:
        raise BagError(f'{path}: too broken to fit: {missing} of {grid.size} measurements '
                       f'missing, the longest gap {longest * 1e3:.0f} ms (at most '
                       f'{MAX_MISSING_FRACTION:.0%} and {MAX_GAP_S * 1e3:.0f} ms are bridged)')
    filled = np.interp(grid, index, values)
    start = times_ns[order][0] / NS_PER_S + phase + shift * sample_time
    return start + grid * sample_time, filled, Timing(jitter_p99, missing, duplicates, longest)


def _check_the_period(path: FilePath, seconds: Array, sample_time: float) -> None:
    """Refuse measurements regularly spaced by another period than ``sample_time``.

    They are named as such (a --sample-time that is not the record's), not as the gaps or
    the jitter they would be on the grid of ``sample_time``.
    """
    steps = np.diff(seconds)
    if steps.size < 2:
        return
    typical = float(np.median(steps))
    regular = np.mean(np.abs(steps - typical) <= 0.25 * typical) >= 0.8
    if regular and typical > 0 and abs(typical / sample_time - 1) > 0.25:
        raise BagError(f'{path}: the measurements come every {typical:.6g} s, not every '
                       f'{sample_time:g} s: give the record’s sample time with --sample-time')


def check_stamps_in_order(path: FilePath, times_ns: npt.NDArray[np.int64], sample_time: float,
                          received_ns: Optional[npt.NDArray[np.int64]] = None) -> None:
    """Refuse measurement stamps that go back by more than the jitter a fit accepts.

    ``times_ns`` are in the order the bag recorded them.  A stamp earlier than one before it
    by more than :data:`MAX_JITTER_PERIODS` of a period is a clock that jumped (a stepped or
    reversed stamp source), which aligning on a grid would turn into a wrong record: raises
    :class:`BagError` saying where and by how much.  ``received_ns``, the receive times of
    header stamps, are named as the way out when they are in order.
    """
    tolerance = round(MAX_JITTER_PERIODS * sample_time * NS_PER_S)
    back, latest = _steps_back(times_ns, tolerance)
    if back.size:
        k = int(back[0]) + 1
        hint = ''
        if received_ns is not None and not _steps_back(received_ns, tolerance)[0].size:
            hint = ('; its receive times are in order: --time receive times the measurements '
                    'by them')
        behind = latest[k - 1] - times_ns[k]
        raise BagError(f'{path}: the measurement stamps go back by {behind / NS_PER_S:.3f} s '
                       f'at {(latest[k - 1] - times_ns[0]) / NS_PER_S:.2f} s into the record '
                       f'(measurement {k + 1} of {times_ns.size}; {back.size} go back in all), '
                       f'more than the {MAX_JITTER_PERIODS:g} of a period of jitter a fit '
                       f'accepts{hint}')


def _steps_back(times_ns: npt.NDArray[np.int64], tolerance: int,
                ) -> tuple[npt.NDArray[np.intp], npt.NDArray[np.int64]]:
    """Return (indexes k where time k + 1 is behind the latest before it, the running latest).

    Behind by more than ``tolerance`` [ns].
    """
    if times_ns.size < 2:
        return np.zeros(0, dtype=np.int64), times_ns
    latest = np.maximum.accumulate(times_ns)
    return np.flatnonzero(latest[:-1] - times_ns[1:] > tolerance), latest


def bag_condition(path: FilePath, condition: Mapping[str, Any], load_kg: Optional[float] = None,
                  supply_bar: Optional[float] = None) -> tuple[float, float]:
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
    checked: list[float] = []
    for what, value, (low, high) in (('load_kg', load, LOAD_RANGE_KG),
                                     ('supply_pressure_bar', supply, SUPPLY_RANGE_BAR)):
        checked.append(check_number(f"{path}: the bag's condition {what}", value, low, high,
                                    error=ValueError))
    return checked[0], checked[1]


def identification_data(path: FilePath, sample_time: float = 0.01,
                        command_topic: Optional[str] = None,
                        measurement_topic: Optional[str] = None, joint: Optional[str] = None,
                        time: str = 'header', source: Optional[str] = None,
                        ) -> IdentificationData:
    """Return the :class:`IdentificationData` of a bag: u and y on a grid of ``sample_time``.

    The command (std_msgs/Float64, V) and the measurement (sensor_msgs/JointState with the
    muscle's joint, or std_msgs/Float64, m) are found by name under any namespace, or named by
    ``command_topic``, ``measurement_topic`` and ``joint``; a measurement topic with several
    sources is refused unless ``source`` names one (a frame id or a joint).  Measurements
    are timed by their header stamps (``time='receive'``: when the bag recorded them),
    aligned on the grid (:func:`align_on_grid`); u(k) is the last command recorded before
    the middle of period k, as the valve held it (zero-order hold).  A bag with a
    controller's ``tracked_reference`` (or ``reference``) under the same namespace is a
    closed-loop record: its reference is read too, held as the commands are.  Raises
    :class:`BagError` naming the problem.
    """
    if time not in ('header', 'receive'):
        raise ValueError(f"time must be 'header' or 'receive', got {time!r}")
    available, condition = bag_topics(path)
    command = resolve_topic(path, available, VALVE_VOLTAGE, COMMAND_TYPES, command_topic,
                            '--command-topic')
    measurement = measurement_topic and resolve_topic(
        path, available, None, MEASUREMENT_TYPES, measurement_topic)
    for name in MEASUREMENT_NAMES:
        measurement = measurement or resolve_topic(path, available, name, MEASUREMENT_TYPES,
                                                   option='--measurement-topic')
    listing = ', '.join(f'{t} ({m})' for t, m in sorted(available.items()))
    if command is None or measurement is None:
        missing = 'valve_voltage' if command is None else 'muscle_state'
        raise BagError(f'{path}: no {missing} messages: no topic of that name and type '
                       f'(name one with --{"command" if command is None else "measurement"}'
                       f'-topic); the bag has {listing or "no topics"}')
    reference = _reference_topic(path, available, command)
    messages = read_serialized(path, (command, measurement) + ((reference,) if reference else ()))
    for topic in (command, measurement):
        if not messages[topic][1]:
            raise BagError(f'{path}: no {topic.lstrip("/")} messages')
    times, y = _measurements(path, measurement, available[measurement], messages[measurement],
                             joint, time, source, sample_time)
    command_times = messages[command][0]
    u_values = _float64_values(path, command, messages[command][1])
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(u_values))):
        raise BagError(f'{path}: NaN or infinite samples')
    check_stamps_in_order(path, times, sample_time,
                          messages[measurement][0] if time == 'header' else None)
    grid, y, timing = align_on_grid(path, times, y, sample_time)
    order = np.argsort(command_times, kind='stable')
    held = np.searchsorted(command_times[order] / NS_PER_S, grid + 0.5 * sample_time,
                           side='right') - 1
    answered = held >= 0
    if answered.sum() < 2:
        raise BagError(f'{path}: the valve commands do not answer the measurements')
    u = u_values[order][held[answered]]
    r = None
    if reference is not None and messages[reference][1]:
        r = _held_on_grid(path, reference, available[reference], messages[reference],
                          grid[answered], sample_time, time)
    return IdentificationData(u, y[answered], condition, (command, measurement), timing, r)


def _reference_topic(path: FilePath, available: Mapping[str, str], command: str) -> Optional[str]:
    """Return the reference topic beside ``command`` (same namespace), or None."""
    namespace = command[:command.rfind('/') + 1]
    for name, msgtypes in REFERENCE_TOPICS:
        topic = namespace + name
        if available.get(topic) in msgtypes:
            return topic
    return None


def _held_on_grid(path: FilePath, topic: str, msgtype: str,
                  serialized: tuple[npt.NDArray[np.int64], list[bytes]], grid: Array,
                  sample_time: float, time: str) -> Array:
    """Return a topic's value held at each grid instant: the last before its period's middle.

    NaN before the first; a JointState is timed as the measurements are (``time``), a Float64
    by when the bag received it.
    """
    times, values = _measurements(path, topic, msgtype, serialized, None, time)
    if not np.all(np.isfinite(values)):
        raise BagError(f'{path}: {topic}: NaN or infinite samples')
    order = np.argsort(times, kind='stable')
    held = np.searchsorted(times[order] / NS_PER_S, grid + 0.5 * sample_time,
                           side='right') - 1
    out = np.full(grid.size, math.nan)
    out[held >= 0] = values[order][held[held >= 0]]
    return out


@dataclasses.dataclass(frozen=True)
class ClosedLoopData:
    """A recorded closed-loop run on the measurement grid.

    Time from the run's start [s], reference r_k and measured contraction y_k [m], valve
    command u_k [V], muscle pressure [Pa] (NaN where not recorded), and the bag's condition.
    A run with disturbances also has the external force [N] and the load [kg] that acted in
    each period k (from t_k to t_k+1; NaN where the bag records none) and ``changes``, the
    periods at which either changed, as
    :class:`~pm_muscle_sim.model.disturbances.Change` items.
    """

    time: Array
    reference: Array
    contraction: Array
    voltage: Array
    pressure: Array
    condition: dict[str, Any]
    force: Optional[Array] = None
    load: Optional[Array] = None
    changes: tuple[Change, ...] = ()

    @property
    def events(self) -> list[tuple[str, float]]:
        """Return (label, time [s]) of each recorded change: where a response is measured."""
        ts = float(np.median(np.diff(self.time)))
        return [(change.label, change.period * ts) for change in self.changes]

    def responses(self, band: float = RECOVERY_BAND_M) -> tuple[DisturbanceResponse, ...]:
        """Return the loop's response to each recorded change (none: ``()``).

        :class:`~pm_muscle_control.core.closed_loop.DisturbanceResponse` items, each measured
        from the period its change acted from.
        """
        if not self.changes:
            return ()
        return disturbance_responses(self.time, self.reference, self.contraction, self.events,
                                     band)

    def rms(self, settle_time: Optional[float] = None) -> float:
        """Return eq. (15) [m] over the whole run, or only ``settle_time`` after each jump."""
        mask = None
        if settle_time is not None:
            ts = float(np.median(np.diff(self.time)))
            mask = settled_mask(self.reference, ts, settle_time)
        return rms_error(self.reference, self.contraction, mask)


def closed_loop_data(path: FilePath, samples: Optional[int] = None) -> ClosedLoopData:
    """Read a closed-loop bag; return its :class:`ClosedLoopData`.

    The run starts at the first ``tracked_reference``; each reference is paired with the
    measurement of the same stamp, each command with the reference it answered.  Raises
    :class:`~pm_muscle_ident.files.bags.BagError` naming the problem (a missing topic, a gap, a
    non-finite sample, fewer than ``samples`` samples).
    """
    condition, topics = read_bag(path)
    for topic in ('tracked_reference', 'muscle_state', 'valve_voltage'):
        if not topics[topic]:
            raise BagError(f'{path}: no {topic} messages')
    references = {stamp_ns(m): m.position[0] for _, m in topics['tracked_reference']}
    states = {stamp_ns(m): m.position[0] for _, m in topics['muscle_state']}
    pressures = {stamp_ns(m): m.fluid_pressure for _, m in topics['muscle_pressure']}
    commands = {t: m.data for t, m in topics['valve_voltage']}
    start = min(references)
    stamps = sorted(t for t in states if t >= start)
    if not stamps or stamps[0] != start:
        raise BagError(f'{path}: the measurement that starts the run is missing')
    if samples is not None:
        if len(stamps) < samples:
            raise BagError(f'{path}: {len(stamps)} measurements from the start, expected '
                           f'{samples}')
        stamps = stamps[:samples]
    grid = np.array(stamps, dtype=np.int64)
    steps = np.diff(grid)
    if steps.size == 0 or np.any(steps != steps[0]):
        raise BagError(f'{path}: the measurements are not on a regular grid (a gap?)')
    missing = [t for t in grid[:-1] if t not in references or t not in commands]
    if missing:
        raise BagError(f'{path}: {len(missing)} periods without a reference or a command '
                       f'(first at {(missing[0] - start) / NS_PER_S:.2f} s)')
    r = np.array([references.get(int(t), math.nan) for t in grid])
    u = np.array([commands.get(int(t), math.nan) for t in grid])
    y = np.array([states[int(t)] for t in grid])
    p = np.array([pressures.get(int(t), math.nan) for t in grid])
    if not (np.all(np.isfinite(r[:-1])) and np.all(np.isfinite(y)) and
            np.all(np.isfinite(u[:-1]))):
        raise BagError(f'{path}: NaN or infinite samples')
    acting = acting_in_periods(path, topics, grid)
    return ClosedLoopData((grid - start) / NS_PER_S, r, y, u, p, condition, *acting)
