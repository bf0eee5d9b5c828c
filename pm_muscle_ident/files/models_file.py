"""The models file: identified plants and their operating conditions, as YAML (no ROS).

    format: pm_muscle_models/1
    source: paper Table 1            # free text
    input_unit: V
    output_unit: cm                  # m, cm or mm: the unit the models map volts to
    models:
      - name: G2
        load_kg: 4.0
        supply_pressure_bar: 4.5
        sample_time_s: 0.0           # 0 for continuous time
        numerator: [0.1464]          # descending powers of s (or z)
        denominator: [1.0, 0.3376]
        fit_percent: 87.5            # optional, as every key below
        structure: armax             # how it was fitted: armax, arx, oe or bj
        numerator_std: [0.0012]      # standard deviations, shaped as the coefficients
        denominator_std: [0.0, 0.0031]
        delay_samples: 1             # the input delay nk of the discrete fit
        delay_s: 0.0                 # transport delay (nk − 1)·Ts [s], MATLAB's IODelay
        residuals: {whiteness_passed: true, cross_correlation_passed: true,
                    whiteness_p: 0.41, cross_correlation_p: 0.12,
                    worst_autocorrelation: 0.03, worst_cross_correlation: 0.04}
        records: 1                   # the records fitted together (pm-muscle fit --merge)
        closed_loop: false           # whether they were closed-loop runs
        estimate:                    # the discrete estimate and its covariance (getcov)
          sample_time_s: 0.01
          denominator: [-0.99663]    # a1…an (or f1…fn), then b1…bn in output_unit/V
          numerator: [0.0014609]
          covariance: [[1.1e-09, -4.6e-12], [-4.6e-12, 2.2e-14]]

``pm-muscle fit`` writes it; ``pm-muscle gap`` and ``pm-muscle design`` read it (a delay as
its Padé approximation, :data:`PADE_ORDER`).  The models keep the file's output unit:
loop-shaping weights are chosen in it (the paper's in cm).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping, Optional, Sequence, TYPE_CHECKING

import numpy as np
import yaml

from pm_muscle_control.core.rational import Rational
from pm_muscle_control.files.yaml_file import (Document, file_name_part, FilePath,
                                               read_coefficients, read_yaml_mapping)
from pm_muscle_ident.core.model_choices import LOAD_RANGE_KG, STRUCTURES, SUPPLY_RANGE_BAR
from pm_muscle_ident.core.residuals import ResidualVerdicts
from pm_muscle_sim.model.checks import check_number

if TYPE_CHECKING:
    from pm_muscle_ident.core.region import Estimate

FORMAT = 'pm_muscle_models/1'
OUTPUT_UNITS = ('m', 'cm', 'mm')
MIN_RELATIVE_COEFFICIENT = 1e-12
"""The smallest numerator a model may have beside its denominator: below it the state-space
computations of gap and design take the model for none (a LAPACK error at 1e-16)."""
MAX_COEFFICIENT = 1e12
"""The largest magnitude of a model's coefficient: beyond it the gap computations overflow,
and no plant in V to m, cm or mm over seconds needs it."""
MAX_DELAY_S = 10.0
"""The longest transport delay a model may have [s]."""
PADE_ORDER = 2
"""The order of the Padé approximation that stands for a model's delay in gap and design."""
RESIDUAL_FLAGS = ('whiteness_passed', 'cross_correlation_passed')
RESIDUAL_NUMBERS = ('whiteness_p', 'cross_correlation_p', 'worst_autocorrelation',
                    'worst_cross_correlation')


class ModelsFileError(ValueError):
    """A models file that cannot be used, with the reason."""


@dataclasses.dataclass(frozen=True)
class DiscreteEstimate:
    """A fit's discrete estimate: a1…an, b1…bn (one sample of delay) and their covariance.

    The covariance is of (a, b) in that order, b in the file's output unit per volt.
    """

    sample_time_s: float
    denominator: tuple[float, ...]
    numerator: tuple[float, ...]
    covariance: tuple[tuple[float, ...], ...]

    def to_document(self) -> dict[str, Any]:
        """Return the mapping a models file records (``estimate``)."""
        return {'sample_time_s': float(self.sample_time_s),
                'denominator': [float(v) for v in self.denominator],
                'numerator': [float(v) for v in self.numerator],
                'covariance': [[float(v) for v in row] for row in self.covariance]}


