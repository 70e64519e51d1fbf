"""The progress likelihood on hand-made maps: progress, not nearness, names the goal."""
import math

import numpy as np
import pytest

from teleop_common.distance_field import DistanceFields, FieldConfig
from teleop_common.grid_paths import wrap
from intent_inference.estimator import build_paths, IntentEstimator, make_params, Paths
from intent_inference.filter import FilterParams, GoalFilter, log_likelihood, PROFILES
from intent_inference.goals import GoalSet
from teleop_common.map_io import OccupancyMap

RES = 0.1
OPEN = FieldConfig(robot_radius=0.0, resolution=0.0)


def occupancy(width, height, walls=()):
    data = np.zeros((int(round(height / RES)), int(round(width / RES))), dtype=np.int8)
    for x0, y0, x1, y1 in walls:
        data[int(round(y0 / RES)):int(round(y1 / RES)),
             int(round(x0 / RES)):int(round(x1 / RES))] = 100
    return OccupancyMap(data, RES, 0.0, 0.0)


def running(goals, grid, profile='progress', rate=None, **overrides):
    est = IntentEstimator(make_params(profile, **overrides), rate)
    est.set_goals(goals)
    fields = DistanceFields.build(grid, goals.xy, OPEN)
    est.set_paths(Paths(fields, 25.0), goals)
    return est, fields


def descend(fields, goal, x, y, step=0.02):
    """Poses (x, y, yaw) down goal's field from (x, y), one per ``step`` metres."""
    out = []
    for _ in range(5000):
        bearing = fields.bearings(x, y)[goal]
        out.append((x, y, bearing))
        if fields.lookup(x, y)[goal] < 0.3:
            break
        x, y = x + step * math.cos(bearing), y + step * math.sin(bearing)
    return out


def drive(est, poses, speed=0.4, rate=20.0, t0=0.0):
    """Feed the poses at ``speed`` m/s, sampled at ``rate`` Hz; returns the updates."""
    step = math.hypot(poses[1][0] - poses[0][0], poses[1][1] - poses[0][1])
    every = max(1, int(round(speed / rate / step)))
    updates = []
    for k, (x, y, yaw) in enumerate(poses[::every]):
        update = est.pose(x, y, yaw, t0 + k / rate)
        if update is not None:
            updates.append(update)
    return updates


def test_progress_term_is_the_difference_of_path_lengths():
    p = FilterParams(w_l=0.0, beta=2.0, evidence_period=0.25)
    phi = np.zeros(3)
    out = log_likelihood(phi, [4.0, 5.5, 9.0], np.array([5.0, 5.0, 9.0]), 1.0, p)
    assert out - out[2] == pytest.approx([2.0, -1.0, 0.0])
    # Standing still: no progress evidence at all, only the angle term (equal here).
    still = log_likelihood(phi, [4.0, 5.5, 9.0], np.array([4.0, 5.5, 9.0]), 1.0, p)
    assert still == pytest.approx([0.0, 0.0, 0.0])
    near = FilterParams(w_l=0.0, near_radius=2.0, near_weight=1.5)
    assert log_likelihood(phi, [0.5, 1.0, 3.0], None, 1.0, near) == \
        pytest.approx([1.5 * 0.75, 1.5 * 0.5, 0.0])


