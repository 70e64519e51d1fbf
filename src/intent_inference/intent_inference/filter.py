"""The recursive Bayesian goal filter: angle, path-length, transition and click models.

Pure numpy, no rclpy: the intent_filter node and the offline evaluator share it. Notation
follows the specification (SPEC section 4.1): ``phi`` angles in [0, pi], ``L`` path
lengths in metres, ``Delta`` the transition probability, ``h`` the click term.
"""
from dataclasses import dataclass, fields, replace
import math

import numpy as np

LIKELIHOODS = ('product', 'mixture')


@dataclass(frozen=True)
class FilterParams:
    """Every constant of the filter. Defaults are the original code's (profile ``boir``)."""

    w_phi: float = 0.6
    w_l: float = 0.4
    l_norm: float = 25.0
    delta: float = 0.2
    likelihood: str = 'product'
    click_radius: float = 4.0
    click_window: float = 10.0
    click_a: float = 0.95
    click_tb: float = 0.35
    floor: float = 1e-6
    rate: float = 4.0

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name == 'likelihood':
                if value not in LIKELIHOODS:
                    raise ValueError(f'likelihood must be one of {LIKELIHOODS}, got {value!r}')
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value):
                raise ValueError(f'{f.name} must be a finite number, got {value!r}')
        positive = ('w_phi', 'w_l', 'l_norm', 'click_radius', 'click_window', 'rate')
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f'{name} must be positive, got {getattr(self, name)}')
        if not 0 <= self.delta < 1:
            raise ValueError(f'delta must be in [0, 1), got {self.delta}')
        if not 0 <= self.click_tb <= self.click_a <= 1:
            raise ValueError(f'click terms need 0 <= click_tb <= click_a <= 1, got '
                             f'{self.click_tb} and {self.click_a}')
        if not 0 <= self.floor < 1e-2:
            raise ValueError(f'floor must be in [0, 0.01), got {self.floor}')

    def with_overrides(self, **overrides):
        """A copy with some constants replaced (unknown names raise TypeError)."""
        return replace(self, **overrides)


PROFILES = {
    # The original BOIR code (uob-erl/operator_intent_packages).
    'boir': FilterParams(),
    # The thesis text's weights.
    'thesis': FilterParams(w_phi=0.65, w_l=0.35),
}


def angle_observation(x, y, yaw, goals):
    """phi_i: absolute angle between the heading and the direction to each goal, [0, pi]."""
    goals = np.asarray(goals, dtype=float)
    bearing = np.arctan2(goals[:, 1] - y, goals[:, 0] - x)
    return np.abs((bearing - yaw + np.pi) % (2 * np.pi) - np.pi)


def likelihood(phi, path_length, params):
    """P(z | g_i) for every goal, from angles ``phi`` and path lengths."""
    a = np.asarray(phi, dtype=float) / np.pi
    b = np.asarray(path_length, dtype=float) / params.l_norm
    if params.likelihood == 'product':
        return np.exp(-a / params.w_phi) * np.exp(-b / params.w_l)
    return params.w_phi * np.exp(-a) + params.w_l * np.exp(-b)


def transition_matrix(n, delta):
    """T[i][i] = 1 - delta, T[i][j] = delta / (n - 1); a single goal keeps its belief."""
    if n < 1:
        raise ValueError(f'need at least one goal, got {n}')
    if n == 1:
        return np.ones((1, 1))
    t = np.full((n, n), delta / (n - 1))
    np.fill_diagonal(t, 1 - delta)
    return t


def predict(belief, delta):
    """T @ belief in O(N), using the matrix's structure (same result as the product)."""
    n = len(belief)
    if n == 1:
        return belief.copy()
    return (1 - delta) * belief + delta / (n - 1) * (belief.sum() - belief)


def select_goal(x, y, goals, radius):
    """Index of the goal nearest to (x, y) if within ``radius``, else None."""
    goals = np.asarray(goals, dtype=float)
    if len(goals) == 0:
        return None
    dist = np.hypot(goals[:, 0] - x, goals[:, 1] - y)
    best = int(np.argmin(dist))
    return best if dist[best] <= radius else None


def click_terms(n, clicked, t_click, t, params):
    """h(t) per goal for a click on goal ``clicked`` at ``t_click`` (ones outside the window).

    The clicked goal's term falls linearly from A at the click to tB at the end of the
    window; the others share the rest, (1 - h) / (n - 1) each.
    """
    h = np.ones(n)
    if clicked is None or not t_click <= t <= t_click + params.click_window:
        return h
    rate = (params.click_a - params.click_tb) / params.click_window
    term = params.click_a - rate * (t - t_click)
    if n > 1:
        h[:] = (1 - term) / (n - 1)
    h[clicked] = term
    return h


class GoalFilter:
    """Belief over N goals, updated from observations and clicks.

    ``update`` takes each goal's angle and path length at time ``t`` (seconds); ``click``
    records an explicit choice that weighs in for ``click_window`` seconds.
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

    @property
    def estimate(self):
        """Index of the most probable goal, -1 before the first update."""
        return int(np.argmax(self.belief)) if self.updates else -1

    def click(self, x, y, t):
        """Register a click at (x, y) at time t; return the selected goal index or None."""
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(t)):
            raise ValueError(f'click must be finite, got ({x}, {y}) at {t}')
        chosen = select_goal(x, y, self.goals, self.params.click_radius)
        if chosen is not None:
            self.clicked, self.t_click = chosen, float(t)
        return chosen

    def update(self, phi, path_length, t):
        """One recursive update; returns the new belief (a copy)."""
        phi = np.asarray(phi, dtype=float)
        path_length = np.asarray(path_length, dtype=float)
        if phi.shape != (self.n,) or path_length.shape != (self.n,):
            raise ValueError(f'expected {self.n} angles and path lengths, got '
                             f'{phi.shape} and {path_length.shape}')
        if not (np.isfinite(phi).all() and np.isfinite(path_length).all()):
            raise ValueError('angles and path lengths must be finite')
        p = self.params
        posterior = likelihood(phi, path_length, p) * predict(self.belief, p.delta) * \
            click_terms(self.n, self.clicked, self.t_click, t, p)
        total = posterior.sum()
        if not total > 0:
            # Every term underflowed: keep the prediction rather than divide by zero.
            posterior, total = predict(self.belief, p.delta), 1.0
        posterior = np.maximum(posterior / total, p.floor)
        self.belief = posterior / posterior.sum()
        self.updates += 1
        return self.belief.copy()
