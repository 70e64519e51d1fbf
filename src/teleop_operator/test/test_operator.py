"""The simulated operator on a kinematic robot (no ROS, no physics): repeatable for a
seed, follows the script, clicks, pauses, watches autonomy."""
import math
import os

import numpy as np
import pytest
import yaml

from teleop_common.distance_field import FieldConfig, PlanningGrid
from teleop_operator.operator import AUTONOMY, leg_plan, OperatorProfile, SimOperator, TELEOP
from teleop_common.scenario import load_scenario, parse_scenario

CONFIG = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config')


def profile(name):
    with open(os.path.join(CONFIG, 'sim_operator.yaml'), encoding='utf-8') as handle:
        values = dict(yaml.safe_load(handle)['sim_operator']['ros__parameters'][name])
    values['via_points'] = int(values['via_points'])
    return OperatorProfile(**values)


def world(name):
    scenario = load_scenario(os.path.join(CONFIG, 'scenarios', name + '.yaml'))
    return scenario, PlanningGrid(scenario.world.rasterise(0.05), FieldConfig(robot_radius=0.45))


def drive(scenario, planning, who, seed, seconds=200.0, loa=lambda t: TELEOP):
    """Unicycle robot obeying the operator while it has control; returns the actions."""
    op = SimOperator(scenario, planning, profile(who), seed)
    x, y, yaw = scenario.start
    actions, t, dt = [], 0.0, 0.05
    while t < seconds:
        level = loa(t)
        a = op.step(t, x, y, yaw, level)
        actions.append((t, a, (x, y)))
        if a.done:
            break
        if level == TELEOP:
            x += a.linear * math.cos(yaw) * dt
            y += a.linear * math.sin(yaw) * dt
            yaw += a.angular * dt
        t += dt
    return actions


@pytest.fixture(scope='module')
def s1b():
    return world('s1b')


def test_same_seed_same_drive_other_seed_other_drive(s1b):
    runs = [drive(*s1b, 'novice', seed, 60.0) for seed in (4, 4, 5)]
    commands = [[(a.linear, a.angular) for _, a, _ in run] for run in runs]
    assert commands[0] == commands[1]
    assert commands[0] != commands[2]


@pytest.mark.parametrize('who', ['expert', 'novice', 'distracted'])
def test_follows_the_script_to_the_end(s1b, who):
    actions = drive(*s1b, who, 1)
    t, last, (x, y) = actions[-1]
    assert last.done
    truth = [a.true_goal for _, a, _ in actions]
    changes = [truth[0]] + [g for g, h in zip(truth[1:], truth) if g != h]
    assert changes == [1, 0]                      # B, then A
    switch = next(t for t, a, _ in actions if a.true_goal == 0)
    assert switch == pytest.approx(10.0, abs=0.06)   # leg 1 ends after 10 s
    assert math.hypot(x + 4.0, y - 3.5) <= 0.7       # reached A


def test_own_route_not_the_shortest_path():
    scenario, planning = world('s1a')        # open room: the shortest way is straight
    offsets = []
    for seed in range(1, 8):
        points = np.array([p for _, _, p in drive(scenario, planning, 'novice', seed)])
        (x0, y0), (x1, y1) = points[0], points[-1]
        # Distance of each point from the straight line start-end.
        off = np.abs((x1 - x0) * (points[:, 1] - y0) - (y1 - y0) * (points[:, 0] - x0)) / \
            np.hypot(x1 - x0, y1 - y0)
        offsets.append(off.max())
    expert = np.array([p for _, _, p in drive(scenario, planning, 'expert', 1)])
    # Its random via points: a way of its own (now and then nearly straight); the expert
    # profile (no via points) keeps close to the line.
    assert np.mean(offsets) > 0.4 and max(offsets) > 1.0
    assert np.max(np.abs(expert[:, 0] - expert[0, 0])) < 0.4


def test_profiles_behave_differently(s1b):
    expert = drive(*s1b, 'expert', 1, 60.0)
    statuses = set()
    for seed in (1, 2, 3):
        distracted = drive(*s1b, 'distracted', seed, 60.0)
        statuses |= {a.status for _, a, _ in distracted}
        assert len(distracted) > len(expert)            # it takes longer
    assert {'pausing', 'looking', 'reacting'} <= statuses
    assert {a.status for _, a, _ in expert} <= {'driving', 'reacting', 'done'}


