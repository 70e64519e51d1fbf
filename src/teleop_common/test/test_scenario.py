"""Scenario files: every shipped scenario loads; each kind of bad file is refused clearly."""
import copy
import glob
import os

import pytest
import yaml

from teleop_common.scenario import load_scenario, parse_scenario, ScenarioError

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')

VALID = {
    'name': 'unit',
    'world': {
        'bounds': [-5, -5, 5, 5],
        'walls': [{'from': [1, -5], 'to': [1, 1], 'thickness': 0.2}],
        'boxes': [{'center': [-2, 2], 'size': [1, 1]}],
        'cylinders': [{'center': [3, 3], 'radius': 0.3}],
    },
    'robot': {'start': {'x': -3, 'y': -3, 'yaw': 0.0}},
    'goals': [{'name': 'A', 'x': 4, 'y': -4}, {'name': 'B', 'x': -4, 'y': 4}],
    'task': {'legs': [{'goal': 'A'}, {'goal': 'B', 'until': {'time': 5.0}}]},
    'degradation': [{'type': 'laser_noise', 'sigma': 0.05, 'window': [1, 2]},
                    {'type': 'camera_latency', 'delay': 0.3,
                     'area': {'min': [0, 0], 'max': [2, 2]}}],
}


def bad(path_and_value):
    """A copy of VALID with one field replaced (value None deletes it)."""
    data = copy.deepcopy(VALID)
    *parents, key = path_and_value[0]
    node = data
    for part in parents:
        node = node[part]
    if path_and_value[1] is None:
        del node[key]
    else:
        node[key] = path_and_value[1]
    return data


def test_valid_scenario_builds_world():
    scenario = parse_scenario(VALID, 'unit.yaml')
    assert scenario.goals == [('A', 4.0, -4.0), ('B', -4.0, 4.0)]
    assert scenario.start == (-3.0, -3.0, 0.0)
    # One wall, one box, one cylinder and four enclosing walls.
    assert len(scenario.world.obstacles) == 7
    assert scenario.world.blocked(1.0, 0.0)
    assert not scenario.world.blocked(0.0, 3.0)
    assert [d.type for d in scenario.degradation] == ['laser_noise', 'camera_latency']
    assert scenario.task.legs[1].until.time == 5.0


SHIPPED = sorted(glob.glob(os.path.join(CONFIG, 'scenarios', '*.yaml'))
                 + glob.glob(os.path.join(CONFIG, 'scenarios', 'variants', '*.yaml')))


@pytest.mark.parametrize('path', SHIPPED)
def test_shipped_scenarios_load(path):
    scenario = load_scenario(path)
    assert scenario.name == os.path.splitext(os.path.basename(path))[0]
    for name, x, y in scenario.goals:
        assert not scenario.world.blocked(x, y), name


@pytest.mark.parametrize('change, field, expected', [
    ((('robot',), None), '(top level)', "missing required field 'robot'"),
    ((('goals', 0, 'x'), 'far'), 'goals[0].x', 'valid number'),
    ((('world', 'boxes', 0, 'size'), [1]), 'world.boxes[0].size', 'at least 2'),
    ((('world', 'boxes', 0, 'size'), [1, -1]), 'world.boxes[0].size[1]', 'greater than 0'),
    ((('world', 'colour'), 'red'), 'world', "unknown key 'colour'"),
    ((('goals', 1), {'name': 'B', 'x': -2.0, 'y': 2.0}), 'goals[1] (B)', 'inside an obstacle'),
    ((('goals', 1, 'name'), 'A'), 'goals[1].name', 'duplicate'),
    ((('robot', 'start', 'x'), 9.0), 'robot.start', 'outside the world bounds'),
    ((('world', 'map'), 'missing_map.yaml'), 'world.map', 'cannot read map file'),
    ((('world', 'bounds'), [5, 5, -5, -5]), 'world', 'xmax > xmin'),
    ((('task', 'legs', 1, 'goal'), 'Z'), 'task.legs[1].goal', "unknown goal 'Z'"),
    ((('degradation', 0, 'type'), 'laser_fog'), 'degradation[0]', 'laser_fog'),
    ((('degradation', 0, 'window'), [3, 1]), 'degradation[0]', 'end > start'),
    ((('goals', 0, 'y'), float('nan')), 'goals[0].y', 'finite number'),
    ((('world', 'enclose'), 'yes'), 'world.enclose', 'valid boolean'),
])
def test_bad_field_is_named(change, field, expected):
    with pytest.raises(ScenarioError) as err:
        parse_scenario(bad(change), 'broken.yaml')
    message = str(err.value)
    assert message.startswith('broken.yaml: ')
    assert f'broken.yaml: {field}' in message
    assert expected in message


def test_unreadable_and_malformed_files(tmp_path):
    with pytest.raises(ScenarioError, match='cannot read scenario file'):
        load_scenario(str(tmp_path / 'nope.yaml'))
    broken = tmp_path / 'broken.yaml'
    broken.write_text('name: [unclosed\n')
    with pytest.raises(ScenarioError, match=f'{broken}: not valid YAML'):
        load_scenario(str(broken))
    broken.write_text('- just\n- a list\n')
    with pytest.raises(ScenarioError, match='expected a mapping'):
        load_scenario(str(broken))


def test_map_world_relative_path_and_corrupt_image(tmp_path):
    (tmp_path / 'maps').mkdir()
    (tmp_path / 'maps' / 'm.yaml').write_text(
        'image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n')
    (tmp_path / 'maps' / 'm.pgm').write_bytes(b'this is not an image')
    scen = copy.deepcopy(VALID)
    scen['world'] = {'map': 'maps/m.yaml'}
    path = tmp_path / 's.yaml'
    path.write_text(yaml.safe_dump(scen))
    with pytest.raises(ScenarioError) as err:
        load_scenario(str(path))
    assert 'world.map' in str(err.value) and 'cannot read image file' in str(err.value)


def test_goal_on_an_unknown_map_cell_refused(tmp_path):
    # A 4 x 4 m map at 0.1 m: free, with an unknown 1 m square (a pillar's inside, say).
    pixels = [[254] * 40 for _ in range(40)]
    for row in range(5, 15):
        pixels[row][25:35] = [205] * 10
    (tmp_path / 'm.pgm').write_bytes(b'P5 40 40 255\n' + bytes(sum(pixels, [])))
    (tmp_path / 'm.yaml').write_text('image: m.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n'
                                     'mode: trinary\n')
    scen = {'name': 'unknown', 'world': {'map': 'm.yaml'},
            'robot': {'start': {'x': 0.5, 'y': 0.5}},
            'goals': [{'name': 'A', 'x': 1.0, 'y': 3.0}, {'name': 'B', 'x': 3.0, 'y': 3.0}]}
    path = tmp_path / 's.yaml'
    path.write_text(yaml.safe_dump(scen))
    with pytest.raises(ScenarioError, match=r'goals\[1\] \(B\): \(3.0, 3.0\) is on an unknown '
                       'cell of world.map'):
        load_scenario(str(path))
    scen['goals'][1] = {'name': 'B', 'x': 3.0, 'y': 1.0}
    path.write_text(yaml.safe_dump(scen))
    assert load_scenario(str(path)).goals[1] == ('B', 3.0, 1.0)
