"""ROS 2 node ``navigator``: autonomy. Follows /expert/path and checks the laser.

It steers like the expert (same pursuit) but slows and stops for laser returns in the
corridor its footprint (config/robot.yaml) sweeps ahead, and with the fraction of it that
reads NaN, down to a standstill (no turning either) at ``blind_stop``; it turns only
where the footprint's corners clear what the laser shows (backing off a little to make room
first); no usable scan
(none, older than ``scan_timeout``, empty, ill-formed or in another frame) is blind.
Refused inputs are counted and logged (a path above ``max_path_poses`` before it is read).
"""
import math
import sys

from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Path
from rclpy.node import Node
from sensor_msgs.msg import LaserScan
from teleop_common.cdr import read_poses
from teleop_common.contract import topic_qos
from teleop_common.grid_paths import lookahead_point
from teleop_common.laser import scan_problem
from teleop_common.drops import Drops
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.ros_convert import now_seconds, usable_pose
from teleop_common.robot import robot as robot_geometry
from teleop_common.ros_params import declare_parameters

from .expert_planner_node import pursuit_params, PURSUIT_PARAMS
from .planning import clear_of_points, look_ahead, pursuit, safe_speed, scan_points, \
    turn_clear

NODE_NAME = 'navigator'

PARAMS = (
    Param('rate', float, 'Commands per second.', 1.0, 100.0),
    Param('stop_distance', float, 'Stop when an obstacle is this close ahead of the front '
          'bumper (m).', 0.0, 5.0),
    Param('slow_distance', float, 'Start slowing at this clearance (m).', 0.05, 10.0),
    Param('side_margin', float, 'The corridor checked ahead is the footprint\'s width plus '
          'this on each side (m).', 0.0, 1.0),
    Param('look_distance', float, 'Length of the corridor checked ahead of the bumper (m).',
          0.1, 10.0),
    Param('blind_stop', float, 'Stop when this fraction of the beams aimed into the '
          'corridor read nothing (NaN); slower in proportion below it.', 0.05, 1.0),
    Param('scan_timeout', float, 'A scan older than this (s) counts as no scan: blind.',
          0.05, 10.0),
    Param('corner_clearance', float, 'It steers only at path points it sees a way to that '
          'passes laser returns by this much (m): no cutting corners.', 0.0, 3.0),
    Param('turn_horizon', float, 'A turn goes ahead only if the footprint\'s corners clear '
          'every laser return over this many seconds of it at the commanded rate (s).',
          0.05, 5.0),
    Param('back_speed', float, 'Reversing speed when a turn has no room (m/s).', 0.0, 1.0),
    Param('back_distance', float, 'It reverses at most this far to make room for a turn '
          '(m): behind the robot is out of the laser\'s view.', 0.0, 2.0),
    Param('laser_mount_x', float, 'Laser position ahead of base_link (m).', -2.0, 2.0),
    Param('input_timeout', float, 'Seconds without /pose before it stops.', 0.05, 10.0),
    Param('map_frame', str, 'Frame of the path and poses.'),
    Param('scan_frame', str, 'Frame of /scan; a scan in another frame is refused.'),
    Param('max_path_poses', int, 'A longer /expert/path is refused unread: rclpy takes '
          'seconds to deserialize tens of thousands of poses, and autonomy would stand '
          'still meanwhile.', 2, 10 ** 7),
) + PURSUIT_PARAMS


