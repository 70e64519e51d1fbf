"""Offline evaluation of recorded sessions: re-run the intent filter (any variant) and the
MI controller on the recorded inputs with the code the nodes run, and compute the SPEC's
metrics. Deterministic: the same bag and options give the same report. No rclpy here.
"""
from dataclasses import dataclass, replace
import math
import os
import zlib

import numpy as np
import yaml

from teleop_common.distance_field import FieldConfig
from intent_inference.estimator import build_paths, CLICK_LATENCY, CLICK_MAX_SKEW, \
    filter_overrides, FROM_PROFILE, IntentEstimator, make_params, PATH_MODELS
from intent_inference.filter import CHOICES, PROFILES, select_goal, SWITCHES
from intent_inference.goals import GoalSet
from mi_control.mi_core import build_controller, MISampler, TaskClassifier
from teleop_common.contract import LOA
from teleop_common.param_spec import file_values
from teleop_common.paths import installed_config_dir
from teleop_common.scenario import leg_plan

from . import metrics


def _number(text, key, value, kind=float):
    try:
        return kind(value)
    except ValueError:
        raise ValueError(f'variant {text!r}: {key} expects a number, got {value!r}') from None


@dataclass(frozen=True)
class Variant:
    """An intent-filter configuration to re-run: a profile plus overrides."""

    name: str
    profile: str = 'boir'
    path_model: str = 'geodesic'
    overrides: tuple = ()        # ((name, value), ...)
    robot_radius: float = None   # m; None: the robot description's planning radius
    l_norm_auto: bool = False
    rate: float = None           # updates per second; None: the profile's
    click_latency: float = None  # s; None: the filter's default (CLICK_LATENCY)
    # A click is an update of its own (IntentEstimator), as the node's default.
    click_update: bool = True
    # Localisation error to test against: Gaussian noise (standard deviations, m and rad)
    # added to every recorded pose, drawn from the session's name, so a re-run repeats.
    pose_noise: float = 0.0
    yaw_noise: float = 0.0
    # A localiser's error that drifts: a Gauss-Markov offset of this standard deviation (m)
    # on x and y, correlated over drift_time seconds, added to every pose as well.
    pose_drift: float = 0.0
    drift_time: float = 5.0
    # Hz: the recorded poses thinned to at most this rate (a localiser slower than the
    # simulator's 20 Hz /pose); None: every pose.
    pose_rate: float = None

    @classmethod
    def parse(cls, text):
        """'name:key=value,key=value' (keys: profile, path_model, robot_radius, l_norm_auto,
        rate, click_latency, click_update, pose_noise, yaw_noise, pose_drift, drift_time,
        pose_rate or any filter constant)."""
        name, _, rest = text.partition(':')
        kwargs, overrides = {}, []
        for item in filter(None, rest.split(',')):
            key, _, value = item.partition('=')
            if key in ('profile', 'path_model'):
                kwargs[key] = value
            elif key in ('robot_radius', 'rate', 'click_latency', 'pose_noise', 'yaw_noise',
                         'pose_drift', 'drift_time', 'pose_rate'):
                kwargs[key] = _number(text, key, value)
            elif key in ('l_norm_auto', 'click_update'):
                kwargs[key] = value.lower() in ('1', 'true', 'yes')
            elif key in SWITCHES:
                overrides.append((key, value.lower() in ('1', 'true', 'yes')))
            elif key in CHOICES:
                overrides.append((key, value))
            else:
                overrides.append((key, _number(text, key, value)))
        if not name:
            raise ValueError(f'variant {text!r}: expected name:key=value,...')
        variant = cls(name, overrides=tuple(overrides), **kwargs)
        try:
            variant.params()
        except ValueError as exc:
            raise ValueError(f'variant {text!r}: {exc}') from None
        return variant

    def params(self):
        """The filter constants this variant runs with; ``ValueError`` for an unknown
        profile, constant or path model, or a bad value."""
        if self.path_model not in PATH_MODELS:
            raise ValueError(f'path_model must be one of {PATH_MODELS}, got '
                             f'{self.path_model!r}')
        for name in ('rate', 'pose_rate'):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ValueError(f'{name} must be positive, got {value}')
        if self.click_latency is not None and not 0 <= self.click_latency <= CLICK_MAX_SKEW:
            raise ValueError(f'click_latency must be in [0, {CLICK_MAX_SKEW}] s, got '
                             f'{self.click_latency}')
        for name in ('pose_noise', 'yaw_noise', 'pose_drift'):
            if not (math.isfinite(getattr(self, name)) and getattr(self, name) >= 0):
                raise ValueError(f'{name} must be a finite number >= 0, got '
                                 f'{getattr(self, name)}')
        if not (math.isfinite(self.drift_time) and self.drift_time > 0):
            raise ValueError(f'drift_time must be positive, got {self.drift_time}')
        return make_params(self.profile, **dict(self.overrides))

    def describe(self):
        parts = [f'profile {self.profile}', f'{self.path_model} paths']
        parts += [f'{k} {v}' for k, v in self.overrides]
        if self.l_norm_auto:
            parts.append('L_norm auto')
        if self.rate:
            parts.append(f'{self.rate:g} Hz')
        if not self.click_update:
            parts.append(f'clicks joining the first update {self.latency:g} s after them')
        if self.pose_noise or self.yaw_noise:
            parts.append(f'pose noise {self.pose_noise:g} m, {self.yaw_noise:g} rad')
        if self.pose_drift:
            parts.append(f'pose drift {self.pose_drift:g} m over {self.drift_time:g} s')
        if self.pose_rate:
            parts.append(f'poses at {self.pose_rate:g} Hz at most')
        return ', '.join(parts)

    @property
    def latency(self):
        """The seconds a click waits for the poses it joins (none as an update of its
        own: it comes after the updates stamped before it)."""
        if self.click_update:
            return 0.0
        return CLICK_LATENCY if self.click_latency is None else self.click_latency

    def noise(self, session):
        """A function adding this variant's localisation error to (x, y, yaw) stamped t,
        or None without: independent noise on each pose, plus the drifting offset."""
        if not (self.pose_noise or self.yaw_noise or self.pose_drift):
            return None
        rng = np.random.default_rng(zlib.crc32(os.path.basename(
            os.path.normpath(str(session.path))).encode()))
        sigma = (self.pose_noise, self.pose_noise, self.yaw_noise)
        offset = np.zeros(3)
        last = None

        def add(x, y, yaw, t):
            nonlocal last
            if self.pose_drift:
                # A first-order Gauss-Markov process, exact for any time step: the offset
                # keeps exp(-dt / drift_time) of itself and stays of std pose_drift.
                keep = 0.0 if last is None else math.exp(-max(t - last, 0.0) / self.drift_time)
                offset[:2] = keep * offset[:2] + math.sqrt(1.0 - keep * keep) * rng.normal(
                    0.0, self.pose_drift, 2)
                last = t
            return tuple(np.array((x, y, yaw)) + offset + rng.normal(0.0, sigma))
        return add


