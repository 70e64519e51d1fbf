"""ROS 2 node ``husky_sim``: runs :class:`SimRunner` and publishes the contract topics.

The simulator owns ``/clock``. Physics runs in the main thread, paced against the wall
clock by ``real_time_factor`` (0: as fast as possible); subscriptions are served by an
executor in a second thread, so a command is taken at the next physics step.
"""
from collections import deque
import math
import sys
import threading
import time

from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
import cv2
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, CompressedImage, Image, LaserScan
from std_msgs.msg import UInt32
from std_srvs.srv import SetBool
from teleop_common.contract import topic_qos
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param, ParameterError
from teleop_common.paths import resolve_config_path
from teleop_common.ros_convert import occupancy_to_msg, to_stamp, typed_array, yaw_to_quaternion
from teleop_common.ros_params import declare_parameters
from teleop_common.scenario import load_scenario

from . import runner as rec
from .camera import CameraConfig
from .kinematics import SkidSteerLimits
from .runner import RunnerConfig, SimRunner
from .sim_core import LaserConfig

NODE_NAME = 'husky_sim'

PARAMS = (
    Param('scenario', str, 'Scenario file: world, goals, start pose, degradation events. '
          'Relative paths are tried in the working directory, then in the installed config/.'),
    Param('seed', int, 'Seed of every random draw (sensor noise, dropouts).', 0, 2**31 - 1),
    Param('real_time_factor', float, 'Simulated seconds per wall second; 0 runs as fast '
          'as possible.', 0.0, 1000.0),
    Param('duration', float, 'Stop after this many simulated seconds; 0 runs until shut '
          'down.', 0.0, 1e7),
    Param('gui', bool, 'Open the PyBullet GUI (needs a display).'),
    Param('physics_rate', float, 'Physics steps per simulated second.', 20.0, 1000.0),
    Param('clock_rate', float, '/clock messages per simulated second.', 1.0, 1000.0),
    Param('scan_rate', float, '/scan rate (Hz, simulated time).', 0.1, 100.0),
    Param('pose_rate', float, '/pose rate (Hz, simulated time).', 0.1, 1000.0),
    Param('odom_rate', float, '/odom rate (Hz, simulated time).', 0.1, 1000.0),
    Param('camera_enabled', bool, 'Render and publish the front camera.'),
    Param('camera_rate', float, 'Camera frame rate (Hz, simulated time).', 0.1, 60.0),
    Param('camera_width', int, 'Image width (pixels).', 16, 1920),
    Param('camera_height', int, 'Image height (pixels).', 16, 1080),
    Param('camera_vfov_deg', float, 'Vertical field of view (degrees).', 10.0, 170.0),
    Param('jpeg_quality', int, 'JPEG quality of /camera/image_raw/compressed.', 1, 100),
    Param('laser_beams', int, 'Beams per scan.', 1, 10000),
    Param('laser_fov_deg', float, 'Angular span of a scan, centred ahead (degrees).',
          1.0, 360.0),
    Param('laser_range_min', float, 'Minimum range (m); closer hits read -inf.', 0.0, 10.0),
    Param('laser_range_max', float, 'Maximum range (m); no hit reads +inf.', 0.5, 100.0),
    Param('laser_mount_x', float, 'Laser position ahead of base_link (m).', -1.0, 1.0),
    Param('laser_mount_z', float, 'Laser height above the ground (m); above the chassis '
          'top (0.41 m) so beams clear the robot.', 0.42, 2.0),
    Param('max_linear', float, 'Linear speed limit (m/s).', 0.01, 5.0),
    Param('max_angular', float, 'Angular speed limit (rad/s).', 0.01, 10.0),
    Param('max_linear_accel', float, 'Linear acceleration limit (m/s^2).', 0.01, 50.0),
    Param('max_angular_accel', float, 'Angular acceleration limit (rad/s^2).', 0.01, 100.0),
    Param('max_wheel_speed', float, 'Track speed limit (m/s).', 0.01, 10.0),
    Param('deadman_timeout', float, 'Seconds (simulated) without /cmd_vel before the base '
          'stops.', 0.05, 10.0),
    Param('contact_release', float, 'Seconds free of contact before a new contact counts '
          'as a new collision.', 0.0, 10.0),
    Param('map_resolution', float, 'Cell size of /map rasterised from the scenario (m).',
          0.01, 1.0),
    Param('map_frame', str, 'Frame of /pose, /map and the goals.'),
    Param('odom_frame', str, 'Frame of /odom (coincides with the start pose).'),
    Param('base_frame', str, 'Robot body frame (child frame of /odom).'),
    Param('laser_frame', str, 'Frame of /scan.'),
    Param('camera_frame', str, 'Frame of the camera topics.'),
    Param('status_period', float, 'Wall seconds between status log lines; 0 disables '
          'them.', 0.0, 3600.0),
    Param('start_paused', bool, 'Hold simulated time until resumed with sim/pause (false).'),
    Param('wait_for_subscribers', int, 'Hold simulated time at 0 until /clock has this many '
          'subscribers (the graph is up); 0 starts at once.', 0, 1000),
    Param('wait_timeout', float, 'Wall seconds to wait for them before starting anyway.',
          0.0, 600.0),
)


