"""Expert planner and navigator helpers on known maps."""
import math

import numpy as np
import pytest

from teleop_common.distance_field import DistanceFields, FieldConfig, PlanningGrid
from mi_control.planning import ExpertPlanner, look_ahead, PursuitParams, safe_speed, \
    turn_clear
from teleop_common.grid_paths import lookahead_point
from teleop_common.map_io import OccupancyMap

RES = 0.1
CFG = FieldConfig(robot_radius=0.35, resolution=0.0)


def corridor():
    """A 20 m x 3 m corridor along x, walled, with a wall stub half way on one side."""
    data = np.zeros((30, 200), dtype=np.int8)
    data[0, :] = data[-1, :] = 100
    data[:, 0] = data[:, -1] = 100
    return data


def planner(data, goals=((18.0, 1.5), (8.0, 2.0))):
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    expert = ExpertPlanner()
    expert.add_fields(DistanceFields.build(grid, np.array(goals), CFG, PlanningGrid(grid, CFG)))
    return expert, grid


def test_full_speed_facing_the_goal_on_a_straight_corridor():
    expert, _ = planner(corridor())
    plan = expert.plan(2.0, 1.5, 0.0, 18.0, 1.5)
    assert plan.linear == pytest.approx(0.4, abs=0.01)
    assert abs(plan.angular) < 0.1      # the path runs along cell centres 5 cm off
    assert plan.distance == pytest.approx(16.0, rel=0.02)


def test_slower_with_a_large_heading_error_and_zero_at_the_goal():
    expert, _ = planner(corridor())
    facing = expert.plan(2.0, 1.5, 0.0, 18.0, 1.5).linear
    askew = expert.plan(2.0, 1.5, math.radians(60), 18.0, 1.5)
    assert askew.linear < 0.6 * facing and askew.angular < -0.5
    backwards = expert.plan(2.0, 1.5, math.pi, 18.0, 1.5)
    assert backwards.linear == 0.0 and abs(backwards.angular) == pytest.approx(1.0)
    near = expert.plan(17.5, 1.5, 0.0, 18.0, 1.5)
    assert near.linear < 0.4 * facing
    at = expert.plan(17.9, 1.5, 0.0, 18.0, 1.5)
    assert at.linear == 0.0 and at.angular == 0.0


def test_path_goes_around_a_wall_and_never_through_blocked_cells():
    data = np.zeros((100, 100), dtype=np.int8)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = 100
    data[0:70, 49:51] = 100                      # wall x in [4.9, 5.1], y < 7
    expert, grid = planner(data)
    path, distance = expert.path(2.0, 2.0, 8.0, 2.0)
    assert distance > 11.0
    assert max(y for _, y in path) > 7.0          # over the top of the wall
    planning = expert.planning
    for x, y in path[:-1]:
        assert planning.free[planning.cell(x, y)], (x, y)
    # Clearance from the occupied cells is at least the robot radius everywhere.
    occupied = np.argwhere(data == 100)
    centres = np.column_stack([(occupied[:, 1] + 0.5) * RES, (occupied[:, 0] + 0.5) * RES])
    for x, y in path[:-1]:
        assert np.min(np.hypot(centres[:, 0] - x, centres[:, 1] - y)) > 0.35


def room():
    data = np.zeros((100, 100), dtype=np.int8)
    data[0, :] = data[-1, :] = data[:, 0] = data[:, -1] = 100
    return data


