"""The controller file: a designed controller as YAML, written by ``pm-muscle design``.

    format: pm_muscle_controller/1
    name: hinf_loop_shaping          # free text
    feedback: negative               # negative: u = K·(r − y); positive: u = K·y (ncfsyn)
    input_unit: m                    # m, cm or mm: the unit of the error K was designed in
    output_unit: V
    sample_time_s: 0.0               # 0 for a continuous-time K
    numerator: [110.8, 144.0]        # descending powers of s (or z)
    denominator: [1.0, 6.383, 0.0]
    margins: {b_max: 0.4112}         # optional, reported only

Reading converts to the error-driven law in SI (V/m) that :class:`LtiLaw` runs; the conversion
of units is :mod:`pm_muscle_sim.model.units`'.  :func:`read_controller_file` (the controller
node's) needs numpy alone; :func:`load_controller_file` gives a python-control system for the
offline tools.
"""

from typing import Any, Callable, Mapping, Optional

import numpy as np
import yaml

from pm_muscle_control.core import siso
from pm_muscle_control.core.laws import LAW_NAMES, LtiLaw, make_law, Pid
from pm_muscle_control.files.yaml_file import (Document, FilePath, read_coefficients,
                                               read_yaml_mapping)
from pm_muscle_sim.model import units
from pm_muscle_sim.model.checks import check_number

FORMAT = 'pm_muscle_controller/1'
_INPUT_UNITS = {'m': 1.0, 'cm': units.M_PER_CM, 'mm': units.M_PER_MM}
_REQUIRED = ('format', 'feedback', 'input_unit', 'output_unit', 'sample_time_s', 'numerator',
             'denominator')


class ControllerFileError(ValueError):
    """A controller file that cannot be used, with the reason."""


def read_controller_file(path: FilePath) -> tuple[siso.TransferFunction, Document]:
    """Read a controller file; return (the error-driven SI transfer function, the document).

    Raises :class:`ControllerFileError` naming the problem for a missing file, invalid YAML, a
    missing or wrong field, or an improper controller.
    """
    document = read_yaml_mapping(path, ControllerFileError)
    if document.get('format') != FORMAT:
        raise ControllerFileError(f'{path}: format must be {FORMAT!r}, got '
                                  f'{document.get("format")!r}')
    missing = [key for key in _REQUIRED if key not in document]
    if missing:
        raise ControllerFileError(f'{path}: missing fields: {", ".join(missing)}')
    if document['feedback'] not in ('negative', 'positive'):
        raise ControllerFileError(f'{path}: feedback must be negative or positive')
    if not isinstance(document['input_unit'], str) or document['input_unit'] not in _INPUT_UNITS:
        raise ControllerFileError(f'{path}: input_unit must be one of {sorted(_INPUT_UNITS)}')
    if document['output_unit'] != 'V':
        raise ControllerFileError(f'{path}: output_unit must be V')
    dt = check_number(f'{path}: sample_time_s', document['sample_time_s'], low=0.0,
                      error=ControllerFileError)
    numerator = read_coefficients(document, 'numerator', path, ControllerFileError)
    denominator = read_coefficients(document, 'denominator', path, ControllerFileError)
    if denominator[0] == 0.0:
        raise ControllerFileError(f'{path}: the leading denominator coefficient is zero')
    # Per metre of error instead of per input unit; error-driven instead of positive feedback.
    scale = 1.0 / _INPUT_UNITS[document['input_unit']]
    if document['feedback'] == 'positive':
        scale = -scale
    try:
        controller = siso.transfer_function([scale * c for c in numerator], denominator, dt,
                                            f'{path}: the controller')
    except ValueError as error:
        raise ControllerFileError(str(error)) from error
    return controller, document


CONDITION_LIMIT = 1e12
"""The widest span of coefficient magnitudes (largest over smallest non-zero) a law takes
without a warning: beyond twelve decades its double arithmetic loses the smaller ones."""


