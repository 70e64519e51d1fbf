"""intent_filter and husky_sim as processes over real DDS: driving and clicking."""
import os
import struct
import time

from geometry_msgs.msg import PointStamped, Pose, PoseArray, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid
import numpy as np
import pytest
from rclpy.serialization import serialize_message
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Float32MultiArray, Int32, String

from ros_harness import CLOCK, LATCHED, NodeProcess, Probe, RELIABLE, SENSOR, stamp_seconds, \
    steer_toward

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, 'scenarios', 'three_goals.yaml')
GOALS = {'A': (4.0, 3.5), 'B': (4.0, -3.5), 'C': (-4.0, 0.0)}


@pytest.fixture(scope='module')
def graph():
    sim = NodeProcess('sim_bridge', 'husky_sim', {'scenario': SCENARIO,
                                                  'camera_enabled': False})
    intent = NodeProcess('intent_inference', 'intent_filter', {'scenario': SCENARIO,
                                                               'use_sim_time': True})
    probe = Probe()
    topics = {
        'clock': probe.subscribe('/clock', Clock, CLOCK),
        'pose': probe.subscribe('/pose', PoseStamped, SENSOR),
        'belief': probe.subscribe('/intent/belief', Float32MultiArray, RELIABLE),
        'goal': probe.subscribe('/intent/goal', Int32, LATCHED),
        'goal_pose': probe.subscribe('/intent/goal_pose', PoseStamped, LATCHED),
        'names': probe.subscribe('/intent/goal_names', String, LATCHED),
        'goals': probe.subscribe('/intent/goals', PoseArray, LATCHED),
    }
    pubs = {
        'cmd': probe.publisher('/cmd_vel', Twist),
        'click': probe.publisher('/clicked_point', PointStamped),
        'set_goals': probe.publisher('/intent/set_goals', PoseArray),
    }
    try:
        probe.wait_for(lambda: len(topics['belief']) > 4, 60, 'beliefs from intent_filter')
        probe.wait_for(lambda: len(topics['pose']) > 0, 30, 'poses from husky_sim')
        for pub in pubs.values():
            probe.wait_matched(pub)
        yield probe, topics, pubs, intent
    finally:
        probe.close()
        codes = {'intent_filter': intent.stop(), 'husky_sim': sim.stop()}
        assert codes == {'intent_filter': 0, 'husky_sim': 0}, intent.output()[-3000:]


def names(topics):
    return topics['names'].last.data.split('\n')


def estimate(topics):
    return names(topics)[topics['goal'].last.data]


def now(topics):
    return stamp_seconds(topics['clock'].last.clock)


def flip_time(topics, name, after):
    """Stamp of the first /intent/goal_pose after ``after`` that points at ``name``."""
    for msg in topics['goal_pose'].messages:
        t = stamp_seconds(msg.header.stamp)
        at = (msg.pose.position.x, msg.pose.position.y)
        if t >= after and at == pytest.approx(GOALS[name]):
            return t
    return None


def drive_toward(probe, topics, cmd, target, seconds):
    """Steer like a simple operator for ``seconds`` of simulated time."""
    t_end = now(topics) + seconds
    while now(topics) < t_end:
        cmd.publish(steer_toward(topics['pose'].last.pose, target))
        time.sleep(0.05)


def test_goals_published_in_order(graph):
    _, topics, _, _ = graph
    assert names(topics) == ['A', 'B', 'C']
    poses = [(p.position.x, p.position.y) for p in topics['goals'].last.poses]
    assert poses == [GOALS['A'], GOALS['B'], GOALS['C']]
    belief = topics['belief'].last
    assert belief.layout.dim[0].label == 'goals' and belief.layout.dim[0].size == 3
    assert sum(belief.data) == pytest.approx(1.0, abs=1e-5)


def test_facing_a_at_rest_the_estimate_is_a(graph):
    _, topics, _, _ = graph
    assert estimate(topics) == 'A'
    assert np.argmax(topics['belief'].last.data) == 0


def test_driving_toward_b_names_b_within_two_seconds(graph):
    probe, topics, pubs, _ = graph
    start = now(topics)
    drive_toward(probe, topics, pubs['cmd'], GOALS['B'], 3.0)
    moved = flip_time(topics, 'B', start)
    assert moved is not None, 'the estimate never became B'
    assert moved - start <= 2.0
    assert estimate(topics) == 'B'


def test_click_near_a_makes_a_the_estimate_at_its_update(graph):
    probe, topics, pubs, intent = graph
    assert estimate(topics) == 'B'
    far = PointStamped()
    far.header.frame_id = 'map'
    far.header.stamp = topics['clock'].last.clock
    far.point.x, far.point.y = -4.0, -4.8      # more than 4 m from every goal
    pubs['click'].publish(far)
    probe.wait_for(lambda: 'click_far_from_goals' in intent.output(), 10, 'the rejection')
    assert estimate(topics) == 'B'
    click = PointStamped()
    click.header.frame_id = 'map'
    click.header.stamp = topics['clock'].last.clock
    click.point.x, click.point.y = 3.5, 3.0
    t_click = stamp_seconds(click.header.stamp)
    pubs['click'].publish(click)
    drive_toward(probe, topics, pubs['cmd'], GOALS['B'], 1.0)   # still heading for B
    flipped = flip_time(topics, 'A', t_click)
    assert flipped is not None, 'the click did not make A the estimate'
    # Its update, the first stamped more than click_latency (0.2 s) after it: at most
    # that plus one update period (0.25 s) and one /pose period later.
    assert flipped - t_click <= 0.2 + 0.25 + 0.05 + 1e-6


