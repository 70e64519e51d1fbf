"""Paths on a planning grid: descent on a distance field, line of sight, a look-ahead
point along a path. Shared by the expert planner, the navigator and the simulated
operator. No rclpy here.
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


def _lower_neighbour(field, row, col):
    """The lowest of the 8 cells around (row, col) if lower than it, else None."""
    h, w = field.shape
    best, step = field[row, col], None
    for dr, dc in _NEIGHBOURS:
        r, c = row + dr, col + dc
        if 0 <= r < h and 0 <= c < w and field[r, c] < best:
            best, step = field[r, c], (r, c)
    return step


def _slope(field, planning, x, y):
    """The field's gradient at (x, y), per metre: that of its bilinear interpolation
    between the four nearest cell centres, None where one of them is blocked."""
    # Not the planning grid's stencil (the filter's per-cell slope, numbered over free
    # cells, for every goal at once): a path needs the slope between cell centres, or it
    # turns only at cell borders, and of one goal's 2-D field.
    res = planning.resolution
    u = (x - planning.origin_x) / res - 0.5
    v = (y - planning.origin_y) / res - 0.5
    col, row = int(math.floor(u)), int(math.floor(v))
    h, w = field.shape
    if not (0 <= row < h - 1 and 0 <= col < w - 1):
        return None
    f00, f01 = field[row, col], field[row, col + 1]
    f10, f11 = field[row + 1, col], field[row + 1, col + 1]
    if not math.isfinite(f00 + f01 + f10 + f11):
        return None
    fu, fv = u - col, v - row
    return (((1 - fv) * (f01 - f00) + fv * (f11 - f10)) / res,
            ((1 - fu) * (f10 - f00) + fu * (f11 - f01)) / res)


def descend(field, planning, x, y, max_steps):
    """Points one cell size apart along the field's descent from (x, y)'s free cell, at
    most ``max_steps`` of them, until the goal's cell.

    The field's slope gives the way at any angle: straight at the goal in open space, and
    round an obstacle at the robot's clearance. A descent over the 8 neighbouring cells
    alone runs at multiples of 45 degrees (a dog-leg in an open room), and a controller
    steering along it reads an operator driving straight at the goal as off its way.
    Where the slope cannot be read (beside a blocked cell) or leads nowhere lower, the
    step goes to the lowest neighbouring cell instead.
    """
    res = planning.resolution
    row, col = planning.snapped_cell(x, y)
    px, py = planning.cell_center(row, col) if not planning.free[planning.cell(x, y)] \
        else (x, y)
    points, within = [], 0
    while len(points) < max_steps:
        row, col = planning.snapped_cell(px, py)
        here = field[row, col]
        slope = _slope(field, planning, px, py) if here > res else None
        norm = math.hypot(*slope) if slope is not None else 0.0
        # A step of one cell size can stay in its cell (across a corner), at most twice.
        if norm > 0.5 and within < 2:
            nx, ny = px - res * slope[0] / norm, py - res * slope[1] / norm
            cell = planning.cell(nx, ny)
            if planning.free[cell] and field[cell] <= here:
                px, py = nx, ny
                within = within + 1 if cell == (row, col) else 0
                if not within:
                    points.append((px, py))
                continue
        within = 0
        step = _lower_neighbour(field, row, col)
        if step is None:
            break
        px, py = planning.cell_center(*step)
        points.append((px, py))
    return points