@pytest.mark.parametrize('degrees', [0, 10, 22.5, 35, 45])
def test_in_open_space_the_path_is_the_straight_line_at_any_angle(degrees):
    start = (2.0, 1.5)
    goal = (start[0] + 7 * math.sin(math.radians(degrees)),
            start[1] + 7 * math.cos(math.radians(degrees)))
    expert, _ = planner(room(), (goal,))
    path, distance = expert.path(*start, *goal)
    # Off the line by at most a cell's half diagonal (the path starts at the cell centre).
    ux, uy = (goal[0] - start[0]) / 7, (goal[1] - start[1]) / 7
    off = [abs((x - start[0]) * uy - (y - start[1]) * ux) for x, y in path]
    assert max(off) < 0.75 * RES, (degrees, max(off))
    length = sum(math.dist(a, b) for a, b in zip(path, path[1:]))
    assert length == pytest.approx(distance, abs=2 * RES)
    # An operator driving straight at the goal at full speed is what the expert suggests.
    yaw = math.atan2(goal[1] - start[1], goal[0] - start[0])
    for u in (0.0, 0.2, 0.4, 0.6):
        x, y = start[0] + u * 7 * ux, start[1] + u * 7 * uy
        assert expert.plan(x, y, yaw, *goal).linear == pytest.approx(0.4, abs=0.005), u


def test_round_a_wall_the_path_is_no_longer_than_the_fields_length():
    data = room()
    data[0:70, 49:51] = 100
    expert, _ = planner(data, ((8.0, 2.0),))
    path, distance = expert.path(2.0, 2.0, 8.0, 2.0)
    length = sum(math.dist(a, b) for a, b in zip(path, path[1:]))
    # Along the 8 neighbouring cells it is about 4 % longer here.
    assert length == pytest.approx(distance, rel=0.01)


def test_unreachable_goal_gives_no_path_and_no_motion():
    data = corridor()
    data[:, 100] = 100                           # the corridor is cut in two
    expert, _ = planner(data)
    plan = expert.plan(2.0, 1.5, 0.0, 18.0, 1.5)
    assert plan.path == [] and plan.linear == 0.0 and math.isinf(plan.distance)


def test_lookahead_point():
    path = [(0, 0), (1, 0), (2, 0), (2, 1)]
    assert lookahead_point(path, 1.5) == (2, 0)
    assert lookahead_point(path, 10.0) == (2, 1)


def test_lookahead_point_checks_each_repeated_point_once():
    checked = []

    def clear(a, b):
        checked.append(b)
        return True
    path = [(0.0, 0.0)] + [(1.0, 1.0)] * 50000 + [(1.0, 2.0)]
    assert lookahead_point(path, 10.0, clear) == (1.0, 2.0)
    assert checked == [(1.0, 1.0), (1.0, 2.0)]
    # A blocked repeat still stops the search at the last point in sight.
    assert lookahead_point([(0.0, 0.0), (1.0, 0.0), (1.0, 0.0), (2.0, 0.0)], 10.0,
                           lambda a, b: b[0] < 2.0) == (1.0, 0.0)


HALF, FRONT, MOUNT = 0.385, 0.495, 0.25      # the Husky's footprint, 5 cm side margin
BEAMS = np.linspace(-3 * math.pi / 4, 3 * math.pi / 4, 360)   # 270 degrees, as /scan
STEP = BEAMS[1] - BEAMS[0]


def ahead(ranges):
    return look_ahead(ranges, BEAMS[0], STEP, MOUNT, HALF, FRONT, 1.5, 10.0)


def beam(angle):
    return int(np.argmin(np.abs(BEAMS - angle)))


def test_look_ahead_sees_what_is_in_the_footprints_way():
    free = ahead(np.full(360, np.inf))
    assert free.clearance == math.inf and free.unknown == 0.0
    ranges = np.full(360, np.inf)
    ranges[beam(0.0)] = 1.25                          # straight ahead of the laser
    assert ahead(ranges).clearance == pytest.approx(1.25 + MOUNT - FRONT, abs=1e-3)
    # Beside the way (0.6 m to the left, 1 m ahead): not in the corridor.
    side = np.full(360, np.inf)
    side[beam(math.atan2(0.6, 0.75))] = math.hypot(0.6, 0.75)
    assert ahead(side).clearance == math.inf
    # Against the body's side: no room at all.
    body = np.full(360, np.inf)
    body[beam(math.atan2(0.3, -0.1))] = math.hypot(0.3, 0.1)
    assert ahead(body).clearance == 0.0
    # Closer than the sensor's minimum reads -inf: an obstacle at the laser.
    close = np.full(360, np.inf)
    close[beam(0.0)] = -np.inf
    assert ahead(close).clearance == 0.0