# s: the most the live filter may receive a message after the recorder does (both match
# the same publisher; on a loaded machine they are scheduled apart).
ARRIVAL_SPREAD = 1.0

# What the evaluator re-runs by default: the node's default profile first, then the
# original's constants, the thesis text's, and the straight-line baseline.
DEFAULT_VARIANTS = (
    Variant('progress', profile='progress'),
    Variant('boir'),
    Variant('thesis', profile='thesis'),
    Variant('euclidean', path_model='euclidean'),
)


@dataclass
class IntentRun:
    """Updates of one filter run: times, beliefs (n, N), estimates, and which of them
    are clicks' own updates (``clicks``, None for none), which the intent metrics leave
    out: they are of the updates at the poses, at the filter's rate."""

    names: tuple
    times: np.ndarray
    beliefs: np.ndarray
    estimates: np.ndarray
    clicks: np.ndarray = None

    def at_poses(self):
        """This run without the clicks' own updates."""
        if self.clicks is None or not self.clicks.any():
            return self
        keep = ~self.clicks
        return IntentRun(self.names, self.times[keep], self.beliefs[keep],
                         self.estimates[keep])


def goal_set_spans(session):
    """[(start, end, names, xy)]: the stretches during which one goal set stood (a filter
    that restarts and announces the same goals again does not start a new one)."""
    spans = []
    for start, names, xy in session.goal_sets:
        if spans and spans[-1][2] == tuple(names) and np.array_equal(spans[-1][3], xy):
            continue
        if spans:
            spans[-1] = (spans[-1][0], start, spans[-1][2], spans[-1][3])
        spans.append((start, math.inf, tuple(names), np.asarray(xy)))
    return spans


def replay_intent(session, variant, rate=None, cache=None, span=None):
    """Re-run the filter on the session's poses, clicks and LOA changes, starting where the
    live filter started (each /intent/goals stamp). Returns an :class:`IntentRun` of the
    updates within ``span`` (one of :func:`goal_set_spans`; default: the last goal set, the
    whole session when it had one). ``cache`` (a dict) shares path models, and the
    events in the filter's order, between variants that need the same."""
    if not session.goal_sets:
        raise ValueError(f'{session.path}: no /intent/goals in the bag (was the intent '
                         'filter running?)')
    span = span or goal_set_spans(session)[-1]
    params = variant.params()
    est = IntentEstimator(params, rate or variant.rate, click_latency=variant.latency,
                          click_update=variant.click_update)
    noise = variant.noise(session)
    gap = 1.0 / variant.pose_rate - 1e-9 if variant.pose_rate else 0.0
    kept = -math.inf
    pending = list(session.goal_sets)
    current = None
    made = []
    for kind, t, payload in _ordered_events(session, params.command_beta > 0,
                                            est.click_latency, cache):
        if kind == 'pose':
            (stamp, x, y, yaw), frame, sent = payload
            while pending and stamp >= pending[0][0]:
                start, names, xy = pending.pop(0)
                current = GoalSet(tuple(names), xy)
                est.set_goals(current)
                est.set_paths(_paths(session, xy, variant.path_model, variant.robot_radius,
                                     variant.l_norm_auto, params.l_norm, cache), current)
            if current is None or frame != session.map_frame or kept <= stamp < kept + gap:
                continue
            kept = stamp
            if noise is not None:
                x, y, yaw = noise(x, y, yaw, stamp)
            est.pose(x, y, yaw, stamp, sent)
            made += est.take_updates()
        elif kind == 'click' and current is not None:
            x, y, stamp, frame = payload
            est.click(x, y, stamp, frame == session.map_frame)
            made += est.take_updates()
        elif kind == 'loa':
            est.loa(payload[0], t, payload[1])
        elif kind == 'command':
            est.command(payload[0], payload[1], t, payload[2])
    # In time order, no click arrives late here: a re-run's belief would repeat an update.
    made = [u for u in made if u.kind != 'rerun' and span[0] <= u.t < span[1]]
    beliefs = np.asarray([u.belief for u in made]).reshape(len(made), -1)
    return IntentRun(span[2], np.asarray([u.t for u in made]), beliefs,
                     np.asarray([u.estimate for u in made], dtype=int),
                     np.asarray([u.kind == 'click' for u in made], dtype=bool))


