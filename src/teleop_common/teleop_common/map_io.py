"""Occupancy grids: ROS map YAML loading (map_server convention) and cell merging.

No rclpy here: the simulator, the intent filter and the offline evaluator share these.
"""
from dataclasses import dataclass
import math
import os

import cv2
import numpy as np

from .yaml_io import read_yaml

OCCUPIED = 100
FREE = 0
UNKNOWN = -1

_MAP_KEYS = {'image', 'resolution', 'origin', 'negate', 'occupied_thresh', 'free_thresh',
             'mode'}


class MapError(ValueError):
    """A map file that cannot be used; the message names the file and the field."""


@dataclass
class OccupancyMap:
    """A 2-D occupancy grid in the ROS convention.

    ``data[row, col]`` holds -1 (unknown), 0 (free) or 100 (occupied); row 0 is the cell
    row at the origin (lowest y), as in ``nav_msgs/OccupancyGrid``.
    """

    data: np.ndarray
    resolution: float
    origin_x: float
    origin_y: float

    def __post_init__(self):
        data = np.asarray(self.data)
        if data.ndim != 2 or data.size == 0:
            raise ValueError(f'occupancy data must be a non-empty 2-D array, got shape '
                             f'{data.shape}')
        if not (math.isfinite(self.resolution) and self.resolution > 0):
            raise ValueError(f'resolution must be a positive number, got {self.resolution}')
        if not (math.isfinite(self.origin_x) and math.isfinite(self.origin_y)):
            raise ValueError('origin must be finite')
        self.data = data.astype(np.int8, copy=False)

    @property
    def height(self):
        return self.data.shape[0]

    @property
    def width(self):
        return self.data.shape[1]

    @property
    def extent(self):
        """(xmin, ymin, xmax, ymax) of the grid in metres."""
        return (self.origin_x, self.origin_y,
                self.origin_x + self.width * self.resolution,
                self.origin_y + self.height * self.resolution)

    def world_to_cell(self, x, y):
        """Return (row, col) of the cell holding the point; may be outside the grid."""
        col = np.floor((np.asarray(x) - self.origin_x) / self.resolution).astype(int)
        row = np.floor((np.asarray(y) - self.origin_y) / self.resolution).astype(int)
        return row, col

    def cell_center(self, row, col):
        """Return (x, y) of a cell centre."""
        return (self.origin_x + (np.asarray(col) + 0.5) * self.resolution,
                self.origin_y + (np.asarray(row) + 0.5) * self.resolution)

    def inside(self, row, col):
        return (0 <= row) & (row < self.height) & (0 <= col) & (col < self.width)

    def is_occupied(self, x, y):
        """True where the point falls in an occupied cell (points off the grid are not)."""
        return self._cell_is(x, y, OCCUPIED)

    def is_unknown(self, x, y):
        """True where the point falls in an unknown cell (points off the grid are not)."""
        return self._cell_is(x, y, UNKNOWN)

    def _cell_is(self, x, y, value):
        row, col = self.world_to_cell(x, y)
        ok = self.inside(row, col)
        if np.ndim(ok) == 0:
            return bool(ok) and self.data[row, col] == value
        out = np.zeros(np.shape(ok), dtype=bool)
        out[ok] = self.data[row[ok], col[ok]] == value
        return out


def _field(path, raw, key, kind, default=None):
    if key not in raw:
        if default is None:
            raise MapError(f'{path}: missing field {key!r}')
        return default
    value = raw[key]
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not math.isfinite(value):
            raise MapError(f'{path}: {key}: expected a finite number, got {value!r}')
        return float(value)
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise MapError(f'{path}: {key}: expected an integer, got {value!r}')
        return value
    if not isinstance(value, kind):
        raise MapError(f'{path}: {key}: expected {kind.__name__}, got {value!r}')
    return value


