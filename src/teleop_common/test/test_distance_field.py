"""Distance fields: Euclidean in the open, detours around walls, unreachable goals."""
import math

import numpy as np
import pytest
from scipy import ndimage

from teleop_common import distance_field
from teleop_common.distance_field import clearance_cells, DistanceFields, EuclideanPaths, \
    FieldConfig, MapUnusable, PlanningGrid
from teleop_common.map_io import load_map_yaml, OccupancyMap
from teleop_common.paths import resolve_config_path

RES = 0.1
OPEN = FieldConfig(robot_radius=0.0, resolution=0.0)


def room(width=10.0, height=10.0, res=RES, fill=0):
    return np.full((int(round(height / res)), int(round(width / res))), fill, dtype=np.int8)


def block(data, x0, y0, x1, y1, res=RES, value=100):
    data[int(round(y0 / res)):int(round(y1 / res)), int(round(x0 / res)):int(round(x1 / res))] = \
        value


def test_open_grid_is_euclidean_within_a_cell_diagonal():
    grid = OccupancyMap(room(), RES, 0.0, 0.0)
    goals = [(2.03, 3.07), (9.5, 9.5)]
    fields = DistanceFields.build(grid, goals, OPEN)
    rng = np.random.default_rng(1)
    for x, y in rng.uniform(0.05, 9.95, (300, 2)):
        lengths = fields.lookup(x, y)
        euclid = np.hypot(np.array(goals)[:, 0] - x, np.array(goals)[:, 1] - y)
        assert np.all(np.abs(lengths - euclid) <= RES * math.sqrt(2)), (x, y)
    assert fields.unreachable == []


def test_bilinear_lengths_are_continuous_across_cells_and_exact_at_their_centres():
    grid = OccupancyMap(room(), RES, 0.0, 0.0)
    goals = [(9.0, 9.0), (1.0, 8.0)]
    fields = DistanceFields.build(grid, goals, OPEN)
    # Along a straight line, 1 mm at a time: read at the cell, a length steps by up to a
    # cell's size at a boundary; interpolated, by no more than the 1 mm moved.
    xs = np.arange(2.0, 4.0, 0.001)
    cell = np.array([fields.lookup(x, 2.5) for x in xs])
    smooth = np.array([fields.lookup(x, 2.5, bilinear=True) for x in xs])
    assert np.abs(np.diff(cell, axis=0)).max() > 0.05
    assert np.abs(np.diff(smooth, axis=0)).max() <= 0.0011
    euclid = np.hypot(np.array(goals)[:, 0] - xs[:, None], np.array(goals)[:, 1] - 2.5)
    assert np.abs(smooth - euclid).max() <= 0.02
    centre = grid.origin_x + 30.5 * RES, grid.origin_y + 40.5 * RES
    assert fields.lookup(*centre, bilinear=True) == pytest.approx(fields.lookup(*centre))


def test_bilinear_lengths_beside_a_wall_read_the_free_cells_only():
    data = room()
    block(data, 5.0, 0.0, 5.5, 7.0)
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    fields = DistanceFields.build(grid, [(8.0, 2.0)], OPEN)
    # At the wall's face two of the four cells round the robot are blocked (inf inside
    # the field): the length is read from the free two, a finite detour round the wall.
    beside = fields.lookup(4.99, 2.05, bilinear=True)[0]
    assert math.isfinite(beside)
    assert beside == pytest.approx(fields.lookup(4.95, 2.05)[0])
    assert beside > 9.0
    # Inside the wall (a robot that snapped): the nearest free cell's value.
    assert fields.lookup(5.2, 2.0, bilinear=True) == pytest.approx(fields.lookup(5.2, 2.0))
    # The straight-line model is exact anywhere: bilinear changes nothing.
    straight = EuclideanPaths([(8.0, 2.0)])
    assert straight.lookup(1.234, 5.0, bilinear=True) == straight.lookup(1.234, 5.0)


def test_path_around_a_wall_is_the_detour():
    data = room()
    block(data, 4.9, 0.0, 5.1, 7.0)              # wall x in [4.9, 5.1], y in [0, 7]
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    fields = DistanceFields.build(grid, [(8.0, 2.0)], OPEN)
    detour = math.hypot(2.9, 5.0) + 0.2 + math.hypot(2.9, 5.0)
    assert fields.lookup(2.0, 2.0)[0] == pytest.approx(detour, rel=0.02)
    assert EuclideanPaths([(8.0, 2.0)]).lookup(2.0, 2.0)[0] == pytest.approx(6.0)


def test_inflation_widens_the_detour():
    data = room()
    block(data, 4.9, 0.0, 5.1, 7.0)
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    r = 0.5
    fields = DistanceFields.build(grid, [(8.0, 2.0)], FieldConfig(robot_radius=r, resolution=0))
    # Around the inflated tip: two tangents to a circle of radius r about the wall end.
    plain = DistanceFields.build(grid, [(8.0, 2.0)], OPEN).lookup(2.0, 2.0)[0]
    assert plain + 0.3 < fields.lookup(2.0, 2.0)[0] < plain + 2 * r + 0.4


