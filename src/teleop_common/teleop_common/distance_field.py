"""Geodesic distance fields: the path length from anywhere in free space to each goal.

Built once per map or goal set, so that an update reads N numbers (4N interpolated)
instead of planning N paths. The occupancy grid is inflated by the robot radius,
coarsened to the planning resolution and cropped to its free space; each goal's field is
a fast-marching solution of the eikonal equation (scikit-fmm), which measures lengths at
any angle, not only along the 8 grid directions (Dijkstra on the grid overestimates
diagonal-ish paths by up to 8%).
No rclpy here.
"""
from dataclasses import dataclass
import math

import cv2
import numpy as np
from scipy import ndimage
import skfmm

from .robot import robot

OCCUPIED_THRESHOLD = 50


@dataclass(frozen=True)
class FieldConfig:
    """How the planning grid is made from an occupancy grid; ``robot_radius`` None takes
    the robot description's planning radius (config/robot.yaml)."""

    robot_radius: float = None
    unknown_blocked: bool = True
    resolution: float = 0.1
    unreachable_length: float = 1000.0

    def __post_init__(self):
        if self.robot_radius is None:
            object.__setattr__(self, 'robot_radius', robot().planning_radius)
        if not (math.isfinite(self.robot_radius) and self.robot_radius >= 0):
            raise ValueError(f'robot_radius must be >= 0, got {self.robot_radius}')
        if not (math.isfinite(self.resolution) and self.resolution >= 0):
            raise ValueError(f'resolution must be >= 0 (0: the map\'s own), got '
                             f'{self.resolution}')
        if not (math.isfinite(self.unreachable_length) and self.unreachable_length > 0):
            raise ValueError(f'unreachable_length must be positive, got '
                             f'{self.unreachable_length}')


def clearance_cells(free):
    """Exact Euclidean distance, in cells, from each cell to the nearest cell that is not
    ``free`` (a huge value where every cell is free).

    OpenCV's exact transform (Felzenszwalb and Huttenlocher) rather than scipy's: it is
    about ten times faster on the 2024 x 2024 ERL arena, which every node and every offline
    evaluation inflates, and where no cell is blocked it says so (scipy's has no zero to
    measure from and returns distances to a corner)."""
    cells = cv2.distanceTransform(np.asarray(free, dtype=np.uint8), cv2.DIST_L2,
                                  cv2.DIST_MASK_PRECISE)
    return cells.astype(np.float64)


class MapUnusable(ValueError):
    """A map with no free space to plan in."""


