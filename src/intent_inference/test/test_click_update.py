"""Clicks as updates of their own (``click_update``): at once, in order, whatever the
arrival order."""
import numpy as np
import pytest

from intent_inference.estimator import build_paths, IntentEstimator, make_params
from intent_inference.goals import GoalSet
from teleop_common.contract import LOA

GOALS = GoalSet(('A', 'B', 'C'), np.array([(4.0, 3.5), (4.0, 0.0), (4.0, -3.5)]))


def running(profile='boir', rate=None, click_update=True):
    est = IntentEstimator(make_params(profile), rate, click_update=click_update)
    est.set_goals(GOALS)
    est.set_paths(build_paths(GOALS.xy, path_model='euclidean'), GOALS)
    return est


def drive(est, times):
    """Poses toward C at the given stamps; returns every update made, in order."""
    made = []
    for t in times:
        est.pose(0.1 * t, -0.1 * t, -0.7, t)
        made += est.take_updates()
    return made


POSES = [round(0.05 * k, 2) for k in range(41)]     # 20 Hz for 2 s


def test_a_click_is_an_update_of_its_own_at_once():
    est = running()
    drive(est, POSES[:21])                            # up to 1.0 s, facing C
    assert est.last_update.estimate == 2
    assert est.click(4.0, 3.4, 1.1) == (0, None)
    made = est.take_updates()
    assert [(u.kind, u.t, u.estimate) for u in made] == [('click', 1.1, 0)]
    assert made[0].belief[0] > 0.75
    # The updates after it weigh the click on.
    after = drive(est, POSES[21:])
    assert after and all(u.kind == 'update' and u.estimate == 0 for u in after)
    # Without click_update it waits for the first update stamped 0.2 s after it.
    plain = running(click_update=False)
    drive(plain, POSES[:21])
    plain.click(4.0, 3.4, 1.1)
    assert plain.take_updates() == []
    assert plain.pose(0.125, -0.125, -0.7, 1.25).estimate == 2
    assert plain.pose(0.15, -0.15, -0.7, 1.5).estimate == 0


def test_the_same_click_before_or_after_its_poses_gives_the_same_beliefs():
    in_time = running()
    drive(in_time, POSES[:21])
    in_time.click(4.0, 3.4, 1.02)
    first = in_time.take_updates() + drive(in_time, POSES[21:])
    late = running()
    made = drive(late, POSES[:33])                    # the click comes after 1.6 s of poses
    late.click(4.0, 3.4, 1.02)
    rerun = late.take_updates()
    assert late.adjusted['click_replayed'] == 1
    assert [u.kind for u in rerun] == ['rerun']
    made += drive(late, POSES[33:])
    expected = {u.t: u.belief for u in first}
    np.testing.assert_allclose(rerun[0].belief, expected[1.5])
    for u in made[-2:]:
        np.testing.assert_allclose(u.belief, expected[u.t])
    # The beliefs published before it arrived could not know it.
    assert made[5].estimate == 2 and expected[1.25][0] > 0.9


def test_a_click_stamped_past_the_next_update_is_made_at_once_and_again_after_it():
    est = running()
    drive(est, POSES[:22])                            # up to 1.05 s; the next update 1.25
    est.click(4.0, 3.4, 1.3)
    early = est.take_updates()
    assert [(u.kind, u.t, u.estimate) for u in early] == [('click', 1.3, 0)]
    assert [u.kind for u in drive(est, [1.1, 1.15, 1.2])] == []
    # The update at 1.25 s comes before the click: the click is taken back, then made
    # again after it, from that update's belief.
    made = drive(est, [1.25])
    assert est.adjusted['click_after_late_pose'] == 1
    assert [(u.kind, u.t) for u in made] == [('update', 1.25), ('click', 1.3)]
    assert made[0].estimate == 2 and made[1].estimate == 0
    assert not np.allclose(made[1].belief, early[0].belief)
    # Delivered after the poses instead: the same beliefs.
    other = running()
    drive(other, POSES[:22] + [1.1, 1.15, 1.2, 1.25])
    other.click(4.0, 3.4, 1.3)
    again = other.take_updates()
    assert [(u.kind, u.t) for u in again] == [('click', 1.3)]
    np.testing.assert_array_equal(again[0].belief, made[1].belief)
    assert 'click_after_late_pose' not in other.adjusted
    after = drive(est, POSES[26:]), drive(other, POSES[26:])
    for ours, theirs in zip(*after):
        np.testing.assert_array_equal(ours.belief, theirs.belief)
    # An update stamped after the click leaves it where it is.
    est.click(4.0, 0.0, 2.1)
    drive(est, [2.05, 2.1])
    assert est.adjusted['click_after_late_pose'] == 1


def test_a_click_is_made_at_once_while_no_pose_comes():
    est = running()
    drive(est, POSES[:21])                            # the robot stops sending poses at 1 s
    est.click(4.0, 3.4, 3.0)
    assert [(u.kind, u.estimate) for u in est.take_updates()] == [('click', 0)]


def test_a_click_names_its_goal_while_autonomy_drives():
    est = running('progress')
    drive(est, POSES[:11])
    est.loa(LOA.AUTONOMY, 0.5)
    held = drive(est, POSES[11:21])
    assert held[-1].held and held[-1].estimate == 2
    est.click(4.0, 3.4, 1.02)
    assert est.take_updates()[0].estimate == 0
    assert all(u.estimate == 0 for u in drive(est, POSES[21:]))


@pytest.mark.parametrize('profile', ['boir', 'progress'])
def test_four_and_twenty_hertz_take_a_click_alike(profile):
    beliefs = []
    for rate in (4.0, 20.0):
        est = running(profile, rate)
        drive(est, POSES[:21])
        est.click(4.0, 3.4, 1.02)
        beliefs.append(est.take_updates()[0].belief)
        drive(est, POSES[21:])
        beliefs.append(est.last_update.belief)
    np.testing.assert_allclose(beliefs[0], beliefs[2], atol=0.05)
    np.testing.assert_allclose(beliefs[1], beliefs[3], atol=0.05)
    if profile == 'progress':      # the click sets aside what came before it
        assert beliefs[0][0] == pytest.approx(0.95) == beliefs[2][0]


def test_a_late_click_whose_updates_are_gone_counts_from_now():
    est = running()
    drive(est, POSES[:21])
    # A new map for the same goals: the updates kept for re-runs are dropped.
    est.set_paths(build_paths(GOALS.xy, path_model='euclidean'), GOALS)
    est.click(4.0, 3.4, 0.6)
    made = est.take_updates()
    assert est.adjusted['click_late'] == 1 and 'click_replayed' not in est.adjusted
    assert [(u.kind, u.estimate) for u in made] == [('click', 0)]


def test_clicks_stamped_past_the_next_update_are_bounded():
    est = running()
    drive(est, POSES[:2])                             # the next update is due at 0.25 s
    stamps = [round(0.3 + 0.01 * k, 2) for k in range(105)]
    for t in stamps:
        est.click(4.0, 3.4, t)
    assert est.adjusted['click_queue_full'] == 5      # the 5 oldest dropped
    kept = stamps[5:]
    # Each update makes again the clicks stamped after it.
    for t in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5):
        made = drive(est, [t])
        assert [u.kind for u in made].count('click') == sum(c >= t for c in kept)
    # The same beliefs as the same clicks delivered once their poses have come.
    other = running()
    drive(other, POSES[:2])
    for t in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5):
        drive(other, [t])
        for c in kept:
            if t <= c < t + 0.25:
                other.click(4.0, 3.4, c)
    np.testing.assert_allclose(other.last_update.belief, est.last_update.belief)
