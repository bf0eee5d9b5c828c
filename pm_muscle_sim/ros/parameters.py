"""ROS parameters declared from one table per node, with descriptors and ranges.

A node lists its parameters once, as :class:`ParameterSpec` rows; :func:`declare_parameters`
declares them all (type fixed by the default, a range for numbers, read-only where the node
cannot change it at run time) and returns their values, and the node's groups of names (the
parameters that rebuild a law, those of the plant) come from the same rows.
"""

import dataclasses
import math

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor


@dataclasses.dataclass(frozen=True)
class ParameterSpec:
    """One row of a node's parameter table.

    ``default`` fixes the type (no dynamic typing); ``low`` and ``high`` give a number its
    range; ``group`` names the rows a node treats together (``None``: on its own).
    """

    name: str
    default: object
    description: str
    low: float = None
    high: float = None
    unit: str = None
    read_only: bool = False
    group: str = None


def descriptor(row):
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


def declare_parameters(node, table):
    """Declare every row of ``table`` on ``node``; return {name: value}.

    A value may come from an override (a params file or ``-p``); rclpy rejects an override
    outside the range or of another type.
    """
    return {row.name: node.declare_parameter(row.name, row.default, descriptor(row)).value
            for row in table}


def group(table, name):
    """Return the names of the rows of ``table`` in the group ``name``, in table order."""
    return tuple(row.name for row in table if row.group == name)


def check_finite(params):
    """Return a reason if any floating-point parameter in ``params`` is not finite, else None."""
    for param in params:
        if isinstance(param.value, float) and not math.isfinite(param.value):
            return f'parameter {param.name} must be finite, got {param.value}'
    return None