def span_segments(segs, span, truth_xy):
    """The true-goal segments within ``span``, their goals renumbered into the span's goal
    set (by position; ``truth_xy`` are the positions the true-goal indices refer to); a
    segment whose goal is not in the set is left out."""
    out = []
    for seg in segs:
        start, end = max(seg.start, span[0]), min(seg.end, span[1])
        if end <= start or seg.goal >= len(truth_xy):
            continue
        near = np.hypot(*(span[3] - truth_xy[seg.goal]).T) < 0.05
        if near.any():
            out.append(metrics.Segment(start, end, int(np.argmax(near))))
    return out


def late_clicks(events, click_latency):
    """The clicks that reached the recorder after the update that must take them (the
    first stamped more than ``click_latency`` after the click): a pose stamped after that
    came first, or the recorder's clock was past it when the click came (its poses may lag
    then). As (stamp, receive time): the live filter most likely got them late too, and
    its beliefs published in between could not know them (it re-runs its updates from the
    click's stamp when the click arrives). Clicks whose stamps the filter clamps are left
    out."""
    last, late = None, []
    for kind, t, payload in events:
        if kind == 'pose':
            last = payload[0][0]
        elif kind == 'click' and last is not None and _stamp_kept(payload[2], last, t):
            if payload[2] + click_latency < max(last, t):
                late.append((payload[2], t))
    return late


def _stamp_kept(stamp, pose_stamp, received):
    """Whether the filter counts a click from its own ``stamp``: not 0, and within
    ``CLICK_MAX_SKEW`` of the pose before it or of the recorder's clock when it came (a
    stamp from another clock is clamped)."""
    return stamp > 0 and min(abs(stamp - pose_stamp), abs(stamp - received)) <= CLICK_MAX_SKEW


def in_time_order(events, click_latency):
    """The bag's events with each click moved just before the pose that must see it: the
    first stamped more than ``click_latency`` after the click, where the live filter
    applies it whenever it arrives (a bag records messages in the recorder's arrival
    order, which can put a click after that pose, or, while the recorder's poses lag,
    before poses stamped earlier than the click). Clicks whose stamps the filter clamps
    (0, another clock: more than ``CLICK_MAX_SKEW`` from both the recorder's clock and
    the pose before them) stay where they arrived. An LOA change or an operator command
    with a send time moves just before the first pose sent after it (the live filter
    re-runs its updates to the same effect when it gets it after such a pose)."""
    where = np.array([k for k, e in enumerate(events) if e[0] == 'pose'], dtype=int)
    moved = {}
    sent = [events[k][2][2] for k in where]
    if where.size and None not in sent:
        sent = np.array(sent, dtype=np.int64)
        for k, (kind, _, payload) in enumerate(events):
            if kind in ('loa', 'command') and payload[-1] is not None:
                first = int(np.searchsorted(sent, payload[-1], side='right'))
                moved[k] = where[first] - 0.5 if first < len(where) else len(events)
    clicks = [k for k, e in enumerate(events) if e[0] == 'click']
    if not clicks and not moved:
        return list(events)
    stamps = np.array([events[k][2][0][0] for k in where])
    for k in clicks:
        received, stamp = events[k][1], events[k][2][2]
        before = int(np.searchsorted(where, k)) - 1
        if before >= 0 and _stamp_kept(stamp, stamps[before], received):
            first = int(np.searchsorted(stamps, stamp + click_latency, side='right'))
            if first < len(where):
                moved[k] = where[first] - 0.5
    if not moved:
        return list(events)
    order = sorted(range(len(events)), key=lambda k: moved.get(k, k))
    return [events[k] for k in order]


def _ordered_events(session, commands, click_latency, cache=None):
    """The session's events (the operator's commands too if ``commands``) in the order the
    filter takes them (:func:`in_time_order`); ``cache`` (a dict) keeps them for the next
    variant."""
    key = ('events', commands, click_latency)
    if cache is not None and key in cache:
        return cache[key]
    events = session.events if commands else [e for e in session.events if e[0] != 'command']
    ordered = in_time_order(events, click_latency)
    if cache is not None:
        cache[key] = ordered
    return ordered


