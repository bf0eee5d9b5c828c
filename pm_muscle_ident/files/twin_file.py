"""A twin's files: its records read from bags, and the simulator parameters file it writes.

The parameters file is one that ``ros2 run pm_muscle simulator --ros-args --params-file
RIG.yaml`` loads unchanged: ``/**/pm_muscle_sim: ros__parameters: {model, valve, effects,
muscle}``, headed by comments naming the bags and the fit.  :func:`read_rig` reads the rig
back from it (or from any simulator parameters file) for ``pm-muscle design --verify-on``.
No ROS import.
"""

from __future__ import annotations

import dataclasses
import math
import os
import tempfile
import typing

import numpy as np
import yaml

from pm_muscle_control.files.yaml_file import read_yaml_mapping
from pm_muscle_ident.core.twin import TwinFit, TwinRecord
from pm_muscle_ident.files.recorded_disturbances import measured_disturbances
from pm_muscle_ident.files.records import bag_condition, identification_data
from pm_muscle_sim.model import effects as effects_model, muscle as muscle_model, units
from pm_muscle_sim.model import valve as valve_model
from pm_muscle_sim.model.plant import Rig

NODE_NAME = 'pm_muscle_sim'
GROUPS: dict[str, tuple[type, tuple[str, ...]]] = {
    'valve': (valve_model.ValveParameters, tuple(valve_model.RANGES)),
    'effects': (effects_model.RigEffects, tuple(effects_model.RANGES)),
    'muscle': (muscle_model.MuscleCoefficients, tuple(muscle_model.RANGES)),
}
"""The simulator's parameter groups a rig is made of, their classes and their fields."""


class TwinFileError(ValueError):
    """A parameters file that does not describe a rig, with the reason."""


@dataclasses.dataclass(frozen=True)
class BagRecord:
    """A bag read for a twin: its path, its record and how the record was aligned."""

    path: str
    record: TwinRecord
    timing_summary: str
    closed_loop: bool


def bag_record(path: str, sample_time: float, load_kg: float | None = None,
               supply_bar: float | None = None, **selection: typing.Any) -> BagRecord:
    """Read one bag as a :class:`~pm_muscle_ident.core.twin.TwinRecord`.

    Its condition is the bag's, or ``load_kg`` and ``supply_bar``
    (:func:`~pm_muscle_ident.files.records.bag_condition`); ``selection`` goes to
    :func:`~pm_muscle_ident.files.records.identification_data`.  A recorded sample time
    other than ``sample_time`` is refused.  Raises BagError or ValueError naming the bag.
    """
    data = identification_data(path, sample_time, **selection)
    disturbed = measured_disturbances(path)
    if disturbed:
        # The twin replays the valve voltage alone: a force it does not know would be fitted
        # as wrong physics.
        raise ValueError(disturbed[0].replace(
            'not an input of the fit; its response is part of the residuals',
            "which a twin's replay has no input for: fit the twin to records without "
            'disturbances'))
    recorded = data.condition.get('sample_time_s')
    if isinstance(recorded, (int, float)) and not math.isclose(recorded, sample_time,
                                                               rel_tol=1e-6):
        raise ValueError(f'{path}: recorded with a sample time of {recorded:g} s, not '
                         f'{sample_time:g} s (give --sample-time {recorded:g}, and only bags '
                         'of one sample time)')
    load, supply = bag_condition(path, data.condition, load_kg, supply_bar)
    record = TwinRecord(name=str(path), u=data.u, y=data.y, load_kg=load,
                        supply_pressure=units.bar_to_pa(supply), sample_time=sample_time)
    return BagRecord(str(path), record, data.timing.summary(), data.closed_loop)


def check_distinct(records: typing.Sequence[BagRecord]) -> None:
    """Refuse one record given under two conditions (the same samples, another condition).

    A copy of a bag whose condition was edited, or ``--load-kg`` over bags of one run, would
    fit one motion to two loads: the twin would average physics that cannot both hold.
    """
    seen: dict[bytes, BagRecord] = {}
    for item in records:
        key = np.ascontiguousarray(item.record.y).tobytes() + item.record.u.tobytes()
        first = seen.setdefault(key, item)
        if first is item:
            continue
        one, two = first.record, item.record
        if (one.load_kg, one.supply_pressure) != (two.load_kg, two.supply_pressure):
            raise ValueError(
                f'{first.path} and {item.path}: one record named with two conditions '
                f'({one.load_kg:g} kg at {units.pa_to_bar(one.supply_pressure):g} bar and '
                f'{two.load_kg:g} kg at {units.pa_to_bar(two.supply_pressure):g} bar): give '
                'each record once, with the condition it was recorded at')
        raise ValueError(f'{first.path} and {item.path}: the same record twice: give each '
                         'record once')