def test_moving_down_a_goals_field_raises_it():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    for goal in (0, 1):
        est, fields = running(goals, grid)
        updates = drive(est, descend(fields, goal, 1.0, 5.0))
        beliefs = np.array([u.belief[goal] for u in updates])
        assert beliefs[-1] > 0.8
        # Rises along the way, not only at the end.
        assert np.mean(beliefs[len(beliefs) // 2:]) > np.mean(beliefs[:len(beliefs) // 4])
        assert updates[-1].estimate == goal


def test_crossing_a_cell_boundary_is_not_progress_toward_the_goal_beside():
    """S1A's start: three goals ahead, the robot starting on a cell boundary and drifting a
    tenth of a millimetre across it as it drives straight at B, the middle one."""
    grid = occupancy(14.0, 10.0)
    goals = GoalSet(('A', 'B', 'C'), np.array([(3.0, 8.5), (7.0, 8.5), (11.0, 8.5)]))
    poses = [(7.0 - 1e-6 + 1e-4 * k, 1.0 + 0.015 * k, math.pi / 2) for k in range(40)]
    named = {}
    for lookup in ('cell', 'bilinear'):
        est, _ = running(goals, grid, length_lookup=lookup)
        updates = [est.pose(x, y, yaw, k / 20.0) for k, (x, y, yaw) in enumerate(poses)]
        named[lookup] = [u.estimate for u in updates if u is not None][1:]
    # Read at the cell, the step into the next column reads as 10 cm toward C.
    assert 2 in named['cell']
    assert named['bilinear'] == [1] * len(named['bilinear'])


def test_standing_still_changes_nothing():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    # Standing still, the progress term adds nothing: the beliefs are those of the same
    # filter without it, update for update.
    runs = []
    for beta in (PROFILES['progress'].beta, 0.0):
        est, _ = running(goals, grid, beta=beta)
        runs.append([est.pose(2.0, 5.3, 0.2, 0.05 * k) for k in range(60)])
    updates = [(a, b) for a, b in zip(*runs) if a is not None]
    assert len(updates) == 12
    for with_progress, without in updates:
        assert np.array_equal(with_progress.belief, without.belief)
    # Moving, it does add something.
    moving = []
    for beta in (PROFILES['progress'].beta, 0.0):
        est, _ = running(goals, grid, beta=beta)
        for k in range(61):
            est.pose(2.0 + 0.02 * k, 5.3 - 0.01 * k, 0.2, 0.05 * k)
        moving.append(est.last_update.belief)
    assert not np.allclose(moving[0], moving[1])


def test_an_operator_who_stops_keeps_their_goal():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    kept = {}
    for transition_speed in (PROFILES['progress'].transition_speed, 0.0):
        est, _ = running(goals, grid, transition_speed=transition_speed)
        k = 0
        for k in range(60):                               # 3 s toward A
            est.pose(2.0 + 0.02 * k, 5.0 - 0.02 * k, -0.245, 0.05 * k)
        driving = est.last_update.belief[0]
        for j in range(1, 401):                           # then 20 s standing still
            est.pose(2.0 + 0.02 * k, 5.0 - 0.02 * k, -0.245, 0.05 * (k + j))
        kept[transition_speed] = (driving, est.last_update.belief[0])
    assert PROFILES['progress'].transition_speed > 0
    driving, after = kept[PROFILES['progress'].transition_speed]
    assert driving > 0.65 and after == pytest.approx(driving, abs=0.01)
    # Without it the Markov transition drifts the belief toward uniform meanwhile.
    driving, after = kept[0.0]
    assert after < driving - 0.2


def test_a_detour_round_a_wall_keeps_the_goal_ahead_of_the_goal_it_passes():
    # A wall from the south edge to y = 7 at x = 5; G is behind it, P on this side beside
    # the way up to the wall's end. The operator drives G's shortest path.
    grid = occupancy(12.0, 10.0, walls=[(4.9, 0.0, 5.1, 7.0)])
    goals = GoalSet(('G', 'P'), np.array([(8.0, 1.0), (2.0, 6.0)]))
    est, fields = running(goals, grid)
    poses = descend(fields, 0, 3.5, 1.0)
    updates = drive(est, poses)
    closest = min(updates, key=lambda u: math.hypot(u.x - 2.0, u.y - 6.0))
    assert math.hypot(closest.x - 2.0, closest.y - 6.0) < 3.0     # it does pass P
    after_start = [u for u in updates if u.t >= 2.0]
    assert all(u.estimate == 0 for u in after_start)
    # The original's path term names the goal it passes: this test can fail.
    boir, _ = running(goals, grid, profile='boir')
    assert any(u.estimate == 1 for u in drive(boir, poses))


def test_a_jump_of_the_fields_is_not_progress():
    # The robot starts in a pocket the map leaves unconnected (a box of walls round it: no
    # goal can be reached from there), then its pose comes out of it (a localisation jump,
    # a gap in a SLAM map). Every path length falls from unreachable_length to a few
    # metres: that is no evidence that it heads for the nearer goal.
    grid = occupancy(12.0, 10.0, walls=[(1.0, 4.3, 2.2, 4.5), (1.0, 5.5, 2.2, 5.7),
                                        (0.8, 4.3, 1.0, 5.7), (2.0, 4.3, 2.2, 5.7)])
    goals = GoalSet(('near', 'far'), np.array([(4.0, 5.0), (11.0, 5.0)]))
    beliefs = {}
    for slack in (PROFILES['progress'].progress_slack, 1e4):
        est, fields = running(goals, grid, progress_slack=slack)
        assert (fields.lookup(1.5, 5.0) >= 1000.0).all()
        est.pose(1.5, 5.0, 0.0, 0.0)
        beliefs[slack] = est.pose(2.5, 5.0, 0.0, 0.25).belief
    assert beliefs[PROFILES['progress'].progress_slack] == pytest.approx([0.5, 0.5])
    # Taken as progress, the jump would all but settle the belief: the test can fail.
    assert beliefs[1e4][0] > 0.999
    # Progress up to the distance moved counts in full.
    p = FilterParams(w_l=0.0, beta=2.0)
    lengths, previous = np.array([4.0, 5.9, 30.0]), np.array([5.0, 5.0, 20.0])
    clipped = log_likelihood(np.zeros(3), lengths, previous, 1.0, p, moved=1.0)
    assert clipped == pytest.approx(2.0 * np.array([1.0, -0.9, -1.0 - p.progress_slack]))


def test_four_and_twenty_hertz_agree():
    grid = occupancy(12.0, 10.0, walls=[(4.9, 0.0, 5.1, 7.0)])
    goals = GoalSet(('G', 'P', 'Q'), np.array([(8.0, 1.0), (2.0, 6.0), (10.0, 9.0)]))
    _, fields = running(goals, grid)
    poses = descend(fields, 0, 3.5, 1.0)
    runs = {}
    for rate in (4.0, 20.0):
        est, _ = running(goals, grid, rate=rate)
        runs[rate] = {round(u.t, 6): u for u in drive(est, poses)}
    common = sorted(set(runs[4.0]) & set(runs[20.0]))
    assert len(common) > 40
    diff = [np.abs(runs[4.0][t].belief - runs[20.0][t].belief).max() for t in common]
    same = [runs[4.0][t].estimate == runs[20.0][t].estimate for t in common]
    assert np.median(diff) < 0.05 and max(diff) < 0.15
    assert np.mean(same) >= 0.95
    # Steady progress toward G, then toward P, at 0.4 m/s: P takes over after the same
    # time at both rates; with the original's per-update weighting (the transition once
    # per update) 20 Hz forgets G and reacts several times sooner.
    takeover = {}
    for period in (0.25, 0.0):
        for rate in (4.0, 20.0):
            f = GoalFilter(goals.xy, PROFILES['progress'].with_overrides(
                evidence_period=period, rate=rate))
            lengths = np.array([9.0, 9.0, 9.0])
            k = 0
            while not (k / rate >= 5.0 and f.estimate == 1) and k < 60 * rate:
                k += 1
                lengths = lengths.copy()
                lengths[0 if k / rate < 5.0 else 1] -= 0.4 / rate
                f.update(np.zeros(3), lengths, k / rate, speed=0.4)
            takeover[period, rate] = k / rate - 5.0
    assert abs(takeover[0.25, 4.0] - takeover[0.25, 20.0]) <= 0.25
    assert takeover[0.0, 20.0] < takeover[0.0, 4.0] / 2


def test_belief_held_while_autonomy_drives():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    est, fields = running(goals, grid)
    towards_a = descend(fields, 0, 1.0, 5.0)
    updates = drive(est, towards_a[:100])
    held_at = updates[-1].belief
    t = updates[-1].t
    est.loa(2, t)
    # Autonomy drives toward B: the belief does not move.
    x, y, _ = towards_a[99]
    for k in range(1, 41):
        update = est.pose(x + 0.02 * k, y + 0.05 * k, math.atan2(5, 2), t + 0.05 * k)
        if update is not None:
            assert update.held and np.array_equal(update.belief, held_at)
    # A click still counts while held.
    est.click(10.0, 8.0, t + 2.1)
    clicked = est.pose(x + 0.9, y + 2.2, 1.2, t + 2.5)
    assert clicked.held and clicked.belief[1] > held_at[1]
    # Back in teleoperation, autonomy's motion is not counted as the operator's progress:
    # two estimators that differ only in where autonomy drove agree after the handback.
    a, b = running(goals, grid), running(goals, grid)
    for est_ in (a[0], b[0]):
        drive(est_, towards_a[:100])
        est_.loa(2, t)
    a[0].pose(x + 2.0, y, 0.0, t + 0.25)
    b[0].pose(x, y + 2.0, 0.0, t + 0.25)
    for est_ in (a[0], b[0]):
        est_.loa(1, t + 0.3)
        est_.pose(x + 1.0, y + 1.0, 0.5, t + 0.5)
    assert np.array_equal(a[0].last_update.belief, b[0].last_update.belief)


def test_the_same_click_before_or_after_its_pose_gives_the_same_belief():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    poses = [(1.0 + 0.02 * k, 5.0, 0.0, 0.05 * k) for k in range(100)]
    streams = []
    for click_first in (True, False):
        est, _ = running(goals, grid)
        beliefs = []
        for x, y, yaw, t in poses:
            if click_first and abs(t - 2.0) < 1e-9:
                est.click(10.0, 8.0, 1.98)
            update = est.pose(x, y, yaw, t)
            if not click_first and abs(t - 2.0) < 1e-9:
                est.click(10.0, 8.0, 1.98)      # stamped before the pose it arrives after
            if update is not None:
                beliefs.append(update.belief)
        assert est.adjusted['click_late'] == 0
        streams.append(np.array(beliefs))
    assert np.array_equal(streams[0], streams[1])
    assert streams[0][-1][1] > 0.5          # the click did count


def _session(est, poses, clicks, arrive, loa=()):
    """Feed ``poses``; click i of ``clicks`` (x, y, stamp) arrives after the pose stamped
    ``arrive[i]``, LOA change (t, level) at its time. Returns the updates' beliefs."""
    beliefs = []
    for x, y, yaw, t in poses:
        for when, level in loa:
            if abs(t - when) < 1e-9:
                est.loa(level, t)
        update = est.pose(x, y, yaw, t)
        if update is not None:
            beliefs.append((t, update.belief))
        for click, when in zip(clicks, arrive):
            if abs(t - when) < 1e-9:
                est.click(*click)
    return beliefs


def test_a_late_click_gives_the_belief_it_would_have_given_in_time():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    poses = [(1.0 + 0.02 * k, 5.0 - 0.01 * k, -0.2, round(0.05 * k, 2)) for k in range(120)]
    # Autonomy drives for a while around the click: held updates and a progress restart
    # among the updates a late click re-runs.
    loa = ((1.4, 2), (2.1, 1))
    click = (10.0, 8.0, 1.52)
    lateness = {'0.7 s late': 2.2, '3 s late': 4.5}
    runs = {}
    for name, arrive in (('in time', 1.5), ('none', -1.0), *lateness.items()):
        est, _ = running(goals, grid)
        runs[name] = _session(est, poses, [click], [arrive], loa)
        if name in lateness:
            # Well within the window of inputs kept: the stamp is kept, not clamped.
            assert est.adjusted == {'click_replayed': 1}
    in_time, none = dict(runs['in time']), dict(runs['none'])
    for name, arrive in lateness.items():
        late = dict(runs[name])
        # The updates published before the late click arrived could not know it; from
        # its arrival on the beliefs are the same, to the bit.
        after = [t for t in in_time if t > arrive]
        assert after and all(np.array_equal(in_time[t], late[t]) for t in after)
        assert not np.array_equal(late[1.75], in_time[1.75])
    # The click counted: without it the operator's heading toward A wins.
    assert in_time[after[0]][1] > 0.5 > none[after[0]][1]


def _loa_session(poses, changes, sent=True):
    """Feed ``poses`` (x, y, yaw, t), pose k sent at SENT0 + k * 8 ms; LOA change i of
    ``changes`` (level, sent after pose j, arrives after pose m) is delivered after pose m.
    Returns ({t: belief}, the estimator)."""
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    est, _ = running(goals, grid)
    est.loa(1, 0.0, SENT0 - 1 if sent else None)
    beliefs = {}
    for k, (x, y, yaw, t) in enumerate(poses):
        update = est.pose(x, y, yaw, t, SENT0 + 8_000_000 * k if sent else None)
        if update is not None:
            beliefs[t] = update
        for level, after, arrives in changes:
            if arrives == k:
                est.loa(level, t, SENT0 + 8_000_000 * after + 4_000_000 if sent else None)
    return beliefs, est


SENT0 = 1_797_000_000_000_000_000      # ns, a wall clock's DDS source timestamp


def test_an_loa_change_gives_the_same_belief_whether_it_arrives_before_or_after_its_poses():
    # Autonomy drives from after pose 40 (t 2.0 s) to after pose 70, toward B while the
    # operator had driven toward A.
    poses = [(1.0 + 0.02 * k, 5.0 - 0.01 * k, -0.3, round(0.05 * k, 2)) for k in range(40)]
    poses += [(1.8 + 0.02 * k, 4.6 + 0.04 * k, 1.1, round(2.0 + 0.05 * k, 2))
              for k in range(30)]
    poses += [(2.4 + 0.03 * k, 5.8 - 0.01 * k, -0.3, round(3.5 + 0.05 * k, 2))
              for k in range(40)]
    in_order, est = _loa_session(poses, [(2, 40, 40), (1, 70, 70)])
    assert est.adjusted == {}
    held = [t for t, u in in_order.items() if u.held]
    assert held[0] == 2.25 and held[-1] == 3.5
    # Updates are at every fifth pose: a change that arrives after one sent after it
    # re-runs the updates since.
    for name, changes, replayed in (('late', [(2, 40, 46), (1, 70, 75)], 2),
                                    ('early', [(2, 40, 38), (1, 70, 66)], 0),
                                    ('late between updates', [(2, 40, 40), (1, 70, 72)], 0)):
        other, est = _loa_session(poses, changes)
        arrived = poses[max(c[2] for c in changes)][3]
        # From the last change's arrival on, every belief is the in-order one to the bit
        # (a late change re-ran the updates it should have held or released).
        after = [t for t in in_order if t > arrived]
        assert all(np.array_equal(in_order[t].belief, other[t].belief) for t in after), name
        assert est.adjusted.get('loa_replayed', 0) == replayed, name
    # Without send times the order of arrival decides, and a late change gives another
    # belief: the comparison above can fail.
    unsent, _ = _loa_session(poses, [(2, 40, 46), (1, 70, 75)], sent=False)
    last = max(in_order)
    assert not np.array_equal(unsent[last].belief, in_order[last].belief)
    # The held stretch does not count autonomy's motion toward B.
    assert in_order[3.5].belief[1] < 0.5


def test_late_and_future_clicks_are_counted_not_queued_forever():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    est, fields = running(goals, grid)
    for k in range(21):
        est.pose(1.0, 5.0, 0.0, 0.05 * k)
    # A new map for the same goals: the updates before it are not re-run, so a click that
    # arrives late joins the next update instead.
    est.set_paths(Paths(fields, 25.0), goals)
    est.click(10.0, 8.0, 0.3)
    assert est.adjusted['click_late'] == 1 and 'click_replayed' not in est.adjusted
    est.click(10.0, 8.0, 1.7e9)                        # a wall-clock stamp
    assert est.adjusted['click_stamp_clamped'] == 1
    for k in range(21, 40):
        est.pose(1.0, 5.0, 0.0, 0.05 * k)
    assert est.filter.clicked == 1 and est.filter.t_click == pytest.approx(1.0)
    assert est._clicks == []
    for k in range(150):
        est.click(10.0, 8.0, 1.95 + 0.001 * k)
    assert len(est._clicks) <= 100 and est.adjusted['click_queue_full'] == 50


def test_profiles_and_their_constants():
    progress = PROFILES['progress']
    assert progress.beta > 0 and progress.evidence_period == 0.25
    assert progress.angle_model == 'path' and progress.w_l == 0
    assert PROFILES['boir'].beta == 0 and PROFILES['boir'].evidence_period == 0
    with pytest.raises(ValueError, match='mixture'):
        FilterParams(likelihood='mixture', beta=1.0)
    with pytest.raises(ValueError, match='beta must be >= 0'):
        FilterParams(beta=-1.0)
    one = GoalFilter([(1.0, 1.0)], progress)
    assert one.update([0.3], [4.0], 0.0).tolist() == [1.0]
    many = build_paths(np.random.default_rng(0).uniform(0, 10, (1000, 2)),
                       path_model='euclidean')
    f = GoalFilter(many.model.goals, progress)
    for k in range(10):
        belief = f.update(np.zeros(1000), many.model.lookup(0.1 * k, 0.0), 0.25 * k)
    assert belief.sum() == pytest.approx(1.0) and np.isfinite(belief).all()


def test_backing_away_is_no_progress_evidence():
    grid = occupancy(12.0, 10.0)
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    runs = []
    for beta in (PROFILES['progress'].beta, 0.0):
        est, _ = running(goals, grid, beta=beta)
        # Facing A, reversing away from it (and toward B's side) at 0.2 m/s.
        for k in range(41):
            est.pose(6.0 - 0.01 * k, 3.0 - 0.004 * k, math.atan2(-1.0, 4.0), 0.05 * k)
        runs.append(est.last_update.belief)
    assert np.array_equal(runs[0], runs[1])


def test_goals_the_evidence_cannot_tell_apart_are_named_steadily():
    phi = np.zeros(3)
    for margin in (0.0, 0.1):
        lengths = np.array([9.0, 5.0, 12.0])
        f = GoalFilter(np.array([(0.0, 9.0), (5.0, 0.0), (12.0, 0.0)]),
                       FilterParams(w_l=0.0, beta=1.0, tie_margin=margin))
        f.update(phi, lengths, 0.0)
        named = []
        # B and C gain alike (a shared corridor), with a little noise either way.
        for k in range(1, 41):
            noise = 0.01 * (-1) ** k
            lengths = lengths - np.array([-0.1, 0.1 + noise, 0.1 - noise])
            f.update(phi, lengths, k * 0.25)
            named.append(f.estimate)
        if margin:
            # Tied: the nearest, B, and it stays named.
            assert set(named) == {1}
        else:
            # The most probable flips with the noise.
            assert {1, 2} <= set(named)
            assert sum(a != b for a, b in zip(named, named[1:])) > 10
        # Real evidence for C names it in either case.
        for k in range(41, 50):
            lengths = lengths - np.array([0.0, -0.2, 0.2])
            f.update(phi, lengths, k * 0.25)
        assert f.estimate == 2
        if margin:
            # Shared progress again: the transition brings B and C level, and C, named
            # last, stays named rather than the nearer B.
            for k in range(50, 90):
                noise = 0.01 * (-1) ** k
                lengths = lengths - np.array([-0.1, 0.05 + noise, 0.05 - noise])
                f.update(phi, lengths, k * 0.25)
                assert f.estimate == 2
            assert f.belief[1] > 0.9 * f.belief[2]


def test_with_nothing_to_tell_goals_apart_the_first_listed_is_named_and_held():
    f = GoalFilter(np.array([(8.0, 0.0), (-8.0, 3.0)]),
                   FilterParams(w_l=0.0, beta=1.0, tie_margin=0.1))
    # No evidence at all (autonomy drives from the start): the first goal listed, though
    # the other is nearer, and it stays named while the belief is held.
    f.update(np.zeros(2), np.array([16.0, 3.0]), 0.0, held=True)
    assert f.estimate == 0
    for k, x in enumerate(np.linspace(-8.0, 0.0, 20)):
        f.update(np.zeros(2), np.array([8.0 - x, 3.0 + abs(x + 8.0)]), k * 0.25, held=True)
        assert f.estimate == 0
    three = GoalFilter(np.array([(0.0, 9.0), (5.0, 0.0), (12.0, 0.0)]),
                       FilterParams(w_l=0.0, beta=1.0, tie_margin=0.1))
    three.update(np.zeros(3), np.array([9.0, 5.0, 12.0]), 0.0)
    three.update(np.zeros(3), np.array([9.5, 4.5, 11.5]), 0.25)
    # A ruled out, B and C tied: the nearer, B; while held, B even once C is nearer.
    assert three.estimate == 1
    three.update(np.zeros(3), np.array([9.5, 6.0, 2.0]), 0.5, held=True)
    assert three.estimate == 1


def test_before_any_evidence_the_heading_names_the_goal_whatever_the_goals_order():
    # Three goals side by side ahead of a robot facing the middle one, B.
    goals = {'A': (-3.0, 6.0), 'B': (0.0, 6.0), 'C': (3.0, 6.0)}
    pose = (0.0, 0.0, math.pi / 2)

    def first_named(order, uniform_tie_break):
        xy = np.array([goals[name] for name in order])
        f = GoalFilter(xy, PROFILES['progress'].with_overrides(
            uniform_tie_break=uniform_tie_break))
        f.update(np.zeros(3), np.hypot(*(xy - pose[:2]).T), 0.0, pose=pose)
        assert np.ptp(f.belief) == 0
        return order[f.estimate]

    for order in ('ABC', 'CAB', 'BCA'):
        assert first_named(order, True) == 'B'
    # Without it the first listed is named: which goal depends on the goals file's order.
    assert [first_named(order, False) for order in ('ABC', 'CAB', 'BCA')] == ['A', 'C', 'B']


def test_tied_goals_are_ranked_by_the_original_cues():
    # A corridor along x: D behind a door beside the robot, F further along, X behind it.
    goals = np.array([(0.0, 3.0), (8.0, 0.0), (-8.0, 0.0)])

    def named(tie_break, yaws):
        f = GoalFilter(goals, FilterParams(w_l=0.0, beta=10.0, delta=0.02, tie_margin=0.1,
                                           tie_break=tie_break))
        lengths = np.array([5.0, 9.0, 7.0])
        out = []
        for k, yaw in enumerate(yaws):
            # D and F gain alike, X falls behind: D and F stay tied.
            f.update(np.zeros(3), lengths, k * 0.25, pose=(0.0, 0.0, yaw))
            out.append(f.estimate)
            lengths = lengths - np.array([0.1, 0.1, -0.1])
        assert f.belief[0] == pytest.approx(f.belief[1])
        assert f.belief[2] < 0.1 * f.belief[0]
        return out

    east, north = [0.0] * 12, [math.pi / 2] * 12
    # The original's terms: F is ahead (angle 0), D beside (90 degrees), 4 m nearer; the
    # angle decides, and the estimate follows the heading while nothing tells them apart.
    assert named('original', east)[2:] == [1] * 10
    assert named('original', east + north)[-10:] == [0] * 10
    # Nearest names D whichever way the robot faces.
    assert named('nearest', east)[2:] == [0] * 10
    assert named('nearest', north)[2:] == [0] * 10
    # Without a pose the lengths alone rank them: D.
    f = GoalFilter(goals, FilterParams(w_l=0.0, beta=1.0, tie_margin=0.1,
                                       tie_break='original'))
    f.update(np.zeros(3), np.array([5.0, 9.0, 7.0]), 0.0)
    f.update(np.zeros(3), np.array([4.9, 8.9, 7.1]), 0.25)
    assert f.estimate == 0
    with pytest.raises(ValueError, match='tie_break'):
        FilterParams(tie_break='farthest')


def test_toward_a_corner_two_goals_share_the_one_ahead_is_named():
    # A wall ends at (8.1, 6); behind it D, near the wall, and F further on, to the north-
    # east: both ways go round the wall's end, and the robot drives straight at it.
    grid = occupancy(16.0, 12.0, walls=[(8.0, 0.0, 8.2, 6.0)])
    goals = GoalSet(('D', 'F', 'X'), np.array([(9.5, 2.0), (14.0, 10.0), (0.5, 2.0)]))
    yaw = math.atan2(4.0, 3.1)
    poses = [(5.0 + 0.02 * k * math.cos(yaw), 2.0 + 0.02 * k * math.sin(yaw), yaw)
             for k in range(180)]
    named = {}
    for tie_break in ('original', 'nearest'):
        est, fields = running(goals, grid, tie_break=tie_break)
        updates = drive(est, poses)
        last = updates[-1]
        assert last.path_lengths[0] < last.path_lengths[1] - 2.0
        assert last.belief[0] == pytest.approx(last.belief[1], rel=0.1)
        assert last.belief[2] < 0.1
        named[tie_break] = {u.estimate for u in updates[4:]}
    # The original's angle term: F lies near the heading, D far off it.
    assert named == {'original': {1}, 'nearest': {0}}


def _turning(params, yaws, dt, held=()):
    """A filter that first learns goal 0 (1.5 m of progress), then stands still at the
    same place while the heading goes through ``yaws`` every ``dt`` s; the beliefs."""
    f = GoalFilter([(10.0, 0.0), (0.0, 10.0), (-10.0, 0.0)], params)
    phi = np.zeros(3)
    for k in range(7):
        f.update(phi, [10.0 - 0.25 * k, 14.0, 20.0], 0.25 * k, speed=1.0, pose=(0, 0, 0.0))
    learnt = f.belief.copy()
    out = []
    for k, yaw in enumerate(yaws):
        out.append(f.update(phi, [8.5, 14.0, 20.0], 1.5 + dt * (k + 1), speed=0.0,
                            held=k in held, pose=(0.0, 0.0, yaw)))
    return learnt, np.array(out)


def test_a_turn_spreads_the_belief_and_jitter_does_not():
    params = PROFILES['progress'].with_overrides(turn_scale=1.0, turn_deadband=0.1)
    quarter = np.linspace(0.0, math.pi / 2, 11)[1:]
    learnt, beliefs = _turning(params, quarter, 0.25)
    assert learnt[0] > 0.8
    # Standing still the transition is off: what spreads the belief is the turn, e^-1
    # per radian beyond the first 0.1 rad.
    keep = math.exp(-(math.pi / 2 - 0.1))
    assert beliefs[-1] == pytest.approx(keep * learnt + (1 - keep) / 3)
    assert np.all(np.diff(beliefs[:, 0]) <= 1e-12)
    # Heading jitter within the deadband counts for nothing.
    _, jitter = _turning(params, 0.05 * np.sin(np.arange(40)), 0.25)
    assert np.allclose(jitter, learnt)
    # Without turn_scale a turn changes nothing either.
    _, off = _turning(params.with_overrides(turn_scale=0.0), quarter, 0.25)
    assert np.allclose(off, learnt)


def test_a_turn_spreads_the_belief_alike_at_4_and_20_hz():
    params = PROFILES['progress'].with_overrides(turn_scale=1.0)
    _, slow = _turning(params, np.linspace(0.0, 2.0, 9)[1:], 0.25)
    _, fast = _turning(params, np.linspace(0.0, 2.0, 41)[1:], 0.05)
    assert slow[-1] == pytest.approx(fast[-1], abs=1e-12)
    assert slow[-1][0] < 0.5


def test_a_turn_while_autonomy_drives_does_not_count():
    params = PROFILES['progress'].with_overrides(turn_scale=1.0)
    quarter = np.linspace(0.0, math.pi / 2, 11)[1:]
    learnt, beliefs = _turning(params, quarter, 0.25, held=range(10))
    assert np.allclose(beliefs, learnt)
    # Taking over facing the new way: only turning from there on counts.
    _, after = _turning(params, np.concatenate([quarter, [math.pi / 2] * 3]), 0.25,
                        held=range(10))
    assert np.allclose(after[-1], learnt)


def test_a_change_of_goal_with_a_turn_on_the_spot_is_recognised_sooner():
    grid = occupancy(20.0, 12.0)
    goals = GoalSet(('A', 'B'), np.array([(8.0, 0.5), (18.0, 6.0)]))
    delays = {}
    for scale in (PROFILES['progress'].turn_scale, 0.0):
        est, fields = running(goals, grid, turn_scale=scale)
        # 5 m toward B, a turn on the spot to face A (a right angle), then on to A.
        to_b = descend(fields, 1, 2.0, 6.0)[:250]
        updates = drive(est, to_b)
        assert updates[-1].estimate == 1
        x, y, yaw = to_b[-1]
        t = updates[-1].t + 0.05
        heading_a = fields.bearings(x, y)[0]
        turn = wrap(heading_a - yaw)
        for k in range(1, 21):
            est.pose(x, y, yaw + turn * k / 20, t)
            t += 0.05
        changed = t
        after = drive(est, descend(fields, 0, x, y), t0=t)
        delays[scale] = next(u.t for u in after if u.estimate == 0) - changed
    assert delays[PROFILES['progress'].turn_scale] < 0.7 * delays[0.0]


def _kept_then_turned(click=False, **overrides):
    """F put alone ahead, then level with D (both gain alike for 20 s), then a turn on the
    spot toward D; the estimate and belief after each stage."""
    goals = np.array([(0.0, 6.0), (6.0, 0.0), (-8.0, -8.0)])     # D north, F east, X
    f = GoalFilter(goals, PROFILES['progress'].with_overrides(**overrides))
    if click:
        f.click(6.0, 0.0, 0.0)
    lengths, t, out = np.array([6.0, 6.0, 11.3]), 0.0, []
    for steps, gain in ((8, (0.0, 0.1, -0.05)), (80, (0.05, 0.05, -0.05))):
        for _ in range(steps):
            f.update(np.zeros(3), lengths, t, speed=0.4, pose=(0.0, 0.0, 0.0))
            lengths, t = lengths - np.array(gain), t + 0.25
        out.append((f.estimate, f.belief.copy()))
    for yaw in np.linspace(0.0, 1.2, 7)[1:]:
        f.update(np.zeros(3), lengths, t, speed=0.0, pose=(0.0, 0.0, yaw))
        t += 0.25
    return out + [(f.estimate, f.belief.copy())]


def test_a_turn_names_tied_goals_afresh_unless_the_kept_one_was_clicked():
    ahead, level, turned = _kept_then_turned()
    assert ahead[0] == 1 and ahead[1][1] > 1.2 * ahead[1][0]
    # D and F tied (within tie_margin), X far behind: F, which evidence put ahead, stays
    # named while they are level ...
    assert level[0] == 1 and level[1][0] > 0.8 * level[1][1] and level[1][2] < 0.2
    # ... until the operator turns toward D: the original's cues name D.
    assert turned[0] == 0
    _, _, kept = _kept_then_turned(turn_releases=False)
    assert kept[0] == 1
    assert np.allclose(kept[1], turned[1])       # the release names; the belief is the same
    # A clicked goal stays named through the turns of its route.
    _, clicked_level, clicked_turned = _kept_then_turned(click=True)
    assert clicked_level[0] == 1 and clicked_turned[0] == 1
    assert clicked_turned[1][0] > 0.8 * clicked_turned[1][1]     # still tied


def _command_session(commands, beta=2.0, deliver=None):
    """Drive toward A, then autonomy drives on toward A from pose 40 while the operator's
    ``commands`` ((v, w), sent after pose k) arrive after pose ``deliver(k)`` (default k).
    Returns ({t: update}, the estimator)."""
    goals = GoalSet(('A', 'B'), np.array([(10.0, 2.0), (10.0, 8.0)]))
    est, _ = running(goals, occupancy(12.0, 10.0), command_beta=beta)
    est.loa(1, 0.0, SENT0 - 1)
    poses = [(1.0 + 0.02 * k, 5.0 - 0.01 * k, -0.46, round(0.05 * k, 2)) for k in range(160)]
    updates = {}
    for k, (x, y, yaw, t) in enumerate(poses):
        update = est.pose(x, y, yaw, t, SENT0 + 50_000_000 * k)
        if update is not None:
            updates[t] = update
        if k == 40:
            est.loa(2, t, SENT0 + 50_000_000 * k + 1)
        for (v, w), after in commands:
            if (deliver or (lambda j: j))(after) == k:
                est.command(v, w, t, SENT0 + 50_000_000 * after + 2)
    return updates, est


def test_while_autonomy_drives_the_operators_command_toward_a_goal_raises_it():
    # The operator steers left, toward B (yaw -0.46 plus 1.5 rad/s for a second), every
    # 0.1 s from pose 44 on, while autonomy carries on toward A for 6 s.
    steer = [((0.4, 1.5), k) for k in range(44, 160, 2)]
    updates, est = _command_session(steer)
    held = [u for u in updates.values() if u.held]
    before = _command_session([])[0][held[0].t].belief
    assert before[0] > 0.5 and held[0].estimate == 0
    assert held[-1].belief[1] > 0.8 and held[-1].estimate == 1
    # What says nothing leaves the belief as it was when autonomy took over: a zero or
    # backward command, or command_beta 0.
    for commands, beta in (([((0.0, 1.5), k) for k in range(44, 160, 2)], 2.0),
                           ([((-0.4, 1.5), k) for k in range(44, 160, 2)], 2.0),
                           (steer, 0.0)):
        other, _ = _command_session(commands, beta)
        assert all(np.array_equal(u.belief, before) and u.estimate == 0
                   for u in other.values() if u.held), (commands[:1], beta)
    # A command counts for COMMAND_TIMEOUT after it was sent (pose 44, 2.2 s), no longer.
    once, _ = _command_session([((0.4, 1.5), 44)])
    moved = [u.t for u in once.values() if u.held and not np.array_equal(u.belief, before)]
    assert moved and len({tuple(u.belief) for u in once.values() if u.held and u.t > 2.7}) == 1
    # A bad message is counted, not read.
    for v, w, reason in ((math.nan, 0.0, 'command_non_finite'),
                         (1e308, -1e308, 'command_out_of_range')):
        est.command(v, w, 1.0)
        assert est.rejected[reason] == 1
    # Steering toward A, the way autonomy goes, keeps A.
    along, _ = _command_session([((0.4, 0.0), k) for k in range(44, 160, 2)])
    assert list(along.values())[-1].belief[0] > before[0]


def test_a_command_gives_the_same_belief_whether_it_arrives_before_or_after_its_poses():
    steer = [((0.4, 1.5), k) for k in range(44, 160, 2)]
    in_order, est = _command_session(steer)
    assert est.adjusted == {}
    # Each command delivered three poses late: the updates since its send time re-run.
    late, est = _command_session(steer, deliver=lambda k: k + 3)
    assert est.adjusted['command_replayed'] > 0
    arrived = 0.05 * (steer[-1][1] + 3)
    assert all(np.array_equal(in_order[t].belief, late[t].belief)
               for t in in_order if t > arrived + 1e-9)
    assert any(not np.array_equal(in_order[t].belief, late[t].belief) for t in in_order), \
        'the beliefs published before a late command arrived cannot know it'
