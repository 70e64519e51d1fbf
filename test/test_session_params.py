"""run_session.sh --params: a user's ROS parameter file over the nodes' defaults - here a
slower novice operator, a stronger progress term and clicks as updates of their own -
checked before anything runs (a value out of range when the node starts), kept with the
session, and replayed by the evaluator as the live filter ran."""
from dataclasses import replace
import json
import os
import subprocess

import numpy as np
import pytest

from ros_harness import WORKSPACE

SCRIPTS = os.path.join(WORKSPACE, 'scripts')
SCENARIO = os.path.join(WORKSPACE, 'test', 'scenarios', 'change_with_click.yaml')
MINE = '''# A slower novice than the shipped one (0.38 m/s), a stronger progress term (beta 3,
# the default's 2), the positions averaged over 0.25 s, and a click's belief published
# when the click comes.
sim_operator:
  ros__parameters:
    novice:
      speed: 0.25
intent_filter:
  ros__parameters:
    beta: 3.0
    pose_smoothing: 0.25
    click_update: true
'''


def run_session(out, params, name='mine'):
    return subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--scenario', SCENARIO,
                           '--profile', 'novice', '--seed', '2', '--mi', 'off', '--rtf', '5',
                           '--camera', 'off', '--out', str(out), '--name', name,
                           '--params', str(params)],
                          capture_output=True, text=True, timeout=600)


@pytest.fixture(scope='module')
def session(tmp_path_factory):
    out = tmp_path_factory.mktemp('sessions')
    params = out / 'mine.yaml'
    params.write_text(MINE)
    run = run_session(out, params)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return out, os.path.join(str(out), 'mine')


def test_the_file_is_kept_with_the_session_and_the_operator_drives_as_it_says(session):
    from teleop_sessions.session_data import load_session
    _, path = session
    s = load_session(path)
    assert s.info['params_files'] == ['params/01-mine.yaml']
    with open(os.path.join(path, 'params', '01-mine.yaml'), encoding='utf-8') as handle:
        assert handle.read() == MINE
    forward = s.odom_speed[:, 1]
    # Driving at its own 0.25 m/s, not the shipped novice's 0.38.
    assert 0.2 < np.percentile(forward, 95) < 0.28


def test_the_evaluator_replays_the_filter_with_the_files_constants(session):
    from teleop_sessions.evaluation import replay_intent, Variant
    from teleop_sessions.session_data import load_session
    _, path = session
    with open(os.path.join(path, 'evaluation.json'), encoding='utf-8') as handle:
        match = json.load(handle)['live_vs_offline']
    assert match['variant'] == 'live'
    assert match['matched_updates'] > 60 and match['max_abs_difference'] < 1e-6
    # The profile's own beta does not reproduce the live beliefs (those before the click,
    # which the file also makes an update of its own): the file's did count.
    s = load_session(path)
    (t_click,) = [payload[2] for kind, _, payload in s.events if kind == 'click']
    run = replay_intent(s, Variant('progress', profile='progress'))
    before = int(np.searchsorted(run.times, t_click))
    live = np.array([b for _, b in s.live_beliefs[:before]])
    assert before > 20 and np.abs(run.beliefs[:before] - live).max() > 1e-3
    # Nor does the file's beta with each pose as received: the live node averaged them.
    raw = replay_intent(s, Variant('raw', profile='progress', overrides=(('beta', 3.0),)))
    assert np.abs(raw.beliefs[:before] - live).max() > 1e-4


def test_the_click_is_an_update_of_its_own_live_and_offline(session):
    from teleop_sessions.evaluation import live_variant, replay_intent
    from teleop_sessions.session_data import load_session
    _, path = session
    s = load_session(path)
    (t_click,) = [payload[2] for kind, _, payload in s.events if kind == 'click']
    config = live_variant(s)
    assert config.click_update
    run = replay_intent(s, config)
    (k,) = np.flatnonzero(run.clicks)
    # Between the updates at the poses, naming A (the click's goal) from then on.
    assert run.times[k] == pytest.approx(t_click, abs=1e-6)
    assert run.times[k - 1] < t_click < run.times[k + 1]
    assert run.estimates[k] == 0 and run.estimates[k - 1] != 0
    live = np.array([b for _, b in s.live_beliefs])
    np.testing.assert_allclose(live[k], run.beliefs[k], atol=1e-6)
    # Without it, no belief of the click's own: the next update at a pose takes it, if
    # stamped 0.2 s after it.
    plain = replay_intent(s, replace(config, click_update=False))
    assert plain.clicks.sum() == 0 and len(plain.times) == len(run.times) - 1
    if plain.times[k] <= t_click + 0.2:
        assert plain.estimates[k] != 0
    # The live beliefs are compared with the click's own update; the metrics count the
    # updates at the poses only.
    with open(os.path.join(path, 'evaluation.json'), encoding='utf-8') as handle:
        report = json.load(handle)
    assert report['live_vs_offline']['offline_updates'] == len(run.times)
    assert report['intent']['progress']['updates'] == len(plain.times)


