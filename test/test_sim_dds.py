"""husky_sim as its own process, observed and driven over real DDS."""
import math
import os
import time

import cv2
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
import numpy as np
import pytest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan
from std_msgs.msg import UInt32

from ros_harness import CLOCK, LATCHED, NodeProcess, Probe, RELIABLE, SENSOR, stamp_seconds

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, 'scenarios', 'facing_wall.yaml')
RATES = {'clock': 100.0, 'scan': 10.0, 'pose': 20.0, 'odom': 50.0, 'image': 10.0,
         'compressed': 10.0, 'camera_info': 10.0}
LASER_MOUNT_X = 0.25    # config/husky_sim.yaml: laser_mount_x


@pytest.fixture(scope='module')
def graph():
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': SCENARIO, 'seed': 3,
                                                  'real_time_factor': 1.0})
    probe = Probe()
    topics = {
        'clock': probe.subscribe('/clock', Clock, CLOCK),
        'scan': probe.subscribe('/scan', LaserScan, SENSOR),
        'pose': probe.subscribe('/pose', PoseStamped, SENSOR),
        'odom': probe.subscribe('/odom', Odometry, SENSOR),
        'image': probe.subscribe('/camera/image_raw', Image, SENSOR),
        'compressed': probe.subscribe('/camera/image_raw/compressed', CompressedImage, SENSOR),
        'camera_info': probe.subscribe('/camera/camera_info', CameraInfo, SENSOR),
        'collisions': probe.subscribe('/sim/collisions', UInt32, LATCHED),
    }
    cmd = probe.publisher('/cmd_vel', Twist, RELIABLE)
    try:
        probe.wait_for(lambda: len(topics['image']) > 2 and len(topics['scan']) > 2, 60,
                       'the simulator to publish')
        probe.wait_matched(cmd)
        yield sim, probe, topics, cmd
    finally:
        probe.close()
        code = sim.stop()
        assert code == 0, sim.output()[-3000:]


def sim_now(topics):
    return stamp_seconds(topics['clock'].last.clock)


def stamps(name, msgs):
    if name == 'clock':
        return [stamp_seconds(m.clock) for m in msgs]
    return [stamp_seconds(m.header.stamp) for m in msgs]


def test_every_topic_at_its_rate(graph):
    _, probe, topics, _ = graph
    first = {name: len(c) for name, c in topics.items()}
    t0 = sim_now(topics)
    probe.wait_for(lambda: sim_now(topics) > t0 + 4.0, 30, '4 s of simulated time')
    for name, rate in RATES.items():
        times = stamps(name, topics[name].messages[first[name]:])
        assert len(times) > 3, name
        measured = (len(times) - 1) / (times[-1] - times[0])
        assert measured == pytest.approx(rate, rel=0.2), name
    names = ('scan', 'pose', 'odom', 'image', 'camera_info')
    frames = {name: topics[name].last.header.frame_id for name in names}
    assert frames == {'scan': 'laser', 'pose': 'map', 'odom': 'odom', 'image': 'camera',
                      'camera_info': 'camera'}
    assert topics['odom'].last.child_frame_id == 'base_link'


def test_straight_ahead_beam_reads_the_wall(graph):
    _, _, topics, _ = graph
    scan = topics['scan'].last
    ahead = int(round(-scan.angle_min / scan.angle_increment))
    assert len(scan.ranges) == 360
    assert math.degrees(scan.angle_max - scan.angle_min) == pytest.approx(270.0)
    assert abs(scan.angle_min + ahead * scan.angle_increment) < scan.angle_increment / 2
    assert scan.ranges[ahead] == pytest.approx(2.00 - LASER_MOUNT_X, abs=0.03)
    # Beams to the side see the enclosing walls of the 10 m room, not the front wall.
    left = int(round((math.pi / 2 - scan.angle_min) / scan.angle_increment))
    assert scan.ranges[left] == pytest.approx(4.95, abs=0.05)


def test_camera_image_and_compressed_frame(graph):
    _, _, topics, _ = graph
    img = topics['image'].last
    assert (img.width, img.height, img.encoding, img.step) == (320, 240, 'rgb8', 960)
    rgb = np.frombuffer(bytes(img.data), dtype=np.uint8).reshape(240, 320, 3)
    assert rgb.std() > 10, 'image is uniform'
    by_stamp = {stamp_seconds(m.header.stamp): m for m in topics['compressed'].messages}
    comp = by_stamp[stamp_seconds(img.header.stamp)]
    assert 'jpeg' in comp.format
    decoded = cv2.imdecode(np.frombuffer(bytes(comp.data), dtype=np.uint8), cv2.IMREAD_COLOR)
    assert decoded.shape == (240, 320, 3)
    assert np.abs(cv2.cvtColor(decoded, cv2.COLOR_BGR2RGB).astype(int) - rgb).mean() < 6
    info = topics['camera_info'].last
    assert (info.width, info.height) == (320, 240)
    assert info.k[0] == pytest.approx(120 / math.tan(math.radians(30)))


