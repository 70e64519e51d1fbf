"""ROS 2 node ``sim_operator``: a simulated operator driving by /teleop/cmd_vel.

Runs the scenario's task script with a named profile (config/sim_operator.yaml), publishes
/operator/true_goal (latched; ground truth for evaluation only) and clicks on
/clicked_point at intent changes when the script says so. It plans on /map plus the
scenario's unmapped obstacles (a person sees those on the camera). Steps at ``rate`` on
simulated time; the node exits with code 0 ``linger`` seconds after the script is done.
"""
from dataclasses import fields
import math
import sys

from geometry_msgs.msg import PointStamped, PoseStamped, Twist
from teleop_common.crash_state import CrashState, default_path
from teleop_common.distance_field import FieldConfig, MapUnusable, PlanningGrid
from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node
from teleop_common.drops import Drops
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param, ParameterError
from teleop_common.ros_convert import msg_to_occupancy, now_seconds, to_stamp, usable_pose
from teleop_common.ros_params import declare_parameters
from teleop_common.timeline import jump_notice
from std_msgs.msg import Int8, Int32
from teleop_common.contract import topic_qos

from .operator import OperatorProfile, SimOperator
from .publishers import operator_publishers
from .task_script import resumable, task_scenario

NODE_NAME = 'sim_operator'
PROFILES = ('expert', 'novice', 'distracted')
_FIELD_HELP = {
    'speed': 'cruise speed (m/s)', 'max_angular': 'top turn rate (rad/s)',
    'heading_gain': 'turn rate per radian of heading error (1/s)',
    'turn_in_place': 'turn on the spot beyond this heading error (deg)',
    'lookahead': 'distance along its route it steers at (m)',
    'reaction_delay': 'seconds between a change of mind and acting on it',
    'heading_noise': 'standard deviation of its steering error (rad)',
    'noise_time': 'correlation time of the steering error (s)',
    'via_points': 'random via points per leg (its own route)',
    'via_spread': 'lateral spread of the via points (m)',
    'pause_rate': 'random pauses per minute', 'pause_min': 'shortest random pause (s)',
    'pause_max': 'longest random pause (s)', 'look_rate': 'look-around turns per minute',
    'look_angle': 'size of a look-around turn (deg)',
    'click_noise': 'how far from the goal its clicks land (m)',
    'watch_steer': 'share of its speed it pushes toward its own goal while autonomy drives '
                   '(the mixer does not forward it; 0: hands off)',
}

PARAMS = (
    Param('scenario', str, 'Scenario file whose task script the operator follows.'),
    Param('profile', str, 'Which operator: ' + ', '.join(PROFILES) + '.', choices=PROFILES),
    Param('seed', int, 'Seed of the operator\'s random choices.', 0, 2**31 - 1),
    Param('rate', float, 'Steps (commands) per simulated second.', 1.0, 100.0),
    Param('linger', float, 'Seconds (simulated) it keeps publishing zero after the task, '
          'before it exits.', 0.0, 60.0),
    Param('progress_period', float, 'Simulated seconds between progress lines.', 0.5, 600.0),
    Param('max_duration', float, 'Give up the task after this many simulated seconds.',
          1.0, 1e6),
    Param('leg_give_up', float, 'Give a leg up after this many simulated seconds of driving '
          'without getting closer to its goal (one it cannot reach), and go on with the next.',
          1.0, 1e6),
    Param('map_frame', str, 'Frame of poses and clicks.'),
    Param('state_file', str, 'Where it keeps its place in the task while it runs, to resume '
          'it after a kill (empty: a file per ROS domain in the runtime directory).'),
    Param('resume_window', float, 'A state file older than this (wall s) is not resumed; '
          '0: never resume.', 0.0, 86400.0),
) + tuple(Param(f'{profile}.{f.name}', float, f'Profile {profile}: {_FIELD_HELP[f.name]}.',
                0.0, 1000.0)
          for profile in PROFILES for f in fields(OperatorProfile))


def load_profile(p, name):
    """The named OperatorProfile from the node's parameter values."""
    values = {f.name: p[f'{name}.{f.name}'] for f in fields(OperatorProfile)}
    values['via_points'] = int(round(values['via_points']))
    try:
        return OperatorProfile(**values)
    except ValueError as exc:
        raise ParameterError(f'profile {name}: {exc}') from None


