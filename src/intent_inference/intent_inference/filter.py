"""The recursive Bayesian goal filter: angle, path-length, transition and click models.

Pure numpy, no rclpy: the intent_filter node and the offline evaluator share it. Notation
follows the specification (SPEC section 4.1): ``phi`` angles in [0, pi], ``L`` path
lengths in metres, ``Delta`` the transition probability, ``h`` the click term.
"""
from dataclasses import dataclass, fields, replace
import math

import numpy as np

from teleop_common.grid_paths import wrap

LIKELIHOODS = ('product', 'mixture')
ANGLE_MODELS = ('straight', 'path')
TIE_BREAKS = ('nearest', 'original')
LENGTH_LOOKUPS = ('cell', 'bilinear')
# The constants that name one of a few choices, and the choices.
CHOICES = {'likelihood': LIKELIHOODS, 'angle_model': ANGLE_MODELS, 'tie_break': TIE_BREAKS,
           'length_lookup': LENGTH_LOOKUPS}
SWITCHES = ('turn_releases', 'click_restarts', 'uniform_tie_break')   # true or false
# s: a longer gap between two updates weighs as this long; a pose stream that stalls must
# not turn one observation into a flood of evidence.
MAX_GAP = 1.0
# A belief whose largest and smallest terms differ by no more than this is uniform (the
# rounding of normalising equal terms).
UNIFORM = 1e-12


