"""Intent inference over a stream of poses, clicks, LOA changes and the operator's commands,
driven by time stamps.

:class:`IntentEstimator` is what the intent_filter node runs and what the offline
evaluator re-runs on a recorded session: the same messages give the same beliefs. Updates
happen at the first pose of each update period (at the pose's stamp).

A click counts from its own stamp and joins the first update stamped more than
``click_latency`` after it, so that a click and the poses around it give the same belief
whichever arrives first. A click that arrives after that update (a loaded machine, a slow
link) re-runs the updates since, from the inputs kept for the last ``CLICK_MAX_SKEW``
seconds, and is counted as ``click_replayed``: the belief is then what it would have been
had the click arrived in time (beliefs published meanwhile could not know it); only where
those inputs are gone (a new map) is it applied at the next update and counted as
``click_late``. A click stamped 0, or more than ``CLICK_MAX_SKEW`` away from
the poses' time (a wall-clock tool against simulated time), is clamped to the poses' time
with a count (``click_stamp_clamped``), never queued for a time that will not come.

With ``click_update`` a click is instead an update of its own at its stamp, right after
the last update stamped before it, made as soon as it arrives, so that its belief can be
published at once whichever of it and the poses arrives first. One that arrives after
updates stamped after it re-runs them (``click_replayed``) and gives the re-run's belief
at once; an update stamped before it that comes after it takes it back and makes it again
after itself (``click_after_late_pose``). :meth:`take_updates` returns every update made,
click updates included, in order.

While autonomy drives (LOA 2) the robot's motion says nothing about the operator's goal:
those updates hold the belief (no transition, no pose evidence; clicks still apply), and
the progress term restarts at the first update the operator drives again. An LOA change
given with the time it was sent (the DDS source timestamp, on the same clock as the
poses' ``sent``) applies to the poses sent after it, whichever of them arrives first: one
that arrives after such poses re-runs the kept updates (``loa_replayed``), so the live node
and the offline re-run, which receive them in different orders, agree. Without a send
time it takes effect at the poses taken after it arrives (and stamped after its arrival
time). With ``command_beta`` > 0 the operator's own commands are evidence on held
updates: each update reads the last command sent before its pose (none if older than
``COMMAND_TIMEOUT``), and a command that arrives after such poses re-runs the kept updates
(``command_replayed``), as an LOA change does. No rclpy here.
"""
import bisect
from collections import Counter, deque
import copy
from dataclasses import dataclass, field, replace
import math

import numpy as np

from teleop_common.contract import LOA
from teleop_common.distance_field import EuclideanPaths, FieldConfig, PlanningGrid
from teleop_common.field_cache import cached_fields
from teleop_common.param_spec import ParameterError
from .filter import angle_observation, CHOICES, FilterParams, GoalFilter, heading_error, \
    PROFILES, select_goal, SWITCHES

PATH_MODELS = ('geodesic', 'euclidean')
# s: a click stamped further than this from the poses' time is from another clock; one
# stamped closer is kept to its stamp, the updates re-run if it arrives late. A loaded
# machine delivered a click 1.14 s after its stamp, so this is well beyond that (and far
# below any difference between a wall clock and simulated time).
CLICK_MAX_SKEW = 5.0
MAX_PENDING_CLICKS = 100     # clicks waiting for their update; the oldest goes beyond
CLICK_LATENCY = 0.2          # s: the default wait for the poses a click joins (see above)
# s: an operator command older than this is stale (the control mixer's source timeout):
# a publisher that stopped is not taken to hold its last command forever.
COMMAND_TIMEOUT = 0.5
# m/s and rad/s: a command beyond these is a bad message, not an operator's (the mixer
# refuses anything beyond its own, much lower, limits too).
COMMAND_LIMITS = (10.0, 20.0)
# A pose this much older than the last one means the clock was reset (a new simulation,
# a replay started again): the filter restarts instead of discarding everything.
TIME_JUMP = 1.0
# The intent_filter node's parameters that replace a profile's constant unless -1
# (FROM_PROFILE); likelihood, angle_model, tie_break, length_lookup, turn_releases,
# click_restarts and uniform_tie_break do unless empty.
FILTER_CONSTANTS = ('w_phi', 'w_l', 'l_norm', 'delta', 'angle_speed', 'transition_speed',
                    'turn_scale', 'turn_deadband', 'beta', 'command_beta',
                    'command_lookahead', 'progress_slack', 'pose_smoothing', 'near_radius',
                    'near_weight', 'tie_margin', 'evidence_period', 'click_radius',
                    'click_window', 'click_a', 'click_tb', 'floor')
