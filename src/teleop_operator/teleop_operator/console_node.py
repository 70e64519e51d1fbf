"""ROS 2 node ``operator_console``: the operator station in a browser.

Serves one page (HTTP + WebSocket, :mod:`console_server`) with the camera (the compressed
frames passed through as they are), the map with the robot, the laser, the goals coloured
by belief and the expert's path, the LOA and the MI signals. From the page a person drives
(keys or a gamepad, hold to drive) on /teleop/cmd_vel, clicks goals on /clicked_point and
asks for an LOA on /mi/loa_request; the task the operator is given (/operator/task, from
the ``task_script`` node) is shown above the panels. Binds loopback unless told otherwise;
the address it logs carries a token that is new at every start.
"""
import base64
import math
import os
import secrets
import struct
import sys
import threading
import time

from ament_index_python.packages import get_package_share_directory, PackageNotFoundError
from geometry_msgs.msg import PointStamped, PoseArray, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Path
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import CompressedImage, LaserScan
from std_msgs.msg import Float32MultiArray, Float64, Int8, Int32, String, UInt32
from teleop_common.contract import LOA, topic_qos
from teleop_common.laser import scan_problem
from teleop_common.drops import Drops
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param, ParameterError, require_at_most
from teleop_common.ros_convert import from_stamp, msg_to_occupancy, now_seconds, planar_pose
from teleop_common.ros_params import declare_parameters

from .console_core import Clients, DriveGate, is_loopback, map_png
from .console_server import ConsoleServer
from .publishers import operator_publishers

NODE_NAME = 'operator_console'
FRAME_HEADER = struct.Struct('<ddB')      # capture stamp, node time at forwarding, format
MAX_PATH_POINTS = 300
MAX_TASK_TEXT = 200

PARAMS = (
    Param('host', str, 'Address the console listens on; a non-loopback one needs '
          'allow_remote.'),
    Param('port', int, 'TCP port (0: any free port, see the logged address).', 0, 65535),
    Param('allow_remote', bool, 'Allow listening on a non-loopback address (whoever has the '
          'token can drive the robot).'),
    Param('max_linear', float, 'Linear speed of a full key press or stick (m/s).', 0.05, 2.0),
    Param('max_angular', float, 'Turn rate of a full key press or stick (rad/s).', 0.1, 4.0),
    Param('start_linear', float, 'Where the page\'s speed slider starts (m/s, at most '
          'max_linear); the default is the expert\'s v_max, the speed range the MI rule base '
          'is built for: faster driving reads as a large error.', 0.05, 2.0),
    Param('command_rate', float, 'Commands a (wall) second while the operator drives.',
          5.0, 100.0),
    Param('deadman_timeout', float, 'Wall seconds without a word from the driving page '
          'before one zero command and silence.', 0.05, 5.0),
    Param('state_rate', float, 'State updates a (wall) second to each page.', 1.0, 60.0),
    Param('camera_stale', float, 'Seconds without a frame before the page says stale.',
          0.2, 30.0),
    Param('scan_points', int, 'Laser points sent to the page per update (at most).',
          10, 5000),
    Param('laser_mount_x', float, 'Laser position ahead of base_link (m).', -2.0, 2.0),
    Param('map_frame', str, 'Frame of /pose, /expert/path and the clicks.'),
    Param('url_file', str, 'Also write the address (with its token) to this file (empty: '
          'only log it).'),
    Param('web_dir', str, 'Directory with the page (empty: the installed one).'),
)


def _finite(*values):
    return all(isinstance(v, float) and math.isfinite(v) for v in values)


