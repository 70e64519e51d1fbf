"""Goal sets: named points in the map frame, from a goals YAML file or a scenario file."""
from dataclasses import dataclass
import math

import numpy as np
from teleop_common.scenario import load_scenario, ScenarioError
from teleop_common.yaml_io import read_yaml


class GoalSetError(ValueError):
    """A goal set that cannot be used; the message says where and why."""


@dataclass(frozen=True)
class GoalSet:
    names: tuple
    xy: np.ndarray

    def __post_init__(self):
        xy = np.asarray(self.xy, dtype=float).reshape(-1, 2)
        if len(self.names) != len(xy):
            raise GoalSetError(f'{len(self.names)} names for {len(xy)} goals')
        if len(xy) == 0:
            raise GoalSetError('the goal set is empty')
        if not np.isfinite(xy).all():
            raise GoalSetError('goal coordinates must be finite')
        seen = set()
        for name in self.names:
            if not isinstance(name, str) or not name.strip() or '\n' in name:
                raise GoalSetError(f'goal names must be non-empty single-line strings, '
                                   f'got {name!r}')
            if name in seen:
                raise GoalSetError(f'duplicate goal name {name!r}')
            seen.add(name)
        object.__setattr__(self, 'names', tuple(self.names))
        object.__setattr__(self, 'xy', xy)

    def __len__(self):
        return len(self.names)

    def same_as(self, other):
        return other is not None and self.names == other.names and \
            np.array_equal(self.xy, other.xy)

    @classmethod
    def from_points(cls, points, prefix='G'):
        """Goals named G1..GN from a sequence of (x, y)."""
        xy = np.asarray(points, dtype=float).reshape(-1, 2)
        return cls(tuple(f'{prefix}{i + 1}' for i in range(len(xy))), xy)


def load_goals_file(path):
    """Goals from a YAML file holding ``goals: [{name, x, y}, ...]``."""
    raw = read_yaml(path, 'goals file', GoalSetError)
    if not isinstance(raw, dict) or not isinstance(raw.get('goals'), list):
        raise GoalSetError(f'{path}: expected a mapping with a list under goals:')
    names, xy = [], []
    for i, goal in enumerate(raw['goals']):
        if not isinstance(goal, dict) or set(goal) != {'name', 'x', 'y'}:
            raise GoalSetError(f'{path}: goals[{i}]: expected exactly name, x and y, got '
                               f'{goal!r}')
        for key in ('x', 'y'):
            value = goal[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value):
                raise GoalSetError(f'{path}: goals[{i}].{key}: expected a finite number, got '
                                   f'{value!r}')
        names.append(goal['name'])
        xy.append((float(goal['x']), float(goal['y'])))
    try:
        return GoalSet(tuple(names), np.array(xy))
    except GoalSetError as exc:
        raise GoalSetError(f'{path}: {exc}') from None


def load_goals(path):
    """Goals from a goals file or a scenario file (whichever ``path`` holds)."""
    try:
        raw = read_yaml(path, 'goals file', GoalSetError)
    except GoalSetError:
        raw = None     # load_goals_file reports it
    if isinstance(raw, dict) and 'world' in raw:
        try:
            scenario = load_scenario(path)
        except ScenarioError as exc:
            raise GoalSetError(str(exc)) from None
        if not scenario.goals:
            raise GoalSetError(f'{path}: the scenario has no goals')
        return GoalSet(tuple(g[0] for g in scenario.goals),
                       np.array([(g[1], g[2]) for g in scenario.goals]))
    return load_goals_file(path)
