"""navigator as a process over DDS: it drives only on scans it can use. An empty scan, a
scan in another frame or one that sees nothing (all NaN) stops autonomy, turning included."""
import math
import threading
import time

from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Path
import pytest
from sensor_msgs.msg import LaserScan

from ros_harness import LATCHED, NodeProcess, Probe, RELIABLE, SENSOR


def scan(kind):
    msg = LaserScan()
    msg.header.frame_id = 'base_link' if kind == 'frame' else 'laser'
    msg.angle_min, msg.angle_max = -math.pi / 2, math.pi / 2
    msg.angle_increment = math.pi / 179
    msg.range_min, msg.range_max = 0.1, 30.0
    value = math.nan if kind == 'nan' else 10.0
    msg.ranges = [] if kind == 'empty' else [value] * 180
    return msg


def straight_path(n):
    """n poses 0.25 m apart along +x, in the map frame."""
    path = Path()
    path.header.frame_id = 'map'
    for k in range(n):
        p = PoseStamped()
        p.header.frame_id = 'map'
        p.pose.position.x = 0.25 * k
        path.poses.append(p)
    return path


@pytest.fixture(scope='module')
def navigator():
    node = NodeProcess('mi_control', 'navigator', {})
    probe = Probe('navigator_probe')
    out = probe.subscribe('/nav/cmd_vel', Twist, RELIABLE)
    path_pub = probe.publisher('/expert/path', Path, LATCHED)
    pose_pub = probe.publisher('/pose', PoseStamped, SENSOR)
    scan_pub = probe.publisher('/scan', LaserScan, SENSOR)
    feed = {'scan': 'ok', 'turn': False}
    stop = threading.Event()

    def publish():
        while not stop.is_set():
            pose = PoseStamped()
            pose.header.frame_id = 'map'
            # Facing +x, or facing away from the path (the navigator turns on the spot).
            pose.pose.orientation.z, pose.pose.orientation.w = (1.0, 0.0) if feed['turn'] \
                else (0.0, 1.0)
            pose_pub.publish(pose)
            scan_pub.publish(scan(feed['scan']))
            time.sleep(0.05)

    probe.wait_matched(path_pub)
    path_pub.publish(straight_path(40))
    thread = threading.Thread(target=publish, daemon=True)
    thread.start()
    yield node, probe, out, feed, path_pub
    stop.set()
    thread.join(2)
    probe.close()
    assert node.stop() == 0


def steady(probe, out, ok, what, seconds=0.8):
    """Waits for a command that is ``ok`` (after an input change), then asserts that every
    command of the next ``seconds`` is."""
    probe.wait_for(lambda: out.messages and ok(out.last), 10.0, what)
    start = len(out)
    time.sleep(seconds)
    commands = out.messages[start:]
    assert commands and all(ok(m) for m in commands), f'{what}: not steady: {commands}'


def moving(m):
    return m.linear.x > 0.1


def stopped(m):
    return m.linear.x == 0.0 and m.angular.z == 0.0


@pytest.mark.parametrize('kind, reason', [('empty', 'scan_empty'), ('frame', 'scan_frame'),
                                          ('nan', None)])
def test_autonomy_drives_only_on_a_scan_it_can_use(navigator, kind, reason):
    node, probe, out, feed, _ = navigator
    feed.update(scan='ok', turn=False)
    steady(probe, out, moving, 'motion on a clear scan')
    feed['scan'] = kind
    steady(probe, out, stopped, f'a stop on a {kind} scan')
    if reason:
        assert reason in node.output()
    feed['turn'] = True                    # facing away: it would turn on the spot
    time.sleep(0.5)                        # a turn would show within a few commands
    steady(probe, out, stopped, f'no turn on a {kind} scan')
    feed['scan'] = 'ok'
    probe.wait_for(lambda: out.messages and abs(out.last.angular.z) > 0.1, 10.0,
                   'a turn on a clear scan')


def test_a_path_longer_than_max_path_poses_is_refused_unread(navigator):
    node, probe, out, feed, path_pub = navigator
    feed.update(scan='ok', turn=False)
    steady(probe, out, moving, 'motion on a clear scan')
    path_pub.publish(straight_path(20001))     # the default max_path_poses is 20 000
    probe.wait_for(lambda: 'ignored an /expert/path of 20001 poses' in node.output(), 10.0,
                   'the refusal')
    # It drives on along the path it had.
    steady(probe, out, moving, 'motion along the path it had')
    path_pub.publish(straight_path(40))
