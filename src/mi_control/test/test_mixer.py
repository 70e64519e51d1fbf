"""Control mixer: LOA transitions, zero on change, deadman, dropped commands."""
import pytest

from teleop_common.contract import LOA
from mi_control.mixer import ControlMixer, ZERO


def test_each_loa_forwards_only_its_source():
    mix = ControlMixer(loa=LOA.TELEOP)
    assert mix.command('teleop', 0.3, 0.1, 0.0) == (0.3, 0.1)
    assert mix.command('nav', 0.2, 0.0, 0.0) is None
    assert mix.set_loa(LOA.AUTONOMY) == ZERO
    assert mix.command('teleop', 0.3, 0.1, 0.1) is None
    assert mix.command('nav', 0.2, 0.0, 0.1) == (0.2, 0.0)
    assert mix.set_loa(LOA.STOP) == ZERO
    assert mix.command('nav', 0.2, 0.0, 0.2) is None and mix.command('teleop', 0.2, 0, 0.2) \
        is None
    assert mix.tick(0.2) == ZERO


@pytest.mark.parametrize('start, target', [(a, b) for a in LOA for b in LOA if a != b])
def test_every_transition_sends_one_zero(start, target):
    mix = ControlMixer(loa=start)
    assert mix.set_loa(target) == ZERO
    assert mix.loa == target
    assert mix.set_loa(target) is None          # no change, no zero
    assert mix.changes == 1


def test_toggle_between_teleop_and_autonomy_not_from_stop():
    mix = ControlMixer(loa=LOA.TELEOP)
    assert mix.toggle() == ZERO and mix.loa == LOA.AUTONOMY
    assert mix.toggle() == ZERO and mix.loa == LOA.TELEOP
    mix.set_loa(LOA.STOP)
    assert mix.toggle() is None and mix.loa == LOA.STOP


def test_deadman_zero_after_half_a_second_of_silence():
    mix = ControlMixer(loa=LOA.TELEOP)
    assert mix.tick(0.0) == ZERO                 # nothing heard yet
    mix.command('teleop', 0.3, 0.0, 1.0)
    assert mix.tick(1.4) is None
    assert mix.tick(1.51) == ZERO
    mix.command('nav', 0.3, 0.0, 2.0)            # the inactive source does not count
    assert mix.tick(2.1) == ZERO


def test_bad_commands_dropped_and_counted():
    mix = ControlMixer(loa=LOA.TELEOP, max_linear=1.0, max_angular=2.0)
    assert mix.command('teleop', float('nan'), 0.0, 0.0) is None
    assert mix.command('teleop', 0.0, float('inf'), 0.0) is None
    assert mix.command('teleop', 1.5, 0.0, 0.0) is None
    assert mix.command('nav', 0.0, -2.5, 0.0) is None
    assert mix.dropped == {'teleop_non_finite': 2, 'teleop_out_of_limit': 1,
                           'nav_out_of_limit': 1}
    assert mix.tick(0.1) == ZERO                 # dropped commands do not feed the deadman


def test_a_clock_jumping_back_does_not_disable_the_deadman():
    mix = ControlMixer(loa=LOA.TELEOP)
    mix.command('teleop', 0.3, 0.0, 100.0)
    assert mix.tick(100.2) is None
    assert mix.tick(3.0) == ZERO                 # time went back: the last command is stale
    assert mix.command('teleop', 0.3, 0.0, 3.1) == (0.3, 0.0)
    assert mix.tick(3.3) is None                 # and the new timeline works as before
    assert mix.tick(3.7) == ZERO