@dataclasses.dataclass(frozen=True)
class NoiseModel:
    """A fit's noise model: C(q) and D(q) after their leading 1, each with its σ.

    ``d`` and ``d_std`` are empty but for a Box-Jenkins model.
    """

    c: tuple[float, ...]
    c_std: tuple[float, ...]
    d: tuple[float, ...] = ()
    d_std: tuple[float, ...] = ()

    def to_document(self) -> dict[str, list[float]]:
        """Return the mapping a models file records (``noise``)."""
        return {key: [float(v) for v in getattr(self, key)] for key in NOISE_KEYS
                if getattr(self, key)}


@dataclasses.dataclass(frozen=True)
class Model:
    """One identified plant and the condition it was identified at.

    ``system`` is the plant without its transport delay ``delay_s``; :attr:`with_pade_delay`
    is python-control's system with the delay as a Padé approximation, for gap and design.
    """

    name: str
    load_kg: float
    supply_pressure_bar: float
    system: Rational
    fit_percent: float = math.nan
    structure: str = ''
    numerator_std: tuple[float, ...] = ()
    denominator_std: tuple[float, ...] = ()
    delay_samples: int = 0
    delay_s: float = 0.0
    residuals: Optional[ResidualVerdicts] = None
    records: int = 1
    closed_loop: bool = False
    estimate: Optional[DiscreteEstimate] = None
    noise: Optional[NoiseModel] = None

    @property
    def region_estimate(self) -> Optional[Estimate]:
        """The :class:`~pm_muscle_ident.core.region.Estimate` of ``estimate``, or None."""
        from pm_muscle_ident.core.region import Estimate
        if self.estimate is None:
            return None
        return Estimate(tuple(self.estimate.denominator), tuple(self.estimate.numerator),
                        np.array(self.estimate.covariance), self.estimate.sample_time_s,
                        self.delay_s)

    @property
    def with_pade_delay(self) -> Any:
        """The python-control plant, its delay as a Padé approximation of :data:`PADE_ORDER`."""
        import control
        if self.delay_s == 0.0:
            return self.system.lti()
        return self.system.lti() * control.tf(*control.pade(self.delay_s, PADE_ORDER))


def _number(entry: Mapping[str, Any], key: str, where: str, required: bool = True,
            low: Optional[float] = None, high: Optional[float] = None) -> float:
    value = entry.get(key)
    if value is None and not required:
        return math.nan
    return check_number(f'{where}: {key}', value, low, high, error=ModelsFileError)


def load_models_file(path: FilePath) -> tuple[list[Model], str, Document]:
    """Read a models file; return (models, output unit, the document).

    Raises :class:`ModelsFileError` naming the problem.
    """
    document = read_yaml_mapping(path, ModelsFileError)
    if document.get('format') != FORMAT:
        raise ModelsFileError(f'{path}: not a models file (format must be {FORMAT!r})')
    if document.get('input_unit') != 'V' or document.get('output_unit') not in OUTPUT_UNITS:
        raise ModelsFileError(f'{path}: input_unit must be V and output_unit one of '
                              f'{OUTPUT_UNITS}')
    entries = document.get('models')
    if not isinstance(entries, list) or len(entries) < 1:
        raise ModelsFileError(f'{path}: models must be a non-empty list')
    models: list[Model] = []
    names: set[str] = set()
    for index, entry in enumerate(entries):
        where = f'{path}: models[{index}]'
        if not isinstance(entry, dict) or not isinstance(entry.get('name'), str):
            raise ModelsFileError(f'{where}: each model needs a name')
        file_name_part(entry['name'], f'{where}.name', ModelsFileError)
        if entry['name'] in names:
            raise ModelsFileError(f'{where}: duplicate name {entry["name"]!r}')
        names.add(entry['name'])
        where = f'{path}: model {entry["name"]!r}'
        numerator = read_coefficients(entry, 'numerator', where, ModelsFileError,
                                      MAX_COEFFICIENT)
        denominator = read_coefficients(entry, 'denominator', where, ModelsFileError,
                                        MAX_COEFFICIENT)
        if denominator[0] == 0.0 or len(numerator) > len(denominator):
            raise ModelsFileError(f'{where}: the model must be proper with a non-zero '
                                  'leading denominator coefficient')
        if not any(numerator):
            raise ModelsFileError(f'{where}: the numerator is zero: the model has no gain')
        if max(map(abs, numerator)) < MIN_RELATIVE_COEFFICIENT * max(map(abs, denominator)):
            raise ModelsFileError(f'{where}: the numerator is zero to round-off (at most '
                                  f'{max(map(abs, numerator)):g} against a denominator '
                                  f'coefficient of {max(map(abs, denominator)):g}): not a '
                                  'model the computations can take (rescale its units)')
        dt = _number(entry, 'sample_time_s', where, low=0.0)
        identification = _identification(entry, where, len(numerator), len(denominator), dt)
        estimate = identification.get('estimate')
        if isinstance(estimate, DiscreteEstimate):
            _check_estimate_is_the_model(estimate, numerator, denominator, dt, where)
        models.append(Model(
            name=entry['name'], load_kg=_number(entry, 'load_kg', where, low=LOAD_RANGE_KG[0],
                                                high=LOAD_RANGE_KG[1]),
            supply_pressure_bar=_number(entry, 'supply_pressure_bar', where,
                                        low=SUPPLY_RANGE_BAR[0], high=SUPPLY_RANGE_BAR[1]),
            system=Rational(tuple(numerator), tuple(denominator), dt or 0.0),
            fit_percent=_number(entry, 'fit_percent', where, required=False),
            **identification))
    return models, document['output_unit'], document


