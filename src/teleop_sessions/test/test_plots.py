"""Belief plots a person can read: every goal its own colour, however many there are."""
import numpy as np
import pytest

from teleop_sessions.evaluation import IntentRun
from teleop_sessions.metrics import segments
from teleop_sessions.plots import belief_plot, goal_colours


@pytest.mark.parametrize('n', [1, 3, 10, 11, 20, 21, 40])
def test_every_goal_gets_a_colour_of_its_own(n):
    colours = goal_colours(n)
    assert len(colours) == n
    assert len({tuple(np.round(c[:3], 3)) for c in colours}) == n


def test_a_plot_of_many_goals_is_written(tmp_path):
    n, times = 25, np.arange(0.0, 60.0, 0.25)
    beliefs = np.full((len(times), n), 1.0 / n)
    estimates = (times // 10).astype(int)
    run = IntentRun(tuple(f'G{k}' for k in range(n)), times, beliefs, estimates)
    path = tmp_path / 'belief.png'
    belief_plot(str(path), run, segments([(0.0, 3), (30.0, 24)], 60.0), 'many', [30.5])
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n'