def _paths(session, xy, path_model, robot_radius, l_norm_auto, l_norm, cache=None):
    """The path model for goals ``xy`` on the session's map; ``cache`` (a dict) shares one
    between the variants (and the metrics) that need the same."""
    key = (path_model, robot_radius, l_norm_auto, l_norm, np.asarray(xy).tobytes())
    if cache is not None and key in cache:
        return cache[key]
    if session.grid is None and path_model != 'euclidean':
        raise NoMap(f'{session.path}: no /map in the bag, and path_model {path_model} plans '
                    'on the map')
    paths = build_paths(np.asarray(xy), session.grid, path_model,
                        FieldConfig(robot_radius=robot_radius), l_norm_auto, l_norm)
    if cache is not None:
        cache[key] = paths
    return paths


def intent_metrics(run, segs):
    run = run.at_poses()
    delays = metrics.delays(run.times, run.estimates, segs)
    return {
        'updates': int(len(run.times)),
        'accuracy': metrics.accuracy(run.times, run.estimates, segs),
        'mean_delay': float(np.mean([d['delay'] for d in delays])) if delays else math.nan,
        'unrecognised_segments': int(sum(not d['recognised'] for d in delays)),
        'log_loss': metrics.log_loss(run.times, run.beliefs, segs),
        'changes_per_min': metrics.changes_per_minute(run.times, run.estimates),
        'segments': [{**d, 'goal': run.names[d['goal']] if 0 <= d['goal'] < len(run.names)
                      else d['goal']} for d in delays],
    }


def align(times, values, recorded_times, recorded_values, max_lag=5.0, match=1e-6):
    """Index into ``times`` (sorted update times, with the offline ``values``) of the
    update each recorded message reports, or -1. The messages carry no stamp and the
    recorder logs them late on a loaded machine (bursts of ten 2.3 s late have been seen),
    so a message is matched, in order and never to an update taken already, to an update
    within ``max_lag`` s before its log time (or half a period after it: the recorder's
    clock may trail): the earliest whose offline value is within ``match`` of it, else the
    closest. A lost message costs only its own update; one that matches no update within
    reach costs nothing else."""
    times = np.asarray(times, dtype=float)
    if len(times) == 0:
        return np.full(len(recorded_times), -1, dtype=int)
    values = np.asarray(values, dtype=float).reshape(len(times), -1)
    slack = 0.5 * float(np.median(np.diff(times))) if len(times) > 1 else 0.0
    out, last = [], -1
    for t, value in zip(recorded_times, recorded_values):
        lo = max(last + 1, int(np.searchsorted(times, t - max_lag, side='left')))
        hi = int(np.searchsorted(times, t + slack, side='right'))
        if lo >= hi:
            out.append(-1)
            continue
        gap = np.abs(values[lo:hi] - np.asarray(value, dtype=float).ravel()).max(axis=1)
        close = np.flatnonzero(gap <= match)
        j = lo + int(close[0] if len(close) else np.argmin(gap))
        out.append(j)
        last = j
    return np.asarray(out, dtype=int)


def live_run(session, reference):
    """The beliefs the live node published, each on the offline update it reports
    (:func:`align`), with the goal it named (/intent/goal, published after the belief
    whenever it changes: the last one recorded before the next belief; the most probable
    goal when the bag has no /intent/goal); returns the run and the matched offline
    indices."""
    k = len(reference.names)
    first = reference.times[0] if len(reference.times) else math.inf
    pairs = [(t, b) for t, b in session.live_beliefs if len(b) == k and t >= first - 2.0]
    idx = align(reference.times, reference.beliefs, [t for t, _ in pairs],
                [b for _, b in pairs])
    kept = idx >= 0
    beliefs = np.asarray([b for (_, b), ok in zip(pairs, kept) if ok]).reshape(-1, k)
    if session.live_goals:
        times = np.array([t for t, _ in session.live_goals])
        # A trailing -1: index -1 (no /intent/goal before that belief) reads "none named".
        named = np.array([g for _, g in session.live_goals] + [-1])
        upto = np.array([t for t, _ in pairs[1:]] + [math.inf])
        last = np.searchsorted(times, upto, side='left') - 1
        estimates = named[last][kept]
    else:
        estimates = np.argmax(beliefs, axis=1) if len(beliefs) else np.zeros(0, dtype=int)
    clicks = None if reference.clicks is None else reference.clicks[idx[kept]]
    return IntentRun(reference.names, reference.times[idx[kept]], beliefs,
                     estimates.astype(int), clicks), idx[kept]


def _loa_at(loa, t):
    """The LOA in force at time t from the [(t, loa)] changes (None before the first)."""
    value = None
    for when, level in loa:
        if when > t:
            break
        value = level
    return value


