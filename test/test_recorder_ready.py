"""The recorder reports ready only once every recorded topic's publishers are matched, so
that a session started after that line loses nothing at its beginning."""
import os
import time

from ros_harness import NodeProcess

HERE = os.path.dirname(os.path.abspath(__file__))
READY = 'publishers matched on every recorded topic'


def test_ready_waits_for_the_publishers(tmp_path):
    recorder = NodeProcess('teleop_sessions', 'session_recorder', {
        'bag_dir': str(tmp_path), 'name': 'ready', 'use_sim_time': True,
        'ready_topics': "['/clock', '/pose']"})
    sim = None
    try:
        recorder.wait_output('recording', 20)
        time.sleep(2.0)
        assert READY not in recorder.output()
        sim = NodeProcess('sim_bridge', 'husky_sim', {
            'scenario': os.path.join(HERE, 'scenarios', 'facing_wall.yaml'),
            'camera_enabled': False, 'start_paused': True})
        recorder.wait_output(READY, 30)
    finally:
        if sim is not None:
            assert sim.stop() == 0, sim.output()
        assert recorder.stop() == 0, recorder.output()


def test_a_ready_topic_that_is_not_recorded_is_refused(tmp_path):
    recorder = NodeProcess('teleop_sessions', 'session_recorder', {
        'bag_dir': str(tmp_path), 'name': 'refused', 'topics': "['/clock']",
        'ready_topics': "['/pose']"})
    assert recorder.wait(timeout=30) == 1
    assert "parameter 'ready_topics'" in recorder.output()
    assert "['/pose'] are not recorded" in recorder.output()


def test_a_bag_another_recorder_is_writing_is_refused_at_start(tmp_path):
    from teleop_common.contract import TOPICS
    from teleop_sessions.bag import BagWriter
    live = BagWriter(str(tmp_path), 'taken', {'/clock': TOPICS['/clock']})
    params = {'bag_dir': str(tmp_path), 'name': 'taken', 'resume': True,
              'topics': "['/clock']", 'ready_topics': "['/clock']"}
    recorder = NodeProcess('teleop_sessions', 'session_recorder', params)
    assert recorder.wait(timeout=30) == 1
    assert 'is being written by another recorder' in recorder.output()
    assert 'Traceback' not in recorder.output()
    live.close()
    # Once that writer is done, the same recorder continues the bag.
    recorder = NodeProcess('teleop_sessions', 'session_recorder', params)
    try:
        recorder.wait_output('recording', 20)
    finally:
        assert recorder.stop() == 0, recorder.output()


def test_a_bag_folder_taken_away_is_counted_and_the_recorder_carries_on(tmp_path):
    import shutil
    from geometry_msgs.msg import Twist
    from ros_harness import Probe
    recorder = NodeProcess('teleop_sessions', 'session_recorder', {
        'bag_dir': str(tmp_path), 'name': 'gone', 'topics': "['/cmd_vel']",
        'ready_topics': "['/cmd_vel']", 'split_seconds': 1.0})
    probe = Probe('recorder_probe')
    try:
        publisher = probe.publisher('/cmd_vel', Twist)
        recorder.wait_output(READY, 30)
        for k in range(80):
            if k == 10:
                shutil.rmtree(tmp_path / 'gone')       # the split after this cannot close
            publisher.publish(Twist())
            time.sleep(0.05)
        recorder.wait_output('could not write a /cmd_vel message', 10)
        assert recorder.proc.poll() is None, recorder.output()
    finally:
        probe.close()
        code = recorder.stop()
    assert code == 0 and 'Traceback' not in recorder.output(), recorder.output()


def test_fast_topics_are_recorded_whole_and_on_time(tmp_path):
    # The simulator's topics at a real-time factor of 20 (3600 messages/s, /clock also
    # setting the recorder's clock): rclpy's executor gives a callback one message per
    # wait, and a recorder that took no more lost a quarter of /clock and logged it late.
    # A slow reliable topic is the control.
    from pathlib import Path
    from geometry_msgs.msg import PoseStamped, Twist
    from nav_msgs.msg import Odometry
    from rosbags.highlevel import AnyReader
    from rosgraph_msgs.msg import Clock
    from ros_harness import Probe
    from sensor_msgs.msg import LaserScan
    from teleop_common.contract import topic_qos
    every = {'/clock': (Clock, 1), '/odom': (Odometry, 2), '/pose': (PoseStamped, 5),
             '/scan': (LaserScan, 10), '/cmd_vel': (Twist, 200)}
    recorder = NodeProcess('teleop_sessions', 'session_recorder', {
        'bag_dir': str(tmp_path), 'name': 'fast', 'use_sim_time': True,
        'ready_topics': str(list(every))})
    probe = Probe('fast_probe')
    sent = dict.fromkeys(every, 0)
    try:
        # The control's writer keeps a history: a keep-last-1 writer (the contract's for
        # commands) replaces a sample lost in the burst before DDS repairs it, a loss no
        # recorder can undo.
        publishers = {topic: probe.publisher(topic, kind, topic_qos(
            topic, depth=10 if topic == '/cmd_vel' else None))
                      for topic, (kind, _) in every.items()}
        recorder.wait_output(READY, 30)
        scan = LaserScan(ranges=[1.0] * 360)
        start = time.monotonic()
        for k in range(8000):
            now = time.time()
            for topic, (kind, period) in every.items():
                if k % period:
                    continue
                message = scan if topic == '/scan' else kind()
                stamp = message.clock if topic == '/clock' else getattr(message, 'header', None)
                stamp = getattr(stamp, 'stamp', stamp)
                if stamp is not None:
                    stamp.sec, stamp.nanosec = int(now), int(now % 1 * 1e9)
                publishers[topic].publish(message)
                sent[topic] += 1
            time.sleep(max(0.0, start + (k + 1) / 2000 - time.monotonic()))
        time.sleep(2.0)
    finally:
        probe.close()
        assert recorder.stop() == 0, recorder.output()
    lags = {topic: [] for topic in every if topic != '/cmd_vel'}
    counts = dict.fromkeys(every, 0)
    with AnyReader([Path(tmp_path / 'fast')]) as reader:
        for connection, log_time, raw in reader.messages():
            counts[connection.topic] += 1
            if connection.topic in lags:
                message = reader.deserialize(raw, connection.msgtype)
                stamp = message.clock if connection.topic == '/clock' else message.header.stamp
                lags[connection.topic].append(log_time * 1e-9 - stamp.sec
                                              - stamp.nanosec * 1e-9)
    assert counts['/cmd_vel'] == sent['/cmd_vel']
    for topic, lag in lags.items():
        assert counts[topic] >= 0.99 * sent[topic], (topic, counts[topic], sent[topic])
        lag.sort()
        # Wall seconds: a full queue of 1000 /clock messages is 0.5 s behind.
        assert lag[int(0.99 * len(lag))] < 0.2, (topic, lag[len(lag) // 2], lag[-1])