def test_map_agrees_with_the_world(graph):
    _, probe, _, _ = graph
    # Transient local: a late subscriber still gets the map.
    grid_msgs = probe.subscribe('/map', OccupancyGrid, LATCHED)
    probe.wait_for(lambda: len(grid_msgs) > 0, 10, '/map')
    msg = grid_msgs.last
    info = msg.info
    assert (info.width, info.height, info.resolution) == (200, 200, pytest.approx(0.05))
    assert (info.origin.position.x, info.origin.position.y) == (-5.0, -5.0)
    data = np.asarray(msg.data, dtype=np.int8).reshape(200, 200)
    cols, rows = np.meshgrid(np.arange(200), np.arange(200))
    x, y = -5.0 + (cols + 0.5) * 0.05, -5.0 + (rows + 0.5) * 0.05
    # Independent geometry: the wall [2.0, 2.1] x [-1.55, 1.55], the box [-2.3, -1.7]^2,
    # and the enclosing walls 0.05 m either side of the bounds.
    wall = (abs(x - 2.05) < 0.05) & (abs(y) < 1.55)
    box = (abs(x + 2.0) < 0.3) & (abs(y) < 0.3)
    border = (abs(x) > 4.95) | (abs(y) > 4.95)
    inside = wall | box | border
    near_wall = (abs(x - 2.05) < 0.12) & (abs(y) < 1.62)
    near_box = (abs(x + 2.0) < 0.37) & (abs(y) < 0.37)
    near = near_wall | near_box | (abs(x) > 4.88) | (abs(y) > 4.88)
    assert (data[inside] == 100).all()
    assert (data[~near] == 0).all()
    assert set(np.unique(data)) == {0, 100}


def drive(probe, cmd, topics, linear, seconds):
    """Publish a constant command at 20 Hz for ``seconds`` of simulated time."""
    t0 = sim_now(topics)
    msg = Twist()
    msg.linear.x = linear
    while sim_now(topics) < t0 + seconds:
        cmd.publish(msg)
        time.sleep(0.05)
    return t0


def pose_at(topics, t):
    """The last /pose stamped at or before ``t``."""
    best = None
    for msg in topics['pose'].messages:
        if stamp_seconds(msg.header.stamp) <= t + 1e-6:
            best = msg
    return best.pose.position.x, best.pose.position.y


def test_drive_then_deadman_stops(graph):
    _, probe, topics, cmd = graph
    x0, _ = topics['pose'].last.pose.position.x, None
    t0 = sim_now(topics)
    msg = Twist()
    msg.linear.x = 0.3
    cmd.publish(msg)
    start = None
    while True:
        cmd.publish(msg)
        moving = [m for m in topics['odom'].messages if m.twist.twist.linear.x > 1e-3]
        if moving and start is None:
            start = stamp_seconds(moving[0].header.stamp) - 0.01
        if start is not None and sim_now(topics) >= start + 2.0:
            break
        time.sleep(0.05)
        assert sim_now(topics) < t0 + 10, 'the robot never moved'
    end = start + 2.0
    x1, y1 = pose_at(topics, end)
    # 0.3 m/s for 2 s moves 0.6 m (the 3 m/s^2 ramp costs 1.5 cm).
    assert x1 - x0 == pytest.approx(0.6, rel=0.1)
    assert abs(y1) < 0.01
    # No more commands: the deadman stops the robot within 0.5 s (+ braking).
    probe.wait_for(lambda: sim_now(topics) > end + 2.0, 10, '2 s after the last command')
    x2, _ = pose_at(topics, end + 1.0)
    x3, _ = pose_at(topics, end + 2.0)
    assert x3 == pytest.approx(x2, abs=1e-4), 'still moving 1 s after the deadman'
    assert 0.05 < x2 - x1 < 0.25
    assert topics['odom'].last.twist.twist.linear.x == pytest.approx(0.0, abs=1e-6)


def test_non_finite_command_is_dropped(graph):
    sim, probe, topics, cmd = graph
    x0 = topics['pose'].last.pose.position.x
    msg = Twist()
    msg.linear.x = float('nan')
    t0 = sim_now(topics)
    while sim_now(topics) < t0 + 1.0:
        cmd.publish(msg)
        time.sleep(0.05)
    assert topics['pose'].last.pose.position.x == pytest.approx(x0, abs=1e-6)
    probe.wait_for(lambda: 'dropped a /cmd_vel with non-finite values' in sim.output(), 10,
                   'the dropped command to be logged')


def test_backing_into_the_box_counts_one_collision(graph):
    _, probe, topics, cmd = graph
    probe.wait_for(lambda: len(topics['collisions']) > 0, 5, '/sim/collisions')
    before = topics['collisions'].last.data
    assert before == 0
    drive(probe, cmd, topics, 0.5, 0.5)     # forward in free space: no contact
    assert topics['collisions'].last.data == before
    t0 = sim_now(topics)
    msg = Twist()
    msg.linear.x = -0.8
    while topics['collisions'].last.data == before:
        cmd.publish(msg)
        time.sleep(0.05)
        assert sim_now(topics) < t0 + 10, 'never reached the box'
    drive(probe, cmd, topics, -0.8, 1.0)    # keep pushing against it
    assert topics['collisions'].last.data == before + 1
    x = topics['pose'].last.pose.position.x
    assert x == pytest.approx(-1.7 + 0.5, abs=0.08)   # rear bumper at the box face