def replay_mi(session, controller, rate=5.0, task_margin=0.1, goal_tolerance=1.0,
              input_timeout=1.0, **kwargs):
    """Re-run an MI controller open loop on the recorded inputs (expert suggestion,
    odometry, pose, expert path, LOA, goal set, belief) through the sampling loop the node
    runs (:class:`~mi_control.mi_core.MISampler`, samples on the odometry stamps): what it
    would have decided. The inputs go in the order they were sent, as the node takes them,
    when the bag has every send time (an earlier recorder's has none: then in the order
    they were recorded, by their arrival). ``kwargs`` go to ``build_controller``
    (rule_base, alpha, init_samples, threshold, holdoff). Returns a list of
    :class:`~mi_control.mi_core.Sample`."""
    inputs = session.mi_inputs
    by_sent = bool(inputs) and all(sent is not None for *_, sent in inputs)
    if by_sent:
        inputs = sorted(inputs, key=lambda entry: entry[3])
    sampler = MISampler(build_controller(controller, **kwargs), TaskClassifier(task_margin),
                        goal_tolerance, input_timeout, rate,
                        order='sent' if by_sent else 'arrival')
    feed = {'expert': sampler.expert, 'path': sampler.path_end, 'loa': sampler.set_loa,
            'goals': sampler.goals, 'belief': sampler.belief}
    samples = []
    for kind, t, payload, sent in inputs:
        if kind == 'odom':
            sample = sampler.odom(*payload, sent)
            if sample is not None:
                samples.append(sample)
        elif kind == 'pose':
            sampler.pose(*payload)
        else:
            feed[kind](t, payload, sent)
    return samples


def mi_agreement(session, samples):
    """How the offline samples of the live controller compare with what the live node
    published: samples (also those within the stretch the live node sampled: at start-up
    it begins once its inputs have reached it, which under load can be later than they
    reached the recorder), raw errors and decisions equal (within 1e-9) and switches."""
    live = session.mi.get('decision')
    errors = session.mi.get('error', np.empty((0, 2)))
    # Half a sample period either side: the live samples are logged when they arrived.
    during = sum(errors[0, 0] - 0.1 <= s.t <= errors[-1, 0] + 0.1 for s in samples) \
        if len(errors) else 0
    # The raw error is what a sample is judged on: it depends on that sample's inputs only,
    # where a decision carries the EMA's memory of every earlier one.
    equal_errors = 0
    if len(errors) and samples:
        idx = align([s.t for s in samples], [s.error for s in samples], errors[:, 0],
                    errors[:, 1], match=1e-9)
        equal_errors = sum(abs(samples[j].error - value) <= 1e-9
                           for j, value in zip(idx, errors[:, 1]) if j >= 0)
    decided = [s for s in samples if not math.isnan(s.decision)]
    equal = 0
    if live is not None and decided:
        idx = align([s.t for s in decided], [s.decision for s in decided], live[:, 0],
                    live[:, 1])
        equal = sum(abs(decided[j].decision - value) <= 1e-9
                    for j, value in zip(idx, live[:, 1]) if j >= 0)
    return {'live_samples': int(len(errors)), 'offline_samples': len(samples),
            'offline_samples_while_live': int(during), 'equal_errors': int(equal_errors),
            'live_decisions': int(len(live)) if live is not
            None else 0, 'offline_decisions': len(decided), 'equal_decisions': int(equal),
            'live_switches': len(session.loa_changes),
            'offline_switches': int(sum(s.switch for s in samples))}


def _switches(session):
    """LOA changes, each with its initiator: 'robot' (a /mi/loa_change just before),
    'operator' (a /mi/loa_request just before) or 'start'."""
    out = []
    for k, (t, loa) in enumerate(session.loa):
        if k == 0:
            continue
        previous = session.loa[k - 1][1]
        robot = any(t - 0.5 <= c <= t + 1e-9 for c in session.loa_changes)
        operator = any(t - 0.5 <= r <= t + 1e-9 for r, _ in session.loa_requests)
        out.append({'t': t, 'from': previous, 'to': loa,
                    'by': 'robot' if robot else ('operator' if operator else 'unknown')})
    return out


def _onsets(session):
    """Degradation onsets: operator pauses and sensor events (window start or the robot's
    first entry into the event's area)."""
    scenario = session.scenario
    out = []
    if scenario is None:
        return out
    if scenario.task is not None:
        out += [('operator_pause', p.window[0]) for p in scenario.task.pauses]
    for event in scenario.degradation:
        start = event.window[0] if event.window else session.start
        if event.area is None:
            out.append((event.type, start))
            continue
        for t, x, y, _ in session.poses:
            if t >= start and event.active(t, x, y):
                out.append((event.type, float(t)))
                break
    return sorted(out, key=lambda o: o[1])


class TruthError(ValueError):
    """A truth file that cannot be used, naming the file and the entry."""


class NoMap(ValueError):
    """A session without a map, asked for a path model that plans on one."""