def test_invalid_beams_are_unknown_not_free():
    blind = ahead(np.full(360, np.nan))
    assert blind.clearance == math.inf and blind.unknown == 1.0
    assert safe_speed(0.4, blind.clearance, 0.25, 0.8, blind.unknown, 0.6) == 0.0
    # Dropping beams outside the corridor (behind the robot's sides) changes nothing.
    sides = np.full(360, np.inf)
    sides[np.abs(BEAMS) > 2.0] = np.nan
    assert ahead(sides).unknown == 0.0
    # Every other beam lost: half the corridor unknown, and autonomy slows accordingly.
    half = np.full(360, np.inf)
    half[::2] = np.nan
    view = ahead(half)
    assert view.unknown == pytest.approx(0.5, abs=0.05)
    assert safe_speed(0.4, view.clearance, 0.25, 0.8, view.unknown, 1.0) == \
        pytest.approx(0.2, abs=0.02)
    assert safe_speed(0.4, view.clearance, 0.25, 0.8, view.unknown, 0.5) == 0.0


def test_safe_speed_slows_toward_an_obstacle():
    assert safe_speed(0.4, 1.0, 0.3, 1.0) == pytest.approx(0.4)
    assert safe_speed(0.4, 0.65, 0.3, 1.0) == pytest.approx(0.2)
    assert safe_speed(0.4, 0.2, 0.3, 1.0) == 0.0
    assert safe_speed(-0.2, 0.0, 0.3, 1.0) == -0.2          # reversing is not limited here
    with pytest.raises(ValueError, match='v_max must be positive'):
        PursuitParams(v_max=0.0)


def test_no_plan_for_a_target_without_a_field():
    expert, _ = planner(corridor(), goals=((18.0, 1.5),))
    assert expert.knows(18.0, 1.5) and not expert.knows(10.0, 1.5)
    assert expert.plan(2.0, 1.5, 0.0, 10.0, 1.5).path == []
    assert expert.plan(2.0, 1.5, 0.0, 18.0, 1.5).path != []


def test_a_turn_is_refused_only_where_a_corner_would_hit_a_return():
    def turn(ranges, angle):
        return turn_clear(ranges, BEAMS[0], STEP, MOUNT, HALF, FRONT, angle)

    free = np.full(360, np.inf)
    assert turn(free, 1.0) and turn(free, -1.0)
    # A box face 0.6 m ahead of base_link (10 cm off the bumper), across the way: half a
    # radian either way sweeps a front corner (0.63 m out) into it; a few degrees do not.
    face = np.full(360, np.inf)
    for i, a in enumerate(BEAMS):
        if abs(a) < 1.2:
            face[i] = (0.6 - MOUNT) / math.cos(a)
    assert not turn(face, 0.5) and not turn(face, -0.5)
    assert turn(face, 0.1) and turn(face, -0.1) and turn(face, 0.0)
    # A return 5 cm off the left side, beside the front half: turning left swings the
    # front of that side into it, turning right swings it away.
    side = np.full(360, np.inf)
    point = (0.3, HALF + 0.05)                        # in base_link
    side[beam(math.atan2(point[1], point[0] - MOUNT))] = math.hypot(point[0] - MOUNT, point[1])
    assert not turn(side, 0.5) and turn(side, -0.5)
    # A return beyond the half-diagonal never blocks a turn.
    far = np.full(360, np.inf)
    far[beam(math.pi / 4)] = 1.5
    assert turn(far, math.pi) and turn(far, -math.pi)