def test_a_bad_file_is_refused_before_anything_runs(session, tmp_path):
    out, path = session
    bad = tmp_path / 'bad.yaml'
    bad.write_text('sim_operator:\n  ros__parameters:\n    novice: {sped: 0.2}\n')
    run = run_session(out, bad)
    assert run.returncode == 2
    assert "no parameter 'novice.sped' in sim_operator" in run.stderr
    # The session of the same name is still there.
    assert os.path.exists(os.path.join(path, 'evaluation.json'))
    bad.write_text('sim_opertor:\n  ros__parameters:\n    seed: 2\n')
    run = run_session(out, bad)
    assert run.returncode == 2 and "section 'sim_opertor' names no node" in run.stderr
    run = run_session(out, tmp_path / 'missing.yaml')
    assert run.returncode == 2 and 'no parameter file' in run.stderr


def test_a_bad_scenario_is_refused_before_the_session_of_its_name_is_replaced(session,
                                                                              tmp_path):
    out, path = session
    with open(SCENARIO, encoding='utf-8') as handle:
        text = handle.read()
    bad = tmp_path / 'outside.yaml'
    bad.write_text(text.replace('{name: C, x: 4.0, y: 3.5}', '{name: C, x: 9.0, y: 3.5}'))
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--scenario', str(bad),
                          '--mi', 'off', '--out', str(out), '--name', 'mine', '--no-eval'],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 2
    assert 'goals[2] (C): (9.0, 3.5) is outside the world bounds' in run.stderr
    assert 'replacing' not in run.stdout
    assert os.path.exists(os.path.join(path, 'evaluation.json'))


# A value out of range stops its node at start, and the session at once, naming it:
# the filter fails once the others are up; the operator while the script waits for the
# recorder (which would go on waiting for the operator's publishers); the mixer while the
# others are still importing, with no signal handler of their own yet (stopped by SIGTERM:
# a script's background processes ignore SIGINT).
@pytest.mark.parametrize('node, value, says', [
    ('intent_filter', 'beta: 200.0', "parameter 'beta': Invalid parameter value (200.0)"),
    ('sim_operator', 'rate: 500.0', "parameter 'rate': Invalid parameter value (500.0)"),
    ('control_mixer', 'max_linear: 50.0', "parameter 'max_linear': Invalid parameter"),
])
def test_a_value_out_of_range_stops_the_session_at_start_naming_it(session, tmp_path, node,
                                                                   value, says):
    out, _ = session
    bad = tmp_path / 'range.yaml'
    bad.write_text(f'{node}:\n  ros__parameters:\n    {value}\n')
    run = run_session(out, bad, name='range')
    assert run.returncode == 1
    assert f'{node} stopped while starting' in run.stderr and says in run.stderr
    # Everything it had started stops cleanly, also the tool waiting to resume the clock.
    for sign in ('did not log', 'did not stop within', 'Traceback'):
        assert sign not in run.stderr


def test_a_scenario_without_a_task_is_refused_for_the_simulated_operator(session):
    out, _ = session
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--scenario', 'erl_arena',
                          '--mi', 'off', '--out', str(out), '--name', 'notask'],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 2
    assert 'scenario erl_arena has no task for the simulated operator' in run.stderr
    assert not os.path.exists(os.path.join(str(out), 'notask'))


@pytest.mark.parametrize('args, says', [
    (['--seed', 'abc'], "--seed expects a whole number >= 0, got 'abc'"),
    (['--seed', '-1'], "--seed expects a whole number >= 0, got '-1'"),
    (['--loa', '7'], "--loa expects 0 (stop), 1 (teleoperation) or 2 (autonomy), got '7'"),
    (['--camera', 'maybe'], "--camera expects on or off, got 'maybe'"),
    (['--target', 'goal'], "--target expects intent or fixed, got 'goal'"),
    (['--timeout', '0'], "--timeout expects a whole number of seconds > 0, got '0'"),
    (['--rtf', '--name', 'x'], '--rtf needs a value'),
    (['--seed'], '--seed needs a value'),
    (['--bogus'], 'unknown option --bogus'),
])
def test_a_bad_option_is_refused_naming_it_before_anything_starts(tmp_path, args, says):
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--out', str(tmp_path)]
                         + args, capture_output=True, text=True, timeout=120)
    assert run.returncode == 2 and says in run.stderr
    assert os.listdir(tmp_path) == []


def test_the_help_lists_every_option_and_no_code():
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--help'],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0
    assert '--no-eval' in run.stdout and 'set -euo' not in run.stdout
