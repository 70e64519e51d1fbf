"""Control arbitration: which source drives the robot at each level of autonomy.

LOA 0 outputs zero; LOA 1 forwards the operator's command, LOA 2 autonomy's. Every LOA
change first emits one zero command; a source silent for longer than its timeout gives a
zero output (so does a clock that jumped back before its last command: the deadman never
waits for time to catch up); a non-finite or out-of-limit command is dropped and counted.
No rclpy here.
"""
from collections import Counter
from dataclasses import dataclass
import math

from teleop_common.contract import LOA

ZERO = (0.0, 0.0)


@dataclass(frozen=True)
class Source:
    """One command source: its name, the LOA at which it drives, its staleness timeout."""

    name: str
    loa: LOA
    timeout: float = 0.5


SOURCES = (Source('teleop', LOA.TELEOP), Source('nav', LOA.AUTONOMY))


class ControlMixer:
    """Arbitrates between sources; each method returns the command to send, or None."""

    def __init__(self, sources=SOURCES, loa=LOA.TELEOP, max_linear=1.0, max_angular=2.0):
        self.sources = {s.name: s for s in sources}
        by_loa = [s.loa for s in sources]
        if len(set(by_loa)) != len(by_loa) or LOA.STOP in by_loa:
            raise ValueError('each source needs its own LOA other than STOP')
        self.loa = LOA(loa)
        self.max_linear = max_linear
        self.max_angular = max_angular
        self.dropped = Counter()
        self.changes = 0
        self._last = {}          # source name -> time of its last valid command

    def active_source(self):
        return next((s for s in self.sources.values() if s.loa == self.loa), None)

    def set_loa(self, loa):
        """Request an LOA; returns the zero command that marks a change, or None."""
        loa = LOA(loa)
        if loa == self.loa:
            return None
        self.loa = loa
        self.changes += 1
        return ZERO

    def toggle(self):
        """Robot-initiated switch: teleoperation <-> autonomy; ignored at LOA 0."""
        if self.loa == LOA.STOP:
            return None
        return self.set_loa(LOA.AUTONOMY if self.loa == LOA.TELEOP else LOA.TELEOP)

    def command(self, source, linear, angular, now):
        """A command from ``source``; returns it when that source is active, else None."""
        if not (math.isfinite(linear) and math.isfinite(angular)):
            self.dropped[f'{source}_non_finite'] += 1
            return None
        if abs(linear) > self.max_linear or abs(angular) > self.max_angular:
            self.dropped[f'{source}_out_of_limit'] += 1
            return None
        self._last[source] = now
        active = self.active_source()
        if active is None or active.name != source:
            return None
        return (float(linear), float(angular))

    def tick(self, now):
        """Periodic check: zero while the active source is silent (or at LOA 0)."""
        active = self.active_source()
        if active is None:
            return ZERO
        last = self._last.get(active.name)
        if last is None or not 0 <= now - last <= active.timeout:
            return ZERO
        return None
