"""The one check of a number where it enters: type, finiteness, range, one message style.

    check_number('load_kg', 90.0, 0.1, 50.0)
    ValueError: load_kg must be a number in [0.1, 50], got 90.0

Every core, file reader and command line checks its numbers through :func:`check_number`, so
a bad value anywhere reads the same way and a boolean is never taken for a number.
"""

import math
from typing import Literal, Optional, overload, Union


def _bounds_text(kind: str, low: Optional[float], high: Optional[float],
                 above: Optional[float]) -> str:
    if above is not None:
        if high is not None:
            return f'{kind} in ({above:g}, {high:g}]'
        return 'positive' if above == 0 else f'{kind} > {above:g}'
    if low is not None and high is not None:
        return f'{kind} in [{low:g}, {high:g}]'
    if low is not None:
        return f'{kind} >= {low:g}'
    if high is not None:
        return f'{kind} <= {high:g}'
    return f'{kind}' if kind == 'an integer' else 'a finite number'


@overload
def check_number(name: str, value: object, low: Optional[float] = None,
                 high: Optional[float] = None, *, above: Optional[float] = None,
                 integer: Literal[False] = False, error: type[Exception] = ValueError) -> float:
    ...


@overload
def check_number(name: str, value: object, low: Optional[float] = None,
                 high: Optional[float] = None, *, above: Optional[float] = None,
                 integer: Literal[True], error: type[Exception] = ValueError) -> int:
    ...


@overload
def check_number(name: str, value: object, low: Optional[float] = None,
                 high: Optional[float] = None, *, above: Optional[float] = None,
                 integer: bool, error: type[Exception] = ValueError) -> Union[int, float]:
    ...


def check_number(name: str, value: object, low: Optional[float] = None,
                 high: Optional[float] = None, *, above: Optional[float] = None,
                 integer: bool = False,
                 error: type[Exception] = ValueError) -> Union[int, float]:
    """Return ``value`` as a float (an int with ``integer``) if it is a valid number, else raise.

    ``low`` and ``high`` are inclusive bounds, ``above`` an exclusive lower bound; any may be
    None.  A bool, a non-number, NaN or an infinity is always refused (an integer must be an
    int).  ``error`` is the exception class raised, with the message
    ``<name> must be <what>, got <value>``.
    """
    kind = 'an integer' if integer else 'a number'
    if (isinstance(value, (int, float)) and not isinstance(value, bool)
            and (isinstance(value, int) or not integer) and math.isfinite(value)
            and (low is None or value >= low) and (high is None or value <= high)
            and (above is None or value > above)):
        return int(value) if integer else float(value)
    raise error(f'{name} must be {_bounds_text(kind, low, high, above)}, got {value!r}')
