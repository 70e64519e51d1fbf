"""session.yaml values keep their meaning: 'off' stays a word, numbers become numbers; the
legs a session's task has, as run_session.sh asks for them; what a session waits for DDS
to match before simulated time starts."""
import os

import yaml

from teleop_common.scenario import load_scenario
from teleop_sessions.session_tool import main, task_legs, unmatched, write_info

SCENARIOS = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'scenarios')


def test_session_info_types(tmp_path):
    path = tmp_path / 'session.yaml'
    write_info(str(path), ['mi=off', 'seed=3', 'real_time_factor=6.0', 'camera=false',
                           'intent_profile=progress', 'fixed_goal='])
    info = yaml.safe_load(path.read_text())
    assert info == {'mi': 'off', 'seed': 3, 'real_time_factor': 6.0, 'camera': False,
                    'intent_profile': 'progress', 'fixed_goal': ''}


def test_a_prepared_session_records_how_the_installed_filter_takes_clicks(tmp_path, capsys):
    """The evaluator reads it to re-run the live filter: a later install may change it."""
    s1b = os.path.join(SCENARIOS, 's1b.yaml')
    assert main(['prepare', s1b, '1', str(tmp_path), 'name=x', 'fixed_goal=']) == 0
    assert capsys.readouterr().out == 'B\n'
    info = yaml.safe_load((tmp_path / 'session.yaml').read_text())
    assert info == {'intent_click_update': True, 'name': 'x', 'fixed_goal': 'B'}
    # And how the session's profile reads path lengths.
    assert main(['prepare', s1b, '1', str(tmp_path), 'intent_profile=progress']) == 0
    info = yaml.safe_load((tmp_path / 'session.yaml').read_text())
    assert info['intent_length_lookup'] == 'bilinear'
    assert main(['prepare', s1b, '1', str(tmp_path), 'intent_profile=boir']) == 0
    assert yaml.safe_load((tmp_path / 'session.yaml').read_text())[
        'intent_length_lookup'] == 'cell'


def test_the_legs_of_a_task_and_none_without_one(tmp_path, capsys):
    s1b = os.path.join(SCENARIOS, 's1b.yaml')
    assert task_legs(load_scenario(s1b), 1) == ['B', 'A']
    s4b = load_scenario(os.path.join(SCENARIOS, 's4b.yaml'))
    assert len(task_legs(s4b, 1)) == 2 and task_legs(s4b, 1) != task_legs(s4b, 2)
    spec = yaml.safe_load(open(s1b, encoding='utf-8'))
    del spec['task']
    free = tmp_path / 'free.yaml'
    free.write_text(yaml.safe_dump(spec))
    assert task_legs(load_scenario(str(free)), 1) == []
    for scenario, legs in ((s1b, 'B A\n'), (str(free), '\n')):
        assert main(['check', scenario, '1']) == 0
        assert capsys.readouterr().out == legs


def test_an_endpoint_is_matched_once_it_has_every_peer_the_graph_shows():
    graph = {'operator': {'publishers': ['/teleop/cmd_vel'], 'subscriptions': ['/pose']},
             'mixer': {'publishers': ['/cmd_vel'], 'subscriptions': ['/teleop/cmd_vel']},
             'recorder': {'publishers': [], 'subscriptions': ['/teleop/cmd_vel', '/cmd_vel']},
             'sim': {'publishers': ['/pose'], 'subscriptions': ['/cmd_vel']}}
    answers = {'operator': {'publishers': {'/teleop/cmd_vel': 2}, 'subscriptions': {'/pose': 1}},
               'mixer': {'publishers': {'/cmd_vel': 2}, 'subscriptions': {'/teleop/cmd_vel': 1}},
               'recorder': {'publishers': {}, 'subscriptions': {'/teleop/cmd_vel': 1,
                                                                '/cmd_vel': 1}},
               'sim': {'publishers': {'/pose': 1}, 'subscriptions': {'/cmd_vel': 1}}}
    assert unmatched(graph, answers) == []
    # The operator's side has matched the mixer, the mixer's side not yet the operator: a
    # command sent now is lost.
    answers['mixer']['subscriptions']['/teleop/cmd_vel'] = 0
    assert unmatched(graph, answers) == ['mixer: /teleop/cmd_vel subscription matched with 0 '
                                         'of 1']
    answers['mixer'] = None
    del graph['sim']
    assert unmatched(graph, answers) == ['sim: not in the graph yet',
                                         'mixer: no endpoints_matched answer']


def test_a_goal_the_robot_cannot_drive_to_is_named_before_the_session(tmp_path, capsys):
    s1b = os.path.join(SCENARIOS, 's1b.yaml')
    assert main(['check', s1b, '1']) == 0
    assert capsys.readouterr().err == ''
    spec = yaml.safe_load(open(s1b, encoding='utf-8'))
    # A wall across the room, short of the east side by 0.6 m: too narrow for the robot
    # round C's side; then by 2 m, which it fits through.
    for gap, cut_off in ((0.6, True), (2.0, False)):
        spec['world']['boxes'] = [{'center': [-gap / 2, 0.0], 'size': [14.0 - gap, 0.3]}]
        walled = tmp_path / 'walled.yaml'
        walled.write_text(yaml.safe_dump(spec))
        assert main(['check', str(walled), '1']) == 0
        err = capsys.readouterr().err
        assert ('goal A (-4.0, 3.5) cannot be reached from robot.start' in err) == cut_off
        assert err.count('cannot be reached') == (3 if cut_off else 0)


def test_a_command_source_set_faster_than_the_mixer_allows_is_named(tmp_path, capsys):
    s1b = os.path.join(SCENARIOS, 's1b.yaml')
    fast = tmp_path / 'fast.yaml'
    fast.write_text('sim_operator:\n  ros__parameters:\n    novice: {speed: 1.5}\n')
    assert main(['check', s1b, '1', str(fast)]) == 0
    assert capsys.readouterr().err.splitlines() == [
        '[session] warning: sim_operator novice.speed 1.5 is above control_mixer max_linear 1: '
        'the mixer drops every command beyond it']
    # A later file wins, as ROS applies them.
    slow = tmp_path / 'slow.yaml'
    slow.write_text('sim_operator:\n  ros__parameters:\n    novice: {speed: 0.3}\n')
    assert main(['check', s1b, '1', str(fast), str(slow)]) == 0
    assert capsys.readouterr().err == ''
    # A slower mixer: every source above it is named, the novice (0.38 m/s) is not.
    mixer = tmp_path / 'mixer.yaml'
    mixer.write_text('control_mixer:\n  ros__parameters:\n    max_linear: 0.39\n')
    assert main(['check', s1b, '1', str(mixer)]) == 0
    named = [line.split(' is above')[0] for line in capsys.readouterr().err.splitlines()]
    assert named == ['[session] warning: sim_operator expert.speed 0.4',
                     '[session] warning: sim_operator distracted.speed 0.4',
                     '[session] warning: navigator v_max 0.4',
                     '[session] warning: operator_console max_linear 0.8',
                     '[session] warning: keyboard_teleop max_linear 1']
