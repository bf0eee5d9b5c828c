"""The wire potentiometer that measures the contraction: Gaussian noise and ADC quantization.

The noise of sample k depends only on the seed and k, not on how many samples were drawn
before, so that a lockstep simulation gives the same measurements however its start-up went.
"""

import dataclasses
import math

import numpy as np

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

    def __post_init__(self):
        """Reject non-physical values."""
        if not (isinstance(self.noise_stddev, (int, float)) and math.isfinite(self.noise_stddev)
                and self.noise_stddev >= 0.0):
            raise ValueError(f'noise_stddev must be finite and >= 0, got {self.noise_stddev!r}')
        if isinstance(self.adc_bits, bool) or not isinstance(self.adc_bits, int) \
                or not 0 <= self.adc_bits <= 32:
            raise ValueError(f'adc_bits must be an integer in [0, 32], got {self.adc_bits!r}')
        if not (isinstance(self.adc_range, (int, float)) and math.isfinite(self.adc_range)
                and self.adc_range > 0.0):
            raise ValueError(f'adc_range must be finite and positive, got {self.adc_range!r}')
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f'seed must be a non-negative integer, got {self.seed!r}')

    @property
    def resolution(self):
        """One ADC count [m], or 0 without quantization."""
        return self.adc_range / 2 ** self.adc_bits if self.adc_bits else 0.0


class Potentiometer:
    """Turns the true contraction into the measured one."""

    def __init__(self, params=None):
        """Create the sensor with ``params`` (the defaults of the brief if None)."""
        self.params = params if params is not None else PotentiometerParameters()

    @property
    def params(self):
        """The sensor's :class:`PotentiometerParameters`; setting them keeps the sample index."""
        return self._params

    @params.setter
    def params(self, params):
        if not isinstance(params, PotentiometerParameters):
            raise TypeError('params must be a PotentiometerParameters')
        self._params = params
        self._block_index = None
        self._block = None

    def noise(self, sample_index):
        """Return the standard-normal noise sample number ``sample_index`` (≥ 0)."""
        block_index, offset = divmod(sample_index, _BLOCK)
        if block_index != self._block_index:
            rng = np.random.default_rng((self._params.seed, block_index))
            self._block = rng.standard_normal(_BLOCK)
            self._block_index = block_index
        return float(self._block[offset])

    def measure(self, contraction, sample_index):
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
