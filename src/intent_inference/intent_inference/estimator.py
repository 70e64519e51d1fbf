"""Intent inference over a stream of poses and clicks, driven by their time stamps.

:class:`IntentEstimator` is what the intent_filter node runs and what the offline
evaluator re-runs on a recorded session: the same messages give the same beliefs. Updates
happen at the first pose of each update period (at the pose's stamp). A click counts from
its own stamp and joins the filter at the first update stamped after it, so that a click
and a pose taken at the same instant are combined the same way whichever arrives first.
No rclpy here.
"""
from collections import Counter
from dataclasses import dataclass
import math

import numpy as np

from .distance_field import DistanceFields, EuclideanPaths, FieldConfig, PlanningGrid
from .filter import angle_observation, FilterParams, GoalFilter, PROFILES, select_goal

PATH_MODELS = ('geodesic', 'euclidean')
# A pose this much older than the last one means the clock was reset (a new simulation,
# a replay started again): the filter restarts instead of discarding everything.
TIME_JUMP = 1.0


def make_params(profile='boir', **overrides):
    """The named profile's constants with some replaced; raises ValueError if invalid."""
    if profile not in PROFILES:
        raise ValueError(f'unknown profile {profile!r}; expected one of {sorted(PROFILES)}')
    try:
        return PROFILES[profile].with_overrides(**overrides)
    except TypeError as exc:
        raise ValueError(str(exc)) from None


@dataclass(frozen=True)
class Paths:
    """A path model for one goal set: distance fields or straight lines, and L_norm."""

    model: object
    l_norm: float
    unreachable: tuple = ()


def build_paths(goals, grid=None, path_model='geodesic', field_cfg=None, l_norm_auto=False,
                l_norm=25.0, progress=None):
    """The path model for ``goals`` (an (N, 2) array) on ``grid``; may take seconds.

    With ``l_norm_auto`` the normaliser is the map's free-space diameter. Raises
    ``ValueError`` (``MapUnusable``) for a map without free space.
    """
    if path_model not in PATH_MODELS:
        raise ValueError(f'path_model must be one of {PATH_MODELS}, got {path_model!r}')
    if path_model == 'euclidean':
        model = EuclideanPaths(goals)
        if l_norm_auto and grid is not None:
            xmin, ymin, xmax, ymax = grid.extent
            l_norm = math.hypot(xmax - xmin, ymax - ymin)
        return Paths(model, l_norm)
    if grid is None:
        raise ValueError('the geodesic path model needs a map')
    planning = PlanningGrid(grid, field_cfg or FieldConfig())
    fields = DistanceFields.build(grid, goals, field_cfg, planning, progress)
    if l_norm_auto:
        l_norm = planning.diameter()
    return Paths(fields, l_norm, tuple(fields.unreachable))


@dataclass(frozen=True)
class Update:
    """One filter update: when, from where, and the resulting belief."""

    t: float
    x: float
    y: float
    yaw: float
    belief: np.ndarray
    estimate: int
    path_lengths: np.ndarray


class IntentEstimator:
    """The goal filter fed from time-stamped poses and clicks.

    The filter runs once goals and their path model are both set (:meth:`set_goals`,
    :meth:`set_paths`); ``started`` is then the stamp of its first update. Input that
    cannot be used is counted in ``rejected`` by reason (and passed to ``on_reject(reason,
    count)`` when given), never raised.
    """

    def __init__(self, params=None, rate=None, on_reject=None):
        self.params = params or FilterParams()
        self.rate = rate if rate is not None else self.params.rate
        if not (math.isfinite(self.rate) and 0 < self.rate <= 1000):
            raise ValueError(f'update rate must be in (0, 1000] Hz, got {self.rate}')
        self.period = 1.0 / self.rate
        self.goals = None
        self.paths = None
        self.filter = None
        self.started = None
        self.rejected = Counter()
        self.on_reject = on_reject
        self._next_due = None
        self._last_t = None
        self._clicks = []
        self.last_update = None

    @property
    def running(self):
        return self.filter is not None

    def set_goals(self, goals):
        """Replace the goal set (a GoalSet); the filter waits for matching paths."""
        self.goals = goals
        self.paths = None
        self._stop()

    def set_paths(self, paths, goals=None):
        """Use a path model built for ``goals`` (ignored if the goal set changed since).

        A running filter keeps its belief (a new map for the same goals); otherwise it
        starts at the next pose.
        """
        if goals is not None and not goals.same_as(self.goals):
            return False
        self.paths = paths
        if self.filter is not None:
            self.filter.params = self.filter.params.with_overrides(l_norm=paths.l_norm)
        return True

    def _stop(self):
        self.filter = None
        self.started = None
        self._clicks = []
        self._next_due = None
        self.last_update = None

    def reject(self, reason):
        """Count one unusable input (and report it to ``on_reject``)."""
        self.rejected[reason] += 1
        if self.on_reject is not None:
            self.on_reject(reason, self.rejected[reason])

    def _start(self, t):
        params = self.params.with_overrides(l_norm=self.paths.l_norm)
        self.filter = GoalFilter(self.goals.xy, params)
        self.started = t
        self._next_due = t

    def click(self, x, y, stamp, frame_ok=True):
        """A click at (x, y) stamped ``stamp`` (0: now); returns (goal index, None) or
        (None, reason), the reason also counted in ``rejected``."""
        if not frame_ok:
            reason = 'click_wrong_frame'
        elif not (math.isfinite(x) and math.isfinite(y) and math.isfinite(stamp)):
            reason = 'click_non_finite'
        elif self.filter is None:
            reason = 'click_before_start'
        else:
            chosen = select_goal(x, y, self.goals.xy, self.filter.params.click_radius)
            if chosen is not None:
                t = stamp if stamp > 0 else (self._last_t or 0.0)
                self._clicks.append((t, x, y))
                return chosen, None
            reason = 'click_far_from_goals'
        self.reject(reason)
        return None, reason

    def pose(self, x, y, yaw, t):
        """A pose stamped ``t``; returns an :class:`Update` when one falls due, else None."""
        if not all(math.isfinite(v) for v in (x, y, yaw, t)):
            self.reject('pose_non_finite')
            return None
        if self._last_t is not None and t < self._last_t:
            if t < self._last_t - TIME_JUMP:
                self.reject('time_jump_back')
                self._last_t = t
                if self.filter is not None:
                    self._stop()
            else:
                self.reject('pose_out_of_order')
                return None
        self._last_t = t
        if self.goals is None:
            self.reject('no_goals')
            return None
        if self.paths is None:
            self.reject('no_path_model')
            return None
        if self.filter is None:
            self._start(t)
        if t < self._next_due - 1e-9:
            return None
        self._next_due += self.period
        if self._next_due <= t:
            self._next_due = t + self.period
        for click in sorted(c for c in self._clicks if c[0] < t):
            self.filter.click(click[1], click[2], click[0])
        self._clicks = [c for c in self._clicks if c[0] >= t]
        lengths = self.paths.model.lookup(x, y)
        phi = angle_observation(x, y, yaw, self.goals.xy)
        belief = self.filter.update(phi, lengths, t)
        self.last_update = Update(t, x, y, yaw, belief, self.filter.estimate, lengths)
        return self.last_update