def controller_warnings(controller: siso.TransferFunction) -> list[str]:
    """Return what is suspicious about a controller (numerator, denominator, dt): lines of text.

    An unstable controller (poles in the right half-plane, or outside the unit circle in
    discrete time, beyond the integrators that a law is expected to have at s = 0 or z = 1)
    and an ill-conditioned one (coefficient magnitudes over :data:`CONDITION_LIMIT` apart)
    still run, but drive a valve bang-bang more often than not.
    """
    numerator, denominator, dt = controller
    found: list[str] = []
    poles = np.roots(denominator) if len(denominator) > 1 else np.array([])
    scale = max(1.0, *np.abs(poles)) if poles.size else 1.0
    if dt:
        outside = [p for p in poles if abs(p) > 1.0 + 1e-9 * scale]
        where = 'outside the unit circle'
    else:
        outside = [p for p in poles if p.real > 1e-9 * scale]
        where = 'in the right half-plane'
    if outside:
        found.append(f'unstable: poles {where} at {", ".join(f"{p:.4g}" for p in outside)} '
                     f'(integrators at {"z = 1" if dt else "s = 0"} are expected, these are not)')
    magnitudes = [abs(c) for c in (*numerator, *denominator) if c]
    if magnitudes and max(magnitudes) > CONDITION_LIMIT * min(magnitudes):
        found.append(f'ill-conditioned: coefficients from {min(magnitudes):.3g} to '
                     f'{max(magnitudes):.3g}, more than {CONDITION_LIMIT:.0e} apart')
    return found


def load_controller_file(path: FilePath) -> tuple[Any, Document]:
    """Read a controller file; return (the controller as a python-control tf, the document).

    Raises :class:`ControllerFileError` as :func:`read_controller_file`.
    """
    import control      # the offline tools' form; the law needs numpy alone
    (numerator, denominator, dt), document = read_controller_file(path)
    return control.tf(numerator, denominator, dt), document


def save_controller_file(path: FilePath, controller: Any, name: str, feedback: str = 'negative',
                         input_unit: str = 'm',
                         margins: Optional[Mapping[str, float]] = None) -> None:
    """Write a SISO python-control ``controller`` (input in ``input_unit``, output in V)."""
    import control      # the offline tools' form; the law needs numpy alone
    if feedback not in ('negative', 'positive') or input_unit not in _INPUT_UNITS:
        raise ValueError('feedback must be negative or positive, input_unit m, cm or mm')
    tf = control.tf(controller)
    if tf.ninputs != 1 or tf.noutputs != 1:
        raise ValueError('the controller must be SISO')
    document = {
        'format': FORMAT,
        'name': str(name),
        'feedback': feedback,
        'input_unit': input_unit,
        'output_unit': 'V',
        'sample_time_s': float(tf.dt) if control.isdtime(tf, strict=True) else 0.0,
        'numerator': _without_round_off(tf.num[0][0]),
        'denominator': _without_round_off(tf.den[0][0]),
        'margins': {k: float(v) for k, v in (margins or {}).items()},
    }
    with open(path, 'w') as handle:
        yaml.safe_dump(document, handle, sort_keys=False)


def _without_round_off(coefficients: Any) -> list[float]:
    """Return ``coefficients`` as floats, those under 1/CONDITION_LIMIT of the largest as 0.

    The conversion of a reduced state-space controller leaves an integrator's zero
    coefficient at round-off (3.6e-15 beside 6.1): a law's double arithmetic cannot use it,
    and it would read as an ill-conditioned controller.
    """
    values = [float(c) for c in coefficients]
    largest = max(map(abs, values), default=0.0)
    return [0.0 if abs(v) < largest / CONDITION_LIMIT else v for v in values]


def law_from_spec(spec: object, sample_time: float,
                  warn: Optional[Callable[[str], None]] = None,
                  **options: Any) -> LtiLaw | Pid:
    """Return the law that ``spec`` names: ``hinf``, ``pid`` or the path of a controller file.

    ``options`` go to :func:`pm_muscle_control.core.laws.make_law`; ``warn``, if given, is
    called with each of a controller file's :func:`controller_warnings`.  Raises ValueError
    (a :class:`ControllerFileError` for a bad file) with the reason.
    """
    spec = str(spec)
    if spec in LAW_NAMES:
        return make_law(spec, sample_time, **options)
    if not spec.endswith(('.yaml', '.yml')):
        raise ValueError(f"law must be 'hinf', 'pid' or a controller file (.yaml), got {spec!r}")
    controller, _ = read_controller_file(spec)
    if warn is not None:
        for line in controller_warnings(controller):
            warn(f'{spec}: {line}')
    return make_law(controller, sample_time, **options)
