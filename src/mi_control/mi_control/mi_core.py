"""Mixed-Initiative control logic: LOA, the goal-directed motion error and its filter,
threshold and fuzzy switching, the operator's task, the hold-off after a switch.

No rclpy here: the mi_controller node and the offline evaluator share it (SPEC 4.3).
"""
import bisect
from collections import Counter, deque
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
            return self.engine.decide(error=ema, speed=speed, current_loa=int(loa),
                                      task=int(task))
        return self.engine.decide(error=ema, speed=speed)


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

    def clock_jumped(self, t):
        """Time went back to t: a hold-off set on the old timeline ends at most
        ``holdoff`` from now, and the filter restarts (its samples are of another time)."""
        self.hold_until = min(self.hold_until, t + self.holdoff)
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


class _History:
    """Values with the time they came (a stamp or an arrival time) and the key they are
    ordered by (that time, or when they were sent), read back as of a key: what was known
    then, whatever arrived since. Keys of one history grow (one publisher each)."""

    def __init__(self, horizon):
        self.horizon = horizon
        self._items = deque()

    def add(self, key, t, value):
        self._items.append((key, t, value))
        while len(self._items) > 2 and self._items[1][1] < t - self.horizon:
            self._items.popleft()

    def restart(self, t, keep, rekey):
        """The clock went back to t: forget all, or (``keep``) all but the latest value,
        which then counts as come at t (and, with ``rekey``, is keyed so)."""
        last = self._items[-1] if self._items else None
        self._items.clear()
        if keep and last is not None:
            self._items.append((t if rekey else last[0], t, last[2]))

    def at(self, key):
        """(key, time, value) of the latest entry keyed at or before ``key``, or None."""
        found = None
        for item in self._items:
            if item[0] > key:
                break
            found = item
        return found


