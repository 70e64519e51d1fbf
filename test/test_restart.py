"""A node killed and restarted rejoins and recovers its state from transient-local topics."""
import os
import signal

from geometry_msgs.msg import Twist
from nav_msgs.msg import Path

from ros_harness import LATCHED, NodeProcess, Probe, RELIABLE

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
