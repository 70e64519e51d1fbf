"""Refusals counted by reason, each reason's warning throttled on its own."""
import pytest

from teleop_common.drops import Drops, Throttle


class Log:
    def __init__(self):
        self.lines = []

    def warning(self, text):
        self.lines.append(text)


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_a_second_kind_of_fault_is_said_at_once_and_a_repeat_only_after_the_period():
    log, clock = Log(), Clock()
    drops = Drops(log, every=2.0, clock=clock)
    drops.drop('pose', 'bad pose')
    drops.drop('scan', 'bad scan')          # another reason: said although 0 s have passed
    drops.drop('pose', 'bad pose again')    # the same reason within 2 s: counted, not said
    assert drops == {'pose': 2, 'scan': 1}
    assert [line.split(';')[0] for line in log.lines] == ['bad pose', 'bad scan']
    clock.t += 2.0
    drops.drop('pose', 'bad pose later')
    assert log.lines[-1] == "bad pose later; dropped so far: {'pose': 3, 'scan': 1}"


def test_new_says_a_risen_count_once_and_nothing_when_no_count_rose():
    log, clock = Log(), Clock()
    throttle, seen = Throttle(log, 2.0, clock), {}
    counts = {'a': 1, 'b': 1}
    throttle.new(counts, seen, 'both rose')
    throttle.new(counts, seen, 'none rose')
    counts['a'] += 1
    throttle.new(counts, seen, 'a rose within the period')
    counts['c'] = 1
    throttle.new(counts, seen, 'c is new')
    assert log.lines == ['both rose', 'c is new']
    assert seen == counts


@pytest.mark.parametrize('every', [-1.0, float('nan')])
def test_a_bad_period_is_refused(every):
    with pytest.raises(ValueError, match='every'):
        Throttle(Log(), every)
