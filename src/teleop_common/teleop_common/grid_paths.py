"""Paths on a planning grid: steepest descent on a distance field, line of sight, a
look-ahead point along a path. Shared by the expert planner, the navigator and the
simulated operator. No rclpy here.
"""
import math

_NEIGHBOURS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


def visible(planning, a, b):
    """True when the straight segment a-b stays in free cells of the planning grid."""
    steps = max(1, int(math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) /
                                 (0.5 * planning.resolution))))
    for k in range(steps + 1):
        u = k / steps
        if not planning.free[planning.cell(a[0] + u * (b[0] - a[0]),
                                           a[1] + u * (b[1] - a[1]))]:
            return False
    return True


def lookahead_point(path, distance, clear=None):
    """The first path point at least ``distance`` along the path (the last one if none).

    With ``clear(a, b)`` (True when the straight segment a-b is free), stop earlier at the
    last point still in straight line of sight of the path's start, so that steering at
    it never cuts a corner into an obstacle.
    """
    travelled = 0.0
    chosen = path[0]
    for (x0, y0), (x1, y1) in zip(path, path[1:]):
        if (x1, y1) == (x0, y0):
            # A repeated point has been checked already: a path of thousands of copies
            # (a faulty publisher) would otherwise stall the caller's control loop.
            continue
        if clear is not None and not clear(path[0], (x1, y1)):
            return chosen if chosen is not path[0] else (x1, y1)
        chosen = (x1, y1)
        travelled += math.hypot(x1 - x0, y1 - y0)
        if travelled >= distance:
            return chosen
    return path[-1]


def descend(field, planning, x, y, max_steps):
    """Cell centres along the field's steepest descent (8 neighbours) from (x, y)'s free
    cell, at most ``max_steps`` of them, until no neighbour is lower."""
    row, col = planning.snapped_cell(x, y)
    h, w = field.shape
    points = []
    for _ in range(max_steps):
        best, step = field[row, col], None
        for dr, dc in _NEIGHBOURS:
            r, c = row + dr, col + dc
            if 0 <= r < h and 0 <= c < w and field[r, c] < best:
                best, step = field[r, c], (r, c)
        if step is None:
            break
        row, col = step
        points.append(planning.cell_center(row, col))
    return points