def test_click_in_another_frame_is_rejected(graph):
    probe, topics, pubs, intent = graph
    click = PointStamped()
    click.header.frame_id = 'odom'
    click.point.x, click.point.y = -4.0, 0.0
    pubs['click'].publish(click)
    probe.wait_for(lambda: "in frame 'odom' rejected: click_wrong_frame" in intent.output(),
                   10, 'the wrong-frame rejection')
    assert estimate(topics) != 'C'


def test_a_click_that_arrives_late_re_runs_the_updates_from_its_stamp(graph):
    probe, topics, pubs, intent = graph
    # The clicks so far arrived in time: nothing re-run.
    assert 'click_replayed' not in intent.output() and estimate(topics) != 'C'
    # A click stamped 0.6 s before now (a slow link): its update has gone by.
    t_click = now(topics) - 0.6
    click = PointStamped()
    click.header.frame_id = 'map'
    click.header.stamp.sec = int(t_click)
    click.header.stamp.nanosec = int(round((t_click - int(t_click)) * 1e9)) % 1_000_000_000
    click.point.x, click.point.y = -4.0, 0.3
    pubs['click'].publish(click)
    probe.wait_for(lambda: 'click_replayed, 1 so far' in intent.output(), 10,
                   'the re-run of the late click')
    probe.wait_for(lambda: flip_time(topics, 'C', t_click) is not None, 10,
                   'C named after the late click')
    assert 'click_late' not in intent.output()


def test_new_goal_set_replaces_the_old_and_resets(graph):
    probe, topics, pubs, _ = graph
    msg = PoseArray()
    msg.header.frame_id = 'map'
    for x, y in ((-3.0, 3.0), (-3.0, -3.0)):
        pose = Pose()
        pose.position.x, pose.position.y, pose.orientation.w = x, y, 1.0
        msg.poses.append(pose)
    pubs['set_goals'].publish(msg)
    probe.wait_for(lambda: names(topics) == ['G1', 'G2'], 20, 'the new goal names')
    probe.wait_for(lambda: len(topics['belief'].last.data) == 2, 10, 'a belief over 2 goals')
    assert len(topics['goals'].last.poses) == 2


def test_a_goal_set_larger_than_max_goals_is_refused_unread_and_the_goals_stay(graph):
    probe, topics, pubs, intent = graph
    before = names(topics)
    msg = PoseArray()
    msg.header.frame_id = 'map'
    # An empty set whose count says a million goals (max_goals is 200): only a node that
    # reads the count before deserializing can name it (the poses are not there to read).
    raw = serialize_message(msg)
    pubs['set_goals'].publish(raw[:-4] + struct.pack('<I', 10 ** 6))
    probe.wait_for(lambda: 'ignored a goal set of 1000000 goals' in intent.output(), 10,
                   'the refusal')
    count = len(topics['belief'])
    probe.wait_for(lambda: len(topics['belief']) > count + 4, 10, 'beliefs to keep coming')
    assert names(topics) == before
    assert len(topics['belief'].last.data) == len(before)


def test_unusable_input_is_logged_and_the_node_keeps_going(graph):
    probe, topics, pubs, intent = graph
    unknown = OccupancyGrid()
    unknown.header.frame_id = 'map'
    unknown.info.resolution, unknown.info.width, unknown.info.height = 0.1, 20, 10
    unknown.info.origin.orientation.w = 1.0
    unknown.data = [-1] * 200
    map_pub = probe.publisher('/map', OccupancyGrid, LATCHED)
    pose_pub = probe.publisher('/pose', PoseStamped, SENSOR)
    for pub in (map_pub, pose_pub):
        probe.wait_matched(pub)
    map_pub.publish(unknown)
    bad_pose = PoseStamped()
    bad_pose.header.frame_id = 'map'
    bad_pose.header.stamp = topics['clock'].last.clock
    bad_pose.pose.position.x = float('nan')
    probe.wait_for(lambda: 'every cell is unknown' in intent.output(), 10, 'the map rejection')
    # /pose is best effort: one message can be lost on a loaded machine, so it goes again
    # until the node says it was not used (fewer than 10 times: only the first is logged).
    rejected = 'input not used: pose_non_finite (1 so far)'
    for _ in range(9):
        pose_pub.publish(bad_pose)
        deadline = time.monotonic() + 1.0
        while rejected not in intent.output() and time.monotonic() < deadline:
            time.sleep(0.05)
        if rejected in intent.output():
            break
    assert rejected in intent.output(), 'the pose rejection was not logged'
    count = len(topics['belief'])
    probe.wait_for(lambda: len(topics['belief']) > count + 4, 10, 'beliefs to keep coming')
