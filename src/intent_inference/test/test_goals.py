"""Goal sets from goals files and scenario files."""
import os

import pytest

from intent_inference.goals import GoalSet, GoalSetError, load_goals

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')


def test_goals_file_and_scenario_file(tmp_path):
    path = tmp_path / 'g.yaml'
    path.write_text('goals:\n  - {name: dock, x: 1.0, y: 2}\n  - {name: door, x: -3, y: 0.5}\n')
    goals = load_goals(str(path))
    assert goals.names == ('dock', 'door') and goals.xy.tolist() == [[1, 2], [-3, 0.5]]
    scen = load_goals(os.path.join(CONFIG, 'scenarios', 'wall_and_boxes.yaml'))
    assert scen.names == ('A', 'B', 'C')


@pytest.mark.parametrize('text, message', [
    ('goals: []\n', 'empty'),
    ('goals:\n  - {name: a, x: 1, y: 1}\n  - {name: a, x: 2, y: 2}\n', "duplicate goal name 'a'"),
    ('goals:\n  - {name: a, x: one, y: 1}\n', 'goals[0].x: expected a finite number'),
    ('goals:\n  - {name: a, x: 1}\n', 'goals[0]: expected exactly name, x and y'),
    ('points: []\n', 'expected a mapping with a list under goals'),
])
def test_bad_goals_files(tmp_path, text, message):
    path = tmp_path / 'g.yaml'
    path.write_text(text)
    with pytest.raises(GoalSetError) as err:
        load_goals(str(path))
    assert str(path) in str(err.value) and message in str(err.value)


def test_missing_file_and_generated_names(tmp_path):
    with pytest.raises(GoalSetError, match='cannot read goals file'):
        load_goals(str(tmp_path / 'none.yaml'))
    assert GoalSet.from_points([(0, 0), (1, 1)]).names == ('G1', 'G2')