class PlanningGrid:
    """Free cells of an inflated, coarsened, cropped occupancy grid."""

    def __init__(self, grid, cfg):
        data = np.asarray(grid.data)
        blocked = data >= OCCUPIED_THRESHOLD
        if cfg.unknown_blocked:
            blocked |= data < 0
        if blocked.all():
            raise MapUnusable('the map has no free cell (all occupied or unknown)')
        if cfg.robot_radius > 0:
            blocked = clearance_cells(~blocked) * grid.resolution <= cfg.robot_radius
        factor = max(1, int(round(cfg.resolution / grid.resolution))) if cfg.resolution else 1
        if factor > 1:
            # A coarse cell is blocked when most of its fine cells are: "any" would narrow
            # every passage by up to a coarse cell on each side and close real doors.
            h, w = blocked.shape
            padded = np.ones((-(-h // factor) * factor, -(-w // factor) * factor), dtype=bool)
            padded[:h, :w] = blocked
            blocked = padded.reshape(padded.shape[0] // factor, factor,
                                     padded.shape[1] // factor, factor).mean(axis=(1, 3)) > 0.5
        free = ~blocked
        if not free.any():
            raise MapUnusable(f'no free space is left after inflating by the robot radius '
                              f'{cfg.robot_radius} m')
        rows, cols = np.nonzero(free)
        r0, r1 = max(rows.min() - 1, 0), min(rows.max() + 2, free.shape[0])
        c0, c1 = max(cols.min() - 1, 0), min(cols.max() + 2, free.shape[1])
        self.free = free[r0:r1, c0:c1]
        self.resolution = grid.resolution * factor
        self.origin_x = grid.origin_x + c0 * self.resolution
        self.origin_y = grid.origin_y + r0 * self.resolution
        self.index = np.full(self.free.shape, -1, dtype=np.int32)
        self.index[self.free] = np.arange(int(self.free.sum()), dtype=np.int32)
        # For every cell, the nearest free cell: a robot or goal in an inflated cell snaps.
        _, (near_r, near_c) = ndimage.distance_transform_edt(~self.free, return_indices=True)
        self.snap = self.index[near_r, near_c]
        self._near = (near_r, near_c)
        self._clearance = None
        self._stencil = None
        labels, count = ndimage.label(self.free, structure=np.ones((3, 3)))
        sizes = np.bincount(labels.ravel())[1:]
        self.labels = labels
        self.main_component = int(np.argmax(sizes)) + 1 if count else 0

    @property
    def shape(self):
        return self.free.shape

    @property
    def free_count(self):
        return int(self.free.sum())

    def cell(self, x, y):
        """(row, col) of the cell holding (x, y), clamped to the grid."""
        h, w = self.free.shape
        col = min(max(int(math.floor((x - self.origin_x) / self.resolution)), 0), w - 1)
        row = min(max(int(math.floor((y - self.origin_y) / self.resolution)), 0), h - 1)
        return row, col

    def cell_center(self, row, col):
        return (self.origin_x + (col + 0.5) * self.resolution,
                self.origin_y + (row + 0.5) * self.resolution)

    def snapped_cell(self, x, y):
        """The free cell nearest to (x, y): (row, col)."""
        row, col = self.cell(x, y)
        return int(self._near[0][row, col]), int(self._near[1][row, col])

    def component(self, x, y):
        """Label of the connected free space (x, y) snaps to: two points with the same
        label are joined by a path the robot fits through."""
        return int(self.labels[self.snapped_cell(x, y)])

    def centers(self):
        ys = self.origin_y + (np.arange(self.free.shape[0]) + 0.5) * self.resolution
        xs = self.origin_x + (np.arange(self.free.shape[1]) + 0.5) * self.resolution
        return np.meshgrid(xs, ys)

    def stencil(self):
        """Per free cell, the finite-difference stencil of a field's gradient: the indices
        of the cell and its left, right, lower and upper neighbours (the cell itself for one
        off the grid or blocked), (free cells, 5), and the x and y weights on them, (free
        cells, 2, 5), in half inverse cell sizes: central differences, one-sided beside an
        obstacle, none where both sides are blocked (small integers, so that a large map's
        stencil stays small). Built once."""
        if self._stencil is None:
            h, w = self.free.shape
            rows, cols = np.nonzero(self.free)
            centre = self.index[rows, cols]
            cells = [centre]
            for dr, dc in ((0, -1), (0, 1), (-1, 0), (1, 0)):
                r, c = rows + dr, cols + dc
                ok = (r >= 0) & (r < h) & (c >= 0) & (c < w)
                ok[ok] = self.free[r[ok], c[ok]]
                cells.append(np.where(ok, self.index[np.clip(r, 0, h - 1),
                                                     np.clip(c, 0, w - 1)], centre))
            cells = np.stack(cells, axis=1)
            weights = []
            for low, high in ((1, 2), (3, 4)):
                has_low, has_high = cells[:, low] != centre, cells[:, high] != centre
                wt = np.zeros(cells.shape, dtype=np.int8)
                both, up, down = has_low & has_high, has_high & ~has_low, has_low & ~has_high
                wt[both, high], wt[both, low] = 1, -1
                wt[up, high], wt[up, 0] = 2, -2
                wt[down, 0], wt[down, low] = 2, -2
                weights.append(wt)
            # np.nonzero goes in row-major order, the order the free cells are numbered in.
            self._stencil = (cells, np.stack(weights, axis=1))
        return self._stencil

    def clearance(self):
        """Distance (m) from each cell centre to the nearest blocked cell of this grid."""
        if self._clearance is None:
            self._clearance = ndimage.distance_transform_edt(self.free) * self.resolution
        return self._clearance

    def geodesic(self, x, y, speed=None):
        """Path length from (x, y) to every cell (inf where unreachable), as a 2-D array.

        With ``speed`` (a positive array over the grid) it is the travel time instead:
        slow cells are avoided where a way round exists.
        """
        row, col = self.snapped_cell(x, y)
        sx, sy = self.cell_center(row, col)
        if not self.free[self.cell(x, y)]:
            x, y = sx, sy
        xs, ys = self.centers()
        seed = 1.5 * self.resolution
        phi = np.hypot(xs - x, ys - y) - seed
        masked = np.ma.MaskedArray(phi, ~self.free)
        try:
            if speed is None:
                dist = skfmm.distance(masked, dx=self.resolution, order=2)
                offset = seed
            else:
                dist = skfmm.travel_time(masked, speed, dx=self.resolution, order=2)
                offset = 0.0
        except ValueError as exc:
            if 'zero contour' not in str(exc):
                raise
            # A pocket of free cells joined only at their corners (a speck of a scanned
            # map): no free cell next to the seed lies outside it, so nothing beyond the
            # seed's own cells can be reached.
            near = self.free & (phi <= 0)
            out = np.where(near, np.hypot(xs - x, ys - y), np.inf)
            return out if speed is None else out / np.where(near, speed, 1.0)
        out = np.ma.filled(dist, np.inf) + offset
        out[~self.free] = np.inf
        return out

    def diameter(self):
        """Approximate free-space diameter (m): two sweeps from the main component."""
        rows, cols = np.nonzero(self.labels == self.main_component)
        start = self.cell_center(rows[0], cols[0])
        first = self.geodesic(*start)
        far = np.unravel_index(np.argmax(np.where(np.isfinite(first), first, -1)), first.shape)
        second = self.geodesic(*self.cell_center(*far))
        return float(np.max(second[np.isfinite(second)]))


class DistanceFields:
    """Path lengths from any position to each of N goals, read in O(N).

    ``lookup(x, y)`` returns, for each goal, the geodesic length from the free cell nearest
    to (x, y); a goal that cannot be reached from there reads ``unreachable_length``.
    ``unreachable`` lists goals outside the main free component (enclosed goals).
    """

    def __init__(self, planning, goals, cfg, values, snap_offsets):
        self.planning = planning
        self.goals = np.asarray(goals, dtype=float)
        self.cfg = cfg
        self._values = values
        self.snap_offsets = snap_offsets
        self._blocks = self._reach_blocks(planning, values, cfg.unreachable_length)
        planning.stencil()
        self.unreachable = [i for i, (gx, gy) in enumerate(self.goals)
                            if planning.labels[planning.snapped_cell(gx, gy)]
                            != planning.main_component]

    @staticmethod
    def _reach_blocks(planning, values, unreachable):
        """Per cell, whether the 2 x 2 block of cells from it up and right is free and its
        four cells reach the same goals (the others read ``unreachable`` in all four): there
        the bilinear lookup needs no check per goal and corner."""
        reach = values < unreachable
        # Which goals each cell reaches, as bits (8 goals a byte).
        sets = np.zeros(planning.shape + (-(-reach.shape[1] // 8),), dtype=np.uint8)
        sets[planning.free] = np.packbits(reach, axis=1)
        quad = [(slice(dr, dr - 1 or None), slice(dc, dc - 1 or None))
                for dr in (0, 1) for dc in (0, 1)]
        blocks = np.zeros(planning.shape, dtype=bool)
        blocks[:-1, :-1] = np.logical_and.reduce(
            [planning.free[q] for q in quad]
            + [(sets[q] == sets[quad[0]]).all(axis=-1) for q in quad[1:]])
        return blocks

    @classmethod
    def build(cls, grid, goals, cfg=None, planning=None, progress=None):
        """Build every goal's field on ``grid`` (an OccupancyMap); may take seconds."""
        cfg = cfg or FieldConfig()
        planning = planning or PlanningGrid(grid, cfg)
        goals = np.asarray(goals, dtype=float)
        values = np.empty((planning.free_count, len(goals)), dtype=np.float32)
        offsets = np.zeros(len(goals))
        for i, (gx, gy) in enumerate(goals):
            row, col = planning.snapped_cell(gx, gy)
            sx, sy = planning.cell_center(row, col)
            inside = planning.free[planning.cell(gx, gy)]
            offsets[i] = 0.0 if inside else math.hypot(gx - sx, gy - sy)
            field = planning.geodesic(gx, gy) + offsets[i]
            field[~np.isfinite(field)] = cfg.unreachable_length
            values[:, i] = field[planning.free]
            if progress is not None:
                progress(i + 1, len(goals))
        return cls(planning, goals, cfg, values, offsets)

    @property
    def n(self):
        return len(self.goals)

    @property
    def values(self):
        """Path lengths, (free cells, N) float32, in the planning grid's free-cell order."""
        return self._values

    def lookup(self, x, y, bilinear=False):
        """Path length (m) from (x, y) to every goal, float64 array of shape (N,): the value
        of the free cell nearest to (x, y) or, ``bilinear``, the bilinear interpolation of
        the four cell centres round (x, y) over those of them that are free and reach the
        goal (the nearest free cell's value where none is)."""
        pl = self.planning
        inside = False
        if bilinear:
            fx = (x - pl.origin_x) / pl.resolution - 0.5
            fy = (y - pl.origin_y) / pl.resolution - 0.5
            c0, r0 = math.floor(fx), math.floor(fy)
            h, w = pl.free.shape
            # The planning grid has a blocked rim, so a robot whose four cells are not all
            # on the grid has no free one among them.
            inside = 0 <= r0 < h - 1 and 0 <= c0 < w - 1
        if inside:
            tx, ty = fx - c0, fy - r0
            weights = np.array(((1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty))
            corners = pl.index[r0:r0 + 2, c0:c0 + 2].ravel()
            if self._blocks[r0, c0]:
                values = self._values.take(corners, axis=0).astype(np.float64)
                return np.where(values[0] < self.cfg.unreachable_length,
                                np.dot(weights, values), values[0])
        row, col = pl.cell(x, y)
        cell = self._values[pl.snap[row, col]].astype(np.float64)
        if not inside:
            return cell
        free = corners >= 0
        if not free.any():
            return cell
        values = self._values[corners[free]].astype(np.float64)
        weights = np.where(values < self.cfg.unreachable_length, weights[free][:, None], 0.0)
        total = weights.sum(axis=0)
        reach = total > 0
        cell[reach] = (weights * values).sum(axis=0)[reach] / total[reach]
        return cell

    def bearings(self, x, y):
        """Direction (rad, map frame) of the shortest path to each goal from (x, y): see
        :meth:`observe`."""
        return self.observe(x, y)[1]

    def observe(self, x, y, bilinear=False):
        """Path lengths (as :meth:`lookup`) and directions (rad, map frame) of the shortest
        paths to every goal from (x, y): the descent of each goal's field at the nearest
        free cell (the planning grid's stencil), or the straight line where the field gives
        none (at a goal, or where it cannot be reached). This runs at every filter update:
        one gather of the cell and its four neighbours."""
        pl = self.planning
        row, col = pl.cell(x, y)
        k = pl.snap[row, col]
        cells, weights = pl.stencil()
        values = self._values[cells[k]].astype(np.float64)
        lengths = self.lookup(x, y, bilinear=True) if bilinear else values[0].copy()
        values[values >= self.cfg.unreachable_length] = np.nan
        gx, gy = (weights[k] @ values) * (0.5 / pl.resolution)
        out = np.arctan2(-gy, -gx)
        # A NaN slope (unreachable) compares False too.
        straight = ~(gx * gx + gy * gy > 0.25)
        if straight.any():
            out[straight] = np.arctan2(self.goals[straight, 1] - y,
                                       self.goals[straight, 0] - x)
        return lengths, out

    def field(self, i):
        """Goal i's field as a 2-D array over the planning grid (inf where blocked)."""
        out = np.full(self.planning.shape, np.inf)
        out[self.planning.free] = self._values[:, i]
        out[out >= self.cfg.unreachable_length] = np.inf
        return out


class EuclideanPaths:
    """The straight-line baseline: same interface as :class:`DistanceFields`."""

    def __init__(self, goals):
        self.goals = np.asarray(goals, dtype=float)
        self.unreachable = []

    @property
    def n(self):
        return len(self.goals)

    def lookup(self, x, y, bilinear=False):
        """Straight-line lengths (exact anywhere: ``bilinear`` changes nothing)."""
        return np.hypot(self.goals[:, 0] - x, self.goals[:, 1] - y)

    def bearings(self, x, y):
        """Direction (rad) of the straight line from (x, y) to each goal."""
        return np.arctan2(self.goals[:, 1] - y, self.goals[:, 0] - x)

    def observe(self, x, y, bilinear=False):
        """Straight-line lengths and directions from (x, y) to every goal."""
        return self.lookup(x, y), self.bearings(x, y)