class SimOperatorNode(Node):
    """Drives the robot through the scenario's task like a person would."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self.scenario = task_scenario(p['scenario'], 'the operator')
        self.profile = load_profile(p, p['profile'])
        self.operator = None
        self.finished = False
        self._pose = None
        self._done_at = None
        self._next_progress = 0.0
        self._true_goal = None
        self.dropped = Drops(self.get_logger())
        self.state = CrashState(p['state_file'] or default_path(NODE_NAME), p['resume_window'])
        self._resume = resumable(self.state, self.get_logger().warning, self.scenario,
                                 p['seed'])
        self._saved = None
        self.pub_cmd, self.pub_click, self.pub_loa = operator_publishers(self)
        self.pub_truth = self.create_publisher(Int32, 'operator/true_goal',
                                               topic_qos('operator/true_goal'))
        self._loa = 1
        self.create_subscription(Int8, 'mi/loa', self._on_loa, topic_qos('mi/loa'))
        self.create_subscription(OccupancyGrid, 'map', self._on_map, topic_qos('map'))
        self.create_subscription(PoseStamped, 'pose', self._on_pose, topic_qos('pose'))
        self.create_timer(1.0 / p['rate'], self._on_step)
        self.get_logger().info(f"{p['profile']} operator (seed {p['seed']}) for scenario "
                               f'{self.scenario.name!r}')

    def _save_state(self):
        progress = self.operator.progress()
        if progress is None:
            self.state.touch()
            return
        # Written again after a jump of the clock (a restart needs the new offset) and
        # every quarter second: a clock that goes back while this node is down must not
        # take the time since the leg began out of the timeline.
        key = (progress, self.operator.timeline.offset)
        self.state.keep({'scenario': self.scenario.path, 'seed': self.params['seed'],
                         'leg': progress[0], 'started': progress[1],
                         'click_pending': progress[2],
                         'timeline': self.operator.timeline.state()}, key != self._saved)
        self._saved = key

    def _on_map(self, msg):
        if self.operator is not None:
            self.get_logger().warning('ignored a second /map: the operator plans its task on '
                                      'the first', throttle_duration_sec=2.0)
            return
        if msg.header.frame_id != self.params['map_frame']:
            self.get_logger().warning(f'ignored a /map in frame {msg.header.frame_id!r}')
            return
        cfg = FieldConfig()
        try:
            # A person watching the camera sees the obstacles the map leaves out; the
            # simulated operator plans around them too (autonomy plans on the map only).
            planning = PlanningGrid(self.scenario.world.as_seen(msg_to_occupancy(msg)), cfg)
        except (ValueError, MapUnusable) as exc:
            self.get_logger().warning(f'ignored a /map: {exc}')
            return
        self.operator = SimOperator(self.scenario, planning, self.profile, self.params['seed'],
                                    1.0 / self.params['rate'], self.params['leg_give_up'])
        legs = ', '.join(self.operator.names[g] for g, _, _ in self.operator.legs)
        self.get_logger().info(f'task: {legs}')
        x, y, _ = self._pose or self.scenario.start
        for k in self.operator.unreachable_legs(x, y):
            self.get_logger().error(
                f'leg {k + 1}: the map gives no way to {self._leg_goal(k)} from the start '
                f'({x:.2f}, {y:.2f}); the operator will head straight for it and give the leg '
                f"up after {self.params['leg_give_up']:.0f} s without getting closer")

    def _leg_goal(self, index):
        return self.operator.names[self.operator.legs[index][0]]

    def _on_loa(self, msg):
        if msg.data not in (0, 1, 2):
            self.dropped.drop('loa', f'ignored /mi/loa {msg.data}: not an LOA')
            return
        self._loa = msg.data

    def _on_pose(self, msg):
        pose = usable_pose(msg, self.params['map_frame'], self.dropped)
        if pose is None:
            return
        self._pose = pose

    def _on_step(self):
        now = now_seconds(self)
        if self.operator is None or self._pose is None or now <= 0.0:
            return
        if self._resume is not None:
            r, self._resume = self._resume, None
            try:
                self.operator.resume(now, self._pose[0], self._pose[1], r['leg'],
                                     float(r['started']), bool(r['click_pending']),
                                     r.get('timeline'))
                self.get_logger().warning(f"resuming leg {r['leg'] + 1} of the task")
            except (KeyError, TypeError, ValueError) as exc:
                self.get_logger().warning(f'cannot resume {r}: {exc}; starting afresh')
        jumps = self.operator.timeline.jumps
        if self.operator.timeline(now) >= self.params['max_duration'] and \
                not self.operator.done:
            self.operator.done = True
            self.get_logger().warning(f'giving up the task at t={now:.1f} s')
        if self.operator.timeline.jumps > jumps:
            self.get_logger().warning(jump_notice(now))
        action = self.operator.step(now, *self._pose, self._loa)
        self._save_state()
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = action.linear, action.angular
        self.pub_cmd.publish(cmd)
        if action.true_goal != self._true_goal and action.true_goal >= 0:
            self._true_goal = action.true_goal
            self.pub_truth.publish(Int32(data=action.true_goal))
            leg = self.operator.leg_index
            self.get_logger().info(f'leg {leg + 1}/{len(self.operator.legs)}: heading for '
                                   f'{self.operator.names[action.true_goal]} at t={now:.1f} s')
        if action.loa_request is not None:
            self.pub_loa.publish(Int8(data=action.loa_request))
            self.get_logger().info(f'autonomy is not taking it to its goal: asks for LOA '
                                   f'{action.loa_request} at t={now:.1f} s')
        if action.click is not None:
            click = PointStamped()
            click.header.frame_id, click.header.stamp = self.params['map_frame'], to_stamp(now)
            click.point.x, click.point.y = action.click
            self.pub_click.publish(click)
            self.get_logger().info(f'click at ({action.click[0]:.2f}, {action.click[1]:.2f})')
        if action.gave_up is not None:
            self.get_logger().warning(
                f'gave up leg {action.gave_up + 1}/{len(self.operator.legs)} '
                f'({self._leg_goal(action.gave_up)}) at t={now:.1f} s: '
                f"{self.params['leg_give_up']:.0f} s of driving without getting closer")
        if action.done:
            if self._done_at is None:
                self._done_at = now
                given_up = self.operator.given_up
                if given_up:
                    self.get_logger().warning(
                        f'task over at t={now:.1f} s with {len(given_up)} leg(s) given up: '
                        + ', '.join(str(k + 1) for k in given_up))
                else:
                    self.get_logger().info(f'task complete at t={now:.1f} s')
            if now - self._done_at >= self.params['linger']:
                self.finished = True
                self.state.clear()
        elif now >= self._next_progress:
            self._next_progress = now + self.params['progress_period']
            gx, gy = self.operator.goals[action.true_goal]
            x, y, _ = self._pose
            self.get_logger().info(f't={now:.1f} s: {action.status}, '
                                   f'{math.hypot(gx - x, gy - y):.1f} m from '
                                   f'{self.operator.names[action.true_goal]}')

    def on_shutdown(self):
        self.pub_cmd.publish(Twist())
        self.state.clear()


def main(args=None):
    return run_node(SimOperatorNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
