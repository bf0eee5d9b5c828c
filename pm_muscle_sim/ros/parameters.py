"""ROS parameters declared from one table per node, with descriptors and ranges.

A node lists its parameters once, as :class:`ParameterSpec` rows; :func:`declare_parameters`
declares them all (type fixed by the default, a range for numbers, read-only where the node
cannot change it at run time) and returns their values, and the node's groups of names (the
parameters that rebuild a law, those of the plant) come from the same rows.

A double parameter takes an integer too, at start-up (``-p load_kg:=4``, a params file's
``4``) and at run time (``ros2 param set ... load_kg 4``), and stores it as the double it
means: YAML and the command line type ``4`` as an integer, and a user who types the paper's
"4 kg" means 4.0.
"""

import dataclasses
import math
from typing import Any, Iterable, Optional, Union

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node
from rclpy.parameter import Parameter


@dataclasses.dataclass(frozen=True)
class ParameterSpec:
    """One row of a node's parameter table.

    ``default`` fixes the type (no dynamic typing); ``low`` and ``high`` give a number its
    range; ``group`` names the rows a node treats together (``None``: on its own).
    """

    name: str
    default: Union[bool, int, float, str]
    description: str
    low: Optional[float] = None
    high: Optional[float] = None
    unit: Optional[str] = None
    read_only: bool = False
    group: Optional[str] = None


def descriptor(row: ParameterSpec) -> ParameterDescriptor:
    """Return the ParameterDescriptor of ``row``: description, unit, range, read-only."""
    text = f'{row.description} [{row.unit}]' if row.unit else row.description
    result = ParameterDescriptor(name=row.name, description=text, read_only=row.read_only)
    if row.low is None or row.high is None:
        return result
    if isinstance(row.default, bool):
        raise TypeError(f'{row.name}: a boolean parameter has no range')
    if isinstance(row.default, int):
        result.integer_range = [IntegerRange(from_value=row.low, to_value=row.high, step=1)]
        result.additional_constraints = f'integer in [{row.low}, {row.high}]'
    else:
        result.floating_point_range = [
            FloatingPointRange(from_value=float(row.low), to_value=float(row.high), step=0.0)]
        result.additional_constraints = f'finite, in [{row.low:g}, {row.high:g}]'
    return result


def declare_parameters(node: Node, table: Iterable[ParameterSpec]) -> dict[str, Any]:
    """Declare every row of ``table`` on ``node``; return {name: value}.

    A value may come from an override (a params file or ``-p``); rclpy rejects an override
    outside the range or of another type, but an integer for a double is taken as that double,
    at start-up and in every later change (a pre-set callback).
    """
    doubles = {row.name for row in table if isinstance(row.default, float)}
    # rclpy checks an override's type when the parameter is declared, before any callback
    # can see it: the integer is made a double in the overrides first.
    overrides = node._parameter_overrides
    for name in doubles & set(overrides):
        overrides[name] = as_double(overrides[name])
    node.add_pre_set_parameters_callback(
        lambda params: [as_double(p) if p.name in doubles else p for p in params])
    return {row.name: node.declare_parameter(row.name, row.default, descriptor(row)).value
            for row in table}


def as_double(param: Parameter) -> Parameter:
    """Return ``param`` with an integer value as the double it means, else ``param`` itself."""
    if param.type_ == Parameter.Type.INTEGER:
        return Parameter(param.name, Parameter.Type.DOUBLE, float(param.value))
    return param


def group_names(table: Iterable[ParameterSpec], name: str) -> tuple[str, ...]:
    """Return the names of the rows of ``table`` in the group ``name``, in table order."""
    return tuple(row.name for row in table if row.group == name)


def check_finite(params: Iterable[Parameter]) -> Optional[str]:
    """Return a reason if any floating-point parameter in ``params`` is not finite, else None."""
    for param in params:
        if isinstance(param.value, float) and not math.isfinite(param.value):
            return f'parameter {param.name} must be finite, got {param.value}'
    return None
