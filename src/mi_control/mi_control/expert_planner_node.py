"""ROS 2 node ``expert_planner``: what a near-optimal system would do now.

Plans on the known map only (never the laser) toward the current target goal: the intent
filter's most probable goal (``target_source: intent``) or a fixed, operator-assigned
goal from the scenario (``fixed``, the original behaviour and the comparison baseline).
Publishes the suggested command on /expert/cmd_vel and the path on /expert/path.

The distance fields of the goal set (/intent/goals, or the scenario's goals) and of any
other target are built in a worker process from the shared field cache (the intent
filter's fields when it has built them), never in the command timer: until a target's
field is ready the suggestion is zero.
"""
from collections import deque
import math
import sys

from geometry_msgs.msg import PoseArray, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Path
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from teleop_common.cdr import read_poses
from teleop_common.contract import topic_qos
from teleop_common.distance_field import FieldConfig
from teleop_common.field_cache import builder_pool, cached_fields
from teleop_common.drops import Drops
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param, ParameterError
from teleop_common.paths import resolve_config_path
from teleop_common.ros_convert import msg_to_occupancy, now_seconds, planar_pose, to_stamp, \
    yaw_to_quaternion
from teleop_common.ros_params import declare_parameters
from teleop_common.scenario import load_scenario

from .planning import ExpertPlanner, PursuitParams

NODE_NAME = 'expert_planner'

PURSUIT_PARAMS = (
    Param('v_max', float, 'Top linear speed (m/s); the MI rule base is built for 0.4.',
          0.05, 2.0),
    Param('w_max', float, 'Top angular speed (rad/s).', 0.05, 5.0),
    Param('lookahead', float, 'Distance along the path to the point steered at (m).',
          0.1, 10.0),
    Param('heading_gain', float, 'Angular speed per radian of heading error (1/s).',
          0.1, 20.0),
    Param('rotate_threshold_deg', float, 'Turn in place beyond this heading error.',
          5.0, 180.0),
    Param('slow_radius', float, 'Slow down linearly inside this distance of the goal (m).',
          0.05, 20.0),
    Param('goal_tolerance', float, 'Stop within this distance of the goal (m).', 0.05, 5.0),
)
MAP_PARAMS = (
    Param('unknown_blocked', bool, 'Treat unknown map cells as obstacles.'),
    Param('planning_resolution', float, 'Cell size of the planning grid (m); 0: the map\'s '
          'own.', 0.0, 2.0),
)
PARAMS = (
    Param('scenario', str, 'Scenario file with the goals (needed for target_source fixed).'),
    Param('target_source', str, 'intent: serve /intent/goal_pose; fixed: serve fixed_goal.',
          choices=('intent', 'fixed')),
    Param('fixed_goal', str, 'Name of the scenario goal served when target_source is '
          'fixed.'),
    Param('rate', float, 'Commands per second.', 1.0, 100.0),
    Param('path_rate', float, 'Paths per second (also on every target change).', 0.1, 50.0),
    Param('pose_timeout', float, 'Seconds without /pose before the suggestion is zero.',
          0.05, 10.0),
    Param('map_frame', str, 'Frame of the map, poses and the path.'),
    Param('max_goals', int, 'A goal set on /intent/goals with more goals is not prepared '
          '(each goal costs a distance field).', 1, 10000),
) + PURSUIT_PARAMS + MAP_PARAMS


def pursuit_params(p):
    return PursuitParams(p['v_max'], p['w_max'], p['lookahead'], p['heading_gain'],
                         math.radians(p['rotate_threshold_deg']), p['slow_radius'],
                         p['goal_tolerance'])


def field_config(p):
    """The planning grid's settings (the inflation is the robot description's)."""
    return FieldConfig(None, p['unknown_blocked'], p['planning_resolution'])


