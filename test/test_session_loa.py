"""A session in which the MI and the operator take control from each other (S3's conflict
for control, MI serving the assigned goal): the live filter held its belief while
autonomy drove, and the offline re-run reproduces every belief, LOA changes included,
from the send times the bag keeps."""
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
    with open(os.path.join(session, 'evaluation.json'), encoding='utf-8') as handle:
        report = json.load(handle)
    # The MI took control and the operator took it back, more than once.
    assert report['mi']['robot_switches'] >= 1 and report['mi']['operator_switches'] >= 1
    match = report['live_vs_offline']
    assert match['matched_updates'] > 200
    assert match['max_abs_difference'] < 1e-6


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
