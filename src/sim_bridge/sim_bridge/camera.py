"""The front camera: TinyRenderer frames rendered in a worker process.

Rendering a 320x240 frame costs tens of milliseconds, more than everything else in a
simulation step, so it runs in its own process with its own copy of the static world:
physics and command handling never wait for it unless the next frame is due before the
previous one is done.
"""
from dataclasses import dataclass
import math
import multiprocessing
import signal

import numpy as np


@dataclass(frozen=True)
class CameraConfig:
    """A pinhole camera fixed to base_link, looking forward."""

    width: int = 320
    height: int = 240
    vfov_deg: float = 60.0
    mount_x: float = 0.45
    mount_z: float = 0.65
    near: float = 0.05
    far: float = 30.0

    def __post_init__(self):
        if not (isinstance(self.width, int) and isinstance(self.height, int)
                and self.width > 0 and self.height > 0):
            raise ValueError(f'camera size must be positive integers, got '
                             f'{self.width}x{self.height}')
        if not 0 < self.vfov_deg < 180:
            raise ValueError(f'camera vfov_deg must be in (0, 180), got {self.vfov_deg}')

    def intrinsics(self):
        """(fx, fy, cx, cy) in pixels for square pixels and a centred principal point."""
        fy = (self.height / 2) / math.tan(math.radians(self.vfov_deg) / 2)
        return fy, fy, self.width / 2, self.height / 2


def view_points(cfg, x, y, yaw):
    """Eye and target points of the camera for a robot pose."""
    eye = [x + cfg.mount_x * math.cos(yaw), y + cfg.mount_x * math.sin(yaw), cfg.mount_z]
    target = [eye[0] + math.cos(yaw), eye[1] + math.sin(yaw), cfg.mount_z]
    return eye, target


def _worker(conn, meshes, cfg):
    # The parent handles Ctrl-C and tells the worker to stop by closing the pipe.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # Imported here: the worker is a fresh interpreter (spawn) and only it renders.
    from .bullet import connect, load_urdf, pybullet, pybullet_data
    from .sim_core import add_static_mesh

    client = connect()
    client.setAdditionalSearchPath(pybullet_data.getDataPath())
    load_urdf(client, 'plane.urdf', [0, 0, -0.001])
    for (verts, idx), rgba in meshes:
        add_static_mesh(client, verts, idx, rgba)
    projection = client.computeProjectionMatrixFOV(cfg.vfov_deg, cfg.width / cfg.height,
                                                   cfg.near, cfg.far)
    while True:
        try:
            request = conn.recv()
        except (EOFError, OSError):
            break
        if request is None:
            break
        frame, x, y, yaw = request
        eye, target = view_points(cfg, x, y, yaw)
        view = client.computeViewMatrix(eye, target, [0, 0, 1])
        _, _, rgba, _, _ = client.getCameraImage(
            cfg.width, cfg.height, view, projection, renderer=pybullet.ER_TINY_RENDERER,
            flags=pybullet.ER_NO_SEGMENTATION_MASK)
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(cfg.height, cfg.width, 4)[..., :3]
        conn.send((frame, np.ascontiguousarray(rgb)))
    client.disconnect()


class CameraRenderer:
    """Renders frames asynchronously: :meth:`request` one, collect it with :meth:`poll`."""

    def __init__(self, meshes, cfg):
        ctx = multiprocessing.get_context('spawn')
        self._conn, child = ctx.Pipe()
        self._proc = ctx.Process(target=_worker, args=(child, meshes, cfg), daemon=True,
                                 name='camera_renderer')
        self._proc.start()
        child.close()
        self.cfg = cfg
        self.pending = None

    def request(self, frame, x, y, yaw):
        """Start rendering a frame for a pose; the previous one must have been collected."""
        if self.pending is not None:
            raise RuntimeError(f'frame {self.pending} is still being rendered')
        self._conn.send((frame, float(x), float(y), float(yaw)))
        self.pending = frame

    def poll(self, timeout=0.0):
        """Return (frame, rgb) when the pending frame is ready within timeout, else None."""
        if self.pending is None:
            return None
        if not self._proc.is_alive():
            raise RuntimeError('the camera renderer process died')
        try:
            if not self._conn.poll(timeout):
                return None
            result = self._conn.recv()
        except (EOFError, OSError) as exc:
            raise RuntimeError('the camera renderer process died') from exc
        self.pending = None
        return result

    def close(self):
        try:
            self._conn.send(None)
        except (BrokenPipeError, OSError):
            pass
        self._proc.join(timeout=2.0)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(timeout=2.0)
