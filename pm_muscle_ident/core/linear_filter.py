"""The recursive linear filter y = B(q)/A(q)·x of the prediction-error fits (no ROS).

:func:`lfilter` is ``scipy.signal.lfilter`` along the last axis for float data: the same
transposed direct form II in the same order of operations (compiled, ``_linear_filter.c``),
so the fits give the same doubles.  It exists because importing scipy.signal takes longer
than fitting a lab's bag.  A copy run without building the extension filters with
scipy.signal itself.
"""

from __future__ import annotations

from typing import Callable, Optional, overload, Union

import numpy as np
import numpy.typing as npt


def _compiled_filter() -> Optional[Callable[..., None]]:
    try:
        from pm_muscle_ident.core._linear_filter import filter_rows
    except ImportError:     # not built: scipy.signal's filter, the same doubles
        return None
    return filter_rows


filter_rows = _compiled_filter()

FloatArray = npt.NDArray[np.float64]


@overload
def lfilter(b: npt.ArrayLike, a: npt.ArrayLike, x: npt.ArrayLike,
            zi: None = None) -> FloatArray: ...


@overload
def lfilter(b: npt.ArrayLike, a: npt.ArrayLike, x: npt.ArrayLike,
            zi: npt.ArrayLike) -> tuple[FloatArray, FloatArray]: ...


def lfilter(b: npt.ArrayLike, a: npt.ArrayLike, x: npt.ArrayLike,
            zi: Optional[npt.ArrayLike] = None) -> Union[FloatArray,
                                                         tuple[FloatArray, FloatArray]]:
    """Filter ``x`` (one signal, or one per row) by b/a; with ``zi``, return (y, final state).

    ``b`` and ``a`` are the coefficients in ascending powers of q⁻¹, ``a[0]`` non-zero;
    ``zi`` the initial state of the max(len(a), len(b)) − 1 delays (one row per signal).
    """
    b = np.atleast_1d(np.asarray(b, dtype=float))
    a = np.atleast_1d(np.asarray(a, dtype=float))
    if b.ndim != 1 or a.ndim != 1 or not b.size or not a.size:
        raise ValueError('the coefficients b and a must be non-empty 1-D sequences')
    if a[0] == 0.0:
        raise ValueError('the leading coefficient a[0] must not be zero')
    length = max(a.size, b.size)
    b = np.r_[b / a[0], np.zeros(length - b.size)]
    a = np.r_[a / a[0], np.zeros(length - a.size)]
    signals = np.asarray(x, dtype=float)
    if signals.ndim not in (1, 2):
        raise ValueError(f'x must be one signal or a 2-D array of them, got {signals.ndim}-D')
    rows = np.ascontiguousarray(np.atleast_2d(signals))
    if zi is None:
        state = np.zeros((rows.shape[0], length - 1))
    else:
        state = np.array(zi, dtype=float)
        expected = signals.shape[:-1] + (length - 1,)
        if state.shape != expected:
            raise ValueError(f'zi must have the shape {expected}, got {state.shape}')
        state = np.ascontiguousarray(state.reshape(rows.shape[0], length - 1))
    output = np.empty_like(rows)
    if filter_rows is None:
        import scipy.signal
        output, state = scipy.signal.lfilter(b, a, rows, zi=state)
    else:
        filter_rows(b, a, rows, state, output, rows.shape[0], rows.shape[1])
    output = output.reshape(signals.shape)
    if zi is None:
        return output
    return output, state.reshape(signals.shape[:-1] + (length - 1,))
