"""The expert's plan and the navigator's safety: paths by steepest descent on a goal's
distance field, a pursuit command toward a look-ahead point, laser clearance.

Distance fields come from intent_inference (one implementation of the path-length model).
No rclpy here.
"""
from dataclasses import dataclass
import math

import numpy as np

from intent_inference.distance_field import DistanceFields

_NEIGHBOURS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class PursuitParams:
    """Command shaping shared by the expert planner and the navigator."""

    v_max: float = 0.4            # m/s, the range the MI rule base is built for
    w_max: float = 1.0            # rad/s
    lookahead: float = 1.0        # m along the path
    heading_gain: float = 1.5     # rad/s per rad of heading error
    rotate_threshold: float = math.radians(75)   # turn in place beyond this error
    slow_radius: float = 1.5      # m: slow down linearly inside this distance of the goal
    goal_tolerance: float = 0.3   # m: stop here

    def __post_init__(self):
        for name in ('v_max', 'w_max', 'lookahead', 'heading_gain', 'rotate_threshold',
                     'slow_radius', 'goal_tolerance'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f'{name} must be positive, got {value}')


def pursuit(x, y, yaw, target, distance_to_goal, params):
    """(v, w) toward ``target``: full speed when facing it, slower with a large heading
    error and near the goal, turning in place beyond ``rotate_threshold``."""
    if distance_to_goal <= params.goal_tolerance:
        return 0.0, 0.0
    alpha = wrap(math.atan2(target[1] - y, target[0] - x) - yaw)
    w = max(-params.w_max, min(params.w_max, params.heading_gain * alpha))
    if abs(alpha) > params.rotate_threshold:
        return 0.0, w
    v = params.v_max * math.cos(alpha) * min(1.0, distance_to_goal / params.slow_radius)
    return max(0.0, v), w


def visible(planning, a, b):
    """True when the straight segment a-b stays in free cells of the planning grid."""
    steps = max(1, int(math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) /
                                 (0.5 * planning.resolution))))
    for k in range(steps + 1):
        u = k / steps
        if not planning.free[planning.cell(a[0] + u * (b[0] - a[0]),
                                           a[1] + u * (b[1] - a[1]))]:
            return False
    return True


def lookahead_point(path, distance, clear=None):
    """The first path point at least ``distance`` along the path (the last one if none).

    With ``clear(a, b)`` (True when the straight segment a-b is free), stop earlier at the
    last point still in straight line of sight of the path's start, so that steering at
    it never cuts a corner into an obstacle.
    """
    travelled = 0.0
    chosen = path[0]
    for (x0, y0), (x1, y1) in zip(path, path[1:]):
        if clear is not None and not clear(path[0], (x1, y1)):
            return chosen if chosen is not path[0] else (x1, y1)
        chosen = (x1, y1)
        travelled += math.hypot(x1 - x0, y1 - y0)
        if travelled >= distance:
            return chosen
    return path[-1]


def clear_of_points(points, clearance):
    """A ``clear(a, b)`` test against obstacle points (n, 2): every point is at least
    ``clearance`` from the segment."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)

    def clear(a, b):
        if not len(points):
            return True
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        d = b - a
        u = np.clip(((points - a) @ d) / max(float(d @ d), 1e-12), 0.0, 1.0)
        return bool(np.min(np.hypot(*(points - (a + u[:, None] * d)).T)) >= clearance)
    return clear


def descend(field, planning, x, y, max_steps):
    """Cell centres along the field's steepest descent (8 neighbours) from (x, y)'s free
    cell, at most ``max_steps`` of them, until no neighbour is lower."""
    row, col = planning.snapped_cell(x, y)
    h, w = field.shape
    points = []
    for _ in range(max_steps):
        best, step = field[row, col], None
        for dr, dc in _NEIGHBOURS:
            r, c = row + dr, col + dc
            if 0 <= r < h and 0 <= c < w and field[r, c] < best:
                best, step = field[r, c], (r, c)
        if step is None:
            break
        row, col = step
        points.append(planning.cell_center(row, col))
    return points


@dataclass(frozen=True)
class Plan:
    path: list              # [(x, y)] from the robot's free cell to the goal
    distance: float         # geodesic distance to the goal (inf: unreachable)
    linear: float
    angular: float


class ExpertPlanner:
    """Plans on the known map only: one distance field per target goal (cached)."""

    def __init__(self, planning, field_cfg, params=None):
        self.planning = planning
        self.field_cfg = field_cfg
        self.params = params or PursuitParams()
        self._fields = {}

    def field(self, gx, gy):
        key = (round(gx, 3), round(gy, 3))
        if key not in self._fields:
            built = DistanceFields.build(None, np.array([key]), self.field_cfg, self.planning)
            self._fields[key] = built.field(0)
        return self._fields[key]

    def path(self, x, y, gx, gy):
        """Steepest descent on the goal's field from the robot's cell; [] if unreachable."""
        field = self.field(gx, gy)
        row, col = self.planning.snapped_cell(x, y)
        if not math.isfinite(field[row, col]):
            return [], math.inf
        points = [self.planning.cell_center(row, col)]
        points += descend(field, self.planning, x, y, field.size)
        return points + [(float(gx), float(gy))], float(field[row, col])

    def plan(self, x, y, yaw, gx, gy):
        """The path to (gx, gy) and the command a near-optimal system would give now."""
        path, distance = self.path(x, y, gx, gy)
        if not path:
            return Plan([], math.inf, 0.0, 0.0)
        target = lookahead_point([(x, y)] + path, self.params.lookahead,
                                 lambda a, b: visible(self.planning, a, b))
        v, w = pursuit(x, y, yaw, target, distance, self.params)
        return Plan(path, distance, v, w)


def scan_points(ranges, angle_min, angle_increment, mount_x, x, y, yaw):
    """The finite laser returns as points (n, 2) in the map frame for a robot pose."""
    r = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(len(r))
    ok = np.isfinite(r)
    px = mount_x + r[ok] * np.cos(angles[ok])
    py = r[ok] * np.sin(angles[ok])
    c, s = math.cos(yaw), math.sin(yaw)
    return np.column_stack([x + c * px - s * py, y + s * px + c * py])


def clearance_ahead(ranges, angle_min, angle_increment, mount_x, half_width, front):
    """Free distance (m) ahead of the robot's front within its width, from a laser scan.

    Beams are placed in base_link (the laser sits ``mount_x`` ahead of it); NaN and
    infinite readings carry no obstacle. ``front`` is the distance from base_link to the
    front bumper.
    """
    r = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(len(r))
    ok = np.isfinite(r)
    px = mount_x + r[ok] * np.cos(angles[ok])
    py = r[ok] * np.sin(angles[ok])
    ahead = (px > front) & (np.abs(py) <= half_width)
    if not ahead.any():
        return math.inf
    return max(0.0, float(px[ahead].min()) - front)


def safe_speed(linear, clearance, stop_distance, slow_distance):
    """Scale a forward speed down linearly from ``slow_distance`` to 0 at ``stop_distance``."""
    if linear <= 0:
        return linear
    if clearance <= stop_distance:
        return 0.0
    return linear * min(1.0, (clearance - stop_distance) / (slow_distance - stop_distance))
