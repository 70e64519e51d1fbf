"""The expert's plan and the navigator's safety: paths by steepest descent on a goal's
distance field, a pursuit command toward a look-ahead point, laser clearance.

Distance fields and path helpers come from teleop_common (one implementation of the
path-length model). No rclpy here.
"""
from dataclasses import dataclass
import math

import numpy as np

from teleop_common.grid_paths import descend, lookahead_point, visible, wrap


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


@dataclass(frozen=True)
class Plan:
    path: list              # [(x, y)] from the robot's free cell to the goal
    distance: float         # geodesic distance to the goal (inf: unreachable)
    linear: float
    angular: float


class ExpertPlanner:
    """Plans on the known map only, on distance fields built beforehand (one per goal).

    :meth:`add_fields` gives it the fields of a goal set (or of a single target); a
    target it has no field for has no plan yet (:meth:`knows` says so), so that building
    one never happens while a command is due.
    """

    def __init__(self, params=None):
        self.params = params or PursuitParams()
        self._sets = []
        self._grids = {}

    @property
    def planning(self):
        return self._sets[0].planning if self._sets else None

    def add_fields(self, fields):
        """Use ``fields`` (a :class:`DistanceFields`) too; the newest come first."""
        self._sets.insert(0, fields)

    def clear(self):
        """Forget every field (a new map)."""
        self._sets, self._grids = [], {}

    def knows(self, gx, gy):
        return self._find(gx, gy) is not None

    def _find(self, gx, gy):
        for fields in self._sets:
            d = np.hypot(fields.goals[:, 0] - gx, fields.goals[:, 1] - gy)
            i = int(np.argmin(d))
            if d[i] < 1e-3:
                return fields, i
        return None

    def field(self, gx, gy):
        """The 2-D field of the goal at (gx, gy) (inf where blocked); None if unknown."""
        found = self._find(gx, gy)
        if found is None:
            return None
        key = (id(found[0]), found[1])
        if key not in self._grids:
            self._grids[key] = found[0].field(found[1])
        return self._grids[key]

    def path(self, x, y, gx, gy):
        """Steepest descent on the goal's field from the robot's cell; [] if unreachable
        (or no field for the goal yet)."""
        field = self.field(gx, gy)
        if field is None:
            return [], math.inf
        planning = self.planning
        row, col = planning.snapped_cell(x, y)
        if not math.isfinite(field[row, col]):
            return [], math.inf
        points = [planning.cell_center(row, col)]
        points += descend(field, planning, x, y, field.size)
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


def body_points(ranges, angle_min, angle_increment, mount_x):
    """The laser returns as points (px, py) in base_link: -inf (closer than the sensor's
    minimum) at the laser itself, no return (+inf) and NaN left out."""
    r = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(len(r))
    hits = np.where(np.isneginf(r), 0.0, r)
    seen = np.isfinite(hits)
    return mount_x + hits[seen] * np.cos(angles[seen]), hits[seen] * np.sin(angles[seen])


@dataclass(frozen=True)
class LookAhead:
    """What the laser says about the corridor the footprint sweeps driving straight on.

    ``clearance``: free distance (m) from the front bumper to the nearest return inside
    the corridor (0 when something is already beside or against the body, inf when
    nothing is seen); ``unknown``: the fraction of the beams aimed into the corridor, up to
    the look-ahead distance, that gave no reading (NaN): what the robot cannot see.
    """

    clearance: float
    unknown: float


def look_ahead(ranges, angle_min, angle_increment, mount_x, half_width, front, horizon,
               range_max):
    """The :class:`LookAhead` of a scan for a robot whose footprint spans ``half_width``
    either side of base_link and ``front`` ahead of it (the laser sits ``mount_x`` ahead
    of base_link); the corridor runs ``horizon`` m beyond the bumper.

    A reading below the sensor's minimum (-inf) is an obstacle at the laser; no return
    (+inf) is free up to ``range_max``; NaN is unknown, never free (REP 117).
    """
    r = np.asarray(ranges, dtype=float)
    angles = angle_min + angle_increment * np.arange(len(r))
    c, s = np.cos(angles), np.sin(angles)
    # A beam is aimed into the corridor when some point of its ray (sampled every 5 cm, as
    # far as the sensor reaches) lies in it.
    far = min(range_max, math.hypot(front + horizon - mount_x, half_width))
    d = np.arange(0.05, far + 0.05, 0.05)
    px, py = mount_x + np.outer(c, d), np.outer(s, d)
    aimed = ((px >= front) & (px <= front + horizon) & (np.abs(py) <= half_width)).any(axis=1)
    unknown = float(np.isnan(r[aimed]).mean()) if aimed.any() else 0.0
    px, py = body_points(r, angle_min, angle_increment, mount_x)
    inside = np.abs(py) <= half_width
    body = inside & (px <= front) & (px >= -front)
    if body.any():
        return LookAhead(0.0, unknown)
    ahead = inside & (px > front)
    clearance = max(0.0, float(px[ahead].min()) - front) if ahead.any() else math.inf
    return LookAhead(clearance, unknown)


def turn_clear(ranges, angle_min, angle_increment, mount_x, half_width, front, turn):
    """Whether turning on the spot by ``turn`` radians (positive: left) keeps the footprint
    (``half_width`` either side of base_link, ``front`` ahead and behind it) off every laser
    return: a rectangle turning sweeps its corners out to its half-diagonal, through what
    the straight-ahead corridor does not cover. Returns already inside the footprint (at
    the laser itself) are the corridor check's business, not a turn's."""
    px, py = body_points(ranges, angle_min, angle_increment, mount_x)
    near = np.hypot(px, py) <= math.hypot(front, half_width)
    outside = ~((np.abs(px[near]) <= front) & (np.abs(py[near]) <= half_width))
    px, py = px[near][outside], py[near][outside]
    if not len(px) or turn == 0:
        return True
    # Turning the body by +d moves a fixed point by -d in the body's frame; 2-degree steps
    # leave at most a few millimetres between two checked poses at the corners.
    steps = np.linspace(0.0, -turn, max(2, int(math.ceil(abs(turn) / math.radians(2))) + 1))
    c, s = np.cos(steps)[:, None], np.sin(steps)[:, None]
    qx, qy = c * px - s * py, s * px + c * py
    return not bool(((np.abs(qx) <= front) & (np.abs(qy) <= half_width)).any())


def safe_speed(linear, clearance, stop_distance, slow_distance, unknown=0.0, blind=1.0):
    """Scale a forward speed down linearly from ``slow_distance`` to 0 at ``stop_distance``,
    and with the unknown fraction ahead down to 0 when ``blind`` of it is unknown."""
    if linear <= 0:
        return linear
    if clearance <= stop_distance or unknown >= blind:
        return 0.0
    seeing = 1.0 - unknown / blind
    return linear * seeing * min(1.0, (clearance - stop_distance) /
                                 (slow_distance - stop_distance))
