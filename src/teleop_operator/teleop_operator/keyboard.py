"""Key bindings of the keyboard teleop: what each key does. No rclpy, no terminal here."""
from dataclasses import dataclass

HELP = """\
Keyboard teleop - drive the robot from this terminal
  w / Up      forward          s / Down   backward
  a / Left    turn left        d / Right  turn right
  space       stop             + / -      faster / slower (x1.2)
  1 .. 9      click goal 1..9 (tell the robot where you are going)
  t           request teleoperation (LOA 1)
  g           request autonomy (LOA 2)
  x           request stop (LOA 0)
  h           this help        Q          quit
A drive key holds for a moment; keep it pressed (key repeat) to keep driving.
"""

ARROWS = {'\x1b[A': 'w', '\x1b[B': 's', '\x1b[C': 'd', '\x1b[D': 'a'}
MOTIONS = {'w': (1, 0), 's': (-1, 0), 'a': (0, 1), 'd': (0, -1)}
LOA_KEYS = {'t': 1, 'g': 2, 'x': 0}


@dataclass(frozen=True)
class KeyAction:
    """What a key asks for: kind is drive, stop, speed, click, loa, help, quit or none."""

    kind: str
    linear: float = 0.0
    angular: float = 0.0
    goal: int = -1
    loa: int = -1


class KeyMap:
    """Turns keys into actions; keeps the current speed scale."""

    def __init__(self, linear=0.4, angular=0.8, max_linear=1.0, max_angular=2.0):
        self.linear = linear
        self.angular = angular
        self.max_linear = max_linear
        self.max_angular = max_angular

    def action(self, key):
        key = ARROWS.get(key, key)
        if key in MOTIONS:
            forward, turn = MOTIONS[key]
            return KeyAction('drive', forward * self.linear, turn * self.angular)
        if key == ' ':
            return KeyAction('stop')
        if key in ('+', '='):
            self._scale(1.2)
            return KeyAction('speed', self.linear, self.angular)
        if key in ('-', '_'):
            self._scale(1 / 1.2)
            return KeyAction('speed', self.linear, self.angular)
        if len(key) == 1 and key in '123456789':
            return KeyAction('click', goal=int(key) - 1)
        if key in LOA_KEYS:
            return KeyAction('loa', loa=LOA_KEYS[key])
        if key in ('h', '?'):
            return KeyAction('help')
        if key in ('Q', '\x03'):
            return KeyAction('quit')
        return KeyAction('none')

    def _scale(self, factor):
        self.linear = min(self.max_linear, max(0.05, self.linear * factor))
        self.angular = min(self.max_angular, max(0.1, self.angular * factor))


def split_keys(text):
    """Split terminal input into keys (arrow escape sequences count as one key)."""
    keys, i = [], 0
    while i < len(text):
        if text.startswith('\x1b[', i) and i + 2 < len(text):
            keys.append(text[i:i + 3])
            i += 3
        else:
            keys.append(text[i])
            i += 1
    return keys
