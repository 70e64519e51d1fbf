"""A task's own time, which goes on across a clock jump backwards. No rclpy here."""
import math


def _finite(value):
    return isinstance(value, (int, float)) and math.isfinite(value)


def jump_notice(t):
    """What a node that keeps a task on a timeline says when the clock went back to t."""
    return (f'the clock went back to t={t:.1f} s: the task carries on where it was (its '
            'timed legs and pauses keep their length)')


class Timeline:
    """Maps clock readings to a time that never goes back.

    A restarted simulator starts simulated time again from zero. A task timed on the raw
    clock would then stretch a timed leg by the jump and replay its scripted pauses; on a
    timeline the task carries on from where it was (the reading after the jump counts as
    no time passed). ``offset`` is what the timeline is ahead of the clock, ``last`` the
    last clock reading (None before the first).
    """

    def __init__(self, offset=0.0, last=None):
        if not (_finite(offset) and offset >= 0):
            raise ValueError(f'Timeline: offset must be a finite number >= 0, got {offset!r}')
        if last is not None and not _finite(last):
            raise ValueError(f'Timeline: last must be a finite number or None, got {last!r}')
        self.offset = float(offset)
        self.last = None if last is None else float(last)
        self.jumps = 0

    def __call__(self, t):
        """The timeline's time at clock reading ``t`` (s)."""
        if not _finite(t):
            raise ValueError(f'Timeline: the clock reading must be a finite number, got {t!r}')
        if self.last is not None and t < self.last:
            self.offset += self.last - t
            self.jumps += 1
        self.last = float(t)
        return self.last + self.offset

    @property
    def now(self):
        """The timeline's time at the last reading (None before the first)."""
        return None if self.last is None else self.last + self.offset

    def state(self):
        """What :meth:`from_state` needs to carry on (a restarted node)."""
        return {'offset': self.offset, 'last': self.last}

    @classmethod
    def from_state(cls, state):
        """The timeline :meth:`state` described; ``ValueError`` for anything else."""
        if not isinstance(state, dict) or set(state) != {'offset', 'last'}:
            raise ValueError(f'Timeline: expected {{"offset", "last"}}, got {state!r}')
        return cls(state['offset'], state['last'])
