"""Map import: map_server conventions, cell counts, merged boxes, world extent."""
import os

import cv2
import numpy as np
import pytest

from teleop_common.map_io import load_map_yaml, MapError, merge_cells, OCCUPIED, UNKNOWN
from teleop_common.scenario import load_scenario
from teleop_common.world import World

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')
ERL_YAML = os.path.join(CONFIG, 'maps', 'erl_arena.yaml')


def write_map(tmp_path, pixels, extra=''):
    cv2.imwrite(str(tmp_path / 'm.png'), np.asarray(pixels, dtype=np.uint8))
    path = tmp_path / 'm.yaml'
    path.write_text('image: m.png\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\n' + extra)
    return str(path)


def test_small_map_follows_map_server_convention(tmp_path):
    # Image row 0 is the top of the map (highest y).
    pixels = [[0, 254, 205],
              [254, 254, 254]]
    grid = load_map_yaml(write_map(tmp_path, pixels))
    assert grid.data.tolist() == [[0, 0, 0], [100, 0, -1]]
    assert grid.extent == (-1.0, 2.0, 0.5, 3.0)
    assert grid.is_occupied(-0.75, 2.75)
    assert not grid.is_occupied(-0.75, 2.25)
    negated = load_map_yaml(write_map(tmp_path, pixels, 'negate: 1\n'))
    # Negated, 205 reads as 0.80 occupancy: occupied.
    assert negated.data.tolist() == [[100, 100, 100], [0, 100, 100]]


def test_bad_map_files_are_refused(tmp_path):
    with pytest.raises(MapError, match='cannot read map file'):
        load_map_yaml(str(tmp_path / 'none.yaml'))
    path = write_map(tmp_path, [[0]], 'colour: blue\n')
    with pytest.raises(MapError, match=r"unknown field\(s\) \['colour'\]"):
        load_map_yaml(path)
    (tmp_path / 'r.yaml').write_text('image: m.png\nresolution: 0.1\norigin: [0, 0, 0.5]\n')
    with pytest.raises(MapError, match='origin: a rotated map'):
        load_map_yaml(str(tmp_path / 'r.yaml'))
    (tmp_path / 'n.yaml').write_text('image: nothere.png\nresolution: 0.1\norigin: [0, 0, 0]\n')
    with pytest.raises(MapError, match='image: cannot read image file'):
        load_map_yaml(str(tmp_path / 'n.yaml'))
    (tmp_path / 'z.yaml').write_text('image: m.png\nresolution: 0\norigin: [0, 0, 0]\n')
    with pytest.raises(MapError, match='resolution: expected a positive number'):
        load_map_yaml(str(tmp_path / 'z.yaml'))


def test_merge_covers_each_cell_once():
    rng = np.random.default_rng(3)
    mask = rng.random((60, 80)) < 0.3
    mask[10:30, 20:50] = True
    rects = merge_cells(mask)
    cover = np.zeros(mask.shape, dtype=int)
    for r0, c0, r1, c1 in rects:
        cover[r0:r1, c0:c1] += 1
    assert np.array_equal(cover, mask.astype(int))
    assert len(rects) < mask.sum()


def test_merge_of_simple_shapes():
    mask = np.zeros((5, 6), dtype=bool)
    mask[1:4, 1:3] = True        # a 3 x 2 block: one rectangle
    mask[0, 4:6] = True          # a separate run: another
    assert sorted(merge_cells(mask)) == [(0, 4, 1, 6), (1, 1, 4, 3)]
    assert merge_cells(np.zeros((3, 3), dtype=bool)) == []


def test_erl_arena_import():
    grid = load_map_yaml(ERL_YAML)
    pixels = cv2.imread(os.path.join(CONFIG, 'maps', 'erl_arena.png'), cv2.IMREAD_GRAYSCALE)
    # Cell counts agree with the image's own pixel classes (0 occupied, 205 unknown).
    assert (grid.data == OCCUPIED).sum() == (pixels == 0).sum()
    assert (grid.data == UNKNOWN).sum() == (pixels == 205).sum()
    assert grid.data.shape == (2024, 2024)
    xmin, ymin, xmax, ymax = grid.extent
    assert xmax - xmin == pytest.approx(2024 * 0.025)
    assert (xmin, ymin) == pytest.approx((-12.662499, -37.962498))
    world = World(grid.extent, [], grid)
    boxes = world.map_boxes()
    # Merging gives few boxes: at most a quarter as many as occupied cells.
    assert 0 < len(boxes) < (grid.data == OCCUPIED).sum() / 4
    area = sum(b.sx * b.sy for b in boxes)
    assert area == pytest.approx((grid.data == OCCUPIED).sum() * 0.025 ** 2)


def test_erl_scenario_uses_the_map_as_known_map():
    scenario = load_scenario(os.path.join(CONFIG, 'scenarios', 'erl_arena.yaml'))
    assert scenario.world.rasterise(0.05) is scenario.world.known_map
    assert len(scenario.goals) == 5