FROM_PROFILE = -1.0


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


def filter_overrides(p):
    """({constant: value}, l_norm_auto): what the intent_filter node's parameter values
    ``p`` (a dict) change in their profile; raises ParameterError for a negative value."""
    overrides = {name: p[name] for name in FILTER_CONSTANTS
                 if p.get(name, FROM_PROFILE) != FROM_PROFILE}
    l_norm_auto = overrides.get('l_norm') == 0.0
    if l_norm_auto:
        del overrides['l_norm']
    for name, value in overrides.items():
        if name != 'l_norm' and value < 0:
            raise ParameterError(f"parameter '{name}': {value} is not allowed; expected -1 "
                                 '(the profile\'s value) or a value >= 0')
    for name in CHOICES:
        if p.get(name):
            overrides[name] = p[name]
    for name in SWITCHES:
        if p.get(name):
            overrides[name] = p[name] == 'true'
    return overrides, l_norm_auto


def filter_settings(p):
    """(FilterParams, update rate, l_norm_auto) from the node's parameter values."""
    overrides, l_norm_auto = filter_overrides(p)
    try:
        params = make_params(p['profile'], **overrides)
    except ValueError as exc:
        raise ParameterError(f'filter parameters: {exc}') from None
    rate = params.rate if p['update_rate'] == FROM_PROFILE else p['update_rate']
    if not rate > 0:
        raise ParameterError(f"parameter 'update_rate': {rate} is not allowed; expected -1 "
                             'or a rate in (0, 50]')
    return params, rate, l_norm_auto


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
    fields = cached_fields(grid, goals, field_cfg, planning, progress)
    if l_norm_auto:
        l_norm = planning.diameter()
    return Paths(fields, l_norm, tuple(fields.unreachable))


def _order(entry):
    return entry[0]


def _last_before(series, key):
    """Index of the last entry of ``series`` ((key, value), sorted) whose key is below
    ``key``; -1 if none is."""
    return bisect.bisect_left(series, key, key=_order) - 1


@dataclass
class _Step:
    """What one update did, to re-run it with a click or an LOA change that arrived late:
    the filter before it, whether the update before it was held, the clicks it applied,
    its arguments and its pose's order (``key``: send time, else stamp)."""

    t: float
    key: float
    before: GoalFilter
    after_held: bool
    clicks: list
    args: dict
    after: list = field(default_factory=list)   # clicks made updates of their own after it

    @property
    def restart(self):
        """(lengths, xy) to count progress from, on the first update after a held one."""
        if self.after_held and not self.args['held']:
            return self.args['path_length'], self.args['pose'][:2]
        return None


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
    held: bool = False
    # 'update' (at a pose), 'click' (a click's own update, at its stamp) or 'rerun' (the
    # belief once a late click has re-run the updates since, at the last one's stamp).
    kind: str = 'update'


