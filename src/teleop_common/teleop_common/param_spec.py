"""Parameter specifications: name, type, description, allowed range; defaults from YAML.

Each node lists its parameters once, as :class:`Param` records; their default values
live in ``config/<node>.yaml`` (the ROS parameter-file format), installed into
``share/teleop_common/config``. No rclpy here, so the tables are checked in plain tests.
"""
from dataclasses import dataclass
import math
import os

from .paths import installed_config_dir
from .yaml_io import read_yaml

_TYPES = (bool, int, float, str, list)   # list: an array of strings


class ParameterError(ValueError):
    """A parameter value or a parameter file that is not acceptable."""


@dataclass(frozen=True)
class Param:
    """One parameter: its type, what it means, and the values it may take."""

    name: str
    type: type
    description: str
    min: float = None
    max: float = None
    choices: tuple = None
    read_only: bool = True

    def __post_init__(self):
        if self.type not in _TYPES:
            raise TypeError(f'parameter {self.name}: type must be one of {_TYPES}')

    def range_text(self):
        if self.choices is not None:
            return 'one of ' + ', '.join(repr(c) for c in self.choices)
        if self.min is not None or self.max is not None:
            lo = '-inf' if self.min is None else repr(self.min)
            hi = 'inf' if self.max is None else repr(self.max)
            return f'[{lo}, {hi}]'
        return f'any {self.type.__name__}'

    def check(self, value):
        """Return the value, converted where lossless (int to float); raise if invalid."""
        if self.type is list:
            if not isinstance(value, (list, tuple)) or \
                    not all(isinstance(v, str) and v for v in value):
                raise ParameterError(f"parameter '{self.name}': expected a list of non-empty "
                                     f'strings, got {value!r}')
            return list(value)
        if self.type is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, self.type) or isinstance(value, bool) != (self.type is bool):
            raise ParameterError(f"parameter '{self.name}': expected {self.type.__name__}, "
                                 f'got {value!r}')
        if self.type is float and not math.isfinite(value):
            raise ParameterError(f"parameter '{self.name}': expected a finite number, got "
                                 f'{value!r}')
        bad = (self.choices is not None and value not in self.choices) or \
            (self.min is not None and value < self.min) or \
            (self.max is not None and value > self.max)
        if bad:
            raise ParameterError(f"parameter '{self.name}': {value!r} is not allowed; "
                                 f'expected {self.range_text()}')
        return value


def require_at_most(values, name, bound, unit):
    """Raise :class:`ParameterError` when parameter ``name`` is above parameter ``bound``
    (a starting speed above its top speed, say), naming both."""
    if values[name] > values[bound]:
        raise ParameterError(f"parameter '{name}': {values[name]} {unit} is above {bound} "
                             f'({values[bound]} {unit})')


def _flatten(prefix, tree, out):
    for key, value in tree.items():
        name = f'{prefix}.{key}' if prefix else str(key)
        if isinstance(value, dict):
            _flatten(name, value, out)
        else:
            out[name] = value
    return out


def file_values(path, node_name):
    """What a ROS parameter file sets for ``node_name`` (its ``<node>``, ``/<node>`` and
    ``/**`` sections, later ones winning, as ROS applies them), flattened; {} if none."""
    raw = read_yaml(path, 'parameter file', ParameterError) or {}
    out = {}
    for key, section in (raw.items() if isinstance(raw, dict) else ()):
        if key in (node_name, '/' + node_name, '/**') and isinstance(section, dict) \
                and isinstance(section.get('ros__parameters'), dict):
            _flatten('', section['ros__parameters'], out)
    return out


def defaults_for(node_name, specs, path=None):
    """The default value of every parameter in ``specs``, from the node's YAML file.

    Raises :class:`ParameterError` when the file lacks a parameter, has one that is not
    declared, or holds a value outside its range.
    """
    if path is None:
        base = installed_config_dir()
        if base is None:
            raise ParameterError(f'no installed config directory: cannot find defaults for '
                                 f'{node_name} (is the workspace built and sourced?)')
        path = os.path.join(base, node_name + '.yaml')
    values = file_values(path, node_name)
    if not values:
        raise ParameterError(f'{path}: expected {node_name}: ros__parameters: {{...}}')
    names = {p.name for p in specs}
    unknown = sorted(set(values) - names - {'use_sim_time'})
    if unknown:
        raise ParameterError(f'{path}: unknown parameter(s) for {node_name}: {unknown}')
    missing = sorted(names - set(values))
    if missing:
        raise ParameterError(f'{path}: no default for parameter(s) {missing}')
    return {p.name: p.check(values[p.name]) for p in specs}


def node_defaults(config_dir=None):
    """{node: {parameter: default}} from every node's ``config/<node>.yaml`` (the installed
    config/ unless ``config_dir``); every declared parameter has its default there."""
    base = config_dir or installed_config_dir()
    if base is None:
        raise ParameterError('no installed config directory (is the workspace built and '
                             'sourced?)')
    out = {}
    for name in sorted(n for n in os.listdir(base) if n.endswith('.yaml')):
        values = file_values(os.path.join(base, name), name[:-5])
        if values:
            out[name[:-5]] = values
    return out


def check_overrides(path, defaults_by_node):
    """The parameters a user's ROS parameter file sets, checked against the nodes'.

    ``defaults_by_node`` is :func:`node_defaults`. Sections are ``<node>:`` (or
    ``/<node>:``) and ``/**:`` (every node that has the name), each with
    ``ros__parameters``. Returns {node: {name: value}}. Raises :class:`ParameterError`
    naming the file, the section and the parameter for a section that names no node or a
    parameter the node does not have (ROS would silently ignore both), or a value of
    another type than its default; the node itself refuses a value out of its range when
    it starts.
    """
    raw = read_yaml(path, 'parameter file', ParameterError)
    if not isinstance(raw, dict) or not raw:
        raise ParameterError(f'{path}: expected <node>: ros__parameters: {{...}} sections')
    out = {}
    for key, section in raw.items():
        node = str(key).lstrip('/') if key != '/**' else '/**'
        if node != '/**' and node not in defaults_by_node:
            raise ParameterError(f'{path}: section {key!r} names no node of the session '
                                 f'(nodes: {", ".join(sorted(defaults_by_node))}, or /**)')
        if not isinstance(section, dict) or set(section) != {'ros__parameters'} \
                or not isinstance(section['ros__parameters'], dict):
            raise ParameterError(f'{path}: section {key!r}: expected ros__parameters: {{...}}')
        targets = list(defaults_by_node) if node == '/**' else [node]
        for name, value in _flatten('', section['ros__parameters'], {}).items():
            fallback = False if name == 'use_sim_time' else None
            declared = {n: defaults_by_node[n].get(name, fallback) for n in targets}
            declared = {n: d for n, d in declared.items() if d is not None}
            if not declared:
                raise ParameterError(f'{path}: {key}: no parameter {name!r}'
                                     + ('' if node == '/**' else f' in {node}'))
            for n, default in declared.items():
                kind = list if isinstance(default, list) else type(default)
                try:
                    out.setdefault(n, {})[name] = Param(name, kind, '').check(value)
                except ParameterError as exc:
                    raise ParameterError(f'{path}: {key}: {exc}') from None
    return out
