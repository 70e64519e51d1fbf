"""Mixed-Initiative control logic: LOA, the goal-directed motion error and its filter,
threshold and fuzzy switching, the operator's task, the hold-off after a switch.

No rclpy here: the mi_controller node and the offline evaluator share it (SPEC 4.3).
"""
from collections import Counter
from dataclasses import dataclass
from enum import Enum, IntEnum
import math

import numpy as np
from teleop_common.paths import resolve_config_path

from teleop_common.contract import LOA

from .fuzzy import FuzzyEngine

ERROR_MAX = 0.1     # m/s; the raw error is clipped to [0, ERROR_MAX]
BEGUN_SPEED = 0.05  # m/s: the robot moving this fast means the task has begun


class Task(IntEnum):
    """What the operator is doing, as the intent-aware rule base's ``task`` input."""

    NAVIGATING = 0
    EXPLORING = 1


class TaskStatus(Enum):
    """Whether the MI controller has a navigation task to watch."""

    IDLE = 'idle'          # no target goal yet
    ACTIVE = 'active'      # a target goal, not reached
    REACHED = 'reached'    # within the reach distance of the target


CONTROLLERS = ('threshold', 'fuzzy', 'fuzzy_intent')
RULE_BASES = {'fuzzy': 'config/fuzzy/mi_fuzzy.fll',
              'fuzzy_intent': 'config/fuzzy/mi_fuzzy_intent.fll'}


def raw_error(expert_speed, robot_speed):
    """e = |S_E - S_R| clipped to [0, 0.1] m/s."""
    return min(max(abs(expert_speed - robot_speed), 0.0), ERROR_MAX)


class ErrorFilter:
    """E_t = a e_t + (1 - a) E_{t-1}, started from the mean of the first ``init_samples``."""

    def __init__(self, alpha=0.06, init_samples=16):
        if not 0 < alpha <= 1:
            raise ValueError(f'alpha must be in (0, 1], got {alpha}')
        if not (isinstance(init_samples, int) and init_samples >= 1):
            raise ValueError(f'init_samples must be a positive integer, got {init_samples}')
        self.alpha = alpha
        self.init_samples = init_samples
        self.restart()

    def restart(self):
        self._first = []
        self.value = None

    @property
    def ready(self):
        return self.value is not None

    def update(self, error):
        """Feed one raw error; returns E, or None while still collecting the first samples."""
        if not math.isfinite(error):
            raise ValueError(f'error must be finite, got {error}')
        if self.value is None:
            self._first.append(error)
            if len(self._first) == self.init_samples:
                self.value = sum(self._first) / self.init_samples
            return self.value
        self.value = self.alpha * error + (1 - self.alpha) * self.value
        return self.value


class ThresholdDecision:
    """Switch when E exceeds the threshold: decision = E - threshold."""

    init_samples = 25

    def __init__(self, threshold=0.07):
        self.threshold = threshold

    def __call__(self, ema, speed, loa, task):
        return ema - self.threshold


class FuzzyDecision:
    """The Mamdani rule base (FLL) on (error, speed[, current_loa, task])."""

    init_samples = 16

    def __init__(self, engine):
        self.engine = engine
        self.intent_aware = {'current_loa', 'task'} <= set(engine.inputs)

    def __call__(self, ema, speed, loa, task):
        if self.intent_aware:
            return self.engine.evaluate(error=ema, speed=speed, current_loa=int(loa),
                                        task=int(task))
        return self.engine.evaluate(error=ema, speed=speed)


@dataclass(frozen=True)
class Sample:
    """One MI sample: the raw and filtered error, the decision, and whether to switch."""

    t: float
    error: float
    ema: float
    decision: float
    switch: bool
    holding: bool


class MIController:
    """Samples the error, filters it and decides on robot-initiated LOA switches.

    ``decide(ema, speed, loa, task)`` returns a number; > 0 means switch. After any LOA
    change (:meth:`loa_changed`) nothing is switched for ``holdoff`` seconds, and the
    filter restarts once the hold-off is over.
    """

    def __init__(self, decide, alpha=0.06, init_samples=None, holdoff=10.0):
        self.decide = decide
        self.filter = ErrorFilter(alpha, init_samples or decide.init_samples)
        self.holdoff = holdoff
        self.hold_until = -math.inf
        self.switches = 0

    def loa_changed(self, t):
        """An LOA change at time t (by anyone): hold off, then restart the filter."""
        self.hold_until = max(self.hold_until, t + self.holdoff)
        self.filter.restart()

    def sample(self, t, expert_speed, robot_speed, loa, task=Task.NAVIGATING):
        """One 5 Hz sample while a task is active; returns a :class:`Sample`."""
        error = raw_error(expert_speed, robot_speed)
        if t < self.hold_until:
            return Sample(t, error, math.nan, math.nan, False, True)
        ema = self.filter.update(error)
        if ema is None:
            return Sample(t, error, math.nan, math.nan, False, False)
        decision = float(self.decide(ema, robot_speed, loa, task))
        switch = loa in (LOA.TELEOP, LOA.AUTONOMY) and decision > 0
        if switch:
            self.switches += 1
            self.loa_changed(t)
        return Sample(t, error, ema, decision, switch, False)


