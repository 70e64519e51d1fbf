"""Mixed-Initiative control logic: LOA, the goal-directed motion error and its filter,
threshold and fuzzy switching, the operator's task, the hold-off after a switch.

No rclpy here: the mi_controller node and the offline evaluator share it (SPEC 4.3).
"""
from dataclasses import dataclass
from enum import Enum, IntEnum
import math

import numpy as np
from teleop_common.paths import resolve_config_path

from teleop_common.contract import LOA

from .fuzzy import FuzzyEngine

ERROR_MAX = 0.1     # m/s; the raw error is clipped to [0, ERROR_MAX]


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
    """Exploring when the inferred goal changed within ``hold`` seconds, or when the belief
    is too flat to name a goal (its largest value below ``flat``); navigating otherwise."""

    def __init__(self, hold=10.0, flat=0.5):
        self.hold = hold
        self.flat = flat
        self._goal = None
        self._changed = -math.inf
        self._peak = 1.0

    def estimate(self, t, goal):
        if self._goal is not None and goal != self._goal:
            self._changed = t
        self._goal = goal

    def belief(self, values):
        values = np.asarray(values, dtype=float)
        self._peak = float(values.max()) if values.size else 0.0

    def task(self, t):
        if t - self._changed < self.hold or self._peak < self.flat:
            return Task.EXPLORING
        return Task.NAVIGATING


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
