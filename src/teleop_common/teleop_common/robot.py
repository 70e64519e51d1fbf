"""The robot's geometry (footprint, planning radius), read once from config/robot.yaml.

Every planner takes its obstacle inflation from here, so that the intent filter, the
expert planner, the simulated operator and the offline evaluator plan on the same grid
(and share the cached distance fields). No rclpy here.
"""
from dataclasses import dataclass
import functools
import math

from .paths import resolve_config_path
from .yaml_io import read_yaml

ROBOT_FILE = 'config/robot.yaml'


class RobotError(ValueError):
    """A robot description that cannot be used."""


@dataclass(frozen=True)
class RobotGeometry:
    """Footprint (m, a rectangle centred on base_link) and planning inflation (m)."""

    length: float
    width: float
    planning_radius: float

    def __post_init__(self):
        for name in ('length', 'width', 'planning_radius'):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                    not math.isfinite(value) or value <= 0:
                raise RobotError(f'robot.{name}: expected a positive number (m), got '
                                 f'{value!r}')

    @property
    def inscribed_radius(self):
        return min(self.length, self.width) / 2

    @property
    def circumscribed_radius(self):
        return math.hypot(self.length, self.width) / 2


def load_robot(path=ROBOT_FILE):
    """The geometry in ``path`` (a robot YAML); raises :class:`RobotError` naming the
    file and the field when it is missing or wrong."""
    resolved = resolve_config_path(path)
    raw = read_yaml(resolved, 'robot file', RobotError)
    section = raw.get('robot') if isinstance(raw, dict) else None
    fields = ('length', 'width', 'planning_radius')
    if not isinstance(section, dict) or set(section) != set(fields):
        raise RobotError(f'{resolved}: expected robot: {{{", ".join(fields)}}}')
    try:
        return RobotGeometry(**section)
    except RobotError as exc:
        raise RobotError(f'{resolved}: {exc}') from None


@functools.lru_cache(maxsize=1)
def robot():
    """The installed (or checked-out) robot description, read once per process."""
    return load_robot()
