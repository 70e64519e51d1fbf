"""The task's own time: it goes on across a clock jump backwards."""
import math

import pytest

from teleop_common.timeline import Timeline


def test_follows_the_clock_and_carries_on_across_a_jump_back():
    line = Timeline()
    assert [line(t) for t in (0.5, 1.0, 60.0)] == [0.5, 1.0, 60.0]
    assert line.jumps == 0
    assert line(0.1) == 60.0            # a restarted simulator: no time passed
    assert line(2.1) == 62.0 and line.jumps == 1
    assert line(2.1) == 62.0            # the same reading again is not a jump
    assert line(1.0) == 62.0 and line.jumps == 2


def test_a_restarted_node_carries_on_from_the_saved_state():
    line = Timeline()
    line(50.0)
    line(0.0)                           # the clock went back: 50 s ahead of it now
    again = Timeline.from_state(line.state())
    assert again(20.0) == 70.0          # same clock since: the offset holds
    earlier = Timeline.from_state({'offset': 0.0, 'last': 50.0})
    assert earlier(8.0) == 50.0         # the clock went back while the node was down


@pytest.mark.parametrize('state', [None, {}, {'offset': 1.0}, {'offset': -1.0, 'last': 0.0},
                                   {'offset': 0.0, 'last': math.nan},
                                   {'offset': 'a', 'last': 0.0}])
def test_a_bad_state_is_refused(state):
    with pytest.raises(ValueError, match='Timeline'):
        Timeline.from_state(state)


def test_a_reading_that_is_not_a_finite_number_is_refused():
    line = Timeline()
    for bad in (math.nan, math.inf, None, '1'):
        with pytest.raises(ValueError, match='finite number'):
            line(bad)
    assert line.last is None
