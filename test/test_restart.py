"""A node killed and restarted rejoins and recovers its state from transient-local topics."""
import os
import signal

from geometry_msgs.msg import PointStamped, PoseArray, Twist
from nav_msgs.msg import Path
from std_msgs.msg import Float32MultiArray, Int32

from ros_harness import alive, child_pids, LATCHED, NodeProcess, Probe, RELIABLE, \
    still_alive

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, 'scenarios', 'three_goals.yaml')


def test_expert_recovers_map_and_target_after_a_kill():
    sim_time = {'use_sim_time': True}
    procs = [NodeProcess('sim_bridge', 'husky_sim', {'scenario': SCENARIO,
                                                     'camera_enabled': False}),
             NodeProcess('intent_inference', 'intent_filter', {**sim_time, 'scenario': SCENARIO}),
             NodeProcess('mi_control', 'control_mixer', {**sim_time, 'initial_loa': 2})]
    expert_params = {**sim_time, 'scenario': SCENARIO, 'target_source': 'intent'}
    expert = NodeProcess('mi_control', 'expert_planner', expert_params)
    probe = Probe()
    try:
        paths = probe.subscribe('/expert/path', Path, LATCHED)
        suggestions = probe.subscribe('/expert/cmd_vel', Twist, RELIABLE)
        probe.wait_for(lambda: paths.last is not None and len(paths.last.poses) > 5, 60,
                       'a path from the expert')
        expert.proc.send_signal(signal.SIGKILL)
        expert.wait(timeout=10)
        before = len(paths)
        # Restarted, it gets the map and the target goal from their latched topics.
        expert = NodeProcess('mi_control', 'expert_planner', expert_params)
        probe.wait_for(lambda: len(paths) > before and len(paths.last.poses) > 5, 60,
                       'a path from the restarted expert')
        probe.wait_for(lambda: suggestions.last is not None and suggestions.last.linear.x > 0.1,
                       30, 'a forward suggestion (the robot faces its goal)')
    finally:
        probe.close()
        codes = [p.stop() for p in procs + [expert]]
    assert codes == [0] * len(codes)


def test_a_killed_operator_resumes_its_leg_and_keeps_the_ground_truth(tmp_path):
    scenario = os.path.join(HERE, 'scenarios', 'change_with_click.yaml')
    sim_time = {'use_sim_time': True}
    procs = [NodeProcess('sim_bridge', 'husky_sim', {'scenario': scenario, 'camera_enabled': False,
                                                     'real_time_factor': 2.0}),
             NodeProcess('mi_control', 'control_mixer', {**sim_time, 'initial_loa': 1,
                                                         'resume_window': 0.0})]
    params = {**sim_time, 'scenario': scenario, 'profile': 'expert', 'seed': 1,
              'state_file': str(tmp_path / 'operator.json')}
    operator = NodeProcess('teleop_operator', 'sim_operator', params)
    probe = Probe()
    try:
        truth = probe.subscribe('/operator/true_goal', Int32, LATCHED)
        clicks = probe.subscribe('/clicked_point', PointStamped, RELIABLE)
        commands = probe.subscribe('/teleop/cmd_vel', Twist, RELIABLE)
        # Killed in its second leg (A, index 0), after that leg's click.
        probe.wait_for(lambda: truth.last is not None and truth.last.data == 0 and
                       len(clicks) == 1, 90, 'the second leg and its click')
        operator.proc.send_signal(signal.SIGKILL)
        operator.wait(timeout=10)
        before = len(truth)
        operator = NodeProcess('teleop_operator', 'sim_operator', params)
        probe.wait_for(lambda: len(truth) > before, 120, 'the restarted operator\'s true goal',
                       logs=procs + [operator])
        assert truth.last.data == 0 and 'resuming leg 2' in operator.output()
        probe.wait_for(lambda: 'task complete' in operator.output(), 90, 'the task to end',
                       logs=procs + [operator])
        assert len(clicks) == 1                          # the click is not made twice
        assert [m.data for m in truth.messages] == [1, 0, 0]
        assert any(m.linear.x > 0.1 for m in commands.messages[-200:])
        assert operator.wait(timeout=30) == 0            # done: it stops by itself
        assert not (tmp_path / 'operator.json').exists()
    finally:
        probe.close()
        codes = [p.stop() for p in procs + [operator]]
    assert codes == [0] * len(codes)


def test_a_restarted_intent_filter_announces_its_goals_again():
    procs = [NodeProcess('sim_bridge', 'husky_sim', {'scenario': SCENARIO,
                                                     'camera_enabled': False})]
    params = {'use_sim_time': True, 'scenario': SCENARIO}
    intent = NodeProcess('intent_inference', 'intent_filter', params)
    probe = Probe()
    try:
        goals = probe.subscribe('/intent/goals', PoseArray, LATCHED)
        beliefs = probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE)
        probe.wait_for(lambda: len(goals) > 0 and len(beliefs) > 4, 60, 'goals and beliefs')
        # It built its fields in a worker process, which is there while the node lives...
        workers = child_pids(intent.proc.pid)
        assert workers and all(alive(pid) for pid in workers)
        intent.proc.send_signal(signal.SIGKILL)
        intent.wait(timeout=10)
        # ...and goes with it, not left running orphaned.
        assert still_alive(workers, 10.0) == [], workers
        counts = (len(goals), len(beliefs))
        intent = NodeProcess('intent_inference', 'intent_filter', params)
        probe.wait_for(lambda: len(goals) > counts[0] and len(beliefs) > counts[1] + 4, 60,
                       'goals and beliefs from the restarted filter')
        assert [(p.position.x, p.position.y) for p in goals.last.poses] == \
            [(p.position.x, p.position.y) for p in goals.messages[0].poses]
    finally:
        probe.close()
        codes = [p.stop() for p in procs + [intent]]
    assert codes == [0] * len(codes)
