"""Declaring ROS parameters with descriptors and ranges, shared by the package's nodes."""

import math

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor


def declare_parameter(node, name, default, description, *, low=None, high=None,
                      read_only=False, unit=None):
    """Declare ``name`` on ``node`` with a descriptor (and a range for numbers).

    The type is fixed by ``default`` (no dynamic typing), so a value of another type is
    rejected by the parameter service.  Returns the value, which may come from an override
    (a params file or ``-p``); rclpy rejects an override outside the range.
    """
    text = f'{description} [{unit}]' if unit else description
    descriptor = ParameterDescriptor(name=name, description=text, read_only=read_only)
    if low is not None and high is not None:
        if isinstance(default, bool):
            raise TypeError('a boolean parameter has no range')
        if isinstance(default, int):
            descriptor.integer_range = [IntegerRange(from_value=low, to_value=high, step=1)]
            descriptor.additional_constraints = f'integer in [{low}, {high}]'
        else:
            descriptor.floating_point_range = [
                FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]
            descriptor.additional_constraints = f'finite, in [{low:g}, {high:g}]'
    return node.declare_parameter(name, default, descriptor).value


def check_finite(params):
    """Return a reason if any floating-point parameter in ``params`` is not finite, else None."""
    for param in params:
        if isinstance(param.value, float) and not math.isfinite(param.value):
            return f'parameter {param.name} must be finite, got {param.value}'
    return None