def test_clicks_at_each_change_when_the_script_says_so():
    scenario, planning = world('s3b')
    actions = drive(scenario, planning, 'expert', 2, 300.0)
    clicks = [(t, a.click, a.true_goal) for t, a, _ in actions if a.click is not None]
    assert [goal for _, _, goal in clicks] == [0, 1, 2]
    for _, (cx, cy), goal in clicks:
        gx, gy = scenario.goals[goal][1:]
        assert math.hypot(cx - gx, cy - gy) < 1.0
    unclicked, _ = world('s3a')
    assert not any(a.click for _, a, _ in drive(unclicked, planning, 'expert', 2, 100.0))


def test_scripted_stop_and_random_legs():
    scenario, planning = world('m1_operator_distraction')
    actions = drive(scenario, planning, 'expert', 1, 40.0)
    during = [a for t, a, _ in actions if 12.5 < t < 31.5]
    assert during and all(a.linear == 0.0 and a.angular == 0.0 for a in during)
    s4a = load_scenario(os.path.join(CONFIG, 'scenarios', 's4a.yaml'))
    legs = [leg_plan(s4a, seed) for seed in range(6)]
    assert legs[0] == leg_plan(s4a, 0)
    assert len({tuple(g for g, _, _ in plan) for plan in legs}) > 1
    assert all(plan[0][0] != plan[1][0] for plan in legs)


def test_watches_autonomy_and_takes_control_back_when_it_goes_elsewhere(s1b):
    scenario, planning = s1b
    # Autonomy from t = 2 s; the robot does not move under it (it goes nowhere useful).
    actions = drive(scenario, planning, 'expert', 1, 20.0,
                    loa=lambda t: AUTONOMY if t >= 2.0 else TELEOP)
    watching = [a for t, a, _ in actions if t >= 2.0]
    assert all(a.status == 'watching' and a.linear == 0.0 for a in watching)
    requests = [t for t, a, _ in actions if a.loa_request == TELEOP]
    assert requests and 2.0 + 5.5 <= requests[0] <= 2.0 + 6.5
    assert all(b - a > 6.0 for a, b in zip(requests, requests[1:]))


def test_with_watch_steer_it_shows_its_own_way_while_autonomy_drives():
    scenario, planning = world('s1b')
    # S1b: B for 10 s, then A (to the left of the robot facing B). Autonomy from 2 s.
    steering = OperatorProfile(**{**vars(profile('expert')), 'watch_steer': 0.5})
    op = SimOperator(scenario, planning, steering, 1)
    x, y, yaw = scenario.start
    op.step(0.0, x, y, yaw)
    early = op.step(3.0, x, y, yaw, AUTONOMY)
    assert early.status == 'watching' and early.linear == pytest.approx(0.5 * steering.speed)
    assert abs(early.angular) < 0.3                       # B is straight ahead
    late = [op.step(t, x, y, yaw, AUTONOMY) for t in np.arange(10.0, 14.0, 0.05)]
    assert late[-1].true_goal == 0 and late[-1].angular > 0.3   # A: turn left
    # The mixer does not forward it, and it does not take the robot anywhere: the
    # robot's pose is the same, so is its take-back request.
    hands_off = SimOperator(scenario, planning, profile('expert'), 1)
    hands_off.step(0.0, x, y, yaw)
    times = [3.0] + list(np.arange(10.0, 14.0, 0.05))
    still = [hands_off.step(t, x, y, yaw, AUTONOMY) for t in times]
    assert all(a.linear == 0.0 and a.angular == 0.0 for a in still)
    assert [a.loa_request for a in still[1:]] == [a.loa_request for a in late]
    with pytest.raises(ValueError, match='watch_steer'):
        OperatorProfile(watch_steer=1.5)


def test_after_autonomy_it_drives_on_from_where_the_robot_is():
    scenario, planning = world('s1a')
    gx, gy = scenario.goals[1][1:]                        # B, straight ahead
    backs = []
    for seed in range(1, 6):
        op = SimOperator(scenario, planning, profile('distracted'), seed)
        op.step(0.0, *scenario.start)                     # plans its own way, via points
        # Autonomy takes the robot most of the way there; then the operator has it back.
        x, y, yaw = gx + 0.5, gy - 1.5, math.pi / 2
        op.step(1.0, x, y, yaw, AUTONOMY)
        handed = math.hypot(gx - x, gy - y)
        farthest, t = handed, 1.0
        while t < 30.0:
            a = op.step(t, x, y, yaw)
            if a.done:
                break
            x += a.linear * math.cos(yaw) * 0.05
            y += a.linear * math.sin(yaw) * 0.05
            yaw += a.angular * 0.05
            farthest, t = max(farthest, math.hypot(gx - x, gy - y)), t + 0.05
        backs.append(farthest - handed)
    # Not back to the via points it had in mind at the start, 2-3 m behind.
    assert max(backs) < 0.3, backs