def truth_from_file(path, session):
    """The true goal over time from a YAML file, for a session without a simulated
    operator (a person at the console, a real robot): a list of ``{t, goal}``, ``t`` in
    seconds from the session's start (increasing), ``goal`` a name of the session's goals.
    Returns [(time, goal index)] on the session's clock; TruthError naming the entry."""
    with open(path, encoding='utf-8') as handle:
        try:
            entries = yaml.safe_load(handle)
        except yaml.YAMLError as exc:
            raise TruthError(f'{path}: not valid YAML ({exc})') from None
    if session.goal_sets:
        names = list(session.goal_sets[0][1])
    elif session.scenario is not None:
        names = [g[0] for g in session.scenario.goals]
    else:
        names = []
    if not isinstance(entries, list) or not entries:
        raise TruthError(f'{path}: expected a list of {{t: seconds, goal: NAME}}')
    out, last = [], -math.inf
    for k, entry in enumerate(entries):
        if not isinstance(entry, dict) or set(entry) != {'t', 'goal'}:
            raise TruthError(f'{path}: entry {k}: expected {{t: seconds, goal: NAME}}, got '
                             f'{entry!r}')
        t, goal = entry['t'], entry['goal']
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) \
                or t < 0 or t <= last:
            raise TruthError(f'{path}: entry {k}: t must be a number of seconds >= 0, later '
                             f'than the entry before, got {t!r}')
        if str(goal) not in names:
            raise TruthError(f'{path}: entry {k}: no goal {goal!r} in this session; expected '
                             f'one of {names}')
        out.append((session.start + float(t), names.index(str(goal))))
        last = t
    return out


def legs_not_reached(session, reach):
    """Names of the goals of the task's legs that end on arrival but that the robot never
    came within ``reach`` of while they lasted (legs the operator gave up), in order.
    Empty without a simulated operator's task and seed, or when the recorded true goals
    do not follow its legs."""
    scenario, seed = session.scenario, session.info.get('seed')
    if not session.truth or scenario is None or scenario.task is None \
            or not isinstance(seed, int) or not len(session.poses):
        return []
    plan = leg_plan(scenario, seed)
    # Legs in a row to one goal are one stretch of the true goal: the last one ends it.
    legs = [leg for k, leg in enumerate(plan) if k + 1 == len(plan) or plan[k + 1][0] != leg[0]]
    segs = metrics.segments(session.truth, session.end)
    if [g for g, _, _ in legs] != [seg.goal for seg in segs]:
        return []
    out = []
    for (goal, until, _), seg in zip(legs, segs):
        if until != 'reached':
            continue
        gx, gy = scenario.goals[goal][1:]
        during = session.poses[(session.poses[:, 0] >= seg.start)
                               & (session.poses[:, 0] <= seg.end + 0.5)]
        if not (np.hypot(during[:, 1] - gx, during[:, 2] - gy) <= reach + 0.05).any():
            out.append(scenario.goals[goal][0])
    return out


def mi_metrics(session, reach_distance=None, cache=None):
    """What the MI did in this session (from the recorded LOA timeline)."""
    scenario = session.scenario
    switches = _switches(session)
    robot = [s for s in switches if s['by'] == 'robot']
    reach = reach_distance or (scenario.task.reach_distance if scenario and scenario.task
                               else 0.7)
    completion = None
    if session.truth and scenario is not None and len(session.poses):
        last_goal = session.truth[-1][1]
        gx, gy = scenario.goals[last_goal][1:]
        after = session.poses[session.poses[:, 0] >= session.truth[-1][0]]
        close = after[np.hypot(after[:, 1] - gx, after[:, 2] - gy) <= reach]
        if len(close):
            completion = float(close[0, 0] - session.start)
    unreached = legs_not_reached(session, reach)
    if unreached:
        completion = None
    false_at = _false_switches(session, robot, cache)
    onsets = _onsets(session)
    reactions = []
    for kind, t in onsets:
        answer = metrics.first_after([s['t'] for s in robot], t, 30.0)
        reactions.append({'degradation': kind, 'start': t,
                          'reaction': (answer - t) if answer is not None else None})
    loa_time = metrics.time_in_loa(session.loa, session.start, session.end)
    return {
        'completion_time': completion,
        'legs_not_reached': unreached,
        'robot_switches': len(robot),
        'operator_switches': sum(s['by'] == 'operator' for s in switches),
        'false_switches': len(false_at),
        'false_switch_times': false_at,
        'reactions': reactions,
        'collisions': session.collisions,
        'collisions_in_autonomy': sum(_loa_at(session.loa, t) == LOA.AUTONOMY
                                      for t in session.collision_times),
        'time_in_loa': {LOA(k).name.lower(): v for k, v in sorted(loa_time.items())},
        'switches': switches,
    }


def _false_switches(session, robot, cache=None):
    """Robot-initiated takeovers while the operator was making deliberate progress: no
    scripted pause, the operator commanding motion, and the geodesic distance to its true
    goal shrinking by 0.3 m or more over the 3 s before. Their times (s, as the switches')."""
    scenario = session.scenario
    if scenario is None or session.grid is None or not session.truth:
        return []
    goals = np.array([g[1:] for g in scenario.goals], dtype=float)
    fields = _paths(session, goals, 'geodesic', Variant('boir').robot_radius, False,
                    make_params('boir').l_norm, cache).model
    pauses = scenario.task.pauses if scenario.task else []
    out = []
    for switch in robot:
        t = switch['t']
        if switch['to'] != LOA.AUTONOMY:
            continue
        if any(p.window[0] - 3.0 <= t <= p.window[1] for p in pauses):
            continue
        commands = session.teleop_speed
        recent = commands[(commands[:, 0] >= t - 2.0) & (commands[:, 0] <= t)]
        if not len(recent) or np.mean(np.abs(recent[:, 1])) < 0.1:
            continue
        goal = [g for when, g in session.truth if when <= t]
        if not goal:
            continue
        then = session.poses[session.poses[:, 0] <= t - 3.0]
        now = session.poses[session.poses[:, 0] <= t]
        if not len(then) or not len(now):
            continue
        before = fields.lookup(then[-1, 1], then[-1, 2])[goal[-1]]
        after = fields.lookup(now[-1, 1], now[-1, 2])[goal[-1]]
        if before - after >= 0.3:
            out.append(round(t, 2))
    return out


