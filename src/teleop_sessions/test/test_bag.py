"""Bags: written with BagWriter, read back with rosbags; a bag cut short is repaired."""
import os

from geometry_msgs.msg import PoseStamped, Twist
import pytest
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
import yaml

from teleop_sessions.bag import BagInUse, BagWriter, message_definition, recording, \
    repair_bag
from teleop_common.contract import TOPICS

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def write(directory, count, close, split_seconds=1.0, chunk_size=2048, resume=False, t0=0,
          flush_every=None):
    bag = BagWriter(str(directory), 'b', {t: TOPICS[t] for t in ('/cmd_vel', '/pose')},
                    split_seconds, chunk_size, resume=resume)
    for k in range(count):
        if flush_every and k % flush_every == 0:
            bag.flush()
        cmd = Twist()
        cmd.linear.x = k * 0.001
        bag.write('/cmd_vel', serialize_message(cmd), t0 + k * 10_000_000)
        pose = PoseStamped()
        pose.header.frame_id = 'map'
        pose.pose.position.x = float(k)
        bag.write('/pose', serialize_message(pose), t0 + k * 10_000_000 + 1)
    if close:
        bag.close()
    return os.path.join(str(directory), 'b')


def test_a_flush_puts_the_open_chunk_on_disk(tmp_path):
    # Flushed every 10 messages per topic (0.1 s of log time), in chunks big enough never
    # to fill: a kill loses only what came after the last flush.
    path = write(tmp_path, 250, close=False, chunk_size=1 << 20, flush_every=10)
    recovered = repair_bag(path)
    messages, _ = read(path)
    assert len(messages) == 400 + recovered
    assert len(messages) == 500 - 2 * (250 % 10 or 10)


def test_a_restarted_writer_continues_the_bag_in_new_splits(tmp_path):
    path = write(tmp_path, 250, close=False)           # killed
    write(tmp_path, 100, close=True, resume=True, t0=5_000_000_000)
    messages, _ = read(path)
    assert sum(t >= 5_000_000_000 for _, t, _ in messages) == 200
    assert 700 > len(messages) > 700 - 2 * 20          # at most the lost chunk is missing
    with open(os.path.join(path, 'metadata.yaml'), encoding='utf-8') as handle:
        info = yaml.safe_load(handle)['rosbag2_bagfile_information']
    assert info['message_count'] == len(messages)
    assert info['relative_file_paths'][:3] == ['b_0.mcap', 'b_1.mcap', 'b_2.mcap']
    assert len(set(info['relative_file_paths'])) == len(info['relative_file_paths'])


def test_a_bag_of_other_topics_is_not_continued(tmp_path):
    write(tmp_path, 3, close=True)
    with pytest.raises(ValueError, match='other topics'):
        BagWriter(str(tmp_path), 'b', {'/cmd_vel': TOPICS['/cmd_vel']}, resume=True)


def test_time_going_back_starts_a_new_split(tmp_path):
    bag = BagWriter(str(tmp_path), 'b', {'/cmd_vel': TOPICS['/cmd_vel']}, 10.0)
    for t in (5, 6, 7, 1, 2):                           # a restarted simulator's clock
        bag.write('/cmd_vel', serialize_message(Twist()), t * 1_000_000_000)
    bag.close()
    assert len(bag.closed_files) == 2 and bag.clock_jumps == 1
    messages, _ = read(os.path.join(str(tmp_path), 'b'))
    assert len(messages) == 5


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


def test_a_bag_being_written_is_neither_repaired_nor_written_twice(tmp_path):
    bag = BagWriter(str(tmp_path), 'b', {'/cmd_vel': TOPICS['/cmd_vel']}, 10.0)
    for k in range(50):
        bag.write('/cmd_vel', serialize_message(Twist()), k * 10_000_000)
    bag.flush()
    path = os.path.join(str(tmp_path), 'b')
    split = os.path.join(path, 'b_0.mcap')
    size = os.path.getsize(split)
    assert recording(path)
    with pytest.raises(BagInUse, match='still being recorded'):
        repair_bag(path)
    with pytest.raises(BagInUse, match='another recorder'):
        BagWriter(str(tmp_path), 'b', {'/cmd_vel': TOPICS['/cmd_vel']}, resume=True)
    assert os.path.getsize(split) == size            # the open split was left alone
    bag.write('/cmd_vel', serialize_message(Twist()), 60 * 10_000_000)
    bag.close()
    assert not recording(path) and not os.path.exists(os.path.join(path, '.recording'))
    assert len(read(path)[0]) == 51 and repair_bag(path) == 0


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


def test_the_evaluator_skips_a_session_still_being_recorded(tmp_path, capsys):
    from teleop_sessions import evaluate_cli
    bag = BagWriter(str(tmp_path), 'live', {'/cmd_vel': TOPICS['/cmd_vel']}, 10.0)
    bag.write('/cmd_vel', serialize_message(Twist()), 0)
    bag.flush()
    assert evaluate_cli.main([str(tmp_path), '--no-plots']) == 1
    err = capsys.readouterr().err
    assert 'skipped' in err and 'live is still being recorded' in err
    assert recording(os.path.join(str(tmp_path), 'live'))     # the recorder carries on
    bag.close()


def test_records_are_put_back_in_the_order_they_were_sent():
    from teleop_sessions.bag import send_order
    # Logged in arrival order; the LOA change was sent between the first two poses.
    logged = [('/pose', 't', 100, 1_000, 'p1'), ('/pose', 't', 150, 1_010, 'p2'),
              ('/mi/loa', 't', 160, 1_005, 'loa'), ('/pose', 't', 200, 1_020, 'p3')]
    assert [r[4] for r in send_order(logged)] == ['p1', 'loa', 'p2', 'p3']
    # A window of log time shorter than the lag leaves the late record where it was.
    assert [r[4] for r in send_order(logged, window=5)] == ['p1', 'p2', 'loa', 'p3']
    # A bag without send times (publish = log time) stays in log-time order.
    unsent = [(topic, kind, log, log, name) for topic, kind, log, _, name in logged]
    assert list(send_order(unsent)) == unsent