def test_enclosed_goal_is_unreachable_with_a_large_finite_length():
    data = room()
    block(data, 6.0, 6.0, 9.0, 6.2)
    block(data, 6.0, 8.8, 9.0, 9.0)
    block(data, 6.0, 6.0, 6.2, 9.0)
    block(data, 8.8, 6.0, 9.0, 9.0)
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    cfg = FieldConfig(robot_radius=0.0, resolution=0.0, unreachable_length=500.0)
    fields = DistanceFields.build(grid, [(7.5, 7.5), (2.0, 2.0)], cfg)
    assert fields.unreachable == [0]
    lengths = fields.lookup(1.0, 1.0)
    assert lengths[0] == 500.0 and np.isfinite(lengths).all()
    assert lengths[1] == pytest.approx(math.sqrt(2), abs=0.15)
    # From inside the enclosure the inside goal is near and the outside one unreachable.
    inside = fields.lookup(7.0, 7.0)
    assert inside[0] == pytest.approx(math.hypot(0.5, 0.5), abs=0.15) and inside[1] == 500.0
    # Interpolated, an unreachable goal reads exactly unreachable_length on either side, and
    # at the enclosure's wall too.
    rng = np.random.default_rng(3)
    for x, y in np.vstack([rng.uniform(0.3, 9.7, (300, 2)), [(6.27, 7.3), (8.73, 7.3)]]):
        cell, smooth = fields.lookup(x, y), fields.lookup(x, y, bilinear=True)
        assert list(smooth == 500.0) == list(cell == 500.0) == [True, False] or \
            list(smooth == 500.0) == list(cell == 500.0) == [False, True], (x, y)
        assert np.abs(smooth - cell)[cell < 500.0].max() <= 0.15, (x, y)


def test_a_pocket_joined_only_at_its_corners_is_unreachable_not_an_error():
    data = room(fill=100)
    block(data, 0.0, 0.0, 5.0, 10.0, value=0)                 # the free half
    for k in range(4):                                         # a diagonal speck
        data[50 + k, 70 + k] = 0
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    planning = PlanningGrid(grid, OPEN)
    field = planning.geodesic(7.05, 5.05)
    assert np.isfinite(field).sum() == 2                       # its own cell, the next one
    assert field[50, 70] == pytest.approx(0.0, abs=1e-9) and np.isinf(field[50, 10])
    timed = planning.geodesic(7.05, 5.05, speed=np.full(planning.shape, 0.5))
    assert timed[51, 71] == pytest.approx(2 * math.hypot(RES, RES))
    cfg = FieldConfig(robot_radius=0.0, resolution=0.0, unreachable_length=500.0)
    fields = DistanceFields.build(grid, [(7.05, 5.05), (2.0, 2.0)], cfg)
    assert fields.unreachable == [0] and fields.lookup(1.0, 1.0)[0] == 500.0


def test_clearance_is_the_exact_euclidean_distance_to_a_blocked_cell():
    rng = np.random.default_rng(3)
    for _ in range(200):
        free = rng.random(tuple(rng.integers(1, 90, 2))) > rng.uniform(0.0, 0.3)
        free.flat[rng.integers(free.size)] = False
        assert clearance_cells(free) == pytest.approx(ndimage.distance_transform_edt(free),
                                                      abs=1e-5)
    assert clearance_cells(np.ones((5, 7), dtype=bool)).min() > 1e6    # nothing blocked


def test_inflation_on_the_arena_is_the_same_as_with_scipys_transform(monkeypatch):
    grid = load_map_yaml(resolve_config_path('config/maps/erl_arena.yaml'))
    for radius in (0.3, 0.45):
        cfg = FieldConfig(robot_radius=radius)
        ours = PlanningGrid(grid, cfg)
        with monkeypatch.context() as patch:
            patch.setattr(distance_field, 'clearance_cells', ndimage.distance_transform_edt)
            reference = PlanningGrid(grid, cfg)
        assert (ours.origin_x, ours.origin_y) == (reference.origin_x, reference.origin_y)
        assert np.array_equal(ours.free, reference.free)


def test_a_room_without_walls_is_not_inflated():
    planning = PlanningGrid(OccupancyMap(room(4.0, 3.0), RES, 0.0, 0.0),
                            FieldConfig(robot_radius=0.5, resolution=0.0))
    assert planning.free.shape == (30, 40) and planning.free.all()


