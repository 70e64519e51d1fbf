"""The recorder killed with SIGKILL mid-session: what it wrote before is still readable."""
import os
import signal
import time

from rosbags.rosbag2 import Reader
from rosgraph_msgs.msg import Clock

from teleop_sessions.bag import repair_bag
from ros_harness import CLOCK, NodeProcess, Probe

HERE = os.path.dirname(os.path.abspath(__file__))


def test_recorder_survives_sigkill(tmp_path):
    scenario = os.path.join(HERE, 'scenarios', 'facing_wall.yaml')
    recorder = NodeProcess('teleop_sessions', 'session_recorder', {
        'bag_dir': str(tmp_path), 'name': 'killed', 'use_sim_time': True,
        'split_seconds': 2.0, 'chunk_kb': 16})
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': scenario, 'camera_enabled': True,
                                                  'real_time_factor': 1.0})
    probe = Probe()
    try:
        clock = probe.subscribe('/clock', Clock, CLOCK)
        probe.wait_for(lambda: len(clock) > 0 and clock.last.clock.sec >= 7, 60,
                       '7 s of simulated time')
        recorder.proc.send_signal(signal.SIGKILL)
        recorder.wait(timeout=10)
        time.sleep(0.5)
    finally:
        probe.close()
        sim.stop()
    path = os.path.join(str(tmp_path), 'killed')
    with Reader(path) as reader:
        before = reader.message_count
        topics = {c.topic for c in reader.connections if c.msgcount}
        assert sum(1 for _ in reader.messages()) == before
    # The closed split files (every 2 s of log time) are readable as they are ...
    assert before > 500 and {'/clock', '/pose', '/scan', '/camera/image_raw/compressed'} <= topics
    # ... and the open one gives back its complete chunks after repair.
    recovered = repair_bag(path)
    with Reader(path) as reader:
        assert reader.message_count == before + recovered
        assert sum(1 for _ in reader.messages()) == reader.message_count
    assert recovered > 0
