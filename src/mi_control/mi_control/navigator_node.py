"""ROS 2 node ``navigator``: autonomy. Follows /expert/path and checks the laser.

It steers like the expert (same pursuit) but slows and stops for laser returns in its way,
so a degraded laser (noise, dropouts) really degrades autonomy; without a fresh pose or
scan it stands still.
"""
import math
import sys

from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Path
from rclpy.node import Node
from sensor_msgs.msg import LaserScan
from teleop_common.contract import topic_qos
from teleop_common.grid_paths import lookahead_point
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.ros_convert import now_seconds, planar_pose
from teleop_common.ros_params import declare_parameters

from .expert_planner_node import pursuit_params, PURSUIT_PARAMS
from .planning import clear_of_points, clearance_ahead, pursuit, safe_speed, scan_points

NODE_NAME = 'navigator'

PARAMS = (
    Param('rate', float, 'Commands per second.', 1.0, 100.0),
    Param('stop_distance', float, 'Stop when an obstacle is this close ahead of the front '
          'bumper (m).', 0.0, 5.0),
    Param('slow_distance', float, 'Start slowing at this clearance (m).', 0.05, 10.0),
    Param('half_width', float, 'Half the width of the corridor checked ahead (m).',
          0.05, 2.0),
    Param('front', float, 'Distance from base_link to the front bumper (m).', 0.0, 2.0),
    Param('corner_clearance', float, 'It steers only at path points it sees a way to that '
          'passes laser returns by this much (m): no cutting corners.', 0.0, 3.0),
    Param('laser_mount_x', float, 'Laser position ahead of base_link (m).', -2.0, 2.0),
    Param('input_timeout', float, 'Seconds without /pose or /scan before it stops.',
          0.05, 10.0),
    Param('map_frame', str, 'Frame of the path and poses.'),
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
        self.pub = self.create_publisher(Twist, 'nav/cmd_vel', topic_qos('nav/cmd_vel'))
        self.create_subscription(Path, 'expert/path', self._on_path, topic_qos('expert/path'))
        self.create_subscription(PoseStamped, 'pose', self._on_pose, topic_qos('pose'))
        self.create_subscription(LaserScan, 'scan', self._on_scan, topic_qos('scan'))
        self.create_timer(1.0 / p['rate'], self._on_tick)
        self.get_logger().info(f"following /expert/path at up to {self._pursuit.v_max} m/s, "
                               f"stopping {p['stop_distance']} m from laser obstacles")

    def _on_path(self, msg):
        if msg.header.frame_id != self.params['map_frame'] and msg.poses:
            self.get_logger().warning(f'ignored a path in frame {msg.header.frame_id!r}')
            return
        self._path = [(p.pose.position.x, p.pose.position.y) for p in msg.poses]

    def _on_pose(self, msg):
        pose = planar_pose(msg, self.params['map_frame'])
        if pose is not None:
            self._pose = (now_seconds(self), *pose)

    def _on_scan(self, msg):
        self._scan = (now_seconds(self), msg)

    def _on_tick(self):
        now, p = now_seconds(self), self.params
        timeout = p['input_timeout']
        stale = self._pose is None or self._scan is None or now - self._pose[0] > timeout \
            or now - self._scan[0] > timeout
        cmd = Twist()
        if not stale and self._path:
            _, x, y, yaw = self._pose
            scan = self._scan[1]
            gx, gy = self._path[-1]
            # Steer at the farthest path point the laser shows a clear way to.
            points = scan_points(scan.ranges, scan.angle_min, scan.angle_increment,
                                 p['laser_mount_x'], x, y, yaw)
            target = lookahead_point([(x, y)] + self._path, self._pursuit.lookahead,
                                     clear_of_points(points, p['corner_clearance']))
            v, w = pursuit(x, y, yaw, target, math.hypot(gx - x, gy - y), self._pursuit)
            ahead = clearance_ahead(scan.ranges, scan.angle_min, scan.angle_increment,
                                    p['laser_mount_x'], p['half_width'], p['front'])
            cmd.linear.x = safe_speed(v, ahead, p['stop_distance'], p['slow_distance'])
            cmd.angular.z = w
        self.pub.publish(cmd)


def main(args=None):
    return run_node(NavigatorNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
