"""Bags: written with BagWriter, read back with rosbags; a bag cut short is repaired."""
import os

from geometry_msgs.msg import PoseStamped, Twist
import pytest
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
import yaml

from teleop_sessions.bag import BagWriter, message_definition, repair_bag
from teleop_common.contract import TOPICS

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def write(directory, count, close, split_seconds=1.0, chunk_size=2048):
    bag = BagWriter(str(directory), 'b', {t: TOPICS[t] for t in ('/cmd_vel', '/pose')},
                    split_seconds, chunk_size)
    for k in range(count):
        cmd = Twist()
        cmd.linear.x = k * 0.001
        bag.write('/cmd_vel', serialize_message(cmd), k * 10_000_000)
        pose = PoseStamped()
        pose.header.frame_id = 'map'
        pose.pose.position.x = float(k)
        bag.write('/pose', serialize_message(pose), k * 10_000_000 + 1)
    if close:
        bag.close()
    return os.path.join(str(directory), 'b')


def read(path):
    with Reader(path) as reader:
        out = [(c.topic, t, TYPESTORE.deserialize_cdr(raw, c.msgtype))
               for c, t, raw in reader.messages()]
        return out, {c.topic: c.msgtype for c in reader.connections}


def test_closed_bag_reads_back_with_rosbags(tmp_path):
    path = write(tmp_path, 250, close=True)
    messages, types = read(path)
    assert types == {'/cmd_vel': 'geometry_msgs/msg/Twist',
                     '/pose': 'geometry_msgs/msg/PoseStamped'}
    assert len(messages) == 500
    poses = [m for topic, _, m in messages if topic == '/pose']
    assert [p.pose.position.x for p in poses] == [float(k) for k in range(250)]
    assert poses[-1].header.frame_id == 'map'
    with open(os.path.join(path, 'metadata.yaml'), encoding='utf-8') as handle:
        info = yaml.safe_load(handle)['rosbag2_bagfile_information']
    assert info['storage_identifier'] == 'mcap' and info['message_count'] == 500
    assert info['relative_file_paths'] == ['b_0.mcap', 'b_1.mcap', 'b_2.mcap']


def test_bag_of_a_killed_recorder_keeps_what_was_written(tmp_path):
    path = write(tmp_path, 250, close=False)          # as if killed mid-write
    messages, _ = read(path)
    assert len(messages) == 400                        # the two closed split files
    recovered = repair_bag(path)
    messages, _ = read(path)
    assert recovered > 0 and len(messages) == 400 + recovered
    assert len(messages) < 500                         # the unfinished chunk is lost
    times = [t for _, t, _ in messages]
    assert times == sorted(times)


def test_existing_bag_not_overwritten(tmp_path):
    write(tmp_path, 3, close=True)
    with pytest.raises(FileExistsError):
        write(tmp_path, 3, close=True)


def test_message_definitions_carry_their_dependencies():
    text = message_definition('nav_msgs/msg/Odometry')
    for dep in ('MSG: std_msgs/Header', 'MSG: geometry_msgs/PoseWithCovariance',
                'MSG: geometry_msgs/Vector3', 'MSG: builtin_interfaces/Time'):
        assert dep in text
    assert text.count('MSG: geometry_msgs/Vector3') == 1
