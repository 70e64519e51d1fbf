"""A session in which the MI and the operator take control from each other (m4: the operator
changes goal while autonomy drives toward the assigned one, and steers toward its new goal
meanwhile; the MI serves the assigned goal): the live filter read the operator's commands
while autonomy drove, and the offline re-run, and a new filter on the replayed session,
reproduce its beliefs, LOA changes and commands included, from the send times the bag
keeps."""
import json
import os
import subprocess

import numpy as np
import pytest
import yaml

from ros_harness import WORKSPACE

SCRIPTS = os.path.join(WORKSPACE, 'scripts')
LEG_CHANGE = 18.0     # s: m4's operator decides on B, autonomy driving


@pytest.fixture(scope='module')
def session(tmp_path_factory):
    out = tmp_path_factory.mktemp('sessions')
    params = out / 'steer.yaml'
    params.write_text(yaml.safe_dump({
        'sim_operator': {'ros__parameters': {'expert': {'watch_steer': 0.5}}}}))
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--scenario',
                          'm4_change_under_autonomy', '--profile', 'expert', '--seed', '3',
                          '--mi', 'fuzzy', '--target', 'fixed', '--rtf', '6', '--camera', 'off',
                          '--out', str(out), '--name', 'loa', '--params', str(params)],
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return os.path.join(str(out), 'loa')


def test_live_beliefs_are_reproduced_across_the_changes_of_control(session):
    from teleop_sessions.evaluation import live_run, replay_intent, Variant
    from teleop_sessions.session_data import load_session
    with open(os.path.join(session, 'evaluation.json'), encoding='utf-8') as handle:
        report = json.load(handle)
    # The MI took control and the operator took it back, more than once.
    assert report['mi']['robot_switches'] >= 1 and report['mi']['operator_switches'] >= 1
    match = report['live_vs_offline']
    assert match['matched_updates'] > 200
    # An LOA change or a command that reached the live filter after a pose sent later
    # re-ran its updates from there (loa_replayed, command_replayed): only the beliefs it
    # published before the input arrived can differ, never for long. (A command the
    # middleware lost on the way to the live filter, under load, leaves a difference far
    # below 1e-4 for the rest of the stretch.)
    s = load_session(session)
    reference = replay_intent(s, Variant('progress', profile='progress'))
    live, matched = live_run(s, reference)
    diff = np.abs(live.beliefs - reference.beliefs[matched]).max(axis=1)
    assert np.count_nonzero(diff > 1e-6) == match['differing_updates']
    assert match['differing_updates'] <= 0.1 * match['matched_updates']
    runs = _runs(diff > 1e-4)
    assert runs.size == 0 or runs.max() <= 4, runs
    changes = np.array([t for t, _ in s.loa[1:]])
    with open(os.path.join(session, 'logs', 'intent_filter.log'), encoding='utf-8') as log:
        text = log.read()
    for t in live.times[diff > 1e-4]:
        assert np.any((changes - 0.5 <= t) & (t <= changes + 0.6)) and \
            '(loa_replayed, ' in text or 'command_replayed' in text, t