def _identification(entry: Mapping[str, Any], where: str, numerator_size: int,
                    denominator_size: int, sample_time: float) -> dict[str, Any]:
    """Return the optional keys of how a model was identified, checked."""
    found: dict[str, Any] = {}
    structure = entry.get('structure', '')
    if structure != '' and structure not in STRUCTURES:
        raise ModelsFileError(f'{where}: structure must be one of {", ".join(STRUCTURES)}, '
                              f'got {structure!r}')
    found['structure'] = structure
    for key, size in (('numerator_std', numerator_size), ('denominator_std', denominator_size)):
        if key in entry:
            values = read_coefficients(entry, key, where, ModelsFileError, MAX_COEFFICIENT)
            if len(values) != size or min(values) < 0.0:
                raise ModelsFileError(f'{where}: {key} must be {size} standard deviations '
                                      f'(≥ 0), one per coefficient of {key[:-4]}')
            found[key] = tuple(values)
    if 'delay_samples' in entry:
        found['delay_samples'] = int(check_number(f'{where}: delay_samples',
                                                  entry['delay_samples'], 1, 10 ** 6,
                                                  integer=True, error=ModelsFileError))
    if 'delay_s' in entry:
        found['delay_s'] = _number(entry, 'delay_s', where, low=0.0, high=MAX_DELAY_S)
        if sample_time and found['delay_s']:
            raise ModelsFileError(f'{where}: delay_s is the transport delay of a continuous '
                                  'model (sample_time_s: 0); a discrete one holds its delay '
                                  'in its polynomials')
    if 'residuals' in entry:
        found['residuals'] = _residuals(entry['residuals'], where)
    if 'records' in entry:
        found['records'] = int(check_number(f'{where}: records', entry['records'], 1, 10 ** 6,
                                            integer=True, error=ModelsFileError))
    if 'closed_loop' in entry:
        if not isinstance(entry['closed_loop'], bool):
            raise ModelsFileError(f'{where}: closed_loop must be true or false')
        found['closed_loop'] = entry['closed_loop']
    if 'estimate' in entry:
        found['estimate'] = _estimate(entry['estimate'], where, denominator_size - 1)
    if 'noise' in entry:
        found['noise'] = _noise(entry['noise'], where, denominator_size - 1)
    return found


NOISE_KEYS = ('c', 'c_std', 'd', 'd_std')
"""The noise model of a fit: C(q) and D(q) after their leading 1, each with its σ."""


