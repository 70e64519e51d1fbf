"""The direct CDR field reads (teleop_common.cdr: the session reader's, the nodes' pose
counts) agree with rosbags' full deserialisation."""
import math

import numpy as np
import pytest
from rosbags.typesys import get_typestore, Stores

from teleop_common.cdr import odom_stamp_speed, path_end, path_frame_end, pose_count, \
    pose_stamped, read_poses, twist_drive

TS = get_typestore(Stores.ROS2_JAZZY)
Header = TS.types['std_msgs/msg/Header']
Time = TS.types['builtin_interfaces/msg/Time']
Point = TS.types['geometry_msgs/msg/Point']
Quaternion = TS.types['geometry_msgs/msg/Quaternion']
Pose = TS.types['geometry_msgs/msg/Pose']
Vector3 = TS.types['geometry_msgs/msg/Vector3']
Twist = TS.types['geometry_msgs/msg/Twist']


def header(rng, k):
    # Frame ids of every length modulo 8 move the later fields across alignments.
    return Header(stamp=Time(sec=int(rng.integers(0, 10 ** 6)),
                             nanosec=int(rng.integers(0, 10 ** 9))), frame_id='f' * k)


def pose(rng, yaw=None):
    yaw = rng.uniform(-math.pi, math.pi) if yaw is None else yaw
    return Pose(position=Point(x=rng.normal(), y=rng.normal(), z=0.0),
                orientation=Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)))


def test_odometry_stamp_and_speed_match_rosbags():
    rng = np.random.default_rng(1)
    Odometry = TS.types['nav_msgs/msg/Odometry']
    for k in range(17):
        msg = Odometry(
            header=header(rng, k), child_frame_id='c' * (k * 3 % 11),
            pose=TS.types['geometry_msgs/msg/PoseWithCovariance'](
                pose=pose(rng), covariance=rng.normal(size=36)),
            twist=TS.types['geometry_msgs/msg/TwistWithCovariance'](
                twist=Twist(linear=Vector3(x=rng.normal(), y=0.0, z=0.0),
                            angular=Vector3(x=0.0, y=0.0, z=rng.normal())),
                covariance=rng.normal(size=36)))
        raw = bytes(TS.serialize_cdr(msg, 'nav_msgs/msg/Odometry'))
        back = TS.deserialize_cdr(raw, 'nav_msgs/msg/Odometry')
        stamp, speed = odom_stamp_speed(raw)
        assert stamp == back.header.stamp.sec + back.header.stamp.nanosec * 1e-9
        assert speed == back.twist.twist.linear.x == msg.twist.twist.linear.x


def test_the_last_pose_of_a_path_matches_rosbags():
    rng = np.random.default_rng(2)
    Path = TS.types['nav_msgs/msg/Path']
    PoseStamped = TS.types['geometry_msgs/msg/PoseStamped']
    for k in range(12):
        poses = [PoseStamped(header=header(rng, (k + j) % 9), pose=pose(rng))
                 for j in range(k)]
        raw = bytes(TS.serialize_cdr(Path(header=header(rng, k), poses=poses),
                                     'nav_msgs/msg/Path'))
        end = path_end(raw)
        assert pose_count(raw) == k
        assert path_frame_end(raw) == ('f' * k, end)
        if not poses:
            assert end is None
            continue
        last = TS.deserialize_cdr(raw, 'nav_msgs/msg/Path').poses[-1].pose.position
        assert end == (last.x, last.y) == (poses[-1].pose.position.x,
                                           poses[-1].pose.position.y)


def test_pose_and_twist_match_rosbags():
    rng = np.random.default_rng(3)
    PoseStamped = TS.types['geometry_msgs/msg/PoseStamped']
    for k in range(17):
        heading = rng.uniform(-math.pi, math.pi)
        msg = PoseStamped(header=header(rng, k), pose=pose(rng, heading))
        raw = bytes(TS.serialize_cdr(msg, 'geometry_msgs/msg/PoseStamped'))
        (stamp, x, y, yaw), frame = pose_stamped(raw)
        assert frame == 'f' * k
        assert stamp == msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        assert (x, y) == (msg.pose.position.x, msg.pose.position.y)
        assert yaw == pytest.approx(heading, abs=1e-12)
        twist = Twist(linear=Vector3(x=rng.normal(), y=1.0, z=2.0),
                      angular=Vector3(x=3.0, y=4.0, z=rng.normal()))
        raw = bytes(TS.serialize_cdr(twist, 'geometry_msgs/msg/Twist'))
        assert twist_drive(raw) == (twist.linear.x, twist.angular.z)


def test_a_truncated_path_is_refused_by_the_count():
    Path = TS.types['nav_msgs/msg/Path']
    raw = bytes(TS.serialize_cdr(Path(header=header(np.random.default_rng(4), 5), poses=[]),
                                 'nav_msgs/msg/Path'))
    with pytest.raises(ValueError, match='not a CDR Path or PoseArray'):
        pose_count(raw[:-4])
    with pytest.raises(ValueError, match='not a CDR nav_msgs/Path'):
        path_frame_end(raw[:10])


def test_a_goal_set_is_counted_and_read_only_within_the_limit():
    from geometry_msgs.msg import PoseArray as RclpyPoseArray
    PoseArray = TS.types['geometry_msgs/msg/PoseArray']
    rng = np.random.default_rng(5)
    for k in range(10):
        poses = [pose(rng) for _ in range(k)]
        raw = bytes(TS.serialize_cdr(PoseArray(header=header(rng, k), poses=poses),
                                     'geometry_msgs/msg/PoseArray'))
        assert pose_count(raw) == k
        msg, count = read_poses(raw, RclpyPoseArray, k)
        assert count == k and msg.header.frame_id == 'f' * k
        assert [(p.position.x, p.position.y) for p in msg.poses] == \
            [(p.position.x, p.position.y) for p in poses]
        if k:
            assert read_poses(raw, RclpyPoseArray, k - 1) == (None, k)
    with pytest.raises(ValueError, match='does not deserialize'):
        read_poses(raw[:-8], RclpyPoseArray, 100)
    # Over the limit, the poses are not read: here they are not even there.
    empty = bytes(TS.serialize_cdr(PoseArray(header=header(rng, 3), poses=[]),
                                   'geometry_msgs/msg/PoseArray'))
    assert read_poses(empty[:-4] + (10 ** 6).to_bytes(4, 'little'), RclpyPoseArray, 200) == \
        (None, 10 ** 6)