MI_KEYS = {'controller': str, 'rule_base': str, 'alpha': float, 'init_samples': int,
           'threshold': float, 'holdoff': float, 'task_margin': float}


def parse_mi_variant(text):
    """'name:controller=fuzzy,alpha=0.1,...' -> (name, keyword arguments of replay_mi)."""
    name, _, rest = text.partition(':')
    kwargs = {}
    for item in filter(None, rest.split(',')):
        key, _, value = item.partition('=')
        if key not in MI_KEYS:
            raise ValueError(f'MI variant {text!r}: unknown key {key!r}; expected one of '
                             f'{sorted(MI_KEYS)}')
        kind = MI_KEYS[key]
        kwargs[key] = value if kind is str else _number(text, key, value, kind)
    if not name or 'controller' not in kwargs:
        raise ValueError(f'MI variant {text!r}: expected name:controller=...,key=value')
    built = {k: v for k, v in kwargs.items() if k != 'task_margin'}
    try:
        build_controller(**built)
        TaskClassifier(kwargs.get('task_margin', 0.1))
    except (ValueError, OSError) as exc:
        raise ValueError(f'MI variant {text!r}: {exc}') from None
    return name, kwargs


def _last_set_segments(session, segs, spans):
    """The true-goal segments the intent metrics are of: the last goal set's."""
    if len(spans) > 1:
        return span_segments(segs, spans[-1], _truth_xy(session, spans))
    return segs


def intent_scores(session, variants):
    """The intent metrics of each variant re-run on ``session``, as :func:`evaluate`
    reports them (of the last goal set), without the live comparison."""
    segs = metrics.segments(session.truth, session.end) if session.truth else []
    segs = _last_set_segments(session, segs, goal_set_spans(session))
    cache = {}
    return [intent_metrics(replay_intent(session, v, cache=cache), segs) for v in variants]


def evaluate(session, variants=DEFAULT_VARIANTS, mi_controller=None, mi_variants=()):
    """The full report of one session as a JSON-ready dict."""
    segs = metrics.segments(session.truth, session.end) if session.truth else []
    report = {
        'session': dict(session.info),
        'bag': session.path,
        'duration': session.duration,
        'repaired_messages': session.repaired,
        'intent': {},
    }
    runs, cache = {}, {}
    if session.goal_sets:
        spans = goal_set_spans(session)
        if len(spans) > 1:
            report['intent_by_goal_set'] = _by_goal_set(session, variants, spans, segs, cache)
        segs = _last_set_segments(session, segs, spans)
        for variant in variants:
            runs[variant.name] = replay_intent(session, variant, cache=cache)
            report['intent'][variant.name] = {'config': variant.describe(),
                                              **intent_metrics(runs[variant.name], segs)}
        report['intent_click_wait'] = _click_wait(session, segs, spans[-1][3])
        live_config = live_variant(session)
        reference, compared = _live_reference(session, live_config, variants, runs, cache)
        live, matched = live_run(session, reference)
        runs['live'] = live
        report['intent']['live'] = {'config': 'as published by the live node' + (
            '' if session.live_goals else ' (no /intent/goal recorded: its most probable goal)'),
                                    **intent_metrics(live, segs)}
        diff = np.abs(live.beliefs - reference.beliefs[matched]).max(axis=1) \
            if len(live.times) else np.zeros(0)
        late = late_clicks(session.events,
                           getattr(live_config, 'latency', CLICK_LATENCY))
        # Updates stamped from a click's stamp on (its own update too) and published before
        # it arrived (the recorder's receive time, plus the most the live filter may get it
        # later) could not know it.
        blind = np.zeros(len(diff), dtype=bool)
        for stamp, received in late:
            blind |= (live.times >= stamp) & (live.times <= received + ARRIVAL_SPREAD)
        report['live_vs_offline'] = {
            'variant': compared, 'live_updates': len(session.live_beliefs),
            'matched_updates': int(len(matched)),
            'clicks_received_late': len(late),
            'offline_updates': int(len(reference.times)),
            'max_abs_difference': float(diff.max()) if diff.size else 0.0,
            'differing_updates': int(np.count_nonzero(diff > 1e-6)),
            'max_abs_difference_once_clicks_arrived':
                float(diff[~blind].max()) if (~blind).any() else 0.0,
            'equal_estimates': int(np.count_nonzero(live.estimates
                                                    == reference.estimates[matched]))}
    report['mi'] = mi_metrics(session, cache=cache) if session.loa else {}
    controller = mi_controller or session.info.get('mi')
    if controller and controller != 'off' and session.loa:
        samples = replay_mi(session, controller)
        report['mi']['offline'] = {
            'controller': controller, 'samples': len(samples),
            'switches_open_loop': int(sum(s.switch for s in samples)),
            'against_live': mi_agreement(session, samples)}
    if session.loa and mi_variants:
        report['mi']['variants'] = {}
        for name, kwargs in mi_variants:
            kwargs = dict(kwargs)
            samples = replay_mi(session, kwargs.pop('controller'), **kwargs)
            report['mi']['variants'][name] = {
                'samples': len(samples), 'switches': [round(s.t, 2) for s in samples
                                                      if s.switch]}
    return _plain(report), runs, segs