class ExpertPlannerNode(Node):
    """Suggests the near-optimal command toward the current target goal."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self._pursuit = pursuit_params(p)
        self._field_cfg = field_config(p)
        self.target = None
        self._goal_set = None
        if p['scenario']:
            self._goal_set = [(x, y) for _, x, y in
                              load_scenario(resolve_config_path(p['scenario'])).goals] or None
        if p['target_source'] == 'fixed':
            if not p['scenario']:
                raise ParameterError("parameter 'scenario': needed when target_source is "
                                     'fixed')
            goals = dict((name, (x, y)) for name, x, y in
                         load_scenario(resolve_config_path(p['scenario'])).goals)
            if p['fixed_goal'] not in goals:
                raise ParameterError(f"parameter 'fixed_goal': {p['fixed_goal']!r} is not a "
                                     f'goal of the scenario; expected one of {sorted(goals)}')
            self.target = goals[p['fixed_goal']]
        self.planner = ExpertPlanner(self._pursuit)
        self.dropped = Drops(self.get_logger())
        self._grid = None
        self._generation = 0
        self._requested = set()
        self._built = deque()
        self._builder = builder_pool()
        self._pose = None
        self._next_path = -math.inf
        self.pub_cmd = self.create_publisher(Twist, 'expert/cmd_vel', topic_qos('expert/cmd_vel'))
        self.pub_path = self.create_publisher(Path, 'expert/path', topic_qos('expert/path'))
        self.create_subscription(OccupancyGrid, 'map', self._on_map, topic_qos('map'))
        self.create_subscription(PoseStamped, 'pose', self._on_pose, topic_qos('pose'))
        if p['target_source'] == 'intent':
            self.create_subscription(PoseStamped, 'intent/goal_pose', self._on_target,
                                     topic_qos('intent/goal_pose'))
            self.create_subscription(PoseArray, 'intent/goals', self._on_goals,   # counted first
                                     topic_qos('intent/goals'), raw=True)
        self.create_timer(1.0 / p['rate'], self._on_tick)
        # Built fields are taken in on wall time, so that they arrive before simulated
        # time starts (and between ticks).
        self.create_timer(0.05, self._take_built, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(
            f"target: {'the intent filter' if self.target is None else p['fixed_goal']}; "
            f'v_max {self._pursuit.v_max} m/s')

    def _on_map(self, msg):
        if msg.header.frame_id != self.params['map_frame']:
            self.dropped.drop('map', f'ignored a /map in frame {msg.header.frame_id!r}')
            return
        try:
            self._grid = msg_to_occupancy(msg)
        except ValueError as exc:
            self.dropped.drop('map', f'ignored a /map: {exc}')
            return
        self._generation += 1
        self._requested = set()
        self.planner.clear()
        self._next_path = -math.inf
        self.get_logger().info('planning on a new map')
        self._request(self._goal_set)
        self._request([self.target] if self.target else None)

    def _on_goals(self, raw):
        try:
            msg, count = read_poses(raw, PoseArray, self.params['max_goals'])
        except ValueError as exc:
            return self.dropped.drop('goals', f'ignored a goal set: {exc}')
        if msg is None:
            return self.dropped.drop('goals', f'ignored a goal set of {count} goals '
                                     f"(max_goals {self.params['max_goals']})")
        if msg.poses and msg.header.frame_id != self.params['map_frame']:
            return self.dropped.drop('goals', f'ignored a goal set in frame '
                                     f'{msg.header.frame_id!r}')
        goal_set = [(p.position.x, p.position.y) for p in msg.poses]
        if not all(math.isfinite(v) for xy in goal_set for v in xy):
            return self.dropped.drop('goals', 'ignored a goal set with a non-finite goal')
        if goal_set:
            self._goal_set = goal_set
            self._request(self._goal_set)

    def _request(self, goals):
        """Build the fields of ``goals`` in the worker, unless each was asked for already
        (a goal set is built as one, as the intent filter builds it: one cache entry)."""
        if self._grid is None or not goals:
            return
        keys = {(round(x, 3), round(y, 3)) for x, y in goals}
        if keys <= self._requested:
            return
        self._requested |= keys
        generation = self._generation
        future = self._builder.submit(cached_fields, self._grid, goals, self._field_cfg)
        future.add_done_callback(lambda f: self._built.append((generation, f)))

    def _take_built(self):
        while self._built:
            generation, future = self._built.popleft()
            if generation != self._generation:
                continue
            try:
                fields = future.result()
            except Exception as exc:  # the worker's error, reported, the target unserved
                self.get_logger().warning(f'could not build the distance fields: {exc}')
                continue
            self.planner.add_fields(fields)
            self._next_path = -math.inf
            self.get_logger().info(f'distance fields for {fields.n} goal(s) ready')

    def _on_pose(self, msg):
        pose = planar_pose(msg, self.params['map_frame'])
        if pose is None:
            self.dropped.drop('pose', f'ignored a /pose in frame {msg.header.frame_id!r} or with '
                              'non-finite values')
            return
        self._pose = (now_seconds(self), *pose)

    def _on_target(self, msg):
        if msg.header.frame_id != self.params['map_frame']:
            self.dropped.drop('target', f'ignored a target in frame {msg.header.frame_id!r}')
            return
        target = (msg.pose.position.x, msg.pose.position.y)
        if not all(math.isfinite(v) for v in target):
            self.dropped.drop('target', f'ignored a non-finite target {target}')
            return
        if target != self.target:
            self.target = target
            self._next_path = -math.inf
            self.get_logger().info(f'target ({target[0]:.2f}, {target[1]:.2f})')
            self._request([target])

    def _on_tick(self):
        now = now_seconds(self)
        fresh = self._pose is not None and \
            0 <= now - self._pose[0] <= self.params['pose_timeout']
        if self.target is None or not fresh or not self.planner.knows(*self.target):
            self.pub_cmd.publish(Twist())
            return
        _, x, y, yaw = self._pose
        plan = self.planner.plan(x, y, yaw, *self.target)
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = plan.linear, plan.angular
        self.pub_cmd.publish(cmd)
        if now >= self._next_path:
            self._next_path = now + 1.0 / self.params['path_rate']
            self.pub_path.publish(self._path_msg(plan.path, now))
            if not plan.path:
                self.get_logger().warning('the target cannot be reached on the known map',
                                          throttle_duration_sec=5.0)

    def _path_msg(self, points, now):
        msg = Path()
        msg.header.frame_id, msg.header.stamp = self.params['map_frame'], to_stamp(now)
        for (x0, y0), (x1, y1) in zip(points, points[1:] + points[-1:]):
            pose = PoseStamped()
            pose.header = msg.header
            pose.pose.position.x, pose.pose.position.y = float(x0), float(y0)
            pose.pose.orientation = yaw_to_quaternion(math.atan2(y1 - y0, x1 - x0))
            msg.poses.append(pose)
        return msg

    def destroy_node(self):
        self._builder.shutdown(wait=False, cancel_futures=True)
        return super().destroy_node()


def main(args=None):
    return run_node(ExpertPlannerNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
