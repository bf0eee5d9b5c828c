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
        fit_percent: 87.5            # optional

``pm-muscle fit`` writes it; ``pm-muscle gap`` and ``pm-muscle design`` read it.  The models
keep the file's output unit: loop-shaping weights are chosen in it (the paper's in cm).
"""

import dataclasses
import math

import control
import yaml

from pm_muscle_control.files.yaml_file import file_name_part, read_coefficients, read_yaml_mapping
from pm_muscle_sim.model.checks import check_number

FORMAT = 'pm_muscle_models/1'
OUTPUT_UNITS = ('m', 'cm', 'mm')
LOAD_RANGE_KG = (0.0, 1000.0)
SUPPLY_RANGE_BAR = (0.0, 100.0)
"""The operating conditions a model may carry: the offline tool's ``--load-kg`` and
``--supply-bar`` take these, and a bag's recorded condition is held to them."""
MAX_COEFFICIENT = 1e12
"""The largest magnitude of a model's coefficient: beyond it the gap computations overflow,
and no plant in V to m, cm or mm over seconds needs it."""


class ModelsFileError(ValueError):
    """A models file that cannot be used, with the reason."""


@dataclasses.dataclass(frozen=True)
class Model:
    """One identified plant and the condition it was identified at."""

    name: str
    load_kg: float
    supply_pressure_bar: float
    system: control.TransferFunction
    fit_percent: float = math.nan


def _number(entry, key, where, required=True, **bounds):
    value = entry.get(key)
    if value is None and not required:
        return math.nan
    return check_number(f'{where}: {key}', value, error=ModelsFileError, **bounds)


def load_models_file(path):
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
    models, names = [], set()
    for index, entry in enumerate(entries):
        where = f'{path}: models[{index}]'
        if not isinstance(entry, dict) or not isinstance(entry.get('name'), str):
            raise ModelsFileError(f'{where}: each model needs a name')
        file_name_part(entry['name'], f'{where}.name', ModelsFileError)
        if entry['name'] in names:
            raise ModelsFileError(f'{where}: duplicate name {entry["name"]!r}')
        names.add(entry['name'])
        numerator = read_coefficients(entry, 'numerator', where, ModelsFileError,
                                      MAX_COEFFICIENT)
        denominator = read_coefficients(entry, 'denominator', where, ModelsFileError,
                                        MAX_COEFFICIENT)
        if denominator[0] == 0.0 or len(numerator) > len(denominator):
            raise ModelsFileError(f'{where}: the model must be proper with a non-zero '
                                  'leading denominator coefficient')
        if not any(numerator):
            raise ModelsFileError(f'{where}: the numerator is zero: the model has no gain')
        dt = _number(entry, 'sample_time_s', where, low=0.0)
        models.append(Model(
            name=entry['name'], load_kg=_number(entry, 'load_kg', where, low=LOAD_RANGE_KG[0],
                                                high=LOAD_RANGE_KG[1]),
            supply_pressure_bar=_number(entry, 'supply_pressure_bar', where,
                                        low=SUPPLY_RANGE_BAR[0], high=SUPPLY_RANGE_BAR[1]),
            system=control.tf(numerator, denominator, dt or 0),
            fit_percent=_number(entry, 'fit_percent', where, required=False)))
    return models, document['output_unit'], document


def save_models_file(path, models, output_unit, source):
    """Write ``models`` (a list of :class:`Model`, SISO, in ``output_unit`` per volt)."""
    if output_unit not in OUTPUT_UNITS:
        raise ValueError(f'output_unit must be one of {OUTPUT_UNITS}')
    entries = []
    for model in models:
        tf = control.tf(model.system)
        entry = {
            'name': model.name, 'load_kg': float(model.load_kg),
            'supply_pressure_bar': float(model.supply_pressure_bar),
            'sample_time_s': float(tf.dt) if control.isdtime(tf, strict=True) else 0.0,
            'numerator': [float(c) for c in tf.num[0][0]],
            'denominator': [float(c) for c in tf.den[0][0]],
        }
        if math.isfinite(model.fit_percent):
            entry['fit_percent'] = float(model.fit_percent)
        entries.append(entry)
    document = {'format': FORMAT, 'source': str(source), 'input_unit': 'V',
                'output_unit': output_unit, 'models': entries}
    with open(path, 'w') as handle:
        yaml.safe_dump(document, handle, sort_keys=False)
