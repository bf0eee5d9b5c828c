"""Reading the package's YAML files: a mapping of fields, polynomial coefficients (no ROS).

The controller, models and case files read through these, each raising its own error type.
"""

import math
import os
import re
from typing import Any, Mapping, Union

import yaml

FilePath = Union[str, 'os.PathLike[str]']
"""A file's path, as the readers and writers take it."""
Document = dict[str, Any]
"""A YAML mapping as read: the fields of a file, checked by its reader."""


class _Loader(yaml.SafeLoader):
    """YAML 1.1 as PyYAML reads it, but with YAML 1.2's numbers: ``1691e-4`` is a number.

    A key given twice in one mapping is an error (PyYAML would keep the last silently).
    """

    def construct_mapping(self, node: yaml.MappingNode,
                          deep: bool = False) -> dict[Any, Any]:
        """Return the mapping of ``node``; refuse a key that it holds twice."""
        if isinstance(node, yaml.MappingNode):
            seen: dict[Any, yaml.Mark] = {}
            for key_node, _ in node.value:
                key = self.construct_object(key_node, deep=True)
                try:
                    first = seen.setdefault(key, key_node.start_mark)
                except TypeError:       # an unhashable key: the constructor says so
                    continue
                if first is not key_node.start_mark:
                    raise yaml.constructor.ConstructorError(
                        None, None, f'the key {key!r} is given twice (first at line '
                        f'{first.line + 1}, column {first.column + 1})', key_node.start_mark)
        return super().construct_mapping(node, deep)


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$'),
    list('-+0123456789.'))


def read_coefficients(entry: Mapping[str, Any], key: str, where: object,
                      error: type[Exception], largest: float = math.inf) -> list[float]:
    """Return ``entry[key]`` as a list of floats, or raise ``error`` naming ``where`` and ``key``.

    Used for the polynomial coefficients of the controller and models files; each must be
    finite and of magnitude at most ``largest``.
    """
    values = entry.get(key)
    if not isinstance(values, list) or not values or not all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            for v in values):
        raise error(f'{where}: {key} must be a non-empty list of finite numbers')
    if any(abs(v) > largest for v in values):
        raise error(f'{where}: {key} has a coefficient beyond ±{largest:g}: not a model the '
                    'computations can take (rescale its units)')
    return [float(v) for v in values]


def read_yaml_mapping(path: FilePath, error: type[Exception]) -> Document:
    """Return the mapping in the YAML file ``path``, or raise ``error`` saying what is wrong.

    Used for the controller and models files.
    """
    try:
        with open(path) as handle:
            document = yaml.load(handle, Loader=_Loader)
    except OSError as exc:
        raise error(f'{path}: cannot read: {exc.strerror}') from exc
    except yaml.YAMLError as exc:
        raise error(f'{path}: not valid YAML: {_one_line(exc)}') from exc
    if not isinstance(document, dict):
        raise error(f'{path}: expected a mapping of fields')
    return document


def _one_line(exc: yaml.YAMLError) -> str:
    """Return a YAML error as one line: what is wrong, and where."""
    problem = getattr(exc, 'problem', None)
    mark = getattr(exc, 'problem_mark', None)
    if problem is None:
        return ' '.join(str(exc).split())
    where = f'line {mark.line + 1}, column {mark.column + 1}: ' if mark is not None else ''
    return where + ' '.join(str(problem).split())


def file_name_part(value: object, where: object, error: type[Exception]) -> str:
    """Return ``value`` if it can name a file or folder of its own, else raise ``error``.

    Names read from a file's content (a case's name, a model's, a run's label) end up in
    paths: one that could leave the folder it is written in (``..``, ``/``), hide itself
    (a leading ``.``), pass for an option (a leading ``-``) or is empty is refused before
    any work, naming ``where`` it was read.
    """
    text = value if isinstance(value, str) else None
    if (not text or text in ('.', '..') or text[0] in '.-' or len(text) > 100
            or any(c in '/\\\0' or not c.isprintable() for c in text)):
        raise error(f'{where}: {value!r} cannot name a file: use letters, digits, spaces, '
                    '"_", "-" and "." (not first), at most 100 characters')
    return text