class ConsoleNode(Node):
    """Bridges the graph and the pages: state out, operator input in."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        require_at_most(p, 'start_linear', 'max_linear', 'm/s')
        if not is_loopback(p['host']) and not p['allow_remote']:
            raise ParameterError(f"parameter 'host': {p['host']!r} is not a loopback address; "
                                 'set allow_remote:=true to listen there')
        web_dir = p['web_dir'] or self._installed_web_dir()
        self._lock = threading.Lock()
        self.gate = DriveGate(p['max_linear'], p['max_angular'], p['deadman_timeout'])
        self.pages = Clients()
        self.dropped = Drops(self.get_logger(), every=1.0)
        self._map_message = None
        self._state = {'pose': None, 'scan': None, 'goals': [], 'names': [], 'belief': [],
                       'goal': -1, 'loa': None, 'path': [], 'error': None, 'ema': None,
                       'decision': None, 'collisions': None, 'clicked': None,
                       'task': None}
        self.frames = 0
        self.pub_cmd, self.pub_click, self.pub_loa = operator_publishers(self)
        subscriptions = (
            (CompressedImage, 'camera/image_raw/compressed', self._on_frame),
            (OccupancyGrid, 'map', self._on_map),
            (PoseStamped, 'pose', self._on_pose),
            (LaserScan, 'scan', self._on_scan),
            (PoseArray, 'intent/goals', self._on_goals),
            (String, 'intent/goal_names', self._on_names),
            (Float32MultiArray, 'intent/belief', self._on_belief),
            (Int32, 'intent/goal', self._on_goal),
            (Path, 'expert/path', self._on_path),
            (Int8, 'mi/loa', self._on_loa),
            (Float64, 'mi/error', lambda m: self._on_scalar('error', m)),
            (Float64, 'mi/error_ema', lambda m: self._on_scalar('ema', m)),
            (Float64, 'mi/decision', lambda m: self._on_scalar('decision', m)),
            (UInt32, 'sim/collisions', self._on_collisions),
            (String, 'operator/task', self._on_task),
        )
        for kind, topic, callback in subscriptions:
            self.create_subscription(kind, topic, callback, topic_qos(topic))
        self.token = secrets.token_urlsafe(16)
        self.server = ConsoleServer(p['host'], p['port'], self.token, web_dir, self)
        self.server.start()
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(1.0 / p['command_rate'], self._on_command_tick, clock=steady)
        self.create_timer(1.0 / p['state_rate'], self._on_state_tick, clock=steady)
        if not is_loopback(p['host']):
            self.get_logger().warn(f"listening on {p['host']}, not loopback: anyone on that "
                                   'network with the address below can drive the robot')
        if p['url_file']:
            with open(p['url_file'], 'w', encoding='utf-8') as handle:
                handle.write(self.server.url + '\n')
        self.get_logger().info(f'console: {self.server.url}')

    @staticmethod
    def _installed_web_dir():
        try:
            return os.path.join(get_package_share_directory('teleop_operator'), 'web')
        except PackageNotFoundError:
            raise ParameterError("parameter 'web_dir': teleop_operator is not installed; "
                                 'give the directory of the page') from None

    # Graph -> pages ------------------------------------------------------------------

    def _on_frame(self, msg):
        kind = msg.format.lower()
        code = 1 if 'png' in kind else 0 if ('jpeg' in kind or 'jpg' in kind) else None
        if code is None or not msg.data:
            self.dropped.drop('camera_format', f'camera frame format {msg.format!r}, '
                              f'{len(msg.data)} bytes')
            return
        self.frames += 1
        header = FRAME_HEADER.pack(from_stamp(msg.header.stamp), now_seconds(self), code)
        self.server.post_frame(header + bytes(msg.data))

    def _on_map(self, msg):
        try:
            grid = msg_to_occupancy(msg)
        except ValueError as exc:
            self.dropped.drop('map', f'/map refused: {exc}')
            return
        if msg.header.frame_id != self.params['map_frame']:
            self.dropped.drop('frame', f"/map in frame {msg.header.frame_id!r}, expected "
                              f"{self.params['map_frame']!r}")
            return
        self._map_message = {
            'type': 'map', 'width': grid.width, 'height': grid.height,
            'resolution': grid.resolution, 'origin': [grid.origin_x, grid.origin_y],
            'png': base64.b64encode(map_png(grid.data)).decode('ascii')}
        self.server.post(self._map_message)

    def _on_pose(self, msg):
        pose = planar_pose(msg, self.params['map_frame'])
        if pose is None:
            self.dropped.drop('pose', f'/pose in frame {msg.header.frame_id!r} or not finite')
            return
        self._state['pose'] = [round(v, 3) for v in pose]

    def _on_scan(self, msg):
        count = len(msg.ranges)
        problem = scan_problem(msg.ranges, msg.angle_min, msg.angle_increment,
                               msg.header.frame_id)
        if problem is not None:
            self.dropped.drop('scan', f'/scan refused ({problem}): {count} ranges, increment '
                              f'{msg.angle_increment}')
            return
        step = max(1, math.ceil(count / self.params['scan_points']))
        ranges = [round(r, 2) if math.isfinite(r) else None for r in msg.ranges[::step]]
        self._state['scan'] = {'a0': msg.angle_min, 'da': msg.angle_increment * step,
                               'r': ranges, 'mount': self.params['laser_mount_x']}

    def _on_goals(self, msg):
        goals = [[p.position.x, p.position.y] for p in msg.poses]
        if not all(_finite(x, y) for x, y in goals):
            self.dropped.drop('goals', '/intent/goals with a non-finite position')
            return
        self._state['goals'] = goals

    def _on_names(self, msg):
        self._state['names'] = msg.data.split('\n') if msg.data else []

    def _on_belief(self, msg):
        belief = [float(b) for b in msg.data]
        if not all(math.isfinite(b) for b in belief):
            self.dropped.drop('belief', '/intent/belief with a non-finite value')
            return
        self._state['belief'] = [round(b, 4) for b in belief]

    def _on_goal(self, msg):
        self._state['goal'] = msg.data

    def _on_path(self, msg):
        if msg.poses and msg.header.frame_id != self.params['map_frame']:
            self.dropped.drop('frame', f'/expert/path in frame {msg.header.frame_id!r}')
            return
        points = [[p.pose.position.x, p.pose.position.y] for p in msg.poses]
        step = max(1, math.ceil(len(points) / MAX_PATH_POINTS))
        self._state['path'] = [[round(x, 2), round(y, 2)] for x, y in points[::step]
                               if _finite(x, y)]

    def _on_loa(self, msg):
        self._state['loa'] = msg.data if msg.data in tuple(LOA) else None

    def _on_scalar(self, key, msg):
        self._state[key] = msg.data if math.isfinite(msg.data) else None

    def _on_collisions(self, msg):
        self._state['collisions'] = msg.data

    def _on_task(self, msg):
        self._state['task'] = msg.data[:MAX_TASK_TEXT] or None

    def _on_state_tick(self):
        with self._lock:
            driving = self.gate.driving
        state = dict(self._state, type='state', t=round(now_seconds(self), 3),
                     driving=driving, dropped=sum(self.dropped.values()),
                     frames=self.frames, clients=self.server.client_count)
        self.server.post_state(state)

    # Pages -> graph (called on the server's thread) ----------------------------------

    def on_open(self, client_id):
        with self._lock:
            role = self.pages.add(client_id)
        self.get_logger().info(f'page {client_id} connected ({role})')
        return [self._hello(role)] + ([self._map_message] if self._map_message else [])

    def _hello(self, role):
        return {'type': 'hello', 'role': role, 'camera_stale': self.params['camera_stale'],
                'max_linear': self.params['max_linear'],
                'start_linear': self.params['start_linear'],
                'max_angular': self.params['max_angular']}

    def on_message(self, client_id, msg):
        kind = msg['type']
        with self._lock:
            if client_id != self.pages.driver and kind != 'heartbeat':
                self.dropped.drop('not_driver', f'page {client_id} is viewing, not driving: '
                                  f'{kind} ignored')
                return
            if kind == 'drive':
                self._publish(self.gate.drive(msg['linear'], msg['angular'], time.monotonic()))
            elif kind == 'stop':
                self._publish(self.gate.stop())
            elif kind == 'heartbeat':
                if client_id == self.pages.driver:
                    self.gate.heartbeat(time.monotonic())
        if kind == 'click':
            click = PointStamped()
            click.header.frame_id = self.params['map_frame']
            click.header.stamp = self.get_clock().now().to_msg()
            click.point.x, click.point.y = msg['x'], msg['y']
            self.pub_click.publish(click)
            self._state['clicked'] = [round(msg['x'], 3), round(msg['y'], 3)]
            self.get_logger().info(f"click at ({msg['x']:.2f}, {msg['y']:.2f})")
        elif kind == 'loa':
            self.pub_loa.publish(Int8(data=msg['loa']))
            self.get_logger().info(f"LOA {LOA(msg['loa']).name} requested")

    def on_bad(self, client_id, reason, detail):
        self.dropped.drop(reason, f'page {client_id} sent a bad message ({detail})')

    def on_close(self, client_id):
        with self._lock:
            was_driver = client_id == self.pages.driver
            successor = self.pages.remove(client_id)
            if was_driver:
                self._publish(self.gate.stop())
        self.get_logger().info(f'page {client_id} closed')
        if successor is not None:
            self.server.post(self._hello('driver'), successor)

    # Commands --------------------------------------------------------------------------

    def _publish(self, command):
        if command is None:
            return
        msg = Twist()
        msg.linear.x, msg.angular.z = command
        self.pub_cmd.publish(msg)

    def _on_command_tick(self):
        with self._lock:
            self._publish(self.gate.tick(time.monotonic()))

    def on_shutdown(self):
        with self._lock:
            self._publish(self.gate.stop())

    def destroy_node(self):
        self.server.close()
        return super().destroy_node()


def main(args=None):
    return run_node(ConsoleNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