def test_robot_in_an_inflated_cell_snaps_to_free_space():
    data = room()
    block(data, 4.9, 0.0, 5.1, 7.0)
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    fields = DistanceFields.build(grid, [(8.0, 2.0)], FieldConfig(robot_radius=0.3,
                                                                  resolution=0))
    inside_wall = fields.lookup(5.0, 3.0)[0]
    beside = fields.lookup(5.45, 3.0)[0]
    assert np.isfinite(inside_wall) and inside_wall < 100
    assert inside_wall == pytest.approx(beside, abs=0.2)
    # Off the map entirely: the nearest free cell too.
    assert fields.lookup(20.0, 2.0)[0] == pytest.approx(fields.lookup(9.95, 2.0)[0], abs=0.2)


def test_unknown_cells_blocked_unless_told_otherwise():
    data = room()
    block(data, 4.9, 0.0, 5.1, 10.0, value=-1)   # an unknown band across the room
    block(data, 4.9, 9.0, 5.1, 10.0, value=0)    # with a gap at the top
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    blocked = DistanceFields.build(grid, [(8.0, 2.0)], OPEN).lookup(2.0, 2.0)[0]
    through = DistanceFields.build(grid, [(8.0, 2.0)], FieldConfig(
        robot_radius=0.0, resolution=0.0, unknown_blocked=False)).lookup(2.0, 2.0)[0]
    assert through == pytest.approx(6.0, abs=0.15)
    assert blocked > 12.0


def test_coarse_planning_grid_of_a_fine_map():
    fine = 0.025
    data = room(res=fine)
    block(data, 4.9, 0.0, 5.1, 7.0, res=fine)
    grid = OccupancyMap(data, fine, 0.0, 0.0)
    cfg = FieldConfig(robot_radius=0.0, resolution=0.1)
    fields = DistanceFields.build(grid, [(8.0, 2.0)], cfg)
    assert fields.planning.resolution == pytest.approx(0.1)
    detour = math.hypot(2.9, 5.0) + 0.2 + math.hypot(2.9, 5.0)
    assert fields.lookup(2.0, 2.0)[0] == pytest.approx(detour, rel=0.02)


def test_diameter_and_unusable_maps():
    planning = PlanningGrid(OccupancyMap(room(10.0, 5.0), RES, 0.0, 0.0), OPEN)
    assert planning.diameter() == pytest.approx(math.hypot(10.0, 5.0), rel=0.02)
    with pytest.raises(MapUnusable, match='no free cell'):
        PlanningGrid(OccupancyMap(room(fill=-1), RES, 0.0, 0.0), FieldConfig())
    corridor = np.pad(room(2.0, 0.5), 1, constant_values=100)   # 0.5 m wide, walled
    with pytest.raises(MapUnusable, match='after inflating'):
        PlanningGrid(OccupancyMap(corridor, RES, 0.0, 0.0), FieldConfig(robot_radius=0.4))


def test_path_directions_lead_round_walls_and_match_the_lengths():
    data = room()
    block(data, 4.9, 0.0, 5.1, 7.0)              # wall x in [4.9, 5.1], y in [0, 7]
    data[50:60, 99] = 100                        # blocked cells at the grid's edge
    block(data, 8.3, 8.3, 9.7, 9.7)
    data[85:95, 85:95] = 0                       # a room with no door round (9, 9)
    grid = OccupancyMap(data, RES, 0.0, 0.0)
    goals = [(8.0, 2.0), (2.0, 2.0), (9.0, 9.0)]
    fields = DistanceFields.build(grid, goals, OPEN)
    rng = np.random.default_rng(2)
    for x, y in rng.uniform(-0.5, 10.5, (500, 2)):
        lengths, _ = fields.observe(x, y)
        assert np.array_equal(lengths, fields.lookup(x, y))
    # In the open, the way to a goal in sight is the straight line.
    _, bearings = fields.observe(1.0, 5.0)
    assert math.degrees(abs(bearings[1] - math.atan2(-3.0, 1.0))) < 5.0
    # Beside the wall on the wrong side, the way to (8, 2) goes up round its end, not
    # through it; hugging the wall (one-sided differences) too.
    for x in (4.0, 4.85):
        _, bearings = fields.observe(x, 3.0)
        assert 60.0 < math.degrees(bearings[0]) < 120.0, x
    # Against the wall's other face, the way to (2, 2) leads up and off it, to the wall's
    # end (a one-sided difference across the wall).
    _, bearings = fields.observe(5.15, 6.5)
    assert abs(math.degrees(bearings[1] - math.atan2(0.5, -0.15))) < 5.0
    _, bearings = fields.observe(4.85, 6.5)
    assert abs(math.degrees(bearings[0] - math.atan2(0.5, 0.15))) < 5.0
    # No way to the enclosed goal: the straight line.
    assert fields.unreachable == [2]
    _, bearings = fields.observe(1.0, 5.0)
    assert bearings[2] == pytest.approx(math.atan2(4.0, 8.0))
