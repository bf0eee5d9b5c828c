"""The identification experiment: a PRBS on the valve after a settling time (no ROS).

One definition for the recorder node, which runs it on the simulator or a rig, and for the
calibration, which replays it on the plant core: reset, hold the valve at the PRBS's low level
for ``settle_s``, then drive it with the PRBS for ``duration_s``, one value per sample.  The
paper's campaign runs it at the nine conditions of Table 1.
"""

import dataclasses
import math
from typing import Any

import numpy as np
import numpy.typing as npt

from pm_muscle_ident.core.prbs import prbs, register_order
from pm_muscle_sim.model import paper
from pm_muscle_sim.model.checks import check_number

CAMPAIGN = paper.CONDITIONS
"""The paper's nine identification conditions (load kg, supply bar), G1 to G9."""


@dataclasses.dataclass(frozen=True)
class PrbsExperiment:
    """The identification experiment's settings (defaults: the recorder node's).

    Attributes
    ----------
    low_v, high_v:
        PRBS levels [V] (0/10 V moves the muscle over its whole stroke, as in the paper).
    clock_period_s:
        PRBS clock period [s].
    duration_s:
        Recorded time [s].
    seed:
        PRBS register seed.
    settle_s:
        Time held at the low level before recording [s].
    sample_time_s:
        Sampling period [s].

    """

    low_v: float = 0.0
    high_v: float = 10.0
    clock_period_s: float = 1.0
    duration_s: float = 120.0
    seed: int = 1
    settle_s: float = 10.0
    sample_time_s: float = paper.SAMPLE_TIME_S

    def __post_init__(self) -> None:
        """Reject settings that do not make an experiment."""
        check_number('low_v', self.low_v, 0.0, 10.0)
        check_number('high_v', self.high_v, 0.0, 10.0)
        if self.low_v >= self.high_v:
            raise ValueError('the PRBS low level must be below its high level')
        check_number('sample_time_s', self.sample_time_s, above=0.0)
        check_number('clock_period_s', self.clock_period_s, low=self.sample_time_s)
        check_number('duration_s', self.duration_s, low=self.sample_time_s)
        check_number('settle_s', self.settle_s, low=0.0)
        order = register_order(math.ceil(self.samples / self._clock_samples))
        if not (isinstance(self.seed, int) and not isinstance(self.seed, bool)
                and 1 <= self.seed < 2 ** order):
            raise ValueError(f'seed must be an integer in [1, {2 ** order - 1}] for this '
                             f'experiment, got {self.seed!r}: its '
                             f'{math.ceil(self.samples / self._clock_samples)} PRBS bits use a '
                             f'{order}-bit register (a longer record or a shorter clock period '
                             'takes a larger seed)')

    @property
    def _clock_samples(self) -> int:
        return max(1, int(round(self.clock_period_s / self.sample_time_s)))

    @property
    def samples(self) -> int:
        """Recorded samples."""
        return int(round(self.duration_s / self.sample_time_s))

    @property
    def settle_samples(self) -> int:
        """Samples held at the low level before recording."""
        return int(round(self.settle_s / self.sample_time_s))

    def sequence(self) -> npt.NDArray[np.float64]:
        """Return the PRBS voltages, one per recorded sample [V]."""
        return prbs(self.samples, clock_period=self._clock_samples,
                    levels=(self.low_v, self.high_v), seed=self.seed)

    def condition(self, load_kg: float, supply_bar: float) -> dict[str, Any]:
        """Return what a bag of this experiment at a condition records about it."""
        return {'load_kg': load_kg, 'supply_pressure_bar': supply_bar,
                'sample_time_s': self.sample_time_s,
                'prbs': {'low_v': self.low_v, 'high_v': self.high_v,
                         'clock_period_s': self.clock_period_s, 'duration_s': self.duration_s,
                         'seed': self.seed}}


def campaign_bag_name(load_kg: float, supply_bar: float) -> str:
    """Return the bag name of a campaign's condition: ``prbs_4kg_4p5bar``."""
    return f'prbs_{load_kg:g}kg_{supply_bar:g}bar'.replace('.', 'p')