def test_bad_profile_refused():
    with pytest.raises(ValueError, match='speed'):
        OperatorProfile(speed=0.0)
    with pytest.raises(ValueError, match='pause_max'):
        OperatorProfile(pause_min=5.0, pause_max=1.0)
    assert np.isfinite(profile('novice').heading_noise)


def test_backs_off_when_pushing_against_something(s1b):
    scenario, planning = s1b
    op = SimOperator(scenario, planning, profile('expert'), 1)
    actions = [op.step(0.05 * k, 0.0, -4.0, math.pi / 2) for k in range(200)]   # never moves
    statuses = [a.status for a in actions]
    first = statuses.index('backing off')
    assert 0.05 * first == pytest.approx(4.0, abs=0.1)
    backing = [a for a in actions[first:first + 25]]
    assert all(a.linear < 0 for a in backing[:20])


def test_a_restarted_operator_resumes_its_leg():
    scenario, planning = world('s3b')
    actions = drive(scenario, planning, 'expert', 2, 300.0)
    # Where the operator was 5 s into its second leg (heading for B, its click done).
    start_b = next(t for t, a, _ in actions if a.true_goal == 1)
    t, _, (x, y) = next(item for item in actions if item[0] >= start_b + 5.0)
    first = SimOperator(scenario, planning, profile('expert'), 2)
    for at, _, (px, py) in actions:
        if at > t:
            break
        first.step(at, px, py, 0.0)
    index, started, click_pending = first.progress()
    assert (index, click_pending) == (1, False) and started == pytest.approx(start_b)
    restarted = SimOperator(scenario, planning, profile('expert'), 2)
    restarted.resume(t, x, y, index, started, click_pending)
    action = restarted.step(t, x, y, 0.0)
    assert action.true_goal == 1 and action.click is None        # B again, no second click
    fresh = SimOperator(scenario, planning, profile('expert'), 2).step(t, x, y, 0.0)
    assert fresh.true_goal == 0                                    # from scratch: leg 1, A
    pending = SimOperator(scenario, planning, profile('expert'), 2)
    pending.resume(t, x, y, 1, started, True)
    assert pending.step(t, x, y, 0.0).click is not None            # a click still to come
    with pytest.raises(ValueError, match='no leg 7'):
        restarted.resume(t, x, y, 7, t, False)


def test_a_clock_that_goes_back_does_not_stretch_a_timed_leg(s1b):
    scenario, planning = s1b                    # B for 10 s, then A
    op = SimOperator(scenario, planning, profile('expert'), 1)
    x, y, yaw = scenario.start
    changed_at = None
    for k in range(300):
        t = 0.05 * k
        clock = t if t < 6.0 else t - 6.0       # the simulator restarted at 6 s
        a = op.step(clock, x, y, yaw)
        if a.true_goal == 0:
            changed_at = t
            break
        x += a.linear * math.cos(yaw) * 0.05
        y += a.linear * math.sin(yaw) * 0.05
        yaw += a.angular * 0.05
    assert changed_at == pytest.approx(10.0, abs=0.15)
    assert op.timeline.jumps == 1


def test_resumed_after_the_clock_went_back_a_timed_leg_keeps_its_length(s1b):
    # Killed 7 s into the 10 s leg to B; the simulator then restarted its clock, and the
    # operator is started again at a clock of 1 s with the timeline it kept. The change
    # to A comes after the leg's remaining 3 s, not after another 10.
    scenario, planning = s1b
    first = SimOperator(scenario, planning, profile('expert'), 1)
    x, y, yaw = scenario.start
    for k in range(141):
        assert first.step(0.05 * k, x, y, yaw).true_goal == 1
    index, started, click_pending = first.progress()
    restarted = SimOperator(scenario, planning, profile('expert'), 1)
    restarted.resume(1.0, x, y, index, started, click_pending, first.timeline.state())
    changes = [1.0 + 0.05 * k for k in range(300)
               if restarted.step(1.0 + 0.05 * k, x, y, yaw).true_goal == 0]
    assert changes[0] == pytest.approx(4.0, abs=0.1)
    stale = SimOperator(scenario, planning, profile('expert'), 1)
    stale.resume(1.0, x, y, index, started, click_pending, {'offset': 0.0, 'last': started})
    changes = [1.0 + 0.05 * k for k in range(300)
               if stale.step(1.0 + 0.05 * k, x, y, yaw).true_goal == 0]
    # The timeline as it was when the leg began (written only on a change): 6 s longer.
    assert changes[0] == pytest.approx(started + 10.0, abs=0.1)


