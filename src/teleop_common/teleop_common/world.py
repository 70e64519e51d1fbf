"""Static world geometry: obstacles, their footprint tests and a raster.

No rclpy and no pybullet here, so scenario validation, rasterisation and tests run
without a physics client.
"""
from dataclasses import dataclass, field
import math

import numpy as np

from .map_io import FREE, OCCUPIED, OccupancyMap, merge_cells


@dataclass(frozen=True)
class Box:
    """An upright box: centre, full size along its own axes, yaw, height."""

    cx: float
    cy: float
    sx: float
    sy: float
    yaw: float = 0.0
    height: float = 1.0
    mapped: bool = True
    kind: str = 'box'

    def contains(self, x, y, margin=0.0):
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = np.asarray(x) - self.cx, np.asarray(y) - self.cy
        u, v = c * dx + s * dy, -s * dx + c * dy
        return (np.abs(u) <= self.sx / 2 + margin) & (np.abs(v) <= self.sy / 2 + margin)

    def corners(self):
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        hx, hy = self.sx / 2, self.sy / 2
        return [(self.cx + c * u - s * v, self.cy + s * u + c * v)
                for u, v in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]

    def bbox(self):
        pts = np.array(self.corners())
        return (*pts.min(axis=0), *pts.max(axis=0))


@dataclass(frozen=True)
class Cylinder:
    """An upright cylinder."""

    cx: float
    cy: float
    radius: float
    height: float = 1.0
    mapped: bool = True
    kind: str = 'cylinder'

    def contains(self, x, y, margin=0.0):
        return np.hypot(np.asarray(x) - self.cx, np.asarray(y) - self.cy) \
            <= self.radius + margin

    def bbox(self):
        return (self.cx - self.radius, self.cy - self.radius,
                self.cx + self.radius, self.cy + self.radius)


def wall_box(x0, y0, x1, y1, thickness, height, mapped=True):
    """A wall segment as a box; it overruns its end points by half the thickness."""
    length = math.hypot(x1 - x0, y1 - y0)
    return Box((x0 + x1) / 2, (y0 + y1) / 2, length + thickness, thickness,
               math.atan2(y1 - y0, x1 - x0), height, mapped, 'wall')


@dataclass
class World:
    """Everything static: obstacles, the area they live in, and an optional map file."""

    bounds: tuple
    obstacles: list = field(default_factory=list)
    known_map: OccupancyMap = None
    map_height: float = 1.0

    def __post_init__(self):
        xmin, ymin, xmax, ymax = self.bounds
        if not (xmax > xmin and ymax > ymin):
            raise ValueError(f'world bounds must have xmax > xmin and ymax > ymin, got '
                             f'{self.bounds}')

    def blocked(self, x, y, margin=0.0):
        """True where a point is inside an obstacle or an occupied cell of the map."""
        hit = np.zeros(np.shape(x), dtype=bool)
        for obstacle in self.obstacles:
            hit |= obstacle.contains(x, y, margin)
        if self.known_map is not None:
            hit |= self.known_map.is_occupied(x, y)
        return hit if np.ndim(hit) else bool(hit)

    def map_boxes(self):
        """The map file's occupied cells merged into boxes (empty without a map)."""
        if self.known_map is None:
            return []
        grid = self.known_map
        res = grid.resolution
        boxes = []
        for row0, col0, row1, col1 in merge_cells(grid.data == OCCUPIED):
            boxes.append(Box(grid.origin_x + (col0 + col1) / 2 * res,
                             grid.origin_y + (row0 + row1) / 2 * res,
                             (col1 - col0) * res, (row1 - row0) * res, 0.0,
                             self.map_height, True, 'map'))
        return boxes

    def solid_boxes(self):
        """All box-shaped geometry, scenario obstacles and merged map cells alike."""
        return [o for o in self.obstacles if isinstance(o, Box)] + self.map_boxes()

    def cylinders(self):
        return [o for o in self.obstacles if isinstance(o, Cylinder)]

    def rasterise(self, resolution):
        """The known map: the map file when there is one, else the mapped obstacles."""
        if self.known_map is not None:
            return self.known_map
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f'raster resolution must be positive, got {resolution}')
        xmin, ymin, xmax, ymax = self.bounds
        width = int(math.ceil((xmax - xmin) / resolution - 1e-9))
        height = int(math.ceil((ymax - ymin) / resolution - 1e-9))
        grid = OccupancyMap(np.full((height, width), FREE, dtype=np.int8), resolution, xmin,
                            ymin)
        _stamp(grid, [o for o in self.obstacles if o.mapped])
        return grid

    def as_seen(self, grid):
        """A copy of ``grid`` (the known map) with the obstacles the map leaves out marked
        occupied: the world as a person watching the camera knows it."""
        seen = OccupancyMap(grid.data.copy(), grid.resolution, grid.origin_x, grid.origin_y)
        _stamp(seen, [o for o in self.obstacles if not o.mapped])
        return seen


def _stamp(grid, obstacles):
    """Mark the cells of ``grid`` that ``obstacles`` cover occupied (in place)."""
    data, resolution = grid.data, grid.resolution
    height, width = data.shape
    for obstacle in obstacles:
        bx0, by0, bx1, by1 = obstacle.bbox()
        r0, c0 = grid.world_to_cell(bx0, by0)
        r1, c1 = grid.world_to_cell(bx1, by1)
        r0, c0 = max(int(r0), 0), max(int(c0), 0)
        r1, c1 = min(int(r1) + 1, height), min(int(c1) + 1, width)
        if r0 >= r1 or c0 >= c1:
            continue
        rows, cols = np.mgrid[r0:r1, c0:c1]
        x, y = grid.cell_center(rows, cols)
        # A cell is occupied when the obstacle covers its centre or, for obstacles thinner
        # than a cell, when it passes within half a cell of the centre.
        inside = obstacle.contains(x, y, 0.0)
        if min(getattr(obstacle, 'sx', 1e9), getattr(obstacle, 'sy', 1e9)) < resolution:
            inside |= obstacle.contains(x, y, resolution / 2)
        data[r0:r1, c0:c1][inside] = OCCUPIED