def _noise(value: object, where: str, order: int) -> NoiseModel:
    """Return a model's ``noise`` mapping, checked: C and D of order n with their σ."""
    if not isinstance(value, dict) or not set(value) <= set(NOISE_KEYS) or \
            not {'c', 'c_std'} <= set(value) or ('d' in value) != ('d_std' in value):
        raise ModelsFileError(f'{where}: noise must be a mapping of c and c_std, and d and '
                              'd_std for a Box-Jenkins model')
    found: dict[str, tuple[float, ...]] = {}
    for key in value:
        found[key] = tuple(read_coefficients(value, key, f'{where}: noise', ModelsFileError,
                                             MAX_COEFFICIENT))
        spread = key.endswith('_std')
        if len(found[key]) != order or (spread and min(found[key]) < 0.0):
            what = 'standard deviations (≥ 0)' if spread else 'coefficients'
            raise ModelsFileError(f'{where}: noise.{key} must have {order} {what}, one per '
                                  'order of the model')
    return NoiseModel(**found)


def _estimate(value: object, where: str, order: int) -> DiscreteEstimate:
    """Return a model's discrete ``estimate`` mapping, checked: order n, a 2n × 2n covariance."""
    keys = ('sample_time_s', 'denominator', 'numerator', 'covariance')
    if not isinstance(value, dict) or set(value) != set(keys):
        raise ModelsFileError(f'{where}: estimate must be a mapping of {", ".join(keys)}')
    here = f'{where}: estimate'
    sample_time = check_number(f'{here}.sample_time_s', value['sample_time_s'], above=0.0,
                               high=10.0, error=ModelsFileError)
    found: dict[str, tuple[float, ...]] = {}
    for key in ('denominator', 'numerator'):
        found[key] = tuple(read_coefficients(value, key, here, ModelsFileError,
                                             MAX_COEFFICIENT))
        if len(found[key]) != order:
            raise ModelsFileError(f'{here}.{key} must have {order} coefficients, one per '
                                  'order of the model')
    rows = value['covariance']
    size = 2 * order
    try:
        covariance = np.array(rows, dtype=float)
    except (TypeError, ValueError):
        covariance = None
    if (covariance is None or covariance.shape != (size, size)
            or not np.all(np.isfinite(covariance))
            or not np.allclose(covariance, covariance.T, rtol=1e-6, atol=0.0)
            or not _positive_definite(covariance)):
        raise ModelsFileError(f'{here}.covariance must be a symmetric positive definite '
                              f'{size} x {size} matrix of numbers (a fit’s covariance, whose '
                              'Cholesky factor samples its 99 % region)')
    return DiscreteEstimate(sample_time, found['denominator'], found['numerator'],
                            tuple(tuple(float(v) for v in row) for row in covariance))


ESTIMATE_TOLERANCE = 1e-3
"""How closely a model's poles and static gain must be its estimate's (relative): a models
file written by ``fit`` holds them to round-off, one rounded by hand to four digits within
this, and an estimate of another model does not."""


def _check_estimate_is_the_model(estimate: DiscreteEstimate, numerator: Sequence[float],
                                 denominator: Sequence[float], sample_time: float,
                                 where: str) -> None:
    """Refuse an ``estimate`` that is unstable, has no continuous equivalent, or is not the model.

    Its discrete poles z must lie inside the unit circle and off the negative real axis, and
    be the model's (at s = ln z / T for a continuous model), with the model's static gain.
    """
    here = f'{where}: estimate.denominator'
    ts = estimate.sample_time_s
    poles = np.roots([1.0, *estimate.denominator])
    if np.any(np.abs(poles) >= 1.0):
        raise ModelsFileError(f'{here}: the estimate is unstable (a pole at z = '
                              f'{_number_text(max(poles, key=abs))}, |z| >= 1)')
    negative = poles[(np.abs(poles.imag) < 1e-12) & (poles.real <= 0.0)]
    if negative.size:
        raise ModelsFileError(f'{here}: the estimate has a pole at z = '
                              f'{_number_text(negative[0])}, on the negative real axis: it has '
                              'no continuous equivalent')
    if sample_time and not math.isclose(sample_time, ts, rel_tol=ESTIMATE_TOLERANCE):
        raise ModelsFileError(f'{where}: estimate.sample_time_s is {ts:g} s, the model has '
                              f'{sample_time:g} s')
    expected = poles if sample_time else np.log(poles.astype(complex)) / ts
    model_poles = np.roots(denominator)
    scale = max(1e-12, float(np.max(np.abs(model_poles), initial=0.0)))
    if len(expected) != len(model_poles) or not np.allclose(
            np.sort_complex(expected), np.sort_complex(model_poles), rtol=0.0,
            atol=ESTIMATE_TOLERANCE * scale):
        raise ModelsFileError(f'{here}: the estimate is not this model: its poles '
                              f'{_roots_text(expected)}, the model has {_roots_text(model_poles)}')
    estimate_gain = sum(estimate.numerator) / (1.0 + sum(estimate.denominator))
    model_gain = (sum(numerator) / sum(denominator) if sample_time
                  else numerator[-1] / denominator[-1])
    if not math.isclose(estimate_gain, model_gain, rel_tol=ESTIMATE_TOLERANCE):
        raise ModelsFileError(f'{where}: estimate.numerator: the estimate is not this model: '
                              f'its static gain {estimate_gain:.6g}, the model has '
                              f'{model_gain:.6g}')