def drive_blocked(scenario, planning, who, seed, seconds, give_up):
    """drive() with a robot that cannot move into obstacles (it stays where it is)."""
    op = SimOperator(scenario, planning, profile(who), seed, give_up=give_up)
    x, y, yaw = scenario.start
    actions, t, dt = [], 0.0, 0.05
    while t < seconds:
        a = op.step(t, x, y, yaw)
        actions.append((t, a, (x, y)))
        if a.done:
            break
        nx, ny = x + a.linear * math.cos(yaw) * dt, y + a.linear * math.sin(yaw) * dt
        if not scenario.world.blocked(nx, ny, margin=0.4):
            x, y = nx, ny
        yaw += a.angular * dt
        t += dt
    return op, actions


def test_gives_up_a_leg_it_cannot_reach_and_goes_on():
    # B is walled in on every side: free space, but no way to it.
    walls = [{'from': a, 'to': b, 'thickness': 0.2} for a, b in
             (([2, 2], [4, 2]), ([4, 2], [4, 4]), ([4, 4], [2, 4]), ([2, 4], [2, 2]))]
    spec = {'name': 'walled', 'world': {'bounds': [-5, -5, 5, 5], 'walls': walls},
            'robot': {'start': {'x': -3, 'y': -3}},
            'goals': [{'name': 'A', 'x': -3, 'y': 3}, {'name': 'B', 'x': 3, 'y': 3}],
            'task': {'legs': [{'goal': 'B'}, {'goal': 'A'}]}}
    scenario = parse_scenario(spec, 'walled.yaml')
    planning = PlanningGrid(scenario.world.rasterise(0.05), FieldConfig(robot_radius=0.45))
    op, actions = drive_blocked(scenario, planning, 'expert', 1, 200.0, give_up=20.0)
    assert op.unreachable_legs(-3.0, -3.0) == [0]
    gave_up = [(t, a) for t, a, _ in actions if a.gave_up is not None]
    assert [a.gave_up for _, a in gave_up] == [0] and op.given_up == [0]
    assert 20.0 < gave_up[0][0] < 60.0            # it drove at B for 20 s and more first
    assert gave_up[0][1].true_goal == 0            # and now heads for A
    t, last, (x, y) = actions[-1]
    assert last.done and math.hypot(x + 3.0, y - 3.0) <= 0.7


def test_never_gives_up_a_leg_it_is_getting_through_or_has_reached():
    scenario, planning = world('s2')               # round a wall: farther before closer
    op, actions = drive_blocked(scenario, planning, 'novice', 1, 300.0, give_up=15.0)
    assert actions[-1][1].done and op.given_up == []
    spec = {'name': 'wait', 'world': {'bounds': [-5, -5, 5, 5]},
            'robot': {'start': {'x': -3, 'y': -3}},
            'goals': [{'name': 'A', 'x': 2, 'y': 2}, {'name': 'B', 'x': -3, 'y': 3}],
            'task': {'legs': [{'goal': 'A', 'until': {'time': 80.0}}, {'goal': 'B'}]}}
    scenario = parse_scenario(spec, 'wait.yaml')
    planning = PlanningGrid(scenario.world.rasterise(0.05), FieldConfig(robot_radius=0.45))
    op, actions = drive_blocked(scenario, planning, 'expert', 1, 200.0, give_up=10.0)
    assert actions[-1][1].done and op.given_up == []
    switch = next(t for t, a, _ in actions if a.true_goal == 1)
    assert switch == pytest.approx(80.0, abs=0.06)  # it waited at A for the script's time


def test_give_up_time_checked():
    scenario, planning = world('s1a')
    with pytest.raises(ValueError, match='give_up'):
        SimOperator(scenario, planning, profile('expert'), 1, give_up=0.0)