@dataclass(frozen=True)
class FilterParams:
    """Every constant of the filter. Defaults are the original code's (profile ``boir``).

    The product likelihood multiplies, per goal: the angle term ``exp(-(phi/pi)/w_phi)``
    (``w_phi`` 0 leaves it out; ``angle_model`` ``straight``: the angle to the goal, as the
    original; ``path``: to the first step of the shortest path), weighed by
    ``min(1, speed / angle_speed)`` when ``angle_speed`` > 0, since the heading of a robot
    that stands still (an operator looking around) says little about where it is going;
    the length term
    ``exp(-(L/L_norm)/w_L)`` (the original's, which favours the nearest goal; ``w_l`` 0
    leaves it out); the progress term ``exp(beta * (L(x_prev) - L(x_now)))``, the
    maximum-entropy cost-to-go model (Dragan & Srinivasa 2012), which favours the goals
    the operator gets closer to (a goal's path length changes by at most the distance
    moved, plus ``progress_slack`` for the fields' cells and the snap to the nearest free
    cell: a larger change is a jump of the field, such as the robot's cell snapping across
    a thin wall or out of a pocket the map leaves unconnected, and counts only up to that);
    the lengths are read (by the estimator) at the robot's cell (``length_lookup``
    ``cell``) or interpolated between the four cell centres round it (``bilinear``): read
    at the cell, a length steps by up to a cell's size as the robot crosses into the next
    cell, and the progress term reads each step as motion toward or away from a goal;
    and the proximity term
    ``exp(near_weight * max(0, 1 - L/near_radius))``, which only acts within
    ``near_radius`` metres of a goal. The estimate is the most probable goal; with
    ``tie_margin`` > 0, goals whose belief is within that fraction of the largest are
    tied, and the estimate among them changes only when evidence tells them apart; until
    then ``tie_break`` names one: ``nearest`` the nearest by path, ``original`` the one
    the original code's likelihood ranks first (angle to the goal itself, path length;
    see ``GoalFilter._choose``); with ``uniform_tie_break`` it names one while the belief
    is uniform too (nothing has told the goals apart yet), else the first listed is named
    then. With ``evidence_period`` > 0 the angle, length, proximity and click terms and the
    transition are rates: an update ``dt`` seconds after the last weighs ``dt /
    evidence_period`` periods, so the belief does not depend on the update rate (the
    progress term needs no such scaling: it sums to ``beta * (L(start) - L(now))`` at any
    rate). 0 weighs every update as one period, as the original. The
    transition is weighed by ``min(1, speed / transition_speed)`` when that is > 0: an
    operator who stands still (distracted, talking) is taken not to change goal meanwhile;
    a change shows when they drive again. With ``turn_scale`` > 0 a turn of the robot is a
    moment a change of goal is likely: ``exp(-turned / turn_scale)`` of the belief stays
    and the rest is spread evenly, ``turned`` the radians turned beyond a play of
    ``turn_deadband`` (see ``GoalFilter._turned``), standing still too (an operator who
    changes their mind often turns on the spot first). With ``turn_releases`` such a turn
    also releases the estimate kept among tied goals (``tie_break`` names one afresh),
    unless it is the goal last clicked. While autonomy drives (a held update) the robot's
    motion is not the operator's, but their own command is: with ``command_beta`` > 0 a
    forward command ``(v, w)`` is evidence ``exp(command_beta * v * dt * cos(yaw + w *
    command_lookahead - b))`` per goal, ``b`` the direction of the goal's shortest path
    from the robot, i.e. the progress the command would make in ``dt`` seconds (the
    directedness of the command; a command that turns reads as the heading it asks for
    ``command_lookahead`` seconds on). A zero or backward command says nothing. With
    ``pose_smoothing`` > 0 (s) the estimator reads the lengths at an exponential average
    of the positions received, of that time constant: a localiser whose every pose jitters
    (AMCL without an EKF, say) would otherwise have the jitter read as progress.
    """

    w_phi: float = 0.6
    w_l: float = 0.4
    l_norm: float = 25.0
    delta: float = 0.2
    likelihood: str = 'product'
    angle_model: str = 'straight'
    angle_speed: float = 0.0
    transition_speed: float = 0.0
    turn_scale: float = 0.0
    turn_deadband: float = 0.1
    turn_releases: bool = False
    beta: float = 0.0
    command_beta: float = 0.0
    command_lookahead: float = 1.0
    progress_slack: float = 0.3
    pose_smoothing: float = 0.0
    near_radius: float = 0.0
    near_weight: float = 0.0
    tie_margin: float = 0.0
    tie_break: str = 'nearest'
    uniform_tie_break: bool = False
    length_lookup: str = 'cell'
    evidence_period: float = 0.0
    click_radius: float = 4.0
    click_restarts: bool = False
    click_window: float = 10.0
    click_a: float = 0.95
    click_tb: float = 0.35
    floor: float = 1e-6
    rate: float = 4.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in CHOICES:
                if value not in CHOICES[f.name]:
                    raise ValueError(f'{f.name} must be one of {CHOICES[f.name]}, got '
                                     f'{value!r}')
                continue
            if f.name in SWITCHES:
                if not isinstance(value, bool):
                    raise ValueError(f'{f.name} must be true or false, got {value!r}')
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value):
                raise ValueError(f'{f.name} must be a finite number, got {value!r}')
        positive = ('l_norm', 'click_radius', 'click_window', 'rate')
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f'{name} must be positive, got {getattr(self, name)}')
        for name in ('w_phi', 'w_l', 'angle_speed', 'transition_speed', 'turn_scale',
                     'turn_deadband', 'beta', 'command_beta', 'command_lookahead',
                     'progress_slack', 'pose_smoothing', 'near_radius', 'near_weight',
                     'tie_margin', 'evidence_period'):
            if getattr(self, name) < 0:
                raise ValueError(f'{name} must be >= 0, got {getattr(self, name)}')
        if not self.tie_margin < 1:
            raise ValueError(f'tie_margin must be in [0, 1), got {self.tie_margin}')
        if not 0 <= self.delta < 1:
            raise ValueError(f'delta must be in [0, 1), got {self.delta}')
        if not 0 <= self.click_tb <= self.click_a <= 1:
            raise ValueError(f'click terms need 0 <= click_tb <= click_a <= 1, got '
                             f'{self.click_tb} and {self.click_a}')
        if not 0 <= self.floor < 1e-2:
            raise ValueError(f'floor must be in [0, 0.01), got {self.floor}')
        if self.likelihood == 'mixture' and not self.w_phi + self.w_l > 0:
            raise ValueError('the mixture likelihood needs w_phi or w_l above 0')
        if self.likelihood == 'mixture' and (self.beta > 0 or self.near_weight > 0
                                             or self.command_beta > 0):
            raise ValueError("the progress, proximity and command terms combine as a "
                             "product: likelihood 'mixture' needs beta, near_weight and "
                             "command_beta 0")

    def with_overrides(self, **overrides):
        """A copy with some constants replaced (an unknown name raises TypeError)."""
        known = {f.name for f in fields(self)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise TypeError(f'no filter constant {unknown[0]!r}; the constants: '
                            f'{", ".join(sorted(known))}')
        return replace(self, **overrides)


PROFILES = {
    # The original BOIR code (uob-erl/operator_intent_packages).
    'boir': FilterParams(),
    # The thesis text's weights.
    'thesis': FilterParams(w_phi=0.65, w_l=0.35),
    # The default: progress toward a goal (beta 2 per metre), no length term (it favours
    # the nearest goal), no angle term (linear in the heading error, it counts a wider
    # berth round an obstacle as evidence against the goal), Delta 0.05 with rates per
    # 0.25 s (the original's update period) so that 4 Hz and 20 Hz agree, no change of
    # goal while standing still, a turn spreading the belief, near-ties named steadily
    # except after a turn away from a goal not clicked, and a click that sets aside what
    # was inferred before it. Chosen on the seeds 1-2 trials and on generated maps no
    # table reports; each choice against its alternatives: docs/results/intent_ablation.md.
    # While autonomy drives, the operator's own commands weigh as much per metre as their
    # driving does (command_beta = beta; docs/results/commands_under_autonomy.md). Path
    # lengths are interpolated between cells, so that the progress term reads the motion,
    # not the cell boundaries crossed (docs/results/length_lookup.md).
    'progress': FilterParams(w_phi=0.0, w_l=0.0, angle_model='path', angle_speed=0.2,
                             transition_speed=0.1, turn_scale=0.6, turn_deadband=0.5,
                             turn_releases=True, beta=2.0, command_beta=2.0, delta=0.05,
                             tie_margin=0.2, tie_break='original', evidence_period=0.25,
                             click_restarts=True, length_lookup='bilinear'),
}


def angle_observation(x, y, yaw, goals):
    """phi_i: absolute angle between the heading and the direction to each goal, [0, pi]."""
    goals = np.asarray(goals, dtype=float)
    return heading_error(np.arctan2(goals[:, 1] - y, goals[:, 0] - x), yaw)


def heading_error(bearings, yaw):
    """Absolute angle between the heading ``yaw`` and each bearing, in [0, pi]."""
    return np.abs((np.asarray(bearings, dtype=float) - yaw + np.pi) % (2 * np.pi) - np.pi)


def likelihood(phi, path_length, params):
    """P(z | g_i) of the angle and length terms for every goal (the original's form)."""
    a = np.asarray(phi, dtype=float) / np.pi
    b = np.asarray(path_length, dtype=float) / params.l_norm
    if params.likelihood == 'product':
        return ((np.exp(-a / params.w_phi) if params.w_phi else 1.0)
                * (np.exp(-b / params.w_l) if params.w_l else 1.0))
    return params.w_phi * np.exp(-a) + params.w_l * np.exp(-b)


def log_likelihood(phi, path_length, previous, periods, params, speed=None, moved=None):
    """log P(z | g_i) of the product form, up to a constant shared by every goal.

    The angle, length and proximity terms weigh ``periods`` evidence periods (the angle
    term less at a ``speed`` below ``angle_speed``: not at all without a speed); the
    progress term is ``beta * (previous - path_length)`` (none without a previous reading),
    each goal's change clipped to ``moved`` (m, the distance moved since then) plus
    ``progress_slack`` when ``moved`` is given.
    """
    length = np.asarray(path_length, dtype=float)
    out = np.zeros(length.shape)
    if params.w_phi > 0:
        heading = periods * _moving(speed, params.angle_speed)
        out -= heading / params.w_phi * np.asarray(phi, dtype=float) / np.pi
    if params.w_l > 0:
        out -= periods / params.w_l * length / params.l_norm
    if params.beta > 0 and previous is not None:
        progress = previous - length
        if moved is not None:
            bound = moved + params.progress_slack
            progress = np.clip(progress, -bound, bound)
        out += params.beta * progress
    if params.near_radius > 0 and params.near_weight > 0:
        out += periods * params.near_weight * np.maximum(0.0, 1.0 - length / params.near_radius)
    return out


def command_log_likelihood(command, yaw, bearings, dt, params):
    """log P(command | g_i) of the operator's command ``(v, w)`` while autonomy drives:
    ``command_beta`` times the progress toward each goal (``bearings``: the directions of
    their shortest paths) that the command would make in ``dt`` seconds; zeros for a zero
    or backward command."""
    v, w = command
    if not v > 0:
        return np.zeros(len(bearings))
    heading = yaw + w * params.command_lookahead
    return params.command_beta * v * dt * np.cos(np.asarray(bearings, dtype=float) - heading)


def _moving(speed, full):
    """How much of an evidence period a motion at ``speed`` counts for: all of it from
    ``full`` m/s on (or always, ``full`` 0), in proportion below, none without a speed."""
    if full <= 0:
        return 1.0
    return min(1.0, speed / full) if speed is not None else 0.0


def transition_matrix(n, delta):
    """T[i][i] = 1 - delta, T[i][j] = delta / (n - 1); a single goal keeps its belief."""
    if n < 1:
        raise ValueError(f'need at least one goal, got {n}')
    if n == 1:
        return np.ones((1, 1))
    t = np.full((n, n), delta / (n - 1))
    np.fill_diagonal(t, 1 - delta)
    return t


def predict(belief, delta, periods=1.0):
    """T^periods @ belief in O(N), using the matrix's structure.

    T = lam I + (1 - lam) U with U the uniform mixing matrix and lam = 1 - N delta / (N - 1),
    so T^k = lam^k I + (1 - lam^k) U also for a fractional k (lam clipped at 0: a delta
    so large that one period overshoots uniform mixes fully).
    """
    n = len(belief)
    if n == 1:
        return belief.copy()
    if periods == 1.0:
        return (1 - delta) * belief + delta / (n - 1) * (belief.sum() - belief)
    return mix(belief, max(0.0, 1.0 - n * delta / (n - 1)) ** periods)


def mix(belief, keep):
    """``keep`` of the belief stays, the rest is spread evenly over the goals."""
    return keep * belief + (1.0 - keep) * belief.sum() / len(belief)


def select_goal(x, y, goals, radius):
    """Index of the goal nearest to (x, y) if within ``radius``, else None."""
    goals = np.asarray(goals, dtype=float)
    if len(goals) == 0:
        return None
    dist = np.hypot(goals[:, 0] - x, goals[:, 1] - y)
    best = int(np.argmin(dist))
    return best if dist[best] <= radius else None


def click_terms(n, clicked, t_click, t, params):
    """h(t) per goal for a click on goal ``clicked`` at ``t_click`` (None, all ones, outside
    the window).

    The clicked goal's term falls linearly from A at the click to tB at the end of the
    window; the others share the rest, (1 - h) / (n - 1) each.
    """
    if clicked is None or not t_click <= t <= t_click + params.click_window:
        return None
    h = np.ones(n)
    rate = (params.click_a - params.click_tb) / params.click_window
    term = params.click_a - rate * (t - t_click)
    if n > 1:
        h[:] = (1 - term) / (n - 1)
    h[clicked] = term
    return h


class GoalFilter:
    """Belief over N goals, updated from observations and clicks.

    ``update`` takes each goal's angle and path length at time ``t`` (seconds); ``click``
    records an explicit choice that weighs in for ``click_window`` seconds. An update with
    ``held=True`` (the operator is not driving) keeps the belief: only a click changes it.
    """

    def __init__(self, goals, params=None):
        self.params = params or FilterParams()
        goals = np.asarray(goals, dtype=float)
        if goals.ndim != 2 or goals.shape[1] != 2 or len(goals) == 0:
            raise ValueError(f'goals must be a non-empty (N, 2) array, got shape {goals.shape}')
        if not np.isfinite(goals).all():
            raise ValueError('goal coordinates must be finite')
        self.goals = goals
        self.reset()

    @property
    def n(self):
        return len(self.goals)

    def reset(self):
        """Uniform belief, no click, no estimate yet."""
        self.belief = np.full(self.n, 1.0 / self.n)
        self.clicked = None
        self.t_click = None
        self.updates = 0
        self._last_t = None
        self._last_lengths = None
        self._last_xy = None
        self._last_pose = None
        self._estimate = -1
        self._earned = False
        self._turn_ref = None

    @property
    def estimate(self):
        """Index of the goal named by the last update (see ``tie_margin``), -1 before it."""
        return self._estimate

    def click(self, x, y, t):
        """Register a click at (x, y) at time t; return the selected goal index or None."""
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(t)):
            raise ValueError(f'click must be finite, got ({x}, {y}) at {t}')
        chosen = select_goal(x, y, self.goals, self.params.click_radius)
        if chosen is not None:
            self.clicked, self.t_click = chosen, float(t)
            if self.params.click_restarts:
                # A click says the operator chose (again): what was inferred before it
                # no longer weighs against the choice.
                self.belief = np.full(self.n, 1.0 / self.n)
        return chosen

    def click_update(self, x, y, t):
        """A click at (x, y) at time t as an update of its own: registers it (as
        :meth:`click`) and weighs its term at the click, A, into the belief at once, with no
        transition and no pose evidence. The updates after it weigh the click on as usual.
        Returns the belief, or None if the click selects no goal."""
        chosen = self.click(x, y, t)
        if chosen is None:
            return None
        posterior = self.belief * click_terms(self.n, chosen, self.t_click, self.t_click,
                                              self.params)
        total = posterior.sum()
        if total > 0:
            posterior = np.maximum(posterior / total, self.params.floor)
            self.belief = posterior / posterior.sum()
        # A click is the operator's own choice: it names a goal also while autonomy drives.
        self._estimate = int(self.belief.argmax()) if self._last_lengths is None else \
            self._choose(self._last_lengths, self._last_pose)
        return self.belief.copy()

    def restart_progress(self, path_length, xy=None):
        """Count progress from here on, ``path_length`` read at ``xy`` (the operator takes
        over where autonomy left off)."""
        self._last_lengths = np.asarray(path_length, dtype=float)
        self._last_xy = None if xy is None else (float(xy[0]), float(xy[1]))

    def _gap(self, t):
        """Seconds since the last update (one period of ``rate`` for the first), at most
        ``MAX_GAP``."""
        if self._last_t is None:
            return 1.0 / self.params.rate
        return min(max(t - self._last_t, 0.0), MAX_GAP)

    def _periods(self, t):
        """How many evidence periods this update stands for (1 per update without rates)."""
        p = self.params
        if p.evidence_period <= 0:
            return 1.0
        return self._gap(t) / p.evidence_period

    def update(self, phi, path_length, t, held=False, speed=None, reversing=False,
               pose=None, command=None, bearings=None):
        """One recursive update; returns the new belief (a copy). ``speed`` (m/s, since the
        last update) weighs the angle term when ``angle_speed`` is set; while
        ``reversing`` (backing away from something) the motion is no progress evidence.
        ``pose`` (x, y, yaw) is where the robot is: tie_break ``original`` reads the angle
        to each goal from it (without it, the path lengths alone rank tied goals). On a
        held update, the operator's ``command`` (v m/s, w rad/s) with the ``bearings`` of
        the goals' shortest paths from ``pose`` is evidence when ``command_beta`` > 0."""
        phi = np.asarray(phi, dtype=float)
        path_length = np.asarray(path_length, dtype=float)
        if phi.shape != (self.n,) or path_length.shape != (self.n,):
            raise ValueError(f'expected {self.n} angles and path lengths, got '
                             f'{phi.shape} and {path_length.shape}')
        if not (np.isfinite(phi).all() and np.isfinite(path_length).all()):
            raise ValueError('angles and path lengths must be finite')
        p = self.params
        periods = self._periods(t)
        clicks = click_terms(self.n, self.clicked, self.t_click, t, p)
        if clicks is not None and periods != 1.0:
            clicks = clicks ** periods
        commanded = held and p.command_beta > 0 and command is not None \
            and pose is not None and command[0] > 0
        if commanded:
            bearings = np.asarray(bearings, dtype=float)
            if bearings.shape != (self.n,) or not np.isfinite(bearings).all() \
                    or not all(map(math.isfinite, command)):
                raise ValueError(f'a command needs {self.n} finite bearings and a finite '
                                 f'(v, w), got {bearings.shape} and {command}')
        if held:
            prior, evidence = self.belief, np.ones(self.n)
            if commanded:
                log_lik = command_log_likelihood(command, pose[2], bearings, self._gap(t), p)
                evidence = np.exp(log_lik - log_lik.max())
        else:
            moving = _moving(speed, p.transition_speed)
            prior = predict(self.belief, p.delta, periods * moving)
            turned = self._turned(pose) if p.turn_scale > 0 or p.turn_releases else 0.0
            if turned > 0 and p.turn_scale > 0:
                prior = mix(prior, math.exp(-turned / p.turn_scale))
            if turned > 0 and p.turn_releases and self.clicked != self._estimate:
                # A turn is when a change of goal shows; a goal the operator clicked stays
                # named through the turns of its route.
                self._earned = False
            if p.likelihood == 'product':
                previous = None if reversing else self._last_lengths
                moved = None if previous is None or p.beta <= 0 or pose is None \
                    or self._last_xy is None else \
                    math.hypot(pose[0] - self._last_xy[0], pose[1] - self._last_xy[1])
                log_lik = log_likelihood(phi, path_length, previous, periods, p, speed, moved)
                evidence = np.exp(log_lik - log_lik.max())
            else:
                evidence = likelihood(phi, path_length, p)
        posterior = evidence * prior if clicks is None else evidence * prior * clicks
        total = posterior.sum()
        if not total > 0:
            # Every term underflowed: keep the prediction rather than divide by zero.
            posterior, total = prior.copy(), prior.sum()
        posterior = np.maximum(posterior / total, p.floor)
        self.belief = posterior / posterior.sum()
        self.updates += 1
        self._last_t = float(t)
        self._last_lengths = path_length
        self._last_xy = None if pose is None else (float(pose[0]), float(pose[1]))
        self._last_pose = pose
        if not held or self._estimate < 0 or commanded:
            # A held belief keeps its estimate too: autonomy moving the robot past goals
            # must not change the goal it serves (unless the operator's command says so).
            self._estimate = self._choose(path_length, pose)
        if held or pose is None:
            self._turn_ref = None
        return self.belief.copy()

    def _turned(self, pose):
        """Radians turned since the last update, past a play of ``turn_deadband``: the
        reference heading follows the heading only once they differ by more than that,
        so jitter smaller than it counts for nothing, at any update rate."""
        if pose is None:
            return 0.0
        yaw = float(pose[2])
        if self._turn_ref is None:
            self._turn_ref = yaw
            return 0.0
        error = wrap(yaw - self._turn_ref)
        excess = abs(error) - self.params.turn_deadband
        if excess <= 0:
            return 0.0
        self._turn_ref += math.copysign(excess, error)
        return excess

    def _choose(self, path_length, pose=None):
        """The most probable goal, unless others are within ``tie_margin`` of it (tied):
        then the last estimate if evidence or a click once put it alone ahead and it is
        still tied, else the most probable if every goal is tied, else the tied goal
        ``tie_break`` ranks first. While the belief is uniform the most probable is the
        first listed; with ``uniform_tie_break`` ``tie_break`` ranks all goals then."""
        belief = self.belief
        best = int(belief.argmax())
        if self.params.uniform_tie_break and belief[best] - belief.min() <= UNIFORM:
            self._earned = False
            return int(self._tie_costs(path_length, np.arange(self.n), pose).argmin())
        margin = self.params.tie_margin
        if margin <= 0:
            return best
        tied = belief >= (1 - margin) * float(belief[best])
        count = np.count_nonzero(tied)
        if count == 1:
            self._earned = True
            return best
        if self._estimate >= 0 and self._earned and tied[self._estimate]:
            return self._estimate
        self._earned = False
        if count == self.n:
            return best
        tied = tied.nonzero()[0]
        return int(tied[self._tie_costs(path_length[tied], tied, pose).argmin()])

    def _tie_costs(self, path_length, goals, pose):
        """Costs of tied ``goals``: the path length (nearest), or minus the original code's
        log-likelihood (its weights, this filter's L_norm): the angle from the heading to
        the goal itself and the path length. The progress evidence cannot tell such goals
        apart, so the cues it replaced decide: in a corridor, say, the goal ahead of the
        operator rather than the door beside them."""
        if self.params.tie_break == 'nearest':
            return path_length
        original = PROFILES['boir']
        cost = path_length * (1.0 / (self.params.l_norm * original.w_l))
        if pose is not None:
            phi = angle_observation(*pose, self.goals[goals])
            cost += phi * (1.0 / (math.pi * original.w_phi))
        return cost