def parameters_document(rig: Rig) -> dict[str, typing.Any]:
    """Return the simulator parameters file's mapping of ``rig``."""
    groups = {}
    for group, (_, fields) in GROUPS.items():
        values = getattr(rig, group)
        groups[group] = {field: _plain(getattr(values, field)) for field in fields}
    return {f'/**/{NODE_NAME}': {'ros__parameters': {'model': 'realistic', **groups}}}


def _plain(value: float | int) -> float | int:
    return value if isinstance(value, int) else float(f'{value:.6g}')


def write_parameters(path: str, fit: TwinFit, header: typing.Sequence[str]) -> None:
    """Write ``fit``'s rig as a simulator parameters file, ``header`` lines as comments first.

    The file is written whole or not at all (a temporary file renamed into place) and an
    existing one is never replaced.
    """
    lines = [f'# {line}' for line in header]
    lines.append('# load with: ros2 run pm_muscle simulator --ros-args --params-file '
                 f'{os.path.basename(path)}')
    body = yaml.safe_dump(parameters_document(fit.rig), sort_keys=False,
                          default_flow_style=False)
    folder = os.path.dirname(os.path.abspath(path))
    with tempfile.NamedTemporaryFile('w', dir=folder, delete=False, suffix='.tmp') as handle:
        handle.write('\n'.join(lines) + '\n' + body)
        temporary = handle.name
    try:
        os.link(temporary, path)       # fails if the file appeared meanwhile
    finally:
        os.unlink(temporary)


def read_rig(path: str) -> Rig:
    """Return the rig of a simulator parameters file (a twin's, or any one).

    The file's ``pm_muscle_sim`` node (under ``/**/`` or a namespace; one only) gives the
    ``valve``, ``effects`` and ``muscle`` groups, nested or as dotted names; a field it does
    not give keeps its default, and ``model: ideal`` switches the effects off as the node
    does.  Raises :class:`TwinFileError` naming the problem.
    """
    document = read_yaml_mapping(path, TwinFileError)
    nodes = [key for key in document
             if isinstance(key, str) and key.rstrip('/').split('/')[-1] == NODE_NAME]
    if len(nodes) != 1:
        found = 'no' if not nodes else f'{len(nodes)} ({", ".join(nodes)})'
        raise TwinFileError(f'{path}: {found} {NODE_NAME} node entries: a simulator parameters '
                            f'file has one (/**/{NODE_NAME})')
    entry = document[nodes[0]]
    parameters = entry.get('ros__parameters') if isinstance(entry, dict) else None
    if not isinstance(parameters, dict):
        raise TwinFileError(f'{path}: {nodes[0]} has no ros__parameters mapping')
    try:
        flat = _flatten(parameters)
    except TwinFileError as error:
        raise TwinFileError(f'{path}: {error}') from None
    model = flat.get('model', 'realistic')
    if not isinstance(model, str) or model not in effects_model.MODELS:
        raise TwinFileError(f'{path}: model must be one of {", ".join(effects_model.MODELS)}, '
                            f'got {model!r}')
    groups: dict[str, typing.Any] = {}
    for group in GROUPS:
        if group in flat:
            raise TwinFileError(f'{path}: {group} must be a mapping of its parameters, got '
                                f'{flat[group]!r}')
    for group, (kind, fields) in GROUPS.items():
        given = {name[len(group) + 1:]: value for name, value in flat.items()
                 if name.startswith(group + '.')}
        unknown = sorted(set(given) - set(fields))
        if unknown:
            raise TwinFileError(f'{path}: unknown {group} parameter {unknown[0]!r} (one of '
                                f'{", ".join(fields)})')
        for name, value in given.items():
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TwinFileError(f'{path}: {group}.{name} must be a number, got {value!r}')
        try:
            groups[group] = kind(**{name: (value if name == 'friction_elements' else
                                           float(value)) for name, value in given.items()})
        except (TypeError, ValueError) as error:
            raise TwinFileError(f'{path}: {error}') from None
    if model == 'ideal':
        groups['effects'] = effects_model.IDEAL
    return Rig(**groups)


def _flatten(mapping: dict[typing.Any, typing.Any], prefix: str = '') -> dict[str, typing.Any]:
    """Return the dotted names of a nested mapping; a name given twice is an error."""
    flat: dict[str, typing.Any] = {}
    for key, value in mapping.items():
        name = f'{prefix}{key}'
        items = _flatten(value, name + '.') if isinstance(value, dict) else {name: value}
        for item, leaf in items.items():
            if item in flat:
                raise TwinFileError(f'the parameter {item} is given twice')
            flat[item] = leaf
    return flat
