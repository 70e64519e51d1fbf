"""The PyBullet world: a Husky driven as a skid-steer base among static obstacles.

No rclpy here; the node owns timing and messages. The robot is moved kinematically (its
body twist is set every physics step from :class:`SkidSteer`) and the physics engine
resolves contacts with the static geometry, so the robot slides along or stops at what
it hits. Gravity is off and the robot is kept planar: there is no ground contact to
model, which keeps the motion exact and repeatable.
"""
from dataclasses import dataclass
import math

import numpy as np

from .bullet import connect, load_urdf, pybullet, pybullet_data
from .kinematics import SkidSteer, SkidSteerLimits
from .meshes import box_mesh, cylinder_mesh, merge_meshes


@dataclass(frozen=True)
class LaserConfig:
    """A planar laser; the mount is given in base_link (x forward, z up)."""

    beams: int = 360
    fov_deg: float = 270.0
    range_min: float = 0.1
    range_max: float = 10.0
    mount_x: float = 0.25
    mount_z: float = 0.45

    def __post_init__(self):
        if not (isinstance(self.beams, int) and self.beams >= 1):
            raise ValueError(f'laser beams must be a positive integer, got {self.beams!r}')
        if not 0 < self.fov_deg <= 360:
            raise ValueError(f'laser fov_deg must be in (0, 360], got {self.fov_deg}')
        if not 0 <= self.range_min < self.range_max:
            raise ValueError(f'laser needs 0 <= range_min < range_max, got '
                             f'{self.range_min} and {self.range_max}')

    @property
    def angle_min(self):
        return -math.radians(self.fov_deg) / 2

    @property
    def angle_max(self):
        return math.radians(self.fov_deg) / 2

    @property
    def angle_increment(self):
        return 0.0 if self.beams == 1 else (self.angle_max - self.angle_min) / (self.beams - 1)

    def angles(self):
        return self.angle_min + self.angle_increment * np.arange(self.beams)


def static_meshes(world):
    """The world's static geometry as two meshes: structure (walls, map) and objects."""
    boxes = world.solid_boxes()
    structure = box_mesh([b for b in boxes if b.kind in ('wall', 'map')])
    objects = merge_meshes(box_mesh([b for b in boxes if b.kind == 'box']),
                           cylinder_mesh(world.cylinders()))
    return structure, objects


def add_static_mesh(client, vertices, indices, rgba=None):
    """Add one static body holding a whole triangle mesh; return its id or None.

    One concave mesh instead of hundreds of boxes: Bullet steps the ERL arena about 30
    times faster that way (boxes each enter the broadphase on their own).
    """
    if len(indices) == 0:
        return None
    verts = np.asarray(vertices, dtype=float).tolist()
    idx = np.asarray(indices, dtype=int).tolist()
    col = client.createCollisionShape(pybullet.GEOM_MESH, vertices=verts, indices=idx,
                                      flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH)
    vis = -1
    if rgba is not None:
        vis = client.createVisualShape(pybullet.GEOM_MESH, vertices=verts, indices=idx,
                                       rgbaColor=rgba)
    return client.createMultiBody(baseMass=0, baseCollisionShapeIndex=col,
                                  baseVisualShapeIndex=vis)


def _wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


STRUCTURE_RGBA = [0.75, 0.72, 0.65, 1.0]
OBJECT_RGBA = [0.85, 0.45, 0.15, 1.0]


