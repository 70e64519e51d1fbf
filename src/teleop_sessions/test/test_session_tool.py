"""session.yaml values keep their meaning: 'off' stays a word, numbers become numbers; the
legs a session's task has, as run_session.sh asks for them."""
import os

import yaml

from teleop_sessions.session_tool import main, task_legs, write_info

SCENARIOS = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'scenarios')


def test_session_info_types(tmp_path):
    path = tmp_path / 'session.yaml'
    write_info(str(path), ['mi=off', 'seed=3', 'real_time_factor=6.0', 'camera=false',
                           'intent_profile=progress', 'fixed_goal='])
    info = yaml.safe_load(path.read_text())
    assert info == {'mi': 'off', 'seed': 3, 'real_time_factor': 6.0, 'camera': False,
                    'intent_profile': 'progress', 'fixed_goal': ''}


def test_the_legs_of_a_task_and_none_without_one(tmp_path, capsys):
    s1b = os.path.join(SCENARIOS, 's1b.yaml')
    assert task_legs(s1b, 1) == ['B', 'A']
    s4b = os.path.join(SCENARIOS, 's4b.yaml')
    assert len(task_legs(s4b, 1)) == 2 and task_legs(s4b, 1) != task_legs(s4b, 2)
    spec = yaml.safe_load(open(s1b, encoding='utf-8'))
    del spec['task']
    free = tmp_path / 'free.yaml'
    free.write_text(yaml.safe_dump(spec))
    assert task_legs(str(free), 1) == []
    assert main(['scenario', 'legs', s1b, '1']) == 0
    assert capsys.readouterr().out == 'B A\n'
