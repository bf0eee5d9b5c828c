"""External disturbances of a run: force steps and pulses on the muscle, load steps (no ROS).

A :class:`Disturbance` is what a case file lists: a force [N] along the muscle's axis
(positive extending it) from ``at_s`` on, or for ``duration_s`` only (a pulse, after which the
force returns to what it was), or a new load mass [kg] from ``at_s`` on.  On a run's sample
grid they become :class:`Change` items, each acting from the start of one control period,
which :func:`apply` makes on a :class:`~pm_muscle_sim.model.plant.MusclePlant`: the order
the simulator node applies what it receives, and the one its replays on the plant core use.
"""

import dataclasses
import math
from typing import Iterable, Optional, Sequence

from pm_muscle_sim.model import plant as plant_model
from pm_muscle_sim.model.checks import check_number

MAX_EXTERNAL_FORCE_N = 500.0
"""The largest external force [N] the simulator applies by default (its
``max_external_force_n``), and the largest a case file may ask for."""
_KEYS = {'at_s', 'force_n', 'duration_s', 'load_kg'}


@dataclasses.dataclass(frozen=True)
class Disturbance:
    """A force step or pulse, or a load step, at ``at_s`` [s] from a run's start."""

    at_s: float
    force_n: Optional[float] = None
    duration_s: Optional[float] = None
    load_kg: Optional[float] = None

    @property
    def is_force(self) -> bool:
        """Whether this is a force step or pulse (else a load step)."""
        return self.force_n is not None

    @property
    def end_s(self) -> float:
        """When it stops changing anything [s]: a pulse's end, else its start."""
        return self.at_s + (self.duration_s or 0.0)

    def describe(self) -> str:
        """Return a short text: ``force 20 N for 10 s at 20 s``, ``load 6 kg at 40 s``."""
        if self.is_force:
            span = f' for {self.duration_s:g} s' if self.duration_s is not None else ''
            return f'force {self.force_n:g} N{span} at {self.at_s:g} s'
        return f'load {self.load_kg:g} kg at {self.at_s:g} s'

    def to_document(self) -> dict[str, float]:
        """Return the case file's mapping of this disturbance."""
        return {key: value for key, value in dataclasses.asdict(self).items()
                if value is not None}


@dataclasses.dataclass(frozen=True)
class Change:
    """What changes from the start of control period ``period`` (0 is the run's start).

    ``force_n`` is the new external force [N] or None (unchanged), ``load_kg`` the new load
    or None; ``label`` says what it is (``force 20 N``, ``force released``, ``load 6 kg``).
    """

    period: int
    force_n: Optional[float]
    load_kg: Optional[float]
    label: str


def parse_disturbance(entry: object, where: str, max_force_n: float = MAX_EXTERNAL_FORCE_N,
                      error: type = ValueError) -> Disturbance:
    """Return the :class:`Disturbance` of a case file's mapping; raise ``error`` saying why.

    ``{at_s, force_n[, duration_s]}`` or ``{at_s, load_kg}``; every value finite and in range.
    """
    if not isinstance(entry, dict):
        raise error(f'{where} must be a mapping with at_s and force_n or load_kg')
    unknown = sorted(set(map(str, entry)) - _KEYS)
    if unknown:
        raise error(f'{where}: unknown key(s) {", ".join(unknown)} (known: at_s, force_n, '
                    'duration_s, load_kg)')
    if 'at_s' not in entry:
        raise error(f'{where}: missing at_s')
    if ('force_n' in entry) == ('load_kg' in entry):
        raise error(f'{where}: give force_n (a force step or pulse) or load_kg (a load step), '
                    'exactly one')
    if 'duration_s' in entry and 'load_kg' in entry:
        raise error(f'{where}: duration_s belongs to a force pulse, not to a load step')

    def number(key: str, low: Optional[float] = None, high: Optional[float] = None,
               above: Optional[float] = None) -> Optional[float]:
        if key not in entry:
            return None
        return float(check_number(f'{where}.{key}', entry[key], low, high, above=above,
                                  error=error))
    return Disturbance(
        at_s=number('at_s', 0.0) or 0.0,
        force_n=number('force_n', -max_force_n, max_force_n),
        duration_s=number('duration_s', above=0.0),
        load_kg=number('load_kg', plant_model.MIN_LOAD_KG, plant_model.MAX_LOAD_KG))


def check_schedule(disturbances: Sequence[Disturbance], duration_s: float, sample_time: float,
                   where: str, error: type = ValueError) -> None:
    """Raise ``error`` unless the disturbances fit in a run of ``duration_s`` [s], in order.

    Each starts inside the run, after the first period (so the run starts undisturbed), and
    after the one before it; a pulse ends inside the run, and no force starts inside one.
    No two changes (a start, a pulse's end) fall on one period.
    """
    last_start = -1
    last_force_end = -math.inf
    taken: dict[int, str] = {}
    for index, item in enumerate(disturbances):
        label = f'{where}[{index}] ({item.describe()})'
        if not sample_time <= item.at_s < duration_s:
            raise error(f'{label}: at_s must be inside the run, from one period '
                        f'({sample_time:g} s) to before its end ({duration_s:g} s)')
        if item.end_s >= duration_s:
            raise error(f'{label}: the pulse must end before the run does ({duration_s:g} s)')
        if item.is_force and item.at_s < last_force_end:
            raise error(f'{label}: starts before the previous force pulse ends')
        start = _period(item.at_s, sample_time)
        if start <= last_start:
            raise error(f'{label}: the disturbances must be in time order, one per period')
        last_start = start
        periods = [start]
        if item.is_force:
            last_force_end = item.end_s
            if item.duration_s is not None:
                periods.append(_period(item.end_s, sample_time))
        for period in periods:
            if period in taken:
                raise error(f'{label}: changes on the period of {taken[period]} '
                            f'({period * sample_time:g} s): one change a period')
            taken[period] = item.describe()


def changes(disturbances: Iterable[Disturbance], sample_time: float,
            initial_force_n: float = 0.0) -> tuple[Change, ...]:
    """Return the :class:`Change` items of ``disturbances`` on a grid of ``sample_time`` [s].

    Each acts from the period nearest to its time; a pulse adds a second change at its end
    that restores the force before it.  In time order.
    """
    result: list[Change] = []
    force = initial_force_n
    for item in disturbances:
        period = _period(item.at_s, sample_time)
        if item.force_n is not None:
            before, force = force, item.force_n
            result.append(Change(period, force, None, f'force {force:g} N'))
            if item.duration_s is not None:
                force = before
                result.append(Change(_period(item.end_s, sample_time), force, None,
                                     'force released' if force == 0.0 else
                                     f'force back to {force:g} N'))
        else:
            result.append(Change(period, None, item.load_kg, f'load {item.load_kg:g} kg'))
    return tuple(sorted(result, key=lambda change: change.period))


def apply(plant: 'plant_model.MusclePlant', change: Change) -> None:
    """Make ``change`` on ``plant``: its external force, or its load (the state carries over)."""
    if change.force_n is not None:
        plant.external_force = change.force_n
    if change.load_kg is not None:
        plant.params = dataclasses.replace(plant.params, load_kg=change.load_kg)


def _period(seconds: float, sample_time: float) -> int:
    return int(math.floor(seconds / sample_time + 0.5))