def _number_text(value: complex) -> str:
    number = complex(value)
    return f'{number.real:.6g}' if abs(number.imag) < 1e-12 else f'{number:.6g}'


def _roots_text(roots: Any) -> str:
    return '[' + ', '.join(_number_text(r) for r in np.sort_complex(roots)) + ']'


def _positive_definite(matrix: Any) -> bool:
    try:
        np.linalg.cholesky((matrix + matrix.T) / 2.0)
    except np.linalg.LinAlgError:
        return False
    return True


def _residuals(value: object, where: str) -> ResidualVerdicts:
    keys = RESIDUAL_FLAGS + RESIDUAL_NUMBERS
    if not isinstance(value, dict) or set(value) != set(keys):
        raise ModelsFileError(f'{where}: residuals must be a mapping of {", ".join(keys)}')
    for key in RESIDUAL_FLAGS:
        if not isinstance(value[key], bool):
            raise ModelsFileError(f'{where}: residuals.{key} must be true or false')
    numbers = {key: check_number(f'{where}: residuals.{key}', value[key], 0.0, 1.0,
                                 error=ModelsFileError) for key in RESIDUAL_NUMBERS}
    return ResidualVerdicts(value['whiteness_passed'], value['cross_correlation_passed'],
                            numbers['whiteness_p'], numbers['cross_correlation_p'],
                            numbers['worst_autocorrelation'], numbers['worst_cross_correlation'])


def save_models_file(path: FilePath, models: Sequence[Model], output_unit: str,
                     source: object) -> None:
    """Write ``models`` (a list of :class:`Model`, SISO, in ``output_unit`` per volt)."""
    if output_unit not in OUTPUT_UNITS:
        raise ValueError(f'output_unit must be one of {OUTPUT_UNITS}')
    entries: list[dict[str, Any]] = []
    for model in models:
        entry: dict[str, Any] = {
            'name': model.name, 'load_kg': float(model.load_kg),
            'supply_pressure_bar': float(model.supply_pressure_bar),
            'sample_time_s': model.system.dt,
            'numerator': list(model.system.numerator),
            'denominator': list(model.system.denominator),
        }
        if math.isfinite(model.fit_percent):
            entry['fit_percent'] = float(model.fit_percent)
        if model.structure:
            entry['structure'] = model.structure
        for key in ('numerator_std', 'denominator_std'):
            if getattr(model, key):
                entry[key] = [float(value) for value in getattr(model, key)]
        if model.delay_samples:
            entry['delay_samples'] = int(model.delay_samples)
            entry['delay_s'] = float(model.delay_s)
        elif model.delay_s:
            entry['delay_s'] = float(model.delay_s)
        if model.residuals is not None:
            entry['residuals'] = model.residuals.to_document()
        if model.records != 1:
            entry['records'] = int(model.records)
        if model.closed_loop:
            entry['closed_loop'] = True
        if model.estimate is not None:
            entry['estimate'] = model.estimate.to_document()
        if model.noise is not None:
            entry['noise'] = model.noise.to_document()
        entries.append(entry)
    document = {'format': FORMAT, 'source': str(source), 'input_unit': 'V',
                'output_unit': output_unit, 'models': entries}
    with open(path, 'w') as handle:
        yaml.safe_dump(document, handle, sort_keys=False)