class MISampler:
    """The mi_controller's sampling, fed the inputs as they arrive (speeds in m/s).

    Samples are driven by the stamps of /odom: the first odometry message stamped at or
    after each due time (every ``1 / rate`` s, at ``phase`` s past the period: half way
    between the expert's 10 Hz ticks) is a sample at its stamp ``t``, with its speed and,
    of every other input, the latest known by then: poses by their stamps; the unstamped
    expert suggestion, LOA, path, goals and belief by the time they were sent (``order``
    'sent': the DDS source timestamps, in ns, of the odometry message and of each input)
    or by their arrival time (``order`` 'arrival', for bags without send times), never
    one sent (or arrived) later, even when the odometry itself arrives late. Arrival
    times differ between processes: on two cores at a real-time factor of 6 the
    recorder and the node received the 10 Hz suggestions more than the 50 ms either side
    of a sample apart, and the offline re-run took other values. Send times are the same
    for the node, which feeds the sampler from its subscriptions, and for the offline
    evaluator, which feeds it a session's messages in the order they were sent, so both
    take the same samples from the same inputs, unless an input sent before an odometry
    message reaches the node after it: those are counted in ``late``.

    A sample is judged while a navigation task is active (the expert has a path, the robot
    is not at its end, and the task has begun: the robot has moved or autonomy holds
    control), the expert's suggestion is fresh (within ``input_timeout`` of the sample: by
    the stamp of the last odometry message sent before it, when ordered by send time, as
    arrival times differ between processes; by its arrival otherwise) and the LOA is
    teleoperation or autonomy. An LOA change holds samples off from the first sample that
    knows it. Inputs that are not finite, or without a send time when ordered by it, are
    dropped and counted in ``dropped``.

    Odometry stamped before the last is dropped (out of order), unless ``JUMP_BACK`` s or more
    before it: the clock went back, and sampling restarts on the new timeline (``clock_jumps``)
    with the latest LOA, path, goals and belief, no pose or suggestion, a shorter hold-off.
    """

    JUMP_BACK = 1.0
    ORDERS = ('sent', 'arrival')

    def __init__(self, mi, tasks, goal_tolerance=1.0, input_timeout=1.0, rate=5.0,
                 phase=0.05, order='arrival'):
        if not (math.isfinite(rate) and rate > 0):
            raise ValueError(f'rate must be positive, got {rate}')
        if order not in self.ORDERS:
            raise ValueError(f'order must be one of {self.ORDERS}, got {order!r}')
        self.mi = mi
        self.tasks = tasks
        self.goal_tolerance = goal_tolerance
        self.input_timeout = input_timeout
        self.period = 1.0 / rate
        self.phase = phase % self.period
        self.by_sent = order == 'sent'
        self.status = TaskStatus.IDLE
        self.loa = None
        self.dropped = Counter()
        self.late = Counter()
        self._sampled = None
        self._horizon = max(input_timeout, 1.0) + 5.0
        self._in = {k: _History(self._horizon) for k in
                    ('expert', 'pose', 'path', 'goals', 'belief', 'loa')}
        self._next_due = None
        self._last = None
        self._odom_sent = deque()       # (send time, stamp) of the recent odometry
        self._begun = False
        self.clock_jumps = 0

    def _add(self, what, t, value, sent, *numbers):
        if not all(map(math.isfinite, (t, *numbers))):
            self.dropped[what] += 1
        elif self.by_sent and sent is None:
            self.dropped[f'{what}_unsent'] += 1
        else:
            key = sent if self.by_sent else t
            if self.by_sent and self._sampled is not None and key < self._sampled:
                self.late[what] += 1
            self._in[what].add(key, t, value)

    def expert(self, t, speed, sent=None):
        """The expert's suggested speed, arrived at time t (sent at ``sent`` ns)."""
        self._add('expert', t, speed, sent, speed)

    def pose(self, stamp, x, y):
        if all(map(math.isfinite, (stamp, x, y))):
            self._in['pose'].add(stamp, stamp, (x, y))
        else:
            self.dropped['pose'] += 1

    def path_end(self, t, point, sent=None):
        """The end of the expert's path (the goal it serves), or None without a path."""
        self._add('path', t, point, sent, *(point or ()))

    def goals(self, t, xy, sent=None):
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        self._add('goals', t, xy, sent, *xy.ravel())

    def belief(self, t, values, sent=None):
        values = np.asarray(values, dtype=float)
        self._add('belief', t, values, sent, *values.ravel())

    def set_loa(self, t, level, sent=None):
        """The LOA became ``level`` at time t; returns False for a value that is no LOA."""
        try:
            self._add('loa', t, LOA(level), sent)
        except ValueError:
            self.dropped['loa'] += 1
            return False
        return True

    def _clock_jumped(self, t):
        self.clock_jumps += 1
        for what, history in self._in.items():
            history.restart(t, what in ('path', 'goals', 'belief', 'loa'), not self.by_sent)
        self._next_due = None
        self._odom_sent.clear()
        self.mi.clock_jumped(t)

    def odom(self, stamp, speed, sent=None):
        """An odometry message (sent at ``sent`` ns); returns a :class:`Sample` when one
        falls due and is judged, else None (``status`` tells the task's state)."""
        if not all(map(math.isfinite, (stamp, speed))):
            self.dropped['odom'] += 1
            return None
        if self.by_sent and sent is None:
            self.dropped['odom_unsent'] += 1
            return None
        if self._last is not None and stamp < self._last - self.JUMP_BACK:
            self._clock_jumped(stamp)
        elif self._last is not None and stamp < self._last:
            self.dropped['odom_out_of_order'] += 1
            return None
        self._last = stamp
        if self.by_sent:
            self._odom_sent.append((sent, stamp))
            while self._odom_sent[0][1] < stamp - self._horizon:
                self._odom_sent.popleft()
        self._begun |= abs(speed) > BEGUN_SPEED
        if self._next_due is None:
            self._next_due = math.ceil((stamp - self.phase) / self.period) * self.period + \
                self.phase
        if stamp < self._next_due - 1e-9:
            return None
        self._next_due += self.period * (math.floor((stamp - self._next_due) / self.period +
                                                    1e-9) + 1)
        return self._sample(stamp, speed, sent if self.by_sent else stamp)

    def _came(self, entry):
        """When an input (key, time, value) came, on the odometry's clock."""
        if not self.by_sent:
            return entry[1]
        k = bisect.bisect_right(self._odom_sent, (entry[0], math.inf)) - 1
        return self._odom_sent[k][1] if k >= 0 else -math.inf

    def _value(self, what, key):
        found = self._in[what].at(key)
        return found[2] if found is not None else None

    def _sample(self, t, speed, key):
        self._sampled = key
        loa = self._value('loa', key)
        if loa is not None and loa != self.loa:
            if self.loa is not None:
                self.mi.loa_changed(t)
            self.loa = loa
        if self.loa == LOA.AUTONOMY:
            self._begun = True
        end, pose = self._value('path', key), self._value('pose', t)
        if end is None or pose is None or not self._begun:
            self.status = TaskStatus.IDLE
        else:
            self.status = TaskStatus.REACHED if math.hypot(end[0] - pose[0], end[1] - pose[1]) \
                <= self.goal_tolerance else TaskStatus.ACTIVE
        expert = self._in['expert'].at(key)
        fresh = expert is not None and t - self._came(expert) <= self.input_timeout
        if self.status != TaskStatus.ACTIVE or not fresh or \
                self.loa not in (LOA.TELEOP, LOA.AUTONOMY):
            return None
        goals, belief = self._value('goals', key), self._value('belief', key)
        if goals is not None:
            self.tasks.goals(goals)
        if belief is not None:
            self.tasks.belief(belief)
        self.tasks.served(end)
        return self.mi.sample(t, expert[2], speed, self.loa, self.tasks.task(t))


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
