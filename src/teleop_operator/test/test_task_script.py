"""The task a person is given, leg by leg: when a leg begins and ends, what they are told."""
import os

import pytest
import yaml

from teleop_common.scenario import leg_plan, load_scenario, parse_scenario
from teleop_operator.task_script import TaskScript

SCENARIOS = os.path.join(os.path.dirname(__file__), '..', '..', '..', 'config', 'scenarios')


def scenario(name, task=None):
    path = os.path.join(SCENARIOS, name + '.yaml')
    if task is None:
        return load_scenario(path)
    with open(path, encoding='utf-8') as handle:
        spec = yaml.safe_load(handle)
    spec['task'] = task
    return parse_scenario(spec, path)


def test_legs_begin_at_the_first_pose_and_end_as_the_scenario_says():
    script = TaskScript(scenario('s1b'), seed=1)        # B for 10 s, then A until reached
    assert script.instruction() == 'Waiting for the task to start'
    first = script.step(0.5, 0.0, -3.0)
    assert (first.leg, first.goal, first.changed, first.done) == (0, 1, True, False)
    assert first.text == 'Leg 1/2: drive to B'
    assert not script.step(10.4, 0.0, 3.5).changed       # at B, but the leg is timed
    second = script.step(10.5, 0.0, 3.0)
    assert (second.leg, second.goal, second.changed) == (1, 0, True)
    assert second.text == 'Leg 2/2: drive to A'
    assert not script.step(20.0, -4.0, 2.7).changed      # 0.8 m from A: not there yet
    end = script.step(21.0, -4.0, 3.0)
    assert end.done and end.changed and script.done_at == 21.0
    assert end.goal == 0 and end.text.startswith('Task complete')
    after = script.step(30.0, 4.0, 3.5)
    assert after.done and not after.changed and script.done_at == 21.0


def test_a_leg_near_another_goal_ends_there_and_clicks_are_asked_for():
    task = {'clicks': True, 'legs': [{'goal': 'C', 'until': {'near_goal': 'B', 'distance': 1.0}},
                                     {'goal': 'A', 'click': False}]}
    script = TaskScript(scenario('s1b', task), seed=1)
    assert script.step(0.0, 0.0, -3.0).text == 'Leg 1/2: drive to C (click C first)'
    assert not script.step(5.0, 0.0, 2.0).changed        # 1.5 m from B
    step = script.step(6.0, 0.5, 3.0)
    assert step.changed and step.goal == 0 and step.text == 'Leg 2/2: drive to A'


def test_a_scripted_pause_is_told_while_it_lasts():
    script = TaskScript(scenario('m1_operator_distraction'), seed=1)
    assert script.step(5.0, *script.scenario.start[:2]).text == 'Leg 1/1: drive to A'
    paused = script.step(12.0, *script.scenario.start[:2]).text
    assert paused.endswith('; now stop and wait until t=32 s (as if distracted)')
    assert not script.step(32.0, *script.scenario.start[:2]).text.endswith('distracted)')
    slow = scenario('s1b', {'legs': [{'goal': 'A'}], 'pauses': [
        {'window': [2.0, 6.5], 'kind': 'slow', 'speed_factor': 0.5}]})
    script = TaskScript(slow, seed=1)
    assert script.step(3.0, 0.0, 0.0).text == ('Leg 1/1: drive to A; now drive at 50 % of your '
                                               'speed until t=6.5 s')


def test_random_legs_are_the_simulated_operators_for_the_same_seed():
    s4b = scenario('s4b')
    for seed in (1, 2, 3):
        script = TaskScript(s4b, seed)
        assert script.legs == leg_plan(s4b, seed)
        assert script.step(0.0, *s4b.start[:2]).goal == leg_plan(s4b, seed)[0][0]
    assert TaskScript(s4b, 1).legs != TaskScript(s4b, 2).legs


def test_a_restarted_script_carries_on_with_its_leg_and_refuses_one_it_does_not_have():
    script = TaskScript(scenario('s1b'), seed=1)
    script.resume(1, 10.0)
    step = script.step(12.0, 0.0, 0.0)
    assert (step.leg, step.goal, step.changed) == (1, 0, False)
    with pytest.raises(ValueError, match='no leg 2'):
        script.resume(2, 0.0)


def test_a_scenario_without_a_task_is_refused():
    with open(os.path.join(SCENARIOS, 's1b.yaml'), encoding='utf-8') as handle:
        spec = yaml.safe_load(handle)
    del spec['task']
    with pytest.raises(ValueError, match='has no task'):
        TaskScript(parse_scenario(spec, 's1b.yaml'), seed=1)


def test_a_clock_that_goes_back_neither_stretches_a_timed_leg_nor_replays_a_pause():
    script = TaskScript(scenario('s1b'), seed=1)        # B for 10 s, then A
    script.step(50.0, 0.0, -3.0)
    script.step(56.0, 0.0, -1.0)
    assert not script.step(0.5, 0.0, -4.0).changed      # the simulator restarted at 6 s
    assert not script.step(4.0, 0.0, -3.0).changed      # 9.5 s into the leg
    assert script.step(4.6, 0.0, -3.0).text == 'Leg 2/2: drive to A'
    paused = TaskScript(scenario('m1_operator_distraction'), seed=1)
    start = paused.scenario.start[:2]
    assert paused.step(12.0, *start).text.endswith('(as if distracted)')
    assert paused.step(40.0, *start).text == 'Leg 1/1: drive to A'
    assert paused.step(12.0, *start).text == 'Leg 1/1: drive to A'  # not replayed


def test_a_restarted_script_keeps_the_timeline_it_had():
    first = TaskScript(scenario('s1b'), seed=1)
    first.step(50.0, 0.0, -3.0)
    first.step(0.5, 0.0, -4.0)                          # the clock went back at 50 s
    again = TaskScript(scenario('s1b'), seed=1)
    again.resume(first.leg, first.started, first.timeline.state())
    assert not again.step(9.0, 0.0, -3.0).changed
    assert again.step(10.6, 0.0, -3.0).changed          # 10 s of the leg, on its timeline
    with pytest.raises(ValueError, match='Timeline'):
        TaskScript(scenario('s1b'), seed=1).resume(0, 0.0, {'offset': -5.0, 'last': 1.0})
