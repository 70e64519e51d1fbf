"""World geometry: footprints and the rasterised /map."""
import math

import pytest

from teleop_common.map_io import FREE, OCCUPIED
from teleop_common.world import Box, Cylinder, wall_box, World


def test_box_contains_rotated():
    box = Box(1.0, 1.0, 2.0, 0.5, math.pi / 2)
    assert box.contains(1.0, 1.9)        # along its (rotated) long side
    assert not box.contains(1.9, 1.0)
    assert box.contains(1.9, 1.0, margin=0.7)


def test_wall_box_spans_its_end_points():
    wall = wall_box(0, 0, 3, 4, 0.2, 1.0)
    assert wall.sx == pytest.approx(5.2) and wall.sy == pytest.approx(0.2)
    assert wall.contains(0, 0) and wall.contains(3, 4) and wall.contains(1.5, 2.0)
    assert not wall.contains(3, 0)


def test_rasterised_map_matches_obstacles():
    obstacles = [Box(0.5, 0.0, 1.0, 1.0), Cylinder(-1.0, 1.0, 0.3),
                 Box(-1.0, -1.0, 0.4, 0.4, mapped=False)]
    world = World((-2.0, -2.0, 2.0, 2.0), obstacles)
    grid = world.rasterise(0.05)
    assert grid.data.shape == (80, 80)
    occupied = (grid.data == OCCUPIED).sum() * 0.05 ** 2
    assert occupied == pytest.approx(1.0 + math.pi * 0.3 ** 2, rel=0.05)
    assert grid.is_occupied(0.5, 0.0) and grid.is_occupied(-1.0, 1.0)
    # An obstacle marked unmapped is in the world but not in the known map.
    assert world.blocked(-1.0, -1.0) and not grid.is_occupied(-1.0, -1.0)
    assert grid.data[grid.world_to_cell(1.5, 1.5)] == FREE
    # As a person on the camera sees it: the unmapped box too, the known map untouched.
    seen = world.as_seen(grid)
    assert seen.is_occupied(-1.0, -1.0) and seen.is_occupied(0.5, 0.0)
    assert (seen.data == OCCUPIED).sum() - (grid.data == OCCUPIED).sum() == \
        pytest.approx(0.4 ** 2 / 0.05 ** 2, rel=0.2)
    assert not grid.is_occupied(-1.0, -1.0)


def test_thin_wall_still_rasterised():
    world = World((0.0, 0.0, 2.0, 2.0), [wall_box(1.0, 0.0, 1.0, 2.0, 0.02, 1.0)])
    grid = world.rasterise(0.1)
    # Every row of cells has the wall in it.
    assert ((grid.data == OCCUPIED).sum(axis=1) >= 1).all()
