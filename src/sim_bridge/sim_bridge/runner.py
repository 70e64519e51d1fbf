"""One simulation run: physics, sensor schedules, degradation and the camera pipeline.

No rclpy here: :meth:`SimRunner.step` returns what is due for publication as plain
records; the node converts them to messages and paces the loop against the wall clock.
Everything a run produces is a function of the scenario, the configuration, the seed and
the commands given at each step.
"""
from collections import deque
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from .camera import CameraConfig, CameraRenderer
from .degradation import Degradation
from .kinematics import SkidSteerLimits
from .sim_core import HuskySim, LaserConfig, OBJECT_RGBA, static_meshes, STRUCTURE_RGBA

_LASER_STREAM, _CAMERA_STREAM = 1, 2


@dataclass(frozen=True)
class RunnerConfig:
    physics_rate: float = 100.0
    clock_rate: float = 100.0
    scan_rate: float = 10.0
    pose_rate: float = 20.0
    odom_rate: float = 50.0
    camera_rate: float = 10.0
    camera_enabled: bool = True
    contact_release: float = 0.25
    laser: LaserConfig = field(default_factory=LaserConfig)
    camera: CameraConfig = field(default_factory=CameraConfig)
    limits: SkidSteerLimits = field(default_factory=SkidSteerLimits)

    def __post_init__(self):
        for name in ('clock_rate', 'scan_rate', 'pose_rate', 'odom_rate', 'camera_rate'):
            rate = getattr(self, name)
            if not 0 < rate <= self.physics_rate:
                raise ValueError(f'{name} must be in (0, physics_rate={self.physics_rate}], '
                                 f'got {rate}')


class Scan(NamedTuple):
    stamp: float
    ranges: np.ndarray


class Pose(NamedTuple):
    stamp: float
    x: float
    y: float
    yaw: float


class Odom(NamedTuple):
    stamp: float
    x: float
    y: float
    yaw: float
    linear: float
    angular: float


class Frame(NamedTuple):
    stamp: float
    index: int
    rgb: np.ndarray


class Clock(NamedTuple):
    stamp: float


class Collisions(NamedTuple):
    stamp: float
    count: int


class _Schedule:
    """Fires every ``period`` seconds of simulated time, first at ``start``."""

    def __init__(self, rate, start):
        self.period = 1.0 / rate
        self.next = start

    def due(self, now, tolerance):
        if now + tolerance < self.next:
            return False
        while self.next <= now + tolerance:
            self.next += self.period
        return True


class SimRunner:
    """Steps the simulation and reports, per step, the outputs that fell due."""

    def __init__(self, scenario, config=None, seed=0, gui=False):
        self.config = config or RunnerConfig()
        cfg = self.config
        self.scenario = scenario
        self.seed = int(seed)
        self.sim = HuskySim(scenario.world, scenario.start, cfg.physics_rate, cfg.limits,
                            cfg.laser, cfg.contact_release, gui)
        self.degradation = Degradation(scenario.degradation)
        self._laser_rng = np.random.default_rng([self.seed, _LASER_STREAM])
        self._schedules = {name: _Schedule(getattr(cfg, name + '_rate'), self.sim.dt)
                           for name in ('clock', 'scan', 'pose', 'odom', 'camera')}
        self._collisions_sent = None
        self._frame_index = 0
        self._captured = {}
        self._delayed = deque()
        self.camera = None
        if cfg.camera_enabled:
            meshes = list(zip(static_meshes(scenario.world), (STRUCTURE_RGBA, OBJECT_RGBA)))
            self.camera = CameraRenderer(meshes, cfg.camera)

    @property
    def time(self):
        return self.sim.time

    def command(self, linear, angular):
        self.sim.command(linear, angular)

    def step(self):
        """Advance one physics step; return the list of outputs due now."""
        self.sim.step()
        now = self.sim.time
        tol = 0.5 * self.sim.dt
        x, y, yaw = self.sim.pose()
        out = []
        if self._schedules['clock'].due(now, tol):
            out.append(Clock(now))
        if self._schedules['odom'].due(now, tol):
            out.append(Odom(now, x, y, yaw, *self.sim.twist()))
        if self._schedules['pose'].due(now, tol):
            out.append(Pose(now, x, y, yaw))
        if self._schedules['scan'].due(now, tol):
            lc = self.config.laser
            ranges = self.degradation.laser(self.sim.scan(), now, x, y, self._laser_rng,
                                            lc.range_min, lc.range_max)
            out.append(Scan(now, ranges))
        if self.sim.collisions != self._collisions_sent:
            self._collisions_sent = self.sim.collisions
            out.append(Collisions(now, self.sim.collisions))
        if self.camera is not None:
            out.extend(self._camera_step(now, x, y, yaw))
        return out

    def _camera_step(self, now, x, y, yaw):
        due = self._schedules['camera'].due(now, 0.5 * self.sim.dt)
        # Collect the frame in flight; wait for it only when the next one is due.
        result = self.camera.poll(30.0 if due else 0.0)
        if result is not None:
            index, rgb = result
            stamp, cx, cy = self._captured.pop(index)
            release = stamp + self.degradation.camera_delay(stamp, cx, cy)
            self._delayed.append((release, stamp, index, rgb, cx, cy))
        if due:
            self._captured[self._frame_index] = (now, x, y)
            self.camera.request(self._frame_index, x, y, yaw)
            self._frame_index += 1
        frames = []
        while self._delayed and self._delayed[0][0] <= now + 1e-9:
            _, stamp, index, rgb, cx, cy = self._delayed.popleft()
            rng = np.random.default_rng([self.seed, _CAMERA_STREAM, index])
            frames.append(Frame(stamp, index,
                                self.degradation.camera_noise(rgb, stamp, cx, cy, rng)))
        return frames

    def close(self):
        if self.camera is not None:
            self.camera.close()
            self.camera = None
        self.sim.close()
