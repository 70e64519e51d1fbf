"""The recorder killed with SIGKILL mid-session: what it wrote before is still readable."""
import os
import re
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


def last_log_time(path):
    with Reader(path) as reader:
        return max(t for _, t, _ in reader.messages()) * 1e-9, reader.message_count


def test_sigkill_loses_at_most_a_second_and_a_restart_continues_the_bag(tmp_path):
    """Small topics only (no camera), default chunks: before the recorder flushed on a
    timer, 6 s of them never filled a chunk and a kill lost everything."""
    scenario = os.path.join(HERE, 'scenarios', 'facing_wall.yaml')
    params = {'bag_dir': str(tmp_path), 'name': 'resumed', 'use_sim_time': True,
              'topics': ['/clock', '/pose', '/odom'], 'ready_topics': ['/clock']}
    recorder = NodeProcess('teleop_sessions', 'session_recorder', params)
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': scenario, 'camera_enabled': False,
                                                  'real_time_factor': 1.0})
    probe = Probe()
    path = os.path.join(str(tmp_path), 'resumed')
    try:
        clock = probe.subscribe('/clock', Clock, CLOCK)
        probe.wait_for(lambda: len(clock) > 0 and clock.last.clock.sec >= 6, 60,
                       '6 s of simulated time')
        recorder.proc.send_signal(signal.SIGKILL)
        killed_at = clock.last.clock.sec + clock.last.clock.nanosec * 1e-9
        recorder.wait(timeout=10)
        # The evaluator's repair makes the cut-off split readable.
        assert repair_bag(path) > 0
        last, count = last_log_time(path)
        assert killed_at - last <= 1.0, f'lost {killed_at - last:.2f} s of messages'
        # The same recorder started again continues the same bag. (A participant that
        # replaces a SIGKILLed one can wait a few seconds before DDS delivers to it: the
        # test waits for what it records, from its status lines.)
        restarted = NodeProcess('teleop_sessions', 'session_recorder',
                                {**params, 'status_period': 0.5})
        probe.wait_for(lambda: 'ready' in restarted.output(), 30, 'the restarted recorder')
        assert 'continuing the bag' in restarted.output()

        def recorded():
            totals = re.findall(r'\]: (\d+) messages, ', restarted.output())
            return int(totals[-1]) if totals else 0

        probe.wait_for(lambda: recorded() > count + 250, 60, '250 messages more in the bag')
        assert restarted.stop() == 0, restarted.output()
    finally:
        probe.close()
        sim.stop()
    with Reader(path) as reader:
        assert reader.message_count > count + 250
        assert sum(1 for _ in reader.messages()) == reader.message_count
        assert {c.topic for c in reader.connections} == {'/clock', '/pose', '/odom'}
    _, total = last_log_time(path)
    with open(os.path.join(path, 'metadata.yaml'), encoding='utf-8') as handle:
        assert f'message_count: {total}' in handle.read()