def _config(p):
    laser = LaserConfig(p['laser_beams'], p['laser_fov_deg'], p['laser_range_min'],
                        p['laser_range_max'], p['laser_mount_x'], p['laser_mount_z'])
    camera = CameraConfig(p['camera_width'], p['camera_height'], p['camera_vfov_deg'])
    limits = SkidSteerLimits(p['max_linear'], p['max_angular'], p['max_linear_accel'],
                             p['max_angular_accel'], SkidSteerLimits.track_width,
                             p['max_wheel_speed'], p['deadman_timeout'])
    return RunnerConfig(p['physics_rate'], p['clock_rate'], p['scan_rate'], p['pose_rate'],
                        p['odom_rate'], p['camera_rate'], p['camera_enabled'],
                        p['contact_release'], laser, camera, limits)


class HuskySimNode(Node):
    """Publishes the simulated robot's sensors and executes /cmd_vel."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        loading = time.monotonic()
        p = declare_parameters(self, PARAMS)
        self.params = p
        for name in ('clock_rate', 'scan_rate', 'pose_rate', 'odom_rate', 'camera_rate'):
            if p[name] > p['physics_rate']:
                raise ParameterError(f"parameter '{name}': {p[name]} exceeds physics_rate "
                                     f"{p['physics_rate']}")
        if p['laser_range_min'] >= p['laser_range_max']:
            raise ParameterError("parameters 'laser_range_min' and 'laser_range_max': "
                                 'expected range_min < range_max')
        scenario_path = resolve_config_path(p['scenario'])
        self.scenario = load_scenario(scenario_path)
        self.runner = SimRunner(self.scenario, _config(p), p['seed'], p['gui'])
        start = self.scenario.start
        self._odom_origin = start
        self._commands = deque(maxlen=1)
        self.dropped_commands = 0
        self.published = {}

        self.pub = {
            'clock': self.create_publisher(Clock, '/clock', topic_qos('clock')),
            'scan': self.create_publisher(LaserScan, 'scan', topic_qos('scan')),
            'pose': self.create_publisher(PoseStamped, 'pose', topic_qos('pose')),
            'odom': self.create_publisher(Odometry, 'odom', topic_qos('odom')),
            'map': self.create_publisher(OccupancyGrid, 'map', topic_qos('map')),
            'collisions': self.create_publisher(UInt32, 'sim/collisions',
                                                topic_qos('sim/collisions')),
        }
        if p['camera_enabled']:
            self.pub['image'] = self.create_publisher(Image, 'camera/image_raw',
                                                      topic_qos('camera/image_raw'))
            self.pub['compressed'] = self.create_publisher(
                CompressedImage, 'camera/image_raw/compressed',
                topic_qos('camera/image_raw/compressed'))
            self.pub['camera_info'] = self.create_publisher(
                CameraInfo, 'camera/camera_info', topic_qos('camera/camera_info'))
        self.create_subscription(Twist, 'cmd_vel', self._on_cmd_vel, topic_qos('cmd_vel'))
        self._running = threading.Event()
        if not p['start_paused']:
            self._running.set()
        self.create_service(SetBool, 'sim/pause', self._on_pause)
        grid = self.scenario.world.rasterise(p['map_resolution'])
        self.pub['map'].publish(occupancy_to_msg(grid, p['map_frame']))
        self._scan_template = self._make_scan_template()
        self._camera_info = self._make_camera_info()
        self._announce(scenario_path, grid, time.monotonic() - loading)

    def _announce(self, scenario_path, grid, load_seconds):
        p = self.params
        log = self.get_logger()
        log.info(f'loaded in {load_seconds:.2f} s: scenario {self.scenario.name!r} from '
                 f'{scenario_path}; start '
                 f'{tuple(round(v, 3) for v in self.scenario.start)}; goals '
                 f'{[g[0] for g in self.scenario.goals]}')
        rtf = 'as fast as possible' if p['real_time_factor'] == 0 else \
            f"real-time factor {p['real_time_factor']}"
        log.info(f"publishing /clock {p['clock_rate']:g} Hz, /scan {p['scan_rate']:g} Hz "
                 f"({p['laser_beams']} beams), /pose {p['pose_rate']:g} Hz, /odom "
                 f"{p['odom_rate']:g} Hz, /map {grid.width}x{grid.height} at "
                 f'{grid.resolution:g} m (latched), /sim/collisions (latched)'
                 + (f", camera {p['camera_width']}x{p['camera_height']} at "
                    f"{p['camera_rate']:g} Hz (raw, compressed, camera_info)"
                    if p['camera_enabled'] else ', camera off')
                 + f'; {rtf}; seed {p["seed"]}')

    def _make_scan_template(self):
        p, lc = self.params, self.runner.config.laser
        msg = LaserScan()
        msg.header.frame_id = p['laser_frame']
        msg.angle_min, msg.angle_max = lc.angle_min, lc.angle_max
        msg.angle_increment = lc.angle_increment
        msg.time_increment = 0.0
        msg.scan_time = 1.0 / p['scan_rate']
        msg.range_min, msg.range_max = lc.range_min, lc.range_max
        return msg

    def _make_camera_info(self):
        cc = self.runner.config.camera
        fx, fy, cx, cy = cc.intrinsics()
        info = CameraInfo()
        info.header.frame_id = self.params['camera_frame']
        info.width, info.height = cc.width, cc.height
        info.distortion_model = 'plumb_bob'
        info.d = [0.0] * 5
        info.k = [fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0]
        info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
        info.p = [fx, 0.0, cx, 0.0, 0.0, fy, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
        return info

    def _on_pause(self, request, response):
        if request.data:
            self._running.clear()
        else:
            self._running.set()
        response.success = True
        response.message = 'paused' if request.data else 'running'
        self.get_logger().info(f'simulation {response.message} at t={self.runner.time:.2f} s')
        return response

    def _on_cmd_vel(self, msg):
        v, w = msg.linear.x, msg.angular.z
        if not (math.isfinite(v) and math.isfinite(w)):
            self.dropped_commands += 1
            self.get_logger().warning(
                f'dropped a /cmd_vel with non-finite values (linear.x={v}, angular.z={w}); '
                f'{self.dropped_commands} dropped so far', throttle_duration_sec=2.0)
            return
        self._commands.append((v, w))

    def _publish(self, out):
        kind = type(out).__name__.lower()
        stamp = to_stamp(out.stamp)
        p = self.params
        if isinstance(out, rec.Clock):
            self.pub['clock'].publish(Clock(clock=stamp))
        elif isinstance(out, rec.Scan):
            msg = self._scan_template
            msg.header.stamp = stamp
            msg.ranges = typed_array(out.ranges, 'f')
            self.pub['scan'].publish(msg)
        elif isinstance(out, rec.Pose):
            msg = PoseStamped()
            msg.header.stamp, msg.header.frame_id = stamp, p['map_frame']
            msg.pose.position.x, msg.pose.position.y = out.x, out.y
            msg.pose.orientation = yaw_to_quaternion(out.yaw)
            self.pub['pose'].publish(msg)
        elif isinstance(out, rec.Odom):
            x0, y0, yaw0 = self._odom_origin
            c, s = math.cos(yaw0), math.sin(yaw0)
            dx, dy = out.x - x0, out.y - y0
            msg = Odometry()
            msg.header.stamp, msg.header.frame_id = stamp, p['odom_frame']
            msg.child_frame_id = p['base_frame']
            msg.pose.pose.position.x = c * dx + s * dy
            msg.pose.pose.position.y = -s * dx + c * dy
            msg.pose.pose.orientation = yaw_to_quaternion(out.yaw - yaw0)
            msg.twist.twist.linear.x = out.linear
            msg.twist.twist.angular.z = out.angular
            self.pub['odom'].publish(msg)
        elif isinstance(out, rec.Collisions):
            self.pub['collisions'].publish(UInt32(data=out.count))
            if out.count:
                self.get_logger().info(f'collision #{out.count} at t={out.stamp:.2f} s')
        elif isinstance(out, rec.Frame):
            self._publish_frame(out, stamp)
            kind = 'image'
        self.published[kind] = self.published.get(kind, 0) + 1

    def _publish_frame(self, out, stamp):
        frame_id = self.params['camera_frame']
        h, w = out.rgb.shape[:2]
        img = Image(height=h, width=w, encoding='rgb8', is_bigendian=0, step=w * 3)
        img.header.stamp, img.header.frame_id = stamp, frame_id
        img.data = out.rgb.tobytes()
        self.pub['image'].publish(img)
        ok, jpeg = cv2.imencode('.jpg', cv2.cvtColor(out.rgb, cv2.COLOR_RGB2BGR),
                                [cv2.IMWRITE_JPEG_QUALITY, self.params['jpeg_quality']])
        if ok:
            comp = CompressedImage(format='rgb8; jpeg compressed bgr8')
            comp.header = img.header
            comp.data = jpeg.tobytes()
            self.pub['compressed'].publish(comp)
        self._camera_info.header = img.header
        self.pub['camera_info'].publish(self._camera_info)

    def run(self, stop):
        """Step, publish and pace until ``stop`` is set, the context is shut down or
        ``duration`` has elapsed."""
        executor = SingleThreadedExecutor(context=self.context)
        executor.add_node(self)
        spinner = threading.Thread(target=self._spin, args=(executor,), daemon=True)
        spinner.start()
        try:
            self._loop(stop)
        finally:
            executor.shutdown(timeout_sec=1.0)
            spinner.join(timeout=2.0)
            self.runner.close()

    @staticmethod
    def _spin(executor):
        try:
            executor.spin()
        except ExternalShutdownException:
            pass

    def _wait_for_graph(self, stop):
        wanted, timeout = self.params['wait_for_subscribers'], self.params['wait_timeout']
        if self.params['start_paused']:
            self.get_logger().info('paused at t=0: resume with the sim/pause service (false)')
        if wanted <= 0:
            return
        deadline = time.monotonic() + timeout
        while self.context.ok() and not stop.is_set() and \
                self.pub['clock'].get_subscription_count() < wanted:
            if time.monotonic() > deadline:
                self.get_logger().warning(
                    f"starting with {self.pub['clock'].get_subscription_count()} of {wanted} "
                    f'/clock subscribers after {timeout:g} s')
                return
            time.sleep(0.05)
        if not stop.is_set():
            self.get_logger().info(f'{wanted} /clock subscribers present: starting the clock')

    def _loop(self, stop):
        self._wait_for_graph(stop)
        p = self.params
        rtf, duration, status_period = p['real_time_factor'], p['duration'], \
            p['status_period']
        runner = self.runner
        wall0, sim0 = time.monotonic(), runner.time
        started = wall0
        next_status = wall0 + status_period
        status_wall, status_sim = wall0, sim0
        while self.context.ok() and not stop.is_set() and \
                (duration == 0 or runner.time < duration - 1e-9):
            if not self._running.is_set():
                self._running.wait(0.1)
                wall0, sim0 = time.monotonic(), runner.time
                continue
            try:
                runner.command(*self._commands.popleft())
            except IndexError:
                pass
            for out in runner.step():
                self._publish(out)
            now = time.monotonic()
            if rtf > 0:
                ahead = (runner.time - sim0) / rtf - (now - wall0)
                if ahead > 0:
                    time.sleep(ahead)
                elif ahead < -0.25:
                    # Fell behind (a slow frame, a loaded machine): do not burst to catch up.
                    wall0, sim0 = now, runner.time
            if status_period > 0 and now >= next_status:
                achieved = (runner.time - status_sim) / max(now - status_wall, 1e-9)
                x, y, yaw = runner.sim.pose()
                self.get_logger().info(
                    f't={runner.time:.1f} s, real-time factor {achieved:.2f}, pose '
                    f'({x:.2f}, {y:.2f}, {math.degrees(yaw):.0f} deg), collisions '
                    f'{runner.sim.collisions}, dropped commands {self.dropped_commands}, '
                    f'published {dict(sorted(self.published.items()))}')
                next_status = now + status_period
                status_wall, status_sim = now, runner.time
        wall = time.monotonic() - started
        self.get_logger().info(
            f'stopped at t={runner.time:.2f} s after {wall:.2f} s wall: real-time factor '
            f'{runner.time / max(wall, 1e-9):.2f}, collisions {runner.sim.collisions}, '
            f'dropped commands {self.dropped_commands}')


def main(args=None):
    return run_node(HuskySimNode, NODE_NAME, args, spin=HuskySimNode.run)


if __name__ == '__main__':
    sys.exit(main())
