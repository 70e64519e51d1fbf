"""The intent filter installs on its own: teleop_common and intent_inference built alone
into a scratch install (no simulator, no pybullet needed), and the node runs there on the
ERL arena's recorded SLAM map and a stream of poses over real DDS."""
import math
import os
import subprocess
import sys
import time

from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid
import pytest
from rclpy.clock import Clock
from std_msgs.msg import Float32MultiArray, Int32, String

from ros_harness import LATCHED, Probe, RELIABLE, SENSOR, WORKSPACE
from teleop_common.map_io import load_map_yaml
from teleop_common.ros_convert import occupancy_to_msg, yaw_to_quaternion

SCENARIO = os.path.join(WORKSPACE, 'config', 'scenarios', 's4a.yaml')
MAP = os.path.join(WORKSPACE, 'config', 'maps', 'erl_arena.yaml')


@pytest.fixture(scope='module')
def scratch(tmp_path_factory):
    base = tmp_path_factory.mktemp('robot_side')
    env = {k: v for k, v in os.environ.items()
           if k not in ('AMENT_PREFIX_PATH', 'COLCON_PREFIX_PATH', 'PYTHONPATH')}
    build = subprocess.run(
        [os.path.join(os.path.dirname(sys.executable), 'colcon'), '--log-base',
         str(base / 'log'), 'build', '--base-paths', os.path.join(WORKSPACE, 'src'),
         '--build-base', str(base / 'build'), '--install-base', str(base / 'install'),
         '--packages-select', 'teleop_common', 'intent_inference',
         '--event-handlers', 'console_cohesion-', 'status-'],
        cwd=str(base), env=env, capture_output=True, text=True, timeout=600)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    install = base / 'install'
    assert sorted(p.name for p in install.iterdir() if p.is_dir()) == \
        ['intent_inference', 'teleop_common']
    site = 'lib/python%d.%d/site-packages' % sys.version_info[:2]
    env['AMENT_PREFIX_PATH'] = f'{install / "intent_inference"}:{install / "teleop_common"}'
    env['PYTHONPATH'] = f'{install / "intent_inference" / site}:{install / "teleop_common" / site}'
    return install, env


def test_only_the_ground_floor_and_the_filter_are_there(scratch):
    _, env = scratch
    probe = subprocess.run([sys.executable, '-c', 'import intent_inference.intent_filter_node, '
                            'teleop_common.contract; import sim_bridge'],
                           env=env, capture_output=True, text=True, timeout=60)
    assert "No module named 'sim_bridge'" in probe.stderr
    for absent in ('mi_control', 'teleop_sessions', 'teleop_operator'):
        check = subprocess.run([sys.executable, '-c', f'import {absent}'], env=env,
                               capture_output=True, text=True, timeout=60)
        assert check.returncode != 0, absent


def test_intent_node_runs_from_the_scratch_install(scratch, tmp_path):
    install, env = scratch
    exe = install / 'intent_inference' / 'lib' / 'intent_inference' / 'intent_filter'
    log = open(tmp_path / 'intent.log', 'w+')
    node = subprocess.Popen([str(exe), '--ros-args', '-p', f'scenario:={SCENARIO}', '-p',
                             'status_period:=0.0'], env=env, stdout=log,
                            stderr=subprocess.STDOUT, start_new_session=True)
    probe = Probe()
    try:
        names = probe.subscribe('/intent/goal_names', String, LATCHED)
        goal = probe.subscribe('/intent/goal', Int32, LATCHED)
        beliefs = probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE)
        pub_map = probe.publisher('/map', OccupancyGrid, LATCHED)
        pub_pose = probe.publisher('/pose', PoseStamped, SENSOR)
        pub_map.publish(occupancy_to_msg(load_map_yaml(MAP), 'map'))
        probe.wait_matched(pub_pose, 60)
        ready = time.monotonic() + 120
        while 'path lengths for 5 goals ready' not in read(log) and time.monotonic() < ready:
            time.sleep(0.2)
        assert 'path lengths for 5 goals ready' in read(log), read(log)[-3000:]
        # Drive east along the arena's south hall, from the start toward E (20.6, -16.3).
        clock = Clock()
        for k in range(200):
            msg = PoseStamped()
            msg.header.frame_id = 'map'
            msg.header.stamp = clock.now().to_msg()
            msg.pose.position.x, msg.pose.position.y = 13.0 + 0.02 * k, -16.0
            msg.pose.orientation = yaw_to_quaternion(math.atan2(-0.3, 7.6))
            pub_pose.publish(msg)
            time.sleep(0.05)
        probe.wait_for(lambda: len(beliefs) > 20, 20, 'beliefs')
        assert names.last.data.split('\n') == ['A', 'B', 'C', 'D', 'E']
        assert goal.last.data == 4, read(log)[-2000:]
        assert beliefs.last.data[4] > 0.5
    finally:
        probe.close()
        node.send_signal(2)
        code = node.wait(timeout=20)
        log.close()
    assert code == 0


def read(handle):
    handle.flush()
    with open(handle.name, encoding='utf-8') as f:
        return f.read()