class IntentEstimator:
    """The goal filter fed from time-stamped poses, clicks and LOA changes.

    The filter runs once goals and their path model are both set (:meth:`set_goals`,
    :meth:`set_paths`); ``started`` is then the stamp of its first update. Input that
    cannot be used is counted in ``rejected`` by reason (and passed to ``on_reject(reason,
    count)`` when given), never raised; input used after an adjustment (a clamped stamp, a
    late click) is counted in ``adjusted``.
    """

    def __init__(self, params=None, rate=None, on_reject=None, click_latency=CLICK_LATENCY,
                 click_update=False):
        self.params = params or FilterParams()
        self.rate = rate if rate is not None else self.params.rate
        if not (math.isfinite(self.rate) and 0 < self.rate <= 1000):
            raise ValueError(f'update rate must be in (0, 1000] Hz, got {self.rate}')
        if not (math.isfinite(click_latency) and 0 <= click_latency <= CLICK_MAX_SKEW):
            raise ValueError(f'click_latency must be in [0, {CLICK_MAX_SKEW}] s, got '
                             f'{click_latency}')
        self.period = 1.0 / self.rate
        self.click_latency = float(click_latency)
        self.click_update = bool(click_update)
        self._made = []
        self.goals = None
        self.paths = None
        self.filter = None
        self.started = None
        self.rejected = Counter()
        self.adjusted = Counter()
        self.on_reject = on_reject
        self._next_due = None
        self._last_t = None
        self._last_update_t = None
        self._clicks = []
        self._loa = [(-math.inf, None)]
        self._commands = []
        self._last_key = None
        self._last_sent = False
        self._held = False
        self.last_update = None
        self._steps = deque()
        self._average = None

    @property
    def running(self):
        return self.filter is not None

    @property
    def now(self):
        """The poses' time: the stamp of the last pose taken (None before any)."""
        return self._last_t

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
            # Updates before the new map are not re-run with its parameters.
            self._steps.clear()
        return True

    def _stop(self):
        self.filter = None
        self.started = None
        self._clicks = []
        self._next_due = None
        self._last_update_t = None
        self.last_update = None
        self._steps.clear()
        self._held = False
        self._made = []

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

    def loa(self, level, t, sent=None):
        """The level of autonomy became ``level``: sent at ``sent`` (ns, the clock of the
        poses' ``sent``), it applies to the poses sent after it; without it (or with poses
        that have none), to the poses taken from now on stamped after ``t`` (its arrival,
        on the poses' clock). The middleware gives send times to every message or to
        none."""
        if not math.isfinite(t) or (sent is not None and not math.isfinite(sent)):
            self.reject('loa_non_finite')
            return
        key, late = self._key(t, sent)
        k = len(self._loa)
        while k > 1 and self._loa[k - 1][0] > key:
            k -= 1
        if k == 1 and late and key < self._loa[0][0]:
            # Older than every change kept: its place in the kept updates is known, but
            # not what came before them.
            self.adjusted['loa_late'] += 1
            key = self._loa[0][0]
        self._loa.insert(k, (key, int(level)))
        if late:
            self._reread(key, 'loa_replayed')

    def _key(self, t, sent):
        """(order, late) of an input that arrived at ``t`` (sent at ``sent``): the order
        its send time or arrival gives it among the poses, and whether poses after it
        have been taken already."""
        if sent is not None and (self._last_sent or self._last_key is None):
            key = sent
        elif self._last_key is None:
            key = t
        elif self._last_sent:
            key = self._last_key
        else:
            key = max(t, self._last_key)
        return key, self._last_key is not None and key < self._last_key

    def command(self, linear, angular, t, sent=None):
        """The operator's own drive command (``linear`` m/s, ``angular`` rad/s), arrived at
        ``t`` and sent at ``sent`` (as :meth:`loa`): evidence while autonomy drives, for
        the poses sent within ``COMMAND_TIMEOUT`` after it (see ``command_beta``). One
        that arrives after such poses re-runs the kept updates (``command_replayed``)."""
        if not all(map(math.isfinite, (linear, angular, t))) or \
                (sent is not None and not math.isfinite(sent)):
            self.reject('command_non_finite')
            return
        if abs(linear) > COMMAND_LIMITS[0] or abs(angular) > COMMAND_LIMITS[1]:
            self.reject('command_out_of_range')
            return
        if self.params.command_beta <= 0:
            return
        key, late = self._key(t, sent)
        bisect.insort(self._commands, (key, (float(linear), float(angular))), key=_order)
        if late:
            self._reread(key, 'command_replayed')
        self._prune(self._commands)

    def _command_at(self, key):
        """The operator's command in effect for a pose of order ``key``, None if there is
        none or it is stale."""
        k = _last_before(self._commands, key)
        if k < 0:
            return None
        timeout = COMMAND_TIMEOUT * (1e9 if self._last_sent else 1.0)   # keys in ns if sent
        sent_at, command = self._commands[k]
        return command if key - sent_at <= timeout else None

    def _command_input(self, key, held):
        """The operator's forward command an update of order ``key`` takes: on held
        updates when ``command_beta`` is set, else None."""
        if not held or self.filter.params.command_beta <= 0:
            return None
        command = self._command_at(key)
        return command if command is not None and command[0] > 0 else None

    def _bearings(self, command, x, y):
        """The goals' shortest-path directions from (x, y) when a command is read."""
        return None if command is None else self.paths.model.observe(x, y)[1]

    def _loa_at(self, key):
        """The LOA in effect for a pose of order ``key`` (send time, else stamp)."""
        return self._loa[max(_last_before(self._loa, key), 0)][1]

    def _prune(self, series):
        """Drop the entries of ``series`` (the LOA changes, the commands) that no kept
        update, nor any later one, can read."""
        oldest = self._steps[0].key if self._steps else self._last_key
        if oldest is None:
            del series[:-1]
            return
        while len(series) > 1 and series[1][0] < oldest:
            series.pop(0)

    def _reread(self, key, reason):
        """Re-run the kept updates from the first that an LOA change or a command at
        ``key`` (which arrived after them) alters, counted as ``reason``."""
        steps = list(self._steps)
        start = None
        for k, step in enumerate(steps):
            held = self._loa_at(step.key) == LOA.AUTONOMY
            command = self._command_input(step.key, held)
            changed = held != step.args['held'] or command != step.args['command']
            if step.key > key and changed and start is None:
                start = k
            if command is not None and step.args['bearings'] is not None:
                bearings = step.args['bearings']
            else:
                bearings = self._bearings(command, *step.args['pose'][:2])
            step.args.update(held=held, command=command, bearings=bearings)
            if k > 0:
                step.after_held = steps[k - 1].args['held']
        if steps:
            self._held = steps[-1].args['held']
        if start is None:
            return
        self.adjusted[reason] += 1
        self._rerun(start)

    def click(self, x, y, stamp, frame_ok=True):
        """A click at (x, y) stamped ``stamp`` (0: now); returns (goal index, None) or
        (None, reason), the reason also counted in ``rejected``."""
        self._made = []
        if not frame_ok:
            reason = 'click_wrong_frame'
        elif not (math.isfinite(x) and math.isfinite(y) and math.isfinite(stamp)):
            reason = 'click_non_finite'
        elif self.filter is None:
            reason = 'click_before_start'
        else:
            chosen = select_goal(x, y, self.goals.xy, self.filter.params.click_radius)
            if chosen is not None and self.click_update:
                self._own_click((self._click_time(stamp), x, y))
                return chosen, None
            if chosen is not None:
                click = (self._click_time(stamp), x, y)
                late = self._late(click[0])
                if late and self._replay(click):
                    self.adjusted['click_replayed'] += 1
                    return chosen, None
                if late:
                    self.adjusted['click_late'] += 1
                self._queue(click)
                return chosen, None
            reason = 'click_far_from_goals'
        self.reject(reason)
        return None, reason

    def _own_click(self, click):
        """A click with ``click_update``: its own update now, after the last update; the
        updates since re-run if some stamped after it were made. An update stamped before
        it that comes later takes it back and makes it again after itself (:meth:`pose`)."""
        if self._last_update_t is not None and click[0] < self._last_update_t:
            kept = [k for k, step in enumerate(self._steps) if step.t <= click[0]]
            if kept:
                self.adjusted['click_replayed'] += 1
                step = self._steps[kept[-1]]
                step.after = sorted(step.after + [click])
                self._rerun(kept[-1])
                t = max([self.last_update.t] + [c[0] for c in self._steps[-1].after])
                self._made.append(replace(self.last_update, t=t, kind='rerun'))
                return
            self.adjusted['click_late'] += 1
        waiting = [c for c in self._steps[-1].after if c[0] >= self._next_due] \
            if self._steps else []
        if len(waiting) >= MAX_PENDING_CLICKS:
            # Each would be made again after every update until one is stamped after it.
            self._steps[-1].after.remove(min(waiting))
            self._rerun(len(self._steps) - 1)
            self.adjusted['click_queue_full'] += 1
        self._click_updates([click])

    def _take_back(self, t):
        """The clicks made updates of their own after the last update but stamped from
        ``t`` on, taken back (the filter re-run without them) for the update at ``t``."""
        step = self._steps[-1] if self._steps else None
        ahead = [c for c in step.after if c[0] >= t] if step else []
        if ahead:
            step.after = [c for c in step.after if c[0] < t]
            self._rerun(len(self._steps) - 1)
            self.adjusted['click_after_late_pose'] += 1
        return ahead

    def _queue(self, click):
        """Keep ``click`` for the update it waits for; the oldest goes beyond
        ``MAX_PENDING_CLICKS``."""
        self._clicks.append(click)
        if len(self._clicks) > MAX_PENDING_CLICKS:
            self._clicks.sort()
            del self._clicks[0]
            self.adjusted['click_queue_full'] += 1

    def _click_updates(self, clicks):
        """Make ``clicks`` (``click_update``) updates of their own after the last update,
        kept with it for a re-run."""
        if not clicks:
            return
        last = self.last_update
        for click in sorted(clicks):
            belief = self.filter.click_update(click[1], click[2], click[0])
            if self._steps:
                self._steps[-1].after.append(click)
            last = Update(click[0], last.x, last.y, last.yaw, belief, self.filter.estimate,
                          last.path_lengths, last.held, 'click')
            self._made.append(last)
        self.last_update = replace(self.last_update, belief=last.belief,
                                   estimate=last.estimate)

    def take_updates(self):
        """The updates the last call to :meth:`pose` or :meth:`click` made (at the pose,
        clicks' own, a re-run's), in order."""
        made, self._made = self._made, []
        return made

    def _click_time(self, stamp):
        """The time a click counts from: its stamp, or the poses' time if the stamp is 0 or
        too far from it (another clock)."""
        now = self._last_t
        if stamp <= 0 or abs(stamp - now) > CLICK_MAX_SKEW:
            self.adjusted['click_stamp_clamped'] += 1
            return now
        return stamp

    def _late(self, t_click):
        """Whether the update a click stamped ``t_click`` joins has already gone by."""
        return self._last_update_t is not None and \
            t_click + self.click_latency < self._last_update_t

    def _replay(self, click):
        """Re-run the kept updates from the one ``click`` joins, with it; False if that
        update is no longer kept."""
        start = next((k for k, step in enumerate(self._steps)
                      if step.t > click[0] + self.click_latency), None)
        if start is None:
            return False
        self._steps[start].clicks = sorted(self._steps[start].clicks + [click])
        self._rerun(start)
        return True

    def _rerun(self, start):
        """Re-run the kept updates from the ``start``-th on, as they are now recorded."""
        steps = list(self._steps)[start:]
        self.filter = steps[0].before
        for step in steps:
            step.before = copy.copy(self.filter)
            belief = self._step(step)
        last = self.last_update
        self.last_update = Update(last.t, last.x, last.y, last.yaw, belief,
                                  self.filter.estimate, last.path_lengths,
                                  steps[-1].args['held'])

    def _step(self, step):
        """Apply one kept update to the filter, then the clicks made updates of their own
        after it; returns the belief."""
        if step.restart is not None:
            self.filter.restart_progress(*step.restart)
        for t_click, x, y in step.clicks:
            self.filter.click(x, y, t_click)
        belief = self.filter.update(**step.args)
        for t_click, x, y in step.after:
            belief = self.filter.click_update(x, y, t_click)
        return belief

    def _smoothed(self, x, y, t):
        """(x, y) averaged over the positions received, per ``pose_smoothing`` (the
        position itself without it); the new one weighs by the time since the last, so a
        gap in the poses does not drag an old position along."""
        tau = self.params.pose_smoothing
        if tau <= 0:
            return x, y
        if self._average is not None:
            ax, ay, at = self._average
            weight = 1.0 - math.exp(-max(t - at, 0.0) / tau)
            x, y = ax + weight * (x - ax), ay + weight * (y - ay)
        self._average = (x, y, t)
        return x, y

    def pose(self, x, y, yaw, t, sent=None):
        """A pose stamped ``t`` (sent at ``sent``, ns, if known: see :meth:`loa`); returns
        an :class:`Update` when one falls due, else None (with ``click_update``, also see
        :meth:`take_updates`)."""
        self._made = []
        if not all(map(math.isfinite, (x, y, yaw, t))) or \
                (sent is not None and not math.isfinite(sent)):
            self.reject('pose_non_finite')
            return None
        if self._last_t is not None and t < self._last_t:
            if t < self._last_t - TIME_JUMP:
                self.reject('time_jump_back')
                self._last_t = t
                self._last_key = None
                self._average = None
                self._loa = self._loa[-1:]
                self._loa[0] = (-math.inf, self._loa[0][1])
                self._commands = []
                if self.filter is not None:
                    self._stop()
            else:
                self.reject('pose_out_of_order')
                return None
        self._last_t = t
        x, y = self._smoothed(x, y, t)
        key = t if sent is None else sent
        if self._last_key is not None and key < self._last_key:
            # Sent before the last one but stamped after it (another publisher, or a
            # clock stepped): its LOA is read in arrival order.
            key = self._last_key
        self._last_key, self._last_sent = key, sent is not None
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
        held = self._loa_at(key) == LOA.AUTONOMY
        command = self._command_input(key, held)
        bearings = self._bearings(command, x, y)
        self._next_due += self.period
        if self._next_due <= t:
            self._next_due = t + self.period
        ahead = []
        if self.click_update:
            ahead, due = self._take_back(t), []
        else:
            due = sorted(c for c in self._clicks if c[0] + self.click_latency < t)
            self._clicks = [c for c in self._clicks if c[0] + self.click_latency >= t]
        params = self.filter.params
        bilinear = params.length_lookup == 'bilinear'
        if params.angle_model == 'path' and params.w_phi > 0:
            lengths, bearings = self.paths.model.observe(x, y, bilinear)
            phi = heading_error(bearings, yaw)
        else:
            lengths = self.paths.model.lookup(x, y, bilinear)
            # Without an angle term (w_phi 0) no angle enters the belief: none is computed.
            phi = angle_observation(x, y, yaw, self.goals.xy) if params.w_phi > 0 \
                else np.zeros(len(lengths))
        previous = self.last_update
        speed, reversing = None, False
        if previous is not None and t > previous.t:
            dx, dy = x - previous.x, y - previous.y
            speed = math.hypot(dx, dy) / (t - previous.t)
            # Backing away from an obstacle is a manoeuvre, not a change of goal.
            reversing = dx * math.cos(yaw) + dy * math.sin(yaw) < 0
        step = _Step(t, key, copy.copy(self.filter), self._held, due,
                     dict(phi=phi, path_length=lengths, t=t, held=held, speed=speed,
                          reversing=reversing, pose=(x, y, yaw), command=command,
                          bearings=bearings))
        belief = self._step(step)
        self._held = held
        self._steps.append(step)
        while self._steps[0].t < t - CLICK_MAX_SKEW:
            self._steps.popleft()
        self._prune(self._loa)
        self._prune(self._commands)
        self._last_update_t = t
        self.last_update = Update(t, x, y, yaw, belief, self.filter.estimate, lengths, held)
        update = self.last_update
        self._made.append(update)
        self._click_updates(ahead)
        return update
