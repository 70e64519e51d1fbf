"""The stamp-driven estimator: update schedule, clicks, bad input, goal changes."""
import math

import numpy as np
import pytest

from intent_inference.estimator import build_paths, IntentEstimator, make_params
from intent_inference.goals import GoalSet
from teleop_common.map_io import OccupancyMap

GOALS = GoalSet(('A', 'B', 'C'), np.array([(4.0, 3.5), (4.0, 0.0), (4.0, -3.5)]))


def running(rate=None, goals=GOALS):
    est = IntentEstimator(make_params('boir'), rate)
    est.set_goals(goals)
    est.set_paths(build_paths(goals.xy, path_model='euclidean'), goals)
    return est


def test_updates_at_the_first_pose_of_each_period():
    est = running()
    times = [round(0.05 * k, 2) for k in range(41)]          # 20 Hz poses for 2 s
    updated = [t for t in times if est.pose(0.0, 0.0, 0.0, t + 10.0) is not None]
    assert updated == [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
    assert est.started == 10.0


def test_fifty_hertz_updates_from_fifty_hertz_poses():
    est = running(rate=50.0)
    count = sum(est.pose(0.0, 0.0, 0.0, 0.02 * k) is not None for k in range(100))
    assert count == 100


def test_same_inputs_same_beliefs_and_heading_decides():
    a, b = running(), running()
    for k in range(20):
        ua = a.pose(0.1 * k, 0.0, 0.0, 0.25 * k)
        ub = b.pose(0.1 * k, 0.0, 0.0, 0.25 * k)
        assert np.array_equal(ua.belief, ub.belief)
    assert GOALS.names[a.last_update.estimate] == 'B'


def test_click_accepted_rejected_and_counted():
    est = IntentEstimator()
    est.set_goals(GOALS)
    assert est.click(4.0, 3.0, 1.0) == (None, 'click_before_start')
    est.set_paths(build_paths(GOALS.xy, path_model='euclidean'), GOALS)
    est.pose(0.0, 0.0, 0.0, 0.0)
    assert est.click(-1.0, 0.0, 0.1) == (None, 'click_far_from_goals')
    assert est.click(4.0, 3.0, 0.1, frame_ok=False) == (None, 'click_wrong_frame')
    assert est.click(4.0, 3.0, 0.1) == (0, None)
    # It joins the first update stamped more than click_latency (0.2 s) after it.
    assert est.pose(0.0, 0.0, 0.0, 0.25).estimate == 1
    assert est.pose(0.0, 0.0, 0.0, 0.5).estimate == 0
    assert est.rejected == {'click_before_start': 1, 'click_far_from_goals': 1,
                            'click_wrong_frame': 1}


def test_bad_poses_counted_not_raised():
    est = running()
    est.pose(0.0, 0.0, 0.0, 5.0)
    assert est.pose(float('nan'), 0.0, 0.0, 5.3) is None
    assert est.pose(0.0, 0.0, 0.0, 4.9) is None                # slightly out of order
    assert est.rejected['pose_non_finite'] == 1
    assert est.rejected['pose_out_of_order'] == 1
    assert est.started == 5.0
    # A clock reset (new simulation): the filter restarts at the new time.
    assert est.pose(0.0, 0.0, 0.0, 0.5) is not None
    assert est.started == 0.5 and est.rejected['time_jump_back'] == 1


def test_no_goals_or_paths_yet():
    est = IntentEstimator()
    assert est.pose(0.0, 0.0, 0.0, 0.0) is None
    est.set_goals(GOALS)
    assert est.pose(0.0, 0.0, 0.0, 0.1) is None
    assert est.rejected == {'no_goals': 1, 'no_path_model': 1}


def test_new_goal_set_resets_and_stale_paths_are_ignored():
    est = running()
    for k in range(8):
        est.pose(0.0, 0.0, 0.0, 0.25 * k)
    other = GoalSet.from_points([(1.0, 1.0), (2.0, 2.0)])
    est.set_goals(other)
    assert not est.running
    assert est.set_paths(build_paths(GOALS.xy, path_model='euclidean'), GOALS) is False
    assert est.set_paths(build_paths(other.xy, path_model='euclidean'), other) is True
    first = est.pose(0.0, 0.0, 0.0, 3.0)
    assert first is not None and len(first.belief) == 2 and est.filter.updates == 1


def test_geodesic_paths_with_auto_normaliser():
    data = np.zeros((50, 100), dtype=np.int8)
    grid = OccupancyMap(data, 0.1, 0.0, 0.0)
    paths = build_paths(np.array([(1.0, 1.0)]), grid, 'geodesic', l_norm_auto=True)
    # No walls to inflate: the diagonal between the outermost cell centres.
    assert paths.l_norm == pytest.approx(math.hypot(9.9, 4.9), rel=0.02)
    with pytest.raises(ValueError, match='needs a map'):
        build_paths(np.array([(1.0, 1.0)]), None, 'geodesic')
    with pytest.raises(ValueError, match='unknown profile'):
        make_params('nope')
    with pytest.raises(ValueError, match="no filter constant 'w_theta'"):
        make_params('boir', w_theta=1.0)


def test_click_joins_the_first_update_stamped_after_it():
    est = running()
    for k in range(4):
        est.pose(0.0, 0.0, -0.7, 0.25 * k)          # facing C
    before = est.last_update.belief
    assert est.click(4.0, 3.4, 1.0) == (0, None)     # stamped with the next update's time
    same_time = est.pose(0.0, 0.0, -0.7, 1.0)
    later = est.pose(0.0, 0.0, -0.7, 1.25)
    # Whichever arrived first, a click and a pose of the same instant: not combined there.
    other = running()
    for k in range(5):
        other.pose(0.0, 0.0, -0.7, 0.25 * k)
    assert np.array_equal(same_time.belief, other.last_update.belief)
    assert later.belief[0] > before[0] and later.estimate == 0


# Side by side, 1.5 m apart, 8 m ahead: driving at B is little progress more toward B
# than toward A or C until close.
ROW = GoalSet(('A', 'B', 'C'), np.array([(8.0, 1.5), (8.0, 0.0), (8.0, -1.5)]))


def _drive_to_b(smoothing, jitter, seed=3):
    """Driving at 0.3 m/s from (0, 0) straight at B of ROW for 20 s, poses at 20 Hz with
    Gaussian jitter (m); the share of the updates after the first second that name B."""
    est = IntentEstimator(make_params('progress', pose_smoothing=smoothing))
    est.set_goals(ROW)
    est.set_paths(build_paths(ROW.xy, path_model='euclidean'), ROW)
    rng = np.random.default_rng(seed)
    named = []
    for k in range(400):
        t = 0.05 * k
        dx, dy = rng.normal(0.0, jitter, 2) if jitter else (0.0, 0.0)
        update = est.pose(0.015 * k + dx, dy, 0.0, t)
        if update is not None and t >= 1.0:
            named.append(ROW.names[update.estimate])
    return named.count('B') / len(named)


def test_pose_smoothing_keeps_jitter_from_reading_as_progress():
    # Exact poses: B throughout, smoothed or not.
    assert _drive_to_b(0.0, 0.0) == 1.0 and _drive_to_b(0.25, 0.0) == 1.0
    # A localiser whose every pose jitters by 10 cm: each pose as received, the jitter
    # reads as progress toward the side goals; averaged over 0.25 s, far less.
    raw = np.mean([_drive_to_b(0.0, 0.1, seed) for seed in range(5)])
    smooth = np.mean([_drive_to_b(0.25, 0.1, seed) for seed in range(5)])
    assert raw < 0.85 and smooth > 0.9


def test_pose_smoothing_follows_a_pose_after_a_gap_and_is_validated():
    est = IntentEstimator(make_params('progress', pose_smoothing=0.5), rate=20.0)
    est.set_goals(GOALS)
    est.set_paths(build_paths(GOALS.xy, path_model='euclidean'), GOALS)
    est.pose(0.0, 0.0, 0.0, 0.0)
    # 0.05 s later, 1 m on: the average moves 1 - e^-0.1 of the way.
    assert est.pose(1.0, 0.0, 0.0, 0.05).x == pytest.approx(1.0 - math.exp(-0.1))
    # After 10 s without poses the average is the pose just received.
    assert est.pose(3.0, 1.0, 0.0, 10.05).x == pytest.approx(3.0, abs=1e-6)
    with pytest.raises(ValueError, match='pose_smoothing'):
        make_params('progress', pose_smoothing=-0.1)
