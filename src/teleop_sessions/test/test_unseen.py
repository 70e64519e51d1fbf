"""The generated validation maps are valid scenarios whose goals can all be reached; the
unseen operators file gives parameter files the simulated operator accepts."""
import math
import os

import numpy as np
import pytest
import yaml

from teleop_common.distance_field import DistanceFields, FieldConfig, PlanningGrid
from teleop_common.scenario import leg_plan, load_scenario
from teleop_common.param_spec import check_overrides, node_defaults
from teleop_sessions.unseen import EXTRA_KINDS, KINDS, load_operators, main, open_room, \
    operator_trials, ring, validation_trials, write_scenarios

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')


def _fields(scenario):
    grid = scenario.world.rasterise(0.05)
    cfg = FieldConfig()
    goals = np.array([g[1:] for g in scenario.goals])
    return grid, cfg, DistanceFields.build(grid, goals, cfg, PlanningGrid(grid, cfg))


@pytest.mark.parametrize('kinds', [KINDS, EXTRA_KINDS])
def test_generated_maps_are_usable_and_differ_by_seed(tmp_path, kinds):
    paths = [path for path, _ in write_scenarios(str(tmp_path), [101, 102], kinds)]
    assert len(paths) == 4 * len(kinds)
    worlds = {}
    for path in paths:
        scenario = load_scenario(path)
        grid, cfg, fields = _fields(scenario)
        assert fields.unreachable == [], path
        start = fields.lookup(*scenario.start[:2])
        assert (start < cfg.unreachable_length).all(), path
        worlds.setdefault(scenario.name.split('-')[0], grid.data.tobytes())
    assert len(set(worlds.values())) == 2 * len(kinds)     # every kind and seed differ


@pytest.mark.parametrize('seed', [101, 102, 301])
def test_a_ring_goal_can_be_reached_either_way_round(tmp_path, seed):
    spec = ring(seed)
    path = tmp_path / 'ring.yaml'
    path.write_text(yaml.safe_dump({'name': 'ring', **spec}))
    scenario = load_scenario(str(path))
    _, _, fields = _fields(scenario)
    x0, y0 = scenario.start[:2]
    block_height = spec['world']['boxes'][0]['size'][1]
    # Just beside the start on either side of the block's axis, the way round to the goal
    # on the far short side is about as long: the block is in the way of a straight line.
    far = [g[0] for g in scenario.goals].index('R3')
    below = fields.lookup(x0, y0 - 1.0)[far]
    above = fields.lookup(x0, y0 + 1.0)[far]
    straight = math.hypot(scenario.goals[far][1] - x0, scenario.goals[far][2] - y0)
    assert abs(below - above) < 2.5
    assert min(below, above) > straight + block_height / 2


@pytest.mark.parametrize('seed', [101, 102, 103, 201])
def test_an_open_room_has_its_goals_side_by_side_across_from_the_start(seed):
    room = open_room(seed)
    xs = [g['x'] for g in room['goals']]
    ys = [g['y'] for g in room['goals']]
    height = room['world']['bounds'][3]
    assert len(xs) == 4 and min(np.diff(xs)) >= 2.5
    assert max(ys) - min(ys) <= 1.3 and min(ys) > height / 2 > room['robot']['start']['y']
    assert all(b['center'][1] < min(ys) - 1.0 for b in room['world']['boxes'])


def test_each_map_drives_its_own_random_legs(tmp_path):
    trials = validation_trials(str(tmp_path), [101, 102, 103])
    assert len(trials) == 54 and len({t['name'] for t in trials}) == 54
    plans = {}
    for t in trials:
        plan = [leg[0] for leg in leg_plan(load_scenario(t['scenario']), t['seed'])]
        assert len(plan) == 3 and all(a != b for a, b in zip(plan, plan[1:]))
        plans.setdefault(t['scenario'], set()).add(tuple(plan))
    # One plan per map (the profiles drive the same legs), not the same on every map.
    assert all(len(p) == 1 for p in plans.values())
    assert len(set.union(*plans.values())) > 3


def test_shipped_unseen_operators_become_parameter_files_the_operator_accepts(tmp_path):
    operators = load_operators(os.path.join(CONFIG, 'unseen_operators.yaml'))
    assert set(operators) == {'hesitant', 'brisk'}
    trials = operator_trials(str(tmp_path), operators, [3, 4, 5])
    assert len(trials) == 2 * 7 * 3 and len({t['name'] for t in trials}) == len(trials)
    for t in trials:
        base, changes = operators[t['operator']]
        assert t['profile'] == base and t['name'].split('-')[1] == t['operator']
        checked = check_overrides(t['params'], node_defaults(CONFIG))['sim_operator']
        assert checked == {f'{base}.{k}': float(v) for k, v in changes.items()}


@pytest.mark.parametrize('text', ['[]', 'x: {base: pilot, changes: {speed: 1}}',
                                  'x: {base: novice}', 'my-op: {base: novice, changes: {a: 1}}'])
def test_bad_operator_entries_are_refused(tmp_path, text):
    path = tmp_path / 'ops.yaml'
    path.write_text(text)
    with pytest.raises(ValueError, match='ops.yaml'):
        load_operators(str(path))


def test_an_operator_field_the_simulated_operator_lacks_stops_before_any_session(
        tmp_path, capsys):
    path = tmp_path / 'ops.yaml'
    path.write_text('slow: {base: novice, changes: {sped: 0.2}}\n')
    assert main(['--root', str(tmp_path), '--operators', str(path), '--out',
                 str(tmp_path / 'out')]) == 2
    assert "no parameter 'novice.sped' in sim_operator" in capsys.readouterr().err
    assert not (tmp_path / 'out' / 's1a-slow-s3').exists()


def test_map_kinds_with_operators_are_refused_before_any_session(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(['--root', str(tmp_path), '--operators', os.path.join(CONFIG,
              'unseen_operators.yaml'), '--kinds', 'ring', '--out', str(tmp_path / 'out')])
    assert exc.value.code == 2
    assert '--kinds is for generated maps' in capsys.readouterr().err
    assert not (tmp_path / 'out').exists()