def _runs(flags):
    """Lengths of the runs of consecutive True in ``flags``."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], flags.astype(int), [0]))))
    return edges[1::2] - edges[::2]


def test_the_belief_is_held_while_autonomy_drives_and_the_changes_keep_their_place(session):
    from teleop_sessions.evaluation import replay_intent, Variant
    from teleop_sessions.session_data import load_session
    s = load_session(session)
    changes = [e for e in s.events if e[0] == 'loa']
    assert len(changes) >= 3 and all(sent is not None for _, _, (_, sent) in changes)
    variant = Variant('hands_off', profile='progress', overrides=(('command_beta', 0.0),))
    run = replay_intent(s, variant)
    held = np.all(np.diff(run.beliefs, axis=0) == 0, axis=1)
    assert held.sum() > 20
    # Without command_beta the belief stays as it was while autonomy drives on toward A;
    # with it (the default), the operator's steering toward B raises B from its leg
    # change on.
    steered = replay_intent(s, Variant('progress', profile='progress'))
    b = run.names.index('B')
    # The filter orders an LOA change by its send time among the poses' (the recorder logs
    # it later): the stretch ends at the stamp of the last pose sent before the hand-back.
    back = changes[2][2][1]
    end = max(p[0][0] for kind, _, p in s.events if kind == 'pose' and p[2] < back)
    after = (run.times > LEG_CHANGE) & (run.times <= end)
    assert s.loa[1][1] == 2 and s.loa[1][0] < LEG_CHANGE < s.loa[2][0]
    assert np.ptp(run.beliefs[after, b]) == 0
    assert steered.beliefs[after, b][-1] > steered.beliefs[after, b][0] + 0.2
    assert steered.estimates[after][-1] == b
    # Each change read one update later (a quarter of a second of poses) gives other
    # beliefs: the comparison above sees where a change falls.
    poses = np.array([e[2][2] for e in s.events if e[0] == 'pose'], dtype=np.int64)
    step = 5 * int(np.median(np.diff(poses)))
    s.events = [(kind, t, (payload[0], payload[1] + step)) if kind == 'loa'
                else (kind, t, payload) for kind, t, payload in s.events]
    shifted = replay_intent(s, variant)
    assert np.abs(shifted.beliefs - run.beliefs).max() > 1e-3


def test_a_replayed_session_run_through_a_new_filter_gives_the_live_beliefs(session):
    """scripts/replay.sh republishes the inputs in the order they were sent; an
    intent_filter started on them publishes, update for update, what the live one did."""
    from mcap.reader import make_reader
    from nav_msgs.msg import OccupancyGrid
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import Float32MultiArray
    from ros_harness import LATCHED, NodeProcess, Probe, RELIABLE
    from teleop_sessions.session_data import load_session
    live = np.array([b for _, b in load_session(session).live_beliefs])
    with open(os.path.join(session, 'loa_0.mcap'), 'rb') as handle:
        raw = next(m.data for _, _, m in make_reader(handle).iter_messages(topics=['/map']))
    intent = NodeProcess('intent_inference', 'intent_filter', {
        'scenario': os.path.join(session, 'scenario.yaml'), 'use_sim_time': True})
    probe = Probe('replay_probe')
    try:
        beliefs = probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE)
        # The map first, latched, so that the distance fields are built before the first
        # pose, as they were live.
        probe.publisher('/map', OccupancyGrid, LATCHED).publish(
            deserialize_message(raw, OccupancyGrid))
        probe.wait_for(lambda: 'path lengths for 3 goals' in intent.output(), 60,
                       'the distance fields', logs=(intent,))
        # --delay: until the filter's subscriptions have matched (poses sent before are
        # lost to it).
        run = subprocess.run([os.path.join(SCRIPTS, 'replay.sh'), session, '--rate', '6',
                              '--delay', '30', '--topics', '/clock', '/pose', '/mi/loa',
                              '/teleop/cmd_vel', '/clicked_point', '/goal_pose'],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr[-2000:]
        probe.wait_for(lambda: len(beliefs) >= len(live) - 2, 10, 'the last beliefs',
                       logs=(intent,))
        again = np.array([m.data for m in beliefs.messages])
    finally:
        probe.close()
        assert intent.stop() == 0, intent.output()[-3000:]
    n = min(len(live), len(again))
    # Either filter may have got an LOA change or a command after a pose sent later (see
    # above): a few beliefs, never for long.
    diff = np.abs(again[:n] - live[:n]).max(axis=1)
    assert np.count_nonzero(diff > 1e-6) <= 0.1 * n, np.flatnonzero(diff > 1e-6)
    runs = _runs(diff > 1e-4)
    assert runs.size == 0 or runs.max() <= 4, runs


def test_replaying_a_topic_the_bag_did_not_record_is_refused_naming_it(session):
    run = subprocess.run([os.path.join(SCRIPTS, 'replay.sh'), session, '--topics', '/pose',
                          '/pos'], capture_output=True, text=True, timeout=120)
    assert run.returncode == 2
    assert 'did not record /pos;' in run.stderr and '/pose' in run.stderr.split(';')[1]