def _click_wait(session, segs, xy):
    """How long the changes of goal wait for their click (:func:`metrics.click_wait`), and
    that as a share of the scored time (%)."""
    radius = PROFILES['progress'].click_radius
    clicks = []
    for kind, t, payload in session.events:
        if kind == 'click' and payload[3] == session.map_frame:
            x, y, stamp, _ = payload
            # Counted from its stamp as the filter counts it (a stamp it clamps: arrival).
            clicks.append((stamp if _stamp_kept(stamp, t, t) else t,
                           select_goal(x, y, xy, radius)))
    wait, count = metrics.click_wait(segs, clicks)
    scored = sum(seg.end - seg.start for seg in segs)
    return {'changes_with_a_click': count, 'seconds': wait,
            'share': 100.0 * wait / scored if count and scored > 0 else None}


def _truth_xy(session, spans):
    """Where the goals the true-goal indices count are: the scenario's, else the first set."""
    goals = getattr(session.scenario, 'goals', None)
    return np.array([(x, y) for _, x, y in goals]) if goals else spans[0][3]


def _by_goal_set(session, variants, spans, segs, cache):
    """Intent metrics of each goal set the session had (``intent`` holds the last one's)."""
    truth_xy = _truth_xy(session, spans)
    out = []
    for span in spans:
        part = span_segments(segs, span, truth_xy)
        out.append({'names': list(span[2]), 'from': span[0],
                    'to': None if math.isinf(span[1]) else span[1],
                    'intent': {v.name: intent_metrics(replay_intent(session, v, cache=cache,
                                                                    span=span), part)
                               for v in variants}})
    return out


def live_variant(session):
    """The configuration the live filter ran, as a :class:`Variant` (None when session.yaml
    does not say): its intent_profile, with what the session's parameter files
    (``params_files``, run_session.sh --params) set for the intent_filter over its
    config/intent_filter.yaml. Whether a click was an update of its own is session.yaml's
    ``intent_click_update`` (the installed default when it was recorded; a session without
    it is from before that was the default, when a click waited) unless a file sets it;
    so is how the profile read path lengths, ``intent_length_lookup`` (a session without
    it is from before lengths were interpolated: ``cell``).
    The map settings (planning_resolution, unknown_blocked) are not part of a variant: a
    session that changed them compares as different."""
    profile = session.info.get('intent_profile')
    if profile is None:
        return None
    recorded = bool(session.info.get('intent_click_update', False))
    lookup = session.info.get('intent_length_lookup', 'cell')
    files = session.info.get('params_files') or []
    values = {}
    for path in files:
        values.update(file_values(os.path.join(session.path, path), 'intent_filter'))
    if not values:
        kept = () if profile not in PROFILES or PROFILES[profile].length_lookup == lookup \
            else (('length_lookup', lookup),)
        return Variant(profile, profile=profile, overrides=kept, click_update=recorded)
    base = installed_config_dir()
    p = {**(file_values(os.path.join(base, 'intent_filter.yaml'), 'intent_filter')
            if base else {}), 'click_update': recorded, 'length_lookup': lookup, **values,
         'profile': profile}
    overrides, l_norm_auto = filter_overrides(p)
    rate = p.get('update_rate', FROM_PROFILE)
    latency = p.get('click_latency')
    return Variant('live', profile=profile, path_model=p.get('path_model', 'geodesic'),
                   overrides=tuple(sorted(overrides.items())), l_norm_auto=l_norm_auto,
                   rate=None if rate == FROM_PROFILE else float(rate),
                   click_latency=None if latency is None else float(latency),
                   click_update=bool(p['click_update']))


def _same_run(a, b):
    """Whether two variants re-run the filter identically: the same constants and update
    rate, and every other setting (path model, noise, ...) equal."""
    pa, pb = a.params(), b.params()

    def rest(v, params):
        return replace(v, name='', profile='', overrides=(), rate=v.rate or params.rate,
                       click_latency=v.latency)
    return pa == pb and rest(a, pa) == rest(b, pb)


def _live_reference(session, live, variants, runs, cache):
    """The offline run of the live node's configuration (:func:`live_variant`; the first
    variant when the session does not say) and its name; ``live`` is that configuration,
    None when the session does not say."""
    for variant in variants:
        if live is None or _same_run(variant, live):
            return runs[variant.name], variant.name
    return replay_intent(session, live, cache=cache), live.name


def _plain(value):
    """Numbers as plain floats/ints (NaN as None) so that JSON output is exact and stable."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return None if math.isnan(value) else float(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value
