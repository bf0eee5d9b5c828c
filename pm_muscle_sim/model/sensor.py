"""The wire potentiometer that measures the contraction: Gaussian noise and ADC quantization.

The noise of sample k depends only on the seed and k, not on how many samples were drawn
before, so that a lockstep simulation gives the same measurements however its start-up went.
"""

import dataclasses
from typing import Optional

import numpy as np
from numpy.typing import NDArray

from pm_muscle_sim.model.checks import check_number

_BLOCK = 1024   # noise samples drawn per generator call


@dataclasses.dataclass(frozen=True)
class PotentiometerParameters:
    """Potentiometer and ADC parameters (SI).

    Attributes
    ----------
    noise_stddev:
        Standard deviation of the Gaussian measurement noise [m].
    adc_bits:
        ADC resolution [bits]; 0 disables quantization.
    adc_range:
        Full-scale range of the ADC, from 0 [m].
    seed:
        Seed of the noise; the same seed gives the same noise sequence.

    """

    noise_stddev: float = 0.05e-3
    adc_bits: int = 12
    adc_range: float = 0.1
    seed: int = 0

    def __post_init__(self) -> None:
        """Reject non-physical values."""
        check_number('noise_stddev', self.noise_stddev, low=0.0)
        check_number('adc_bits', self.adc_bits, 0, 32, integer=True)
        check_number('adc_range', self.adc_range, above=0.0)
        check_number('seed', self.seed, low=0, integer=True)

    @property
    def resolution(self) -> float:
        """One ADC count [m], or 0 without quantization."""
        return self.adc_range / 2 ** self.adc_bits if self.adc_bits else 0.0


class Potentiometer:
    """Turns the true contraction into the measured one."""

    def __init__(self, params: Optional[PotentiometerParameters] = None) -> None:
        """Create the sensor with ``params`` (the defaults of the brief if None)."""
        self.params = params if params is not None else PotentiometerParameters()

    @property
    def params(self) -> PotentiometerParameters:
        """The sensor's :class:`PotentiometerParameters`; setting them keeps the sample index."""
        return self._params

    @params.setter
    def params(self, params: PotentiometerParameters) -> None:
        if not isinstance(params, PotentiometerParameters):
            raise TypeError('params must be a PotentiometerParameters')
        self._params = params
        self._block_index: Optional[int] = None
        self._block: NDArray[np.float64] = np.zeros(0)

    def noise(self, sample_index: int) -> float:
        """Return the standard-normal noise sample number ``sample_index`` (≥ 0)."""
        block_index, offset = divmod(sample_index, _BLOCK)
        if block_index != self._block_index:
            rng = np.random.default_rng((self._params.seed, block_index))
            self._block = rng.standard_normal(_BLOCK)
            self._block_index = block_index
        return float(self._block[offset])

    def measure(self, contraction: float, sample_index: int) -> float:
        """Return the measured contraction [m] for the true one, as sample ``sample_index``.

        The reading is clipped to the ADC's range and rounded to its counts.
        """
        p = self._params
        reading = contraction + p.noise_stddev * self.noise(sample_index)
        reading = min(max(reading, 0.0), p.adc_range)
        step = p.resolution
        if step:
            reading = min(round(reading / step), 2 ** p.adc_bits - 1) * step
        return reading
