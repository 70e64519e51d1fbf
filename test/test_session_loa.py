"""A session in which the MI and the operator take control from each other (S3's conflict
for control, MI serving the assigned goal): the live filter held its belief while
autonomy drove, and the offline re-run, and a new filter on the replayed session,
reproduce its beliefs, LOA changes included, from the send times the bag keeps."""
import json
import os
import subprocess

import numpy as np
import pytest

from ros_harness import WORKSPACE

SCRIPTS = os.path.join(WORKSPACE, 'scripts')


@pytest.fixture(scope='module')
def session(tmp_path_factory):
    out = tmp_path_factory.mktemp('sessions')
    run = subprocess.run([os.path.join(SCRIPTS, 'run_session.sh'), '--scenario',
                          'm3_conflict_for_control', '--profile', 'expert', '--seed', '3',
                          '--mi', 'fuzzy', '--target', 'fixed', '--rtf', '6', '--camera', 'off',
                          '--out', str(out), '--name', 'loa'],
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
    # A change that reached the live filter after a pose sent later re-ran its updates
    # from there (loa_replayed): only the one or two beliefs it published before the
    # change arrived can differ, and only at a change.
    assert match['differing_updates'] <= 2
    s = load_session(session)
    reference = replay_intent(s, Variant('progress', profile='progress'))
    live, matched = live_run(s, reference)
    differing = live.times[np.abs(live.beliefs - reference.beliefs[matched]).max(axis=1) > 1e-6]
    changes = np.array([t for t, _ in s.loa[1:]])
    assert len(differing) == match['differing_updates']
    assert all(np.any((changes - 0.5 <= t) & (t <= changes + 0.6)) for t in differing)
    with open(os.path.join(session, 'logs', 'intent_filter.log'), encoding='utf-8') as log:
        assert not len(differing) or '(loa_replayed, ' in log.read()


def test_the_belief_is_held_while_autonomy_drives_and_the_changes_keep_their_place(session):
    from teleop_sessions.evaluation import replay_intent, Variant
    from teleop_sessions.session_data import load_session
    s = load_session(session)
    changes = [e for e in s.events if e[0] == 'loa']
    assert len(changes) >= 3 and all(sent is not None for _, _, (_, sent) in changes)
    variant = Variant('progress', profile='progress')
    run = replay_intent(s, variant)
    held = np.all(np.diff(run.beliefs, axis=0) == 0, axis=1)
    assert held.sum() > 20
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
                              '/clicked_point', '/goal_pose'],
                             capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr[-2000:]
        probe.wait_for(lambda: len(beliefs) >= len(live) - 2, 10, 'the last beliefs',
                       logs=(intent,))
        again = np.array([m.data for m in beliefs.messages])
    finally:
        probe.close()
        assert intent.stop() == 0, intent.output()[-3000:]
    n = min(len(live), len(again))
    # Either filter may have got an LOA change after a pose sent later (see above).
    differing = np.flatnonzero(np.abs(again[:n] - live[:n]).max(axis=1) > 1e-6)
    assert len(differing) <= 2, differing