def load_map_yaml(path):
    """Load a map_server map YAML and its image into an :class:`OccupancyMap`.

    Supports the ``trinary`` (default), ``scale`` and ``raw`` modes and ``negate``; the
    origin's yaw must be 0. Raises :class:`MapError` naming the file and the field.
    """
    raw = read_yaml(path, 'map file', MapError)
    if not isinstance(raw, dict):
        raise MapError(f'{path}: expected a mapping with image, resolution and origin')
    unknown = sorted(set(raw) - _MAP_KEYS)
    if unknown:
        raise MapError(f'{path}: unknown field(s) {unknown}; expected some of '
                       f'{sorted(_MAP_KEYS)}')
    image = _field(path, raw, 'image', str)
    resolution = _field(path, raw, 'resolution', float)
    if resolution <= 0:
        raise MapError(f'{path}: resolution: expected a positive number, got {resolution}')
    origin = _field(path, raw, 'origin', list)
    if len(origin) != 3 or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                   and math.isfinite(v) for v in origin):
        raise MapError(f'{path}: origin: expected [x, y, yaw] numbers, got {origin!r}')
    if origin[2] != 0:
        raise MapError(f'{path}: origin: a rotated map (yaw {origin[2]}) is not supported; '
                       'expected yaw 0')
    negate = _field(path, raw, 'negate', int, 0)
    occupied_thresh = _field(path, raw, 'occupied_thresh', float, 0.65)
    free_thresh = _field(path, raw, 'free_thresh', float, 0.196)
    if not 0 <= free_thresh <= occupied_thresh <= 1:
        raise MapError(f'{path}: expected 0 <= free_thresh <= occupied_thresh <= 1, got '
                       f'{free_thresh} and {occupied_thresh}')
    mode = _field(path, raw, 'mode', str, 'trinary')
    if mode not in ('trinary', 'scale', 'raw'):
        raise MapError(f'{path}: mode: expected trinary, scale or raw, got {mode!r}')
    image_path = image if os.path.isabs(image) else os.path.join(
        os.path.dirname(os.path.abspath(path)), image)
    pixels = cv2.imread(image_path, cv2.IMREAD_GRAYSCALE)
    if pixels is None:
        raise MapError(f'{path}: image: cannot read image file {image_path}')
    grid = pixels_to_occupancy(pixels, mode, negate, occupied_thresh, free_thresh)
    # Image row 0 is the top of the map; grid row 0 is at the origin.
    return OccupancyMap(np.flipud(grid).copy(), resolution, float(origin[0]),
                        float(origin[1]))


def pixels_to_occupancy(pixels, mode, negate, occupied_thresh, free_thresh):
    """Convert 8-bit grey pixels to occupancy values as map_server does."""
    pixels = pixels.astype(np.float64)
    if mode == 'raw':
        return np.where(pixels > 100, UNKNOWN, pixels).astype(np.int8)
    occ = pixels / 255.0 if negate else (255.0 - pixels) / 255.0
    grid = np.full(pixels.shape, UNKNOWN, dtype=np.int8)
    grid[occ > occupied_thresh] = OCCUPIED
    grid[occ < free_thresh] = FREE
    if mode == 'scale':
        between = (occ >= free_thresh) & (occ <= occupied_thresh)
        scaled = np.rint(99 * (occ - free_thresh) / max(occupied_thresh - free_thresh, 1e-9))
        grid[between] = scaled[between].astype(np.int8)
    return grid


def merge_cells(mask):
    """Cover the true cells of a 2-D boolean mask with few axis-aligned rectangles.

    Runs of consecutive cells in each row are extended downwards while the next row has
    exactly the same run. Returns a list of ``(row0, col0, row1, col1)`` half-open cell
    ranges that cover every true cell exactly once.
    """
    mask = np.asarray(mask, dtype=bool)
    if mask.ndim != 2:
        raise ValueError(f'mask must be 2-D, got shape {mask.shape}')
    rects = []
    open_runs = {}
    padded = np.zeros((mask.shape[0], mask.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    edges = np.diff(padded, axis=1)
    for row in range(mask.shape[0] + 1):
        if row < mask.shape[0]:
            starts = np.flatnonzero(edges[row] == 1)
            ends = np.flatnonzero(edges[row] == -1)
            runs = set(zip(starts.tolist(), ends.tolist()))
        else:
            runs = set()
        for run in list(open_runs):
            if run not in runs:
                rects.append((open_runs.pop(run), run[0], row, run[1]))
        for run in runs:
            open_runs.setdefault(run, row)
    return rects