class TaskClassifier:
    """The operator's task, the intent-aware rule base's ``task`` input.

    Navigating when the goal the expert serves is the operator's inferred goal and that
    goal stands out (its belief exceeds the next one by ``margin``); exploring when they
    differ, when no goal stands out, or before there is a belief, a goal set and a served
    goal. The default margin, 0.1, was chosen on the seeds 1-2 intent sessions: where the
    leading goal is ahead by 0.1 or more it is the operator's true goal 92 % of the time
    (53 % below); larger margins gain little (93.5 % at 0.5) and cover fewer moments.
    """

    def __init__(self, margin=0.1, match=0.05):
        if not 0 <= margin <= 1:
            raise ValueError(f'margin must be in [0, 1], got {margin}')
        self.margin = margin
        self.match = match
        self._goals = None
        self._belief = None
        self._served = None

    def goals(self, xy):
        """The goal set (N, 2), in the belief's order."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        self._goals = xy if len(xy) else None

    def belief(self, values):
        values = np.asarray(values, dtype=float)
        self._belief = values if values.size and np.isfinite(values).all() else None

    def served(self, point):
        """The goal the expert serves: (x, y), or None."""
        self._served = None if point is None else (float(point[0]), float(point[1]))

    def served_index(self):
        """Index of the goal the expert serves, or None (none, or not one of the goals)."""
        if self._goals is None or self._served is None:
            return None
        d = np.hypot(self._goals[:, 0] - self._served[0], self._goals[:, 1] - self._served[1])
        k = int(np.argmin(d))
        return k if d[k] <= self.match else None

    def task(self, t=None):
        belief = self._belief
        served = self.served_index()
        if belief is None or served is None or len(belief) != len(self._goals):
            return Task.EXPLORING
        order = np.argsort(belief)
        lead = belief[order[-1]] - (belief[order[-2]] if len(belief) > 1 else 0.0)
        if order[-1] == served and lead >= self.margin:
            return Task.NAVIGATING
        return Task.EXPLORING


class MISampler:
    """The mi_controller's sampling, fed time-stamped inputs (seconds, speeds in m/s).

    The node feeds it from its subscriptions and calls :meth:`sample` on its timer; the
    offline evaluator feeds it a recorded session's messages in the order they were
    recorded and calls :meth:`sample` at the live node's sample times: one loop for both.
    A sample happens while a navigation task is active (the expert has a path, the robot
    is not at its end, and the task has begun: the robot has moved or autonomy holds
    control), the expert's and the robot's speeds are fresh, and the LOA is teleoperation
    or autonomy. Inputs that are not finite are dropped and counted in ``dropped``.
    """

    def __init__(self, mi, tasks, goal_tolerance=1.0, input_timeout=1.0):
        self.mi = mi
        self.tasks = tasks
        self.goal_tolerance = goal_tolerance
        self.input_timeout = input_timeout
        self.status = TaskStatus.IDLE
        self.loa = None
        self.dropped = Counter()
        self._expert = self._odom = self._pose = self._end = None
        self._begun = False

    def _finite(self, what, *values):
        if all(math.isfinite(v) for v in values):
            return True
        self.dropped[what] += 1
        return False

    def expert(self, t, speed):
        if self._finite('expert', t, speed):
            self._expert = (t, speed)

    def odom(self, t, speed):
        if self._finite('odom', t, speed):
            self._odom = (t, speed)
            self._begun |= abs(speed) > BEGUN_SPEED

    def pose(self, x, y):
        if self._finite('pose', x, y):
            self._pose = (x, y)

    def path_end(self, point):
        """The end of the expert's path (the goal it serves), or None without a path."""
        if point is not None and not self._finite('path', *point):
            return
        self._end = point
        self.tasks.served(point)

    def goals(self, xy):
        if self._finite('goals', *np.asarray(xy, dtype=float).ravel()):
            self.tasks.goals(xy)

    def belief(self, values):
        if self._finite('belief', *np.asarray(values, dtype=float).ravel()):
            self.tasks.belief(values)

    def set_loa(self, t, level):
        """The LOA is ``level`` from time ``t``; returns False for a value that is no LOA."""
        try:
            loa = LOA(level)
        except ValueError:
            self.dropped['loa'] += 1
            return False
        if self.loa is not None and loa != self.loa:
            self.mi.loa_changed(t)
        self.loa = loa
        return True

    def _task_status(self):
        if self.loa == LOA.AUTONOMY:
            self._begun = True
        if self._end is None or self._pose is None or not self._begun:
            return TaskStatus.IDLE
        distance = math.hypot(self._end[0] - self._pose[0], self._end[1] - self._pose[1])
        return TaskStatus.REACHED if distance <= self.goal_tolerance else TaskStatus.ACTIVE

    def sample(self, t):
        """One sample at time t: a :class:`Sample`, or None when there is nothing to judge
        (``status`` tells the task's state)."""
        self.status = self._task_status()
        fresh = all(v is not None and t - v[0] <= self.input_timeout
                    for v in (self._expert, self._odom))
        if self.status != TaskStatus.ACTIVE or not fresh or \
                self.loa not in (LOA.TELEOP, LOA.AUTONOMY):
            return None
        return self.mi.sample(t, self._expert[1], self._odom[1], self.loa, self.tasks.task(t))


def build_controller(controller, rule_base='', alpha=0.06, init_samples=0, threshold=0.07,
                     holdoff=10.0):
    """The MIController for a controller name (shared by the node and the evaluator).

    ``rule_base`` empty takes the controller's FLL file from config/fuzzy/;
    ``init_samples`` 0 takes the controller's own (16 fuzzy, 25 threshold).
    """
    if controller not in CONTROLLERS:
        raise ValueError(f'controller must be one of {CONTROLLERS}, got {controller!r}')
    if controller == 'threshold':
        decide = ThresholdDecision(threshold)
    else:
        path = rule_base or RULE_BASES[controller]
        decide = FuzzyDecision(FuzzyEngine.from_fll(resolve_config_path(path)))
        wants_intent = controller == 'fuzzy_intent'
        if decide.intent_aware != wants_intent:
            raise ValueError(f"rule base {path} {'lacks' if wants_intent else 'has'} the "
                             f'current_loa and task inputs; controller is {controller}')
    return MIController(decide, alpha, init_samples or None, holdoff)
