"""Pseudo-random binary sequences: maximal-length LFSR sequences, as MATLAB's idinput('prbs').

A Fibonacci linear-feedback shift register of ``order`` bits with the taps below runs through
all 2^order − 1 non-zero states: its output, a maximal-length sequence (MLS), has period
2^order − 1, 2^(order−1) ones, and a two-valued periodic autocorrelation (white but for the
mean), which is why it excites every frequency up to the clock's.  No ROS.
"""

import math
from typing import Iterable, Optional

import numpy as np
import numpy.typing as npt

from pm_muscle_sim.model.checks import check_number

# Taps of maximal-length Fibonacci LFSRs (bit numbers, 1-based), orders 2-20; the tests check
# that each one really has period 2^order − 1.
TAPS: dict[int, tuple[int, ...]] = {
    2: (2, 1), 3: (3, 2), 4: (4, 3), 5: (5, 3), 6: (6, 5), 7: (7, 6), 8: (8, 6, 5, 4),
    9: (9, 5), 10: (10, 7), 11: (11, 9), 12: (12, 6, 4, 1), 13: (13, 4, 3, 1),
    14: (14, 5, 3, 1), 15: (15, 14), 16: (16, 15, 13, 4), 17: (17, 14), 18: (18, 11),
    19: (19, 6, 2, 1), 20: (20, 17),
}


def mls(order: int, seed: int = 1) -> npt.NDArray[np.int8]:
    """Return one period (2^order − 1 bits, 0/1) of the maximal-length sequence of ``order``.

    ``seed`` is the register's initial state, an integer in [1, 2^order − 1]: another seed gives
    the same sequence shifted in time.
    """
    if order not in TAPS:
        raise ValueError(f'order must be in {min(TAPS)}-{max(TAPS)}, got {order!r}')
    if isinstance(seed, bool) or not isinstance(seed, int) or not 1 <= seed < 2 ** order:
        raise ValueError(f'seed must be an integer in [1, {2 ** order - 1}], got {seed!r}')
    state = seed
    length = 2 ** order - 1
    out = np.empty(length, dtype=np.int8)
    shifts = [tap - 1 for tap in TAPS[order]]
    for k in range(length):
        out[k] = state & 1
        feedback = 0
        for shift in shifts:
            feedback ^= (state >> (order - 1 - shift)) & 1
        state = (state >> 1) | (feedback << (order - 1))
    return out


def register_order(bits: int) -> int:
    """Return the order of the shortest register whose sequence covers ``bits`` (2 to 20)."""
    return min(max(2, math.ceil(math.log2(bits + 1))), max(TAPS))


def prbs(length: int, clock_period: int = 1, levels: Iterable[float] = (0.0, 1.0),
         order: Optional[int] = None, seed: int = 1) -> npt.NDArray[np.float64]:
    """Return a PRBS of ``length`` samples, as MATLAB's ``idinput(length, 'prbs', band, levels)``.

    Each bit of the MLS is held for ``clock_period`` samples (MATLAB's band [0, 1/clock]); the
    bits map to ``levels`` (low, high).  Without ``order`` the shortest register whose period
    covers ``length`` is used (up to 20 bits, repeating beyond); the result is deterministic for
    a seed.
    """
    check_number('length', length, low=1, integer=True)
    check_number('clock_period', clock_period, low=1, integer=True)
    low, high = (check_number('a PRBS level', v) for v in levels)
    if low == high:
        raise ValueError(f'levels must be two different finite values, got {levels!r}')
    bits_needed = math.ceil(length / clock_period)
    if order is None:
        order = register_order(bits_needed)
    period = mls(order, seed)
    bits = np.tile(period, math.ceil(bits_needed / period.size))[:bits_needed]
    levels_of_bits: npt.NDArray[np.float64] = np.where(
        np.repeat(bits, clock_period)[:length] > 0, high, low)
    return levels_of_bits