class NavigatorNode(Node):
    """Publishes /nav/cmd_vel: the expert path, followed with a laser safety check."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        if p['slow_distance'] <= p['stop_distance']:
            raise ValueError("parameters 'slow_distance' and 'stop_distance': expected "
                             'slow_distance > stop_distance')
        self.params = p
        self._pursuit = pursuit_params(p)
        self._path = []
        self._pose = None
        self._scan = None
        self._backing_from = None
        self.dropped = Drops(self.get_logger())
        robot = robot_geometry()
        self._half_width = robot.width / 2 + p['side_margin']
        self._front = robot.length / 2
        self.pub = self.create_publisher(Twist, 'nav/cmd_vel', topic_qos('nav/cmd_vel'))
        self.create_subscription(Path, 'expert/path', self._on_path_bytes,   # counted, then read
                                 topic_qos('expert/path'), raw=True)
        self.create_subscription(PoseStamped, 'pose', self._on_pose, topic_qos('pose'))
        self.create_subscription(LaserScan, 'scan', self._on_scan, topic_qos('scan'))
        self.create_timer(1.0 / p['rate'], self._on_tick)
        self.get_logger().info(f"following /expert/path at up to {self._pursuit.v_max} m/s, "
                               f"stopping {p['stop_distance']} m from laser obstacles")

    def _on_path_bytes(self, raw):
        limit = self.params['max_path_poses']
        try:
            msg, count = read_poses(raw, Path, limit)
        except ValueError as exc:
            return self.dropped.drop('path_invalid', f'ignored an /expert/path: {exc}')
        if msg is None:
            return self.dropped.drop('path_too_long', f'ignored an /expert/path of {count} '
                                     f'poses (max_path_poses {limit})')
        self._on_path(msg)

    def _on_path(self, msg):
        if msg.header.frame_id != self.params['map_frame'] and msg.poses:
            self.dropped.drop('path_frame', f'ignored a path in frame {msg.header.frame_id!r}')
            return
        path = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]
        if not all(math.isfinite(v) for xy in path for v in xy):
            self.dropped.drop('path_non_finite', 'ignored a path with a non-finite point')
            return
        self._path = path

    def _on_pose(self, msg):
        pose = usable_pose(msg, self.params['map_frame'], self.dropped)
        if pose is None:
            return
        self._pose = (now_seconds(self), *pose)

    def _on_scan(self, msg):
        problem = scan_problem(msg.ranges, msg.angle_min, msg.angle_increment,
                               msg.header.frame_id, self.params['scan_frame'])
        if problem is not None:
            self.dropped.drop(f'scan_{problem}', f'ignored a /scan ({problem}: '
                              f'{len(msg.ranges)} beams, frame {msg.header.frame_id!r}, '
                              f'increment {msg.angle_increment})')
            return
        self._scan = (now_seconds(self), msg)

    def _back_off(self, x, y):
        """Reverse (up to ``back_distance`` from where the turn was first refused) to make
        room for the corners; then stand still: behind the robot is out of the laser's view,
        known free only as far as it came."""
        if self._backing_from is None:
            self._backing_from = (x, y)
            self.get_logger().info('a turn would sweep a corner into what the laser sees: '
                                   'backing off to make room')
        backed = math.hypot(x - self._backing_from[0], y - self._backing_from[1])
        if backed < self.params['back_distance']:
            return -self.params['back_speed']
        self.get_logger().warning('no room to turn after backing off: standing still',
                                  throttle_duration_sec=5.0)
        return 0.0

    def _on_tick(self):
        now, p = now_seconds(self), self.params
        lost = self._pose is None or not 0 <= now - self._pose[0] <= p['input_timeout']
        blind = self._scan is None or not 0 <= now - self._scan[0] <= p['scan_timeout']
        cmd = Twist()
        if blind and self._path and not lost:
            self.get_logger().warning('no recent /scan: autonomy cannot see its way and stands '
                                      'still', throttle_duration_sec=5.0)
        if not (lost or blind) and self._path:
            _, x, y, yaw = self._pose
            scan = self._scan[1]
            gx, gy = self._path[-1]
            # Steer at the farthest path point the laser shows a clear way to.
            points = scan_points(scan.ranges, scan.angle_min, scan.angle_increment,
                                 p['laser_mount_x'], x, y, yaw)
            target = lookahead_point([(x, y)] + self._path, self._pursuit.lookahead,
                                     clear_of_points(points, p['corner_clearance']))
            v, w = pursuit(x, y, yaw, target, math.hypot(gx - x, gy - y), self._pursuit)
            ahead = look_ahead(scan.ranges, scan.angle_min, scan.angle_increment,
                               p['laser_mount_x'], self._half_width, self._front,
                               p['look_distance'], scan.range_max)
            cmd.linear.x = safe_speed(v, ahead.clearance, p['stop_distance'],
                                      p['slow_distance'], ahead.unknown, p['blind_stop'])
            # Turning on the spot blind sweeps the corners through what it cannot see; and
            # seeing, it turns only where the corners pass what the laser shows.
            seeing = ahead.unknown < p['blind_stop']
            if seeing and turn_clear(scan.ranges, scan.angle_min, scan.angle_increment,
                                     p['laser_mount_x'], self._half_width,
                                     self._front + p['side_margin'], w * p['turn_horizon']):
                cmd.angular.z = w
                self._backing_from = None
            elif w and seeing and cmd.linear.x == 0.0:
                cmd.linear.x = self._back_off(x, y)
            elif w:
                self.get_logger().warning('not turning: ' + (
                    'a corner would sweep into what the laser sees' if seeing else
                    'the laser cannot see where the corners would sweep'),
                    throttle_duration_sec=5.0)
        self.pub.publish(cmd)


def main(args=None):
    return run_node(NavigatorNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
