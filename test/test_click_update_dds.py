"""intent_filter as a process over real DDS, the robot standing still and its pose source
silent: by default (click_update) a click still shows in the belief at once; with
click_update false it waits for the update that takes it, which no pose makes."""
import os
import time

from geometry_msgs.msg import PointStamped, PoseStamped
from nav_msgs.msg import OccupancyGrid
import pytest
from rclpy.time import Time
from std_msgs.msg import Float32MultiArray, Int32

from ros_harness import LATCHED, NodeProcess, Probe, RELIABLE, SENSOR
from teleop_common import contract
from teleop_common.contract import qos_profile
from teleop_common.ros_convert import occupancy_to_msg, yaw_to_quaternion
from teleop_common.scenario import load_scenario

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, 'scenarios', 'three_goals.yaml')


def pose_msg(probe, x, y, yaw):
    msg = PoseStamped()
    msg.header.frame_id = 'map'
    msg.header.stamp = probe.node.get_clock().now().to_msg()
    msg.pose.position.x, msg.pose.position.y = x, y
    msg.pose.orientation = yaw_to_quaternion(yaw)
    return msg


@pytest.mark.parametrize('click_update', [None, False], ids=['default', 'waiting'])
def test_a_click_on_a_standing_robot_whose_poses_stopped(click_update):
    scenario = load_scenario(SCENARIO)
    params = {'scenario': SCENARIO}
    if click_update is not None:
        params['click_update'] = click_update
    intent = NodeProcess('intent_inference', 'intent_filter', params)
    probe = Probe()
    try:
        beliefs = probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE)
        grid = probe.publisher('/map', OccupancyGrid, LATCHED)
        grid.publish(occupancy_to_msg(scenario.world.rasterise(0.05), 'map'))
        pose = probe.publisher('/pose', PoseStamped, SENSOR)
        click = probe.publisher('/clicked_point', PointStamped)
        probe.wait_matched(click, 30)
        # Poses at 20 Hz until the filter has made a few updates; then none.
        x, y, yaw = scenario.start
        deadline = time.monotonic() + 60
        while len(beliefs) < 3:
            assert time.monotonic() < deadline, intent.output()[-3000:]
            pose.publish(pose_msg(probe, x, y, yaw))
            time.sleep(0.05)
        time.sleep(0.5)
        before = len(beliefs)
        assert beliefs.last.data[2] < 0.5
        msg = PointStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = probe.node.get_clock().now().to_msg()
        msg.point.x, msg.point.y = -3.8, 0.2           # near C
        click.publish(msg)
        probe.wait_for(lambda: 'selects goal C' in intent.output(), 10, 'the click taken')
        if click_update is None:
            probe.wait_for(lambda: len(beliefs) > before, 5, 'the click\'s own belief')
            assert beliefs.last.data[2] > 0.5
        else:
            time.sleep(2.0)
            assert len(beliefs) == before, 'a belief without a pose to update at'
    finally:
        probe.close()
        assert intent.stop() == 0, intent.output()[-3000:]


@pytest.mark.parametrize('lead', [1.5, 0.0], ids=['stamped-ahead', 'stamped-now'])
def test_a_click_stamped_ahead_of_the_poses_shows_steadily(lead):
    """A tool whose clock runs ahead of the poses' (by less than the 5 s taken as another
    clock): each update before the click's stamp is made without it and the click made
    again after it; only the belief with the click is published, so it never goes back."""
    scenario = load_scenario(SCENARIO)
    intent = NodeProcess('intent_inference', 'intent_filter', {'scenario': SCENARIO})
    probe = Probe()
    try:
        beliefs = probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE)
        # Deep enough to keep every change, however quickly they follow each other.
        named = probe.subscribe('/intent/goal', Int32, qos_profile(contract.LATCHED, 50))
        grid = probe.publisher('/map', OccupancyGrid, LATCHED)
        grid.publish(occupancy_to_msg(scenario.world.rasterise(0.05), 'map'))
        pose = probe.publisher('/pose', PoseStamped, SENSOR)
        click = probe.publisher('/clicked_point', PointStamped)
        probe.wait_matched(click, 30)
        x, y, yaw = scenario.start           # standing still, facing A, away from C

        def poses_for(seconds):
            end = time.monotonic() + seconds
            while time.monotonic() < end:
                pose.publish(pose_msg(probe, x, y, yaw))
                time.sleep(0.05)

        deadline = time.monotonic() + 60
        while len(beliefs) < 3:
            assert time.monotonic() < deadline, intent.output()[-3000:]
            poses_for(0.05)
        poses_for(0.5)
        assert beliefs.last.data[2] < 0.5
        msg = PointStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = Time(seconds=probe.node.get_clock().now().nanoseconds * 1e-9
                                + lead).to_msg()
        msg.point.x, msg.point.y = -3.8, 0.2           # near C
        before, goals_before = len(beliefs), len(named)
        click.publish(msg)
        probe.wait_for(lambda: len(beliefs) > before, 5, 'the click\'s own belief')
        poses_for(lead + 1.0)                          # past the click's stamp
        # At 4 Hz, about ten updates, six of them before the click's stamp, unless the
        # machine is slow to deliver them.
        deadline = time.monotonic() + 20
        while len(beliefs) < before + 4 * lead + 2:
            assert time.monotonic() < deadline, intent.output()[-3000:]
            poses_for(0.05)
        after = [m.data[2] for m in beliefs.messages[before:]]
        assert min(after) > 0.5, f'the belief went back on the click: P(C) {after}'
        assert [m.data for m in named.messages[goals_before:]] == [2]
    finally:
        probe.close()
        assert intent.stop() == 0, intent.output()[-3000:]
