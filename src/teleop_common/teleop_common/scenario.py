"""Scenario files: the world, the goals, the robot's start, the operator's task, degradation.

One scenario file drives a whole session; every node that needs one loads it through
:func:`load_scenario`. The schema is documented in ``config/scenarios/README.md``. A bad
file raises :class:`ScenarioError` whose message names the file, the field and what was
expected. No rclpy here.
"""
import math
import os
from typing import Annotated, Literal, Optional, Union

from pydantic import BaseModel, ConfigDict, Field, StrictBool, ValidationError, \
    model_validator

import numpy as np

from .map_io import MapError, load_map_yaml
from .world import Box, Cylinder, wall_box, World
from .yaml_io import read_yaml

Num = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Positive = Annotated[Num, Field(gt=0)]
NonNegative = Annotated[Num, Field(ge=0)]
Point = Annotated[list[Num], Field(min_length=2, max_length=2)]
Name = Annotated[str, Field(strict=True, min_length=1, pattern=r'^\S(.*\S)?$')]
# The random stream random legs are drawn from (the simulated operator draws its others
# from streams 1-4 and 6 of the same seed).
LEGS_STREAM = 5


class ScenarioError(ValueError):
    """A scenario file that cannot be used."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra='forbid', frozen=True, populate_by_name=True)


class WallSpec(_Strict):
    start: Point = Field(alias='from')
    end: Point = Field(alias='to')
    thickness: Positive = 0.1
    height: Optional[Positive] = None
    mapped: StrictBool = True


class BoxSpec(_Strict):
    center: Point
    size: Annotated[list[Positive], Field(min_length=2, max_length=2)]
    yaw: Num = 0.0
    height: Optional[Positive] = None
    mapped: StrictBool = True


class CylinderSpec(_Strict):
    center: Point
    radius: Positive
    height: Optional[Positive] = None
    mapped: StrictBool = True


class WorldSpec(_Strict):
    bounds: Optional[Annotated[list[Num], Field(min_length=4, max_length=4)]] = None
    map: Optional[Name] = None
    enclose: StrictBool = True
    wall_height: Positive = 1.0
    walls: list[WallSpec] = []
    boxes: list[BoxSpec] = []
    cylinders: list[CylinderSpec] = []

    @model_validator(mode='after')
    def _bounds_or_map(self):
        if self.bounds is None and self.map is None:
            raise ValueError('give bounds [xmin, ymin, xmax, ymax] or a map file')
        if self.bounds is not None:
            xmin, ymin, xmax, ymax = self.bounds
            if not (xmax > xmin and ymax > ymin):
                raise ValueError(f'bounds must be [xmin, ymin, xmax, ymax] with xmax > xmin '
                                 f'and ymax > ymin, got {self.bounds}')
        return self


class Pose2(_Strict):
    x: Num
    y: Num
    yaw: Num = 0.0


class RobotSpec(_Strict):
    start: Pose2


class GoalSpec(_Strict):
    name: Name
    x: Num
    y: Num


class CircleArea(_Strict):
    center: Point
    radius: Positive

    def contains(self, x, y):
        return math.hypot(x - self.center[0], y - self.center[1]) <= self.radius


class RectArea(_Strict):
    min: Point
    max: Point

    @model_validator(mode='after')
    def _ordered(self):
        if not (self.max[0] > self.min[0] and self.max[1] > self.min[1]):
            raise ValueError('max must be greater than min on both axes')
        return self

    def contains(self, x, y):
        return self.min[0] <= x <= self.max[0] and self.min[1] <= y <= self.max[1]


Window = Annotated[list[NonNegative], Field(min_length=2, max_length=2)]


class _Event(_Strict):
    window: Optional[Window] = None
    area: Optional[Union[CircleArea, RectArea]] = None

    @model_validator(mode='after')
    def _window_ordered(self):
        if self.window is not None and not self.window[1] > self.window[0]:
            raise ValueError(f'window must be [start, end] with end > start, got '
                             f'{self.window}')
        return self

    def active(self, t, x, y):
        """True while the event applies: inside its time window and its area."""
        if self.window is not None and not self.window[0] <= t < self.window[1]:
            return False
        return self.area is None or self.area.contains(x, y)


class LaserNoise(_Event):
    type: Literal['laser_noise']
    sigma: Positive
    # Probability that a beam with no return reads a spurious one: a noisy laser sees
    # phantom obstacles, not only blurred real ones.
    phantom: Annotated[Num, Field(ge=0, le=1)] = 0.05


class LaserDropout(_Event):
    type: Literal['laser_dropout']
    probability: Annotated[Num, Field(gt=0, le=1)]


class CameraNoise(_Event):
    type: Literal['camera_noise']
    sigma: Positive


class CameraLatency(_Event):
    type: Literal['camera_latency']
    delay: Positive


Degradation = Annotated[Union[LaserNoise, LaserDropout, CameraNoise, CameraLatency],
                        Field(discriminator='type')]


class UntilTime(_Strict):
    time: Positive


class UntilNearGoal(_Strict):
    near_goal: Name
    distance: Positive


class UntilNearPoint(_Strict):
    near_point: Point
    distance: Positive


class LegSpec(_Strict):
    goal: Name
    until: Union[Literal['reached'], UntilTime, UntilNearGoal, UntilNearPoint] = 'reached'
    click: Optional[StrictBool] = None


class OperatorPause(_Strict):
    window: Window
    kind: Literal['stop', 'slow'] = 'stop'
    speed_factor: Annotated[Num, Field(ge=0, le=1)] = 0.0


class RandomLegs(_Strict):
    count: Annotated[int, Field(strict=True, ge=1)]


class TaskSpec(_Strict):
    clicks: StrictBool = False
    reach_distance: Positive = 0.7
    legs: list[LegSpec] = []
    random_legs: Optional[RandomLegs] = None
    pauses: list[OperatorPause] = []

    @model_validator(mode='after')
    def _legs_or_random(self):
        if bool(self.legs) == (self.random_legs is not None):
            raise ValueError('give either legs (at least one) or random_legs, not both')
        return self


class ScenarioSpec(_Strict):
    name: Name
    description: str = ''
    world: WorldSpec
    robot: RobotSpec
    goals: list[GoalSpec] = []
    task: Optional[TaskSpec] = None
    degradation: list[Degradation] = []


class Scenario:
    """A validated scenario: the parsed spec, its world and where it came from."""

    def __init__(self, spec, world, path):
        self.spec = spec
        self.world = world
        self.path = path

    @property
    def name(self):
        return self.spec.name

    @property
    def goals(self):
        """Goals as a list of (name, x, y) in file order."""
        return [(g.name, g.x, g.y) for g in self.spec.goals]

    @property
    def start(self):
        s = self.spec.robot.start
        return s.x, s.y, s.yaw

    @property
    def degradation(self):
        return list(self.spec.degradation)

    @property
    def task(self):
        return self.spec.task


# Pydantic puts union member names and discriminator tags in error locations; users
# should only see their own field names.
_UNION_TAGS = frozenset({cls.__name__ for cls in _Strict.__subclasses__()} | {
    'laser_noise', 'laser_dropout', 'camera_noise', 'camera_latency', "literal['reached']"})


def _loc(loc):
    text = ''
    for part in loc:
        if isinstance(part, int):
            text += f'[{part}]'
        elif part not in _UNION_TAGS and not part.startswith('function-'):
            text += ('.' if text else '') + str(part)
    return text or '(top level)'


def _format_errors(path, exc):
    """One line per problem: file, dotted field path, what was expected."""
    lines = []
    for err in exc.errors():
        loc, kind = err['loc'], err['type']
        if kind in ('missing', 'extra_forbidden') and loc:
            what = 'missing required field' if kind == 'missing' else 'unknown key'
            line = f'{path}: {_loc(loc[:-1])}: {what} {loc[-1]!r}'
        else:
            line = f'{path}: {_loc(loc)}: {err["msg"]} (got {err.get("input")!r})'
        if line not in lines:
            lines.append(line)
    return '\n'.join(lines[:12])


def _build_world(spec, path):
    wspec = spec.world
    known_map = None
    if wspec.map is not None:
        map_path = wspec.map if os.path.isabs(wspec.map) else os.path.join(
            os.path.dirname(os.path.abspath(path)), wspec.map)
        try:
            known_map = load_map_yaml(map_path)
        except MapError as exc:
            raise ScenarioError(f'{path}: world.map: {exc}') from exc
    bounds = wspec.bounds if wspec.bounds is not None else known_map.extent
    height = wspec.wall_height
    obstacles = []
    for w in wspec.walls:
        obstacles.append(wall_box(*w.start, *w.end, w.thickness, w.height or height,
                                  w.mapped))
    for b in wspec.boxes:
        obstacles.append(Box(b.center[0], b.center[1], b.size[0], b.size[1], b.yaw,
                             b.height or height, b.mapped))
    for c in wspec.cylinders:
        obstacles.append(Cylinder(c.center[0], c.center[1], c.radius, c.height or height,
                                  c.mapped))
    if wspec.enclose and wspec.bounds is not None:
        xmin, ymin, xmax, ymax = bounds
        t = 0.1
        for x0, y0, x1, y1 in ((xmin, ymin, xmax, ymin), (xmax, ymin, xmax, ymax),
                               (xmax, ymax, xmin, ymax), (xmin, ymax, xmin, ymin)):
            obstacles.append(wall_box(x0, y0, x1, y1, t, height))
    return World(tuple(bounds), obstacles, known_map, height)


def _check_semantics(spec, world, path):
    xmin, ymin, xmax, ymax = world.bounds
    start = spec.robot.start
    names = [g.name for g in spec.goals]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise ScenarioError(f'{path}: goals[{i}].name: duplicate goal name {name!r}')
    points = [('robot.start', start.x, start.y)] + [
        (f'goals[{i}] ({g.name})', g.x, g.y) for i, g in enumerate(spec.goals)]
    for where, x, y in points:
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            raise ScenarioError(f'{path}: {where}: ({x}, {y}) is outside the world bounds '
                                f'{list(world.bounds)}')
        if world.blocked(x, y):
            raise ScenarioError(f'{path}: {where}: ({x}, {y}) is inside an obstacle; '
                                'expected a point in free space')
    for where, x, y in points[1:] if world.known_map is not None else ():
        # The planners treat unknown cells as blocked (the inside of a pillar, beyond the
        # mapped area): no one could ever drive to such a goal.
        if world.known_map.is_unknown(x, y):
            raise ScenarioError(f'{path}: {where}: ({x}, {y}) is on an unknown cell of '
                                'world.map; expected a point in free space')
    if spec.task is not None:
        if spec.task.random_legs is not None and len(names) < 2:
            raise ScenarioError(f'{path}: task.random_legs: needs at least two goals')
        for i, leg in enumerate(spec.task.legs):
            if leg.goal not in names:
                raise ScenarioError(f'{path}: task.legs[{i}].goal: unknown goal '
                                    f'{leg.goal!r}; expected one of {names}')
            near = getattr(leg.until, 'near_goal', None)
            if near is not None and near not in names:
                raise ScenarioError(f'{path}: task.legs[{i}].until.near_goal: unknown goal '
                                    f'{near!r}; expected one of {names}')


def parse_scenario(data, path='<scenario>'):
    """Validate a scenario given as a mapping; return a :class:`Scenario`."""
    if not isinstance(data, dict):
        raise ScenarioError(f'{path}: expected a mapping at the top level, got '
                            f'{type(data).__name__}')
    try:
        spec = ScenarioSpec.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError(_format_errors(path, exc)) from None
    world = _build_world(spec, path)
    _check_semantics(spec, world, path)
    return Scenario(spec, world, path)


def load_scenario(path):
    """Read and validate a scenario file; raise :class:`ScenarioError` if it is bad."""
    return parse_scenario(read_yaml(path, 'scenario file', ScenarioError), path)


def leg_plan(scenario, seed):
    """(goal index, until, click) per leg of the scenario's task; random legs are drawn
    from the seed."""
    task = scenario.task
    names = [g[0] for g in scenario.goals]
    if task.random_legs is None:
        return [(names.index(leg.goal), leg.until,
                 task.clicks if leg.click is None else leg.click) for leg in task.legs]
    rng = np.random.default_rng([int(seed), LEGS_STREAM])
    legs, previous = [], None
    for _ in range(task.random_legs.count):
        previous = int(rng.choice([i for i in range(len(names)) if i != previous]))
        legs.append((previous, 'reached', task.clicks))
    return legs


def leg_over(scenario, goal, until, started, t, x, y):
    """Whether a leg of ``leg_plan`` toward goal index ``goal``, begun at ``started``, is
    over at time t with the robot at (x, y)."""
    if until == 'reached':
        gx, gy = scenario.goals[goal][1:]
        return math.hypot(gx - x, gy - y) <= scenario.task.reach_distance
    if hasattr(until, 'time'):
        return t - started >= until.time
    if hasattr(until, 'near_goal'):
        names = [g[0] for g in scenario.goals]
        nx, ny = scenario.goals[names.index(until.near_goal)][1:]
    else:
        nx, ny = until.near_point
    return math.hypot(nx - x, ny - y) <= until.distance
