"""The disturbances a bag records: the external force and the load, period by period (no ROS).

A closed-loop run with disturbances records ``external_force`` (std_msgs/Float64, N) and
``load_mass`` (std_msgs/Float64, kg), each message stamped with the period it acts from
(:mod:`~pm_muscle_ident.ros.closed_loop_recorder`); these read them back.
"""

import math
from typing import Any, Mapping, Optional, Sequence

import numpy as np
import numpy.typing as npt

from pm_muscle_control.files.yaml_file import FilePath
from pm_muscle_ident.files.bags import (bag_topics, BagError, DISTURBANCE_TOPICS, read_topics,
                                        resolve_topic)
from pm_muscle_sim.interface.names import EXTERNAL_FORCE, LOAD_MASS
from pm_muscle_sim.model.disturbances import Change

Array = npt.NDArray[Any]


def acting_in_periods(path: FilePath, topics: Mapping[str, Sequence[tuple[int, Any]]],
                      stamps: npt.NDArray[np.int64],
                      ) -> tuple[Optional[Array], Optional[Array], tuple[Change, ...]]:
    """Return the force and the load acting in each period, and their changes, from a bag.

    ``topics`` is :func:`~pm_muscle_ident.files.bags.read_bag`'s, ``stamps`` the periods'
    stamps [ns]; a value holds from its message's stamp to the next.  (None, None, ()) for a
    bag without disturbance topics.
    """
    if not topics[EXTERNAL_FORCE] and not topics[LOAD_MASS]:
        return None, None, ()
    held: dict[str, Array] = {}
    for name in (EXTERNAL_FORCE, LOAD_MASS):
        times = np.array([t for t, _ in topics[name]], dtype=np.int64)
        values = np.array([m.data for _, m in topics[name]], dtype=float)
        if not np.all(np.isfinite(values)):
            raise BagError(f'{path}: {name}: NaN or infinite values')
        if np.any(np.diff(times) < 0):
            raise BagError(f'{path}: {name}: its stamps go back')
        index = np.searchsorted(times, stamps, side='right') - 1
        held[name] = np.where(index >= 0, values[np.maximum(index, 0)], math.nan)
    force, load = held[EXTERNAL_FORCE], held[LOAD_MASS]
    # A value is held from its first message on, so a change is a step between finite values.
    force_steps = (force[1:] != force[:-1]) & np.isfinite(force[:-1])
    load_steps = (load[1:] != load[:-1]) & np.isfinite(load[:-1])
    changes: list[Change] = []
    for k in np.flatnonzero(force_steps | load_steps) + 1:
        new_force = force[k] if force_steps[k - 1] else None
        new_load = load[k] if load_steps[k - 1] else None
        labels = ([] if new_force is None else
                  [f'force {new_force:g} N' if new_force else 'force released'])
        labels += [] if new_load is None else [f'load {new_load:g} kg']
        changes.append(Change(int(k), None if new_force is None else float(new_force),
                              None if new_load is None else float(new_load), ', '.join(labels)))
    return force, load, tuple(changes)


def measured_disturbances(path: FilePath) -> list[str]:
    """Return a line for each disturbance a bag records (``external_force``, ``load_mass``).

    A fit takes the valve voltage as its only input: a recorded force or load change is a
    measured input it leaves out, whose response then sits in the fit's residuals.
    """
    available, _ = bag_topics(path)
    found = {name: resolve_topic(path, available, name, (msgtype,))
             for name, msgtype in DISTURBANCE_TOPICS.items()}
    if not any(found.values()):
        return []
    messages = read_topics(path, [topic for topic in found.values() if topic])
    lines: list[str] = []
    forces = [m.data for _, m in messages.get(found[EXTERNAL_FORCE] or '', [])]
    if any(force != 0.0 for force in forces):
        lines.append(f'{path}: {found[EXTERNAL_FORCE]} records an external force (up to '
                     f'{max(map(abs, forces)):g} N): a measured disturbance, not an input of '
                     'the fit; its response is part of the residuals')
    loads = [m.data for _, m in messages.get(found[LOAD_MASS] or '', [])]
    if len(set(loads)) > 1:
        lines.append(f'{path}: {found[LOAD_MASS]} records the load changing ('
                     + ' -> '.join(f'{load:g}' for load in loads) + ' kg): one model is '
                     'fitted to every load of the record')
    return lines
