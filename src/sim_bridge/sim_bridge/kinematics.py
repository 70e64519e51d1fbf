"""Skid-steer base: command limits, acceleration limits, wheel-speed limits, deadman."""
from dataclasses import dataclass
import math


@dataclass(frozen=True)
class SkidSteerLimits:
    """Limits of a Husky-class skid-steer base (Clearpath's published figures)."""

    max_linear: float = 1.0        # m/s
    max_angular: float = 2.0       # rad/s
    max_linear_accel: float = 3.0  # m/s^2
    max_angular_accel: float = 6.0  # rad/s^2
    track_width: float = 0.555     # m, wheel centre to wheel centre
    max_wheel_speed: float = 1.5   # m/s at the tread
    deadman: float = 0.5           # s without a command before the base stops

    def __post_init__(self):
        for name in ('max_linear', 'max_angular', 'max_linear_accel', 'max_angular_accel',
                     'track_width', 'max_wheel_speed', 'deadman'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not math.isfinite(value) or value <= 0:
                raise ValueError(f'{name} must be a positive number, got {value!r}')


def _clamp(value, limit):
    return max(-limit, min(limit, value))


def _approach(current, target, max_step):
    return current + _clamp(target - current, max_step)


class SkidSteer:
    """Turns (v, w) commands into the body twist a skid-steer base achieves.

    The command is clamped to the speed limits, then to the wheel-speed limit (scaling
    both tracks so that the turning radius is kept), and the body twist moves toward it
    no faster than the acceleration limits allow. A command older than ``deadman``
    seconds is replaced by zero.
    """

    def __init__(self, limits=None):
        self.limits = limits or SkidSteerLimits()
        self.linear = 0.0
        self.angular = 0.0
        self._command = (0.0, 0.0)
        self._command_time = None

    def command(self, linear, angular, now):
        """Accept a command at time ``now`` (s); refuse non-finite values."""
        for name, value in (('linear', linear), ('angular', angular), ('now', now)):
            if not math.isfinite(value):
                raise ValueError(f'{name} must be finite, got {value}')
        self._command = (float(linear), float(angular))
        self._command_time = float(now)

    def target(self, now):
        """The command in force at ``now`` after speed and wheel limits."""
        if self._command_time is None or now - self._command_time > self.limits.deadman:
            return 0.0, 0.0
        lim = self.limits
        v = _clamp(self._command[0], lim.max_linear)
        w = _clamp(self._command[1], lim.max_angular)
        half = lim.track_width / 2
        fastest = max(abs(v - w * half), abs(v + w * half))
        if fastest > lim.max_wheel_speed:
            scale = lim.max_wheel_speed / fastest
            v, w = v * scale, w * scale
        return v, w

    def deadman_active(self, now):
        return self._command_time is None or now - self._command_time > self.limits.deadman

    def step(self, now, dt):
        """Advance by ``dt`` seconds; return the body twist (v, w) for this step."""
        if not dt > 0:
            raise ValueError(f'dt must be positive, got {dt}')
        v, w = self.target(now)
        self.linear = _approach(self.linear, v, self.limits.max_linear_accel * dt)
        self.angular = _approach(self.angular, w, self.limits.max_angular_accel * dt)
        return self.linear, self.angular
