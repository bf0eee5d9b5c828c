"""Reading the package's YAML files: a mapping of fields, polynomial coefficients (no ROS).

The controller, models and case files read through these, each raising its own error type.
"""

import math
import re

import yaml


class _Loader(yaml.SafeLoader):
    """YAML 1.1 as PyYAML reads it, but with YAML 1.2's numbers: ``1691e-4`` is a number."""


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$'),
    list('-+0123456789.'))


def read_coefficients(entry, key, where, error):
    """Return ``entry[key]`` as a list of floats, or raise ``error`` naming ``where`` and ``key``.

    Used for the polynomial coefficients of the controller and models files.
    """
    values = entry.get(key)
    if not isinstance(values, list) or not values or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in values):
        raise error(f'{where}: {key} must be a non-empty list of finite numbers')
    return [float(v) for v in values]


def read_yaml_mapping(path, error):
    """Return the mapping in the YAML file ``path``, or raise ``error`` saying what is wrong.

    Used for the controller and models files.
    """
    try:
        with open(path) as handle:
            document = yaml.load(handle, Loader=_Loader)
    except OSError as exc:
        raise error(f'{path}: cannot read: {exc.strerror}') from exc
    except yaml.YAMLError as exc:
        raise error(f'{path}: not valid YAML: {exc}') from exc
    if not isinstance(document, dict):
        raise error(f'{path}: expected a mapping of fields')
    return document