class HuskySim:
    """Physics, laser and contacts of one robot in a static world."""

    def __init__(self, world, start, physics_rate=100.0, limits=None, laser=None,
                 contact_release=0.25, gui=False):
        if not physics_rate > 0:
            raise ValueError(f'physics_rate must be positive, got {physics_rate}')
        self.dt = 1.0 / physics_rate
        self.laser = laser or LaserConfig()
        self.contact_release = contact_release
        self.drive = SkidSteer(limits or SkidSteerLimits())
        self.steps = 0
        self.collisions = 0
        self._last_contact_step = None
        self._client = connect(gui)
        c = self._client
        c.setAdditionalSearchPath(pybullet_data.getDataPath())
        c.setGravity(0, 0, 0)
        c.setTimeStep(self.dt)
        c.setPhysicsEngineParameter(deterministicOverlappingPairs=1)
        structure, objects = static_meshes(world)
        self._static = [b for b in (
            add_static_mesh(c, *structure, STRUCTURE_RGBA if gui else None),
            add_static_mesh(c, *objects, OBJECT_RGBA if gui else None)) if b is not None]
        if gui:
            load_urdf(c, 'plane.urdf', [0, 0, -0.001])
        x, y, yaw = start
        self.robot = load_urdf(c, 'husky/husky.urdf', [x, y, 0.0],
                               c.getQuaternionFromEuler([0, 0, yaw]))
        self._pose = (float(x), float(y), float(yaw))
        self._twist = (0.0, 0.0)
        self._beam_angles = self.laser.angles()

    @property
    def time(self):
        """Simulated time in seconds."""
        return self.steps * self.dt

    def pose(self):
        """(x, y, yaw) of base_link in the map frame."""
        return self._pose

    def twist(self):
        """(v, w): the body twist actually achieved over the last step."""
        return self._twist

    def command(self, linear, angular):
        """Set the drive command now; it holds until the deadman expires."""
        self.drive.command(linear, angular, self.time)

    def in_contact(self):
        return self._last_contact_step == self.steps

    def step(self):
        """Advance one physics step."""
        c = self._client
        x, y, yaw = self._pose
        v, w = self.drive.step(self.time, self.dt)
        c.resetBaseVelocity(self.robot, [v * math.cos(yaw), v * math.sin(yaw), 0.0],
                            [0.0, 0.0, w])
        c.stepSimulation()
        self.steps += 1
        pos, orn = c.getBasePositionAndOrientation(self.robot)
        new_yaw = c.getEulerFromQuaternion(orn)[2]
        if abs(pos[2]) > 1e-6 or abs(orn[0]) > 1e-7 or abs(orn[1]) > 1e-7:
            c.resetBasePositionAndOrientation(
                self.robot, [pos[0], pos[1], 0.0], c.getQuaternionFromEuler([0, 0, new_yaw]))
        dx, dy = pos[0] - x, pos[1] - y
        self._twist = ((dx * math.cos(yaw) + dy * math.sin(yaw)) / self.dt,
                       _wrap(new_yaw - yaw) / self.dt)
        self._pose = (pos[0], pos[1], new_yaw)
        self._update_contacts()

    def _update_contacts(self):
        touching = any(self._client.getContactPoints(bodyA=self.robot, bodyB=body)
                       for body in self._static)
        if not touching:
            return
        last = self._last_contact_step
        if last is None or (self.steps - last) * self.dt > self.contact_release:
            self.collisions += 1
        self._last_contact_step = self.steps

    def scan(self):
        """Laser ranges (float32) from the mount: +inf no return, -inf closer than min."""
        x, y, yaw = self._pose
        cfg = self.laser
        mx = x + cfg.mount_x * math.cos(yaw)
        my = y + cfg.mount_x * math.sin(yaw)
        angles = yaw + self._beam_angles
        origin = np.array([mx, my, cfg.mount_z])
        ends = np.column_stack([mx + cfg.range_max * np.cos(angles),
                                my + cfg.range_max * np.sin(angles),
                                np.full(cfg.beams, cfg.mount_z)])
        starts = np.broadcast_to(origin, ends.shape)
        hits = self._client.rayTestBatch(starts.tolist(), ends.tolist())
        fraction = np.array([h[2] if h[0] >= 0 else np.inf for h in hits])
        ranges = (fraction * cfg.range_max).astype(np.float32)
        ranges[ranges < cfg.range_min] = -np.inf
        return ranges

    def close(self):
        try:
            self._client.disconnect()
        except pybullet.error:
            pass
