"""ROS 2 node ``intent_filter``: the operator-intent filter over the known goals.

Thin wrapper around :class:`IntentEstimator`: converts /pose, /clicked_point, /goal_pose
and /map to plain values, builds distance fields in a worker process (so a new map never
stalls the updates), and publishes the belief, the estimate and markers (of the last update
a message makes: a pose's, then the clicks stamped after it made again). Updates happen at
the first /pose of each update period, at that pose's stamp (and with ``click_update`` at
each click, at its stamp), so that a recorded session replayed offline gives the same
beliefs.
"""
from collections import deque
import math
import sys
import time

from geometry_msgs.msg import PointStamped, Pose, PoseArray, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rcl_interfaces.msg import SetParametersResult
from teleop_common.cdr import read_poses
from teleop_common.contract import LOA, topic_qos
from teleop_common.drops import Throttle
from teleop_common.field_cache import builder_pool
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.paths import resolve_config_path
from teleop_common.ros_convert import from_stamp, msg_to_occupancy, quaternion_to_yaw, \
    sent_time, to_stamp, typed_array, yaw_to_quaternion
from teleop_common.ros_params import declare_parameters
from std_msgs.msg import ColorRGBA, Float32MultiArray, Int32, Int8, MultiArrayDimension, \
    String
from visualization_msgs.msg import Marker, MarkerArray

from teleop_common.distance_field import FieldConfig
from .estimator import build_paths, CLICK_MAX_SKEW, filter_settings, IntentEstimator, \
    PATH_MODELS
from .filter import ANGLE_MODELS, LENGTH_LOOKUPS, LIKELIHOODS, PROFILES, TIE_BREAKS
from .goals import GoalSet, GoalSetError, load_goals

NODE_NAME = 'intent_filter'
POSE_QUEUE = 1000
_PROFILE_NOTE = ' -1 takes the profile\'s value.'
# A filter switch (filter.SWITCHES) as a parameter: empty takes the profile's.
SWITCH_CHOICES = ('', 'true', 'false')

PARAMS = (
    Param('scenario', str, 'Scenario file whose goals to use (empty: goals_file).'),
    Param('goals_file', str, 'Goals YAML (goals: [{name, x, y}]) used when scenario is '
          'empty; may be set at run time (the belief resets).', read_only=False),
    Param('profile', str, 'Named constants: progress (progress toward each goal), boir (the '
          'original code) or thesis (the thesis text\'s weights).',
          choices=tuple(sorted(PROFILES))),
    Param('likelihood', str, 'Likelihood form; empty takes the profile\'s.',
          choices=('',) + LIKELIHOODS),
    Param('angle_model', str, 'Angle observation: straight (to the goal, the original) or '
          'path (to the first step of the shortest path); empty takes the profile\'s.',
          choices=('',) + ANGLE_MODELS),
    Param('w_phi', float, 'Weight of the angle observation (larger is weaker; 0 leaves it '
          'out).' + _PROFILE_NOTE, -1.0, 100.0),
    Param('w_l', float, 'Weight of the path-length term (larger is weaker; 0 leaves it out).'
          + _PROFILE_NOTE, -1.0, 100.0),
    Param('l_norm', float, 'Path-length normaliser (m); 0: the map\'s free-space '
          'diameter.' + _PROFILE_NOTE, -1.0, 1e5),
    Param('delta', float, 'Transition probability Delta (per evidence period).' +
          _PROFILE_NOTE, -1.0, 0.99),
    Param('angle_speed', float, 'The angle term weighs fully from this speed (m/s) and less '
          'below it: a robot standing still (an operator looking around) says little; 0 '
          'weighs it always (the original).' + _PROFILE_NOTE, -1.0, 10.0),
    Param('transition_speed', float, 'The transition (Delta) acts fully from this speed '
          '(m/s) and less below it: an operator standing still is taken not to change goal; '
          '0 applies it always (the original).' + _PROFILE_NOTE, -1.0, 10.0),
    Param('turn_scale', float, 'A turn of the robot spreads the belief: e^-1 of it stays '
          'per this many radians turned (an operator who changes goal turns; 0: turns say '
          'nothing).' + _PROFILE_NOTE, -1.0, 100.0),
    Param('turn_deadband', float, 'Heading changes smaller than this (rad) count as no turn '
          '(pose jitter, small course corrections).' + _PROFILE_NOTE, -1.0, 3.14),
    Param('beta', float, 'Progress evidence per metre of path-length progress (1/m; '
          '0 leaves the progress term out).' + _PROFILE_NOTE, -1.0, 100.0),
    Param('command_beta', float, 'While autonomy drives: evidence per metre of progress '
          'the operator\'s own /teleop/cmd_vel would make toward each goal (1/m; 0: the '
          'belief is held then, clicks still count).' + _PROFILE_NOTE, -1.0, 100.0),
    Param('command_lookahead', float, 'A command that turns reads as the heading it asks for '
          'this many seconds on.' + _PROFILE_NOTE, -1.0, 10.0),
    Param('progress_slack', float, 'A goal\'s path length changes by at most the distance '
          'moved plus this (m: the fields\' cells, the snap to the nearest free cell); a '
          'larger change (the robot\'s cell snapping across a thin wall or out of an '
          'unconnected pocket) counts only up to that as progress.' + _PROFILE_NOTE,
          -1.0, 100.0),
    Param('pose_smoothing', float, 'Time constant (s) of an exponential average of the '
          'positions received, at which the path lengths are read: for a localiser whose '
          'every pose jitters (0: each pose as received).' + _PROFILE_NOTE, -1.0, 10.0),
    Param('near_radius', float, 'Proximity evidence acts within this path length of a goal '
          '(m; 0 leaves the proximity term out).' + _PROFILE_NOTE, -1.0, 1000.0),
    Param('near_weight', float, 'Proximity log-evidence per evidence period at the goal '
          '(0 leaves the proximity term out).' + _PROFILE_NOTE, -1.0, 100.0),
    Param('turn_releases', str, 'Whether a turn releases the estimate kept among tied goals '
          '(tie_break names one afresh) unless the operator clicked it; empty takes the '
          'profile\'s.', choices=SWITCH_CHOICES),
    Param('tie_margin', float, 'Goals whose belief is within this fraction of the largest '
          'are tied: the estimate stays the one evidence or a click put ahead, else names the '
          'one tie_break ranks first, or the most probable when all are tied (0: the most '
          'probable always, the original).' + _PROFILE_NOTE, -1.0, 0.99),
    Param('tie_break', str, 'Which tied goal is named: nearest (by path) or original (the '
          'original code\'s angle and length terms rank them); empty takes the profile\'s.',
          choices=('',) + TIE_BREAKS),
    Param('uniform_tie_break', str, 'Whether tie_break names the goal while the belief is '
          'uniform (before any evidence) too, rather than the first goal listed; empty takes '
          'the profile\'s.', choices=SWITCH_CHOICES),
    Param('length_lookup', str, 'Path lengths read at the robot\'s cell of the distance '
          'fields (cell) or interpolated between the cells round it (bilinear: progress '
          'does not step at cell boundaries); empty takes the profile\'s.',
          choices=('',) + LENGTH_LOOKUPS),
    Param('evidence_period', float, 'Seconds one period of angle, proximity and click '
          'evidence and of transition stands for (0: one update, the original; > 0 makes '
          'the belief independent of the update rate).' + _PROFILE_NOTE, -1.0, 10.0),
    Param('click_radius', float, 'A click selects the nearest goal within this (m).'
          + _PROFILE_NOTE, -1.0, 1e4),
    Param('click_restarts', str, 'Whether a click resets the belief to uniform before its '
          'term applies (what was inferred before the choice does not weigh against it); '
          'empty takes the profile\'s.', choices=SWITCH_CHOICES),
    Param('click_window', float, 'Seconds a click weighs in.' + _PROFILE_NOTE, -1.0, 3600.0),
    Param('click_a', float, 'Click term at the click (A).' + _PROFILE_NOTE, -1.0, 1.0),
    Param('click_tb', float, 'Click term at the end of the window (tB).' + _PROFILE_NOTE,
          -1.0, 1.0),
    Param('floor', float, 'Least belief any goal keeps.' + _PROFILE_NOTE, -1.0, 0.01),
    Param('click_latency', float, 'A click joins the first update stamped more than this '
          'after it (s), so that the order in which a click and the poses arrive does not '
          'matter (not used with click_update).', 0.0, CLICK_MAX_SKEW),
    Param('click_update', bool, 'A click is an update of its own at its stamp, its belief '
          'published as soon as it arrives (made again after an update stamped before it '
          'that comes later), instead of joining the first update stamped click_latency '
          'after it.'),
    Param('update_rate', float, 'Updates per second (of /pose time); at most the /pose '
          'rate.' + _PROFILE_NOTE, -1.0, 50.0),
    Param('path_model', str, 'geodesic (distance fields on the map) or euclidean (the '
          'straight-line baseline).', choices=PATH_MODELS),
    Param('unknown_blocked', bool, 'Treat unknown map cells as obstacles.'),
    Param('planning_resolution', float, 'Cell size of the distance fields (m); 0: the '
          'map\'s own.', 0.0, 2.0),
    Param('unreachable_length', float, 'Path length reported for a goal that cannot be '
          'reached (m).', 1.0, 1e7),
    Param('map_frame', str, 'Frame of the map, poses, clicks and goals.'),
    Param('max_goals', int, 'A goal set on intent/set_goals with more goals is refused (each '
          'goal costs a distance field).', 1, 10000),
    Param('marker_rate', float, 'Publications of /intent/markers per second (of /pose '
          'time); 0 disables them.', 0.0, 50.0),
    Param('status_period', float, 'Wall seconds between status lines; 0 disables them.',
          0.0, 3600.0),
)


_ADJUSTED = {
    'click_stamp_clamped': 'stamp 0 or from another clock, counted from now',
    'click_replayed': 'arrived after its update, the updates since re-run with it',
    'click_late': 'arrived after its update, counted from the next one (from now with '
                  'click_update)',
    'click_queue_full': 'too many clicks waiting, the oldest dropped',
    'loa_replayed': 'arrived after poses sent after it, the updates since re-run with it',
    'loa_late': 'sent before every update kept, applied from the oldest kept',
}


def _colour(p):
    """Blue (unlikely) to red (likely)."""
    return ColorRGBA(r=float(p), g=0.2, b=float(1.0 - p), a=0.9)


class IntentFilterNode(Node):
    """Publishes the belief over the goals and the most probable goal."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self._throttle = Throttle(self.get_logger())
        params, rate, self._l_norm_auto = filter_settings(p)
        self.estimator = IntentEstimator(params, rate, on_reject=self._log_rejection,
                                         click_latency=p['click_latency'],
                                         click_update=p['click_update'])
        self._field_cfg = FieldConfig(None, p['unknown_blocked'],
                                      p['planning_resolution'], p['unreachable_length'])
        self._grid = None
        self._built = deque()
        self._generation = 0
        self._builder = builder_pool()
        self._published_estimate = None
        self._announced_start = None
        self._next_markers = -math.inf
        self._marker_cache = None
        self._held = False
        self.updates = 0

        out = (('goals', PoseArray, 'intent/goals'), ('names', String, 'intent/goal_names'),
               ('belief', Float32MultiArray, 'intent/belief'), ('goal', Int32, 'intent/goal'),
               ('goal_pose', PoseStamped, 'intent/goal_pose'),
               ('markers', MarkerArray, 'intent/markers'))
        for name, kind, topic in out:
            setattr(self, 'pub_' + name, self.create_publisher(kind, topic, topic_qos(topic)))
        self.create_subscription(OccupancyGrid, 'map', self._on_map, topic_qos('map'))
        # Before the poses: the executor takes ready subscriptions in the order they were
        # made, and an LOA change taken after a pose sent later re-runs updates.
        self.create_subscription(Int8, 'mi/loa', self._on_loa, topic_qos('mi/loa'))
        if params.command_beta > 0:
            # The mixer wants only the newest command (depth 1); the filter reads each one
            # at the poses sent after it, as the recorder's bag does, so it keeps them all.
            self.create_subscription(Twist, 'teleop/cmd_vel', self._on_command,
                                     topic_qos('teleop/cmd_vel', depth=POSE_QUEUE))
        # Best effort like any sensor stream, but a queue deep enough that a busy moment
        # (a loaded machine, a fast simulation) delays poses instead of dropping them:
        # updates go by the poses' stamps, and a replay must see the same poses.
        self.create_subscription(PoseStamped, 'pose', self._on_pose,
                                 topic_qos('pose', depth=POSE_QUEUE))
        inputs = ((PointStamped, 'clicked_point', self._on_click),
                  (PoseStamped, 'goal_pose', self._on_goal_pose),
                  (PoseArray, 'intent/set_goals', self._on_set_goals))
        for kind, topic, callback in inputs:      # a goal set counted before it is read
            self.create_subscription(kind, topic, callback, topic_qos(topic),
                                     raw=kind is PoseArray)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        # Built path models are taken in on the executor's thread, on wall time, so that
        # they are ready before simulated time starts (and between poses).
        self.create_timer(0.05, self._take_built, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.pub_goal.publish(Int32(data=-1))
        if p['status_period'] > 0:
            self.create_timer(p['status_period'], self._status,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        goals = self._initial_goals()
        self.get_logger().info(
            f"profile {p['profile']}: w_phi {params.w_phi}, w_L {params.w_l}, L_norm "
            f"{'auto' if self._l_norm_auto else params.l_norm}, Delta {params.delta}, "
            f'{params.likelihood} likelihood, {rate:g} Hz, {p["path_model"]} path lengths')
        if goals is not None:
            self._set_goals(goals, 'start')
        else:
            self.get_logger().warning('no goals yet: set the scenario or goals_file parameter '
                                      'or publish a PoseArray on intent/set_goals')

    # ----- inputs -------------------------------------------------------------------------

    def _initial_goals(self):
        source = self.params['scenario'] or self.params['goals_file']
        if not source:
            return None
        return load_goals(resolve_config_path(source))

    def _log_rejection(self, reason, count):
        # Clicks are logged where they are handled; frequent inputs at 1, 10, 100, ... so
        # that a stream of bad messages is visible without flooding the log.
        if not reason.startswith('click_') and math.log10(count).is_integer():
            self.get_logger().warning(f'input not used: {reason} ({count} so far)')

    def _reject(self, reason, detail):
        self.estimator.rejected[reason] += 1
        self._throttle.warn(reason, f'{detail} ({reason})')

    def _frame_ok(self, frame_id, what):
        if frame_id == self.params['map_frame']:
            return True
        expected = self.params['map_frame']
        self._reject(f'{what}_wrong_frame',
                     f'ignored {what} in frame {frame_id!r}; expected {expected!r}')
        return False

    def _on_map(self, msg):
        if not self._frame_ok(msg.header.frame_id, 'map'):
            return
        try:
            grid = msg_to_occupancy(msg)
        except ValueError as exc:
            self._reject('map_invalid', f'ignored a /map: {exc}')
            return
        if not (grid.data >= 0).any():
            self._reject('map_all_unknown', 'ignored a /map in which every cell is unknown')
            return
        self._grid = grid
        self.get_logger().info(f'map {grid.width}x{grid.height} at {grid.resolution:g} m')
        if self.params['path_model'] == 'geodesic':
            self._build()

    def _on_pose(self, msg, info):
        self._take_built()
        if not self._frame_ok(msg.header.frame_id, 'pose'):
            return
        pos = msg.pose.position
        self.estimator.pose(pos.x, pos.y, quaternion_to_yaw(msg.pose.orientation),
                            from_stamp(msg.header.stamp), sent_time(info))
        self._publish_latest()

    def _on_loa(self, msg, info):
        if msg.data not in tuple(LOA):
            self._reject('loa_invalid', f'ignored /mi/loa {msg.data}: not an LOA')
            return
        now = self.get_clock().now().nanoseconds * 1e-9
        before = dict(self.estimator.adjusted)
        # /mi/loa has no header: the time it was sent orders it among the poses, as the
        # recorder's bag does offline.
        self.estimator.loa(msg.data, now, sent_time(info))
        for kind, count in self.estimator.adjusted.items():
            if count != before.get(kind, 0):
                # A re-run is routine under load; only a change too old to place is not.
                log = self.get_logger().info if kind == 'loa_replayed' else \
                    self.get_logger().warning
                log(f'/mi/loa {msg.data}: {_ADJUSTED[kind]} ({kind}, {count} so far)')
        held = msg.data == LOA.AUTONOMY
        if held != self._held:
            self._held = held
            also = ' and the operator\'s own commands' \
                if self.estimator.params.command_beta > 0 else ''
            self.get_logger().info(f'autonomy drives: belief held (clicks{also} still count)'
                                   if held else f'LOA {msg.data}: the operator\'s motion is '
                                   'evidence again')

    def _on_command(self, msg, info):
        # Like /mi/loa, a Twist has no header: its send time orders it among the poses.
        now = self.get_clock().now().nanoseconds * 1e-9
        self.estimator.command(msg.linear.x, msg.angular.z, now, sent_time(info))

    def _click(self, x, y, header, what):
        frame_ok = header.frame_id == self.params['map_frame']
        before = dict(self.estimator.adjusted)
        stamp = from_stamp(header.stamp)
        chosen, reason = self.estimator.click(x, y, stamp, frame_ok)
        self._publish_latest()
        if chosen is not None:
            self.get_logger().info(f'{what} at ({x:.2f}, {y:.2f}) selects goal '
                                   f'{self.estimator.goals.names[chosen]}')
            for kind, count in self.estimator.adjusted.items():
                if count != before.get(kind, 0):
                    self.get_logger().warning(
                        f'{what} stamped {stamp:.3f} s with the poses at '
                        f'{self.estimator.now:.3f} s: {_ADJUSTED[kind]} ({kind}, {count} so '
                        'far)')
        else:
            self.get_logger().warning(
                f'{what} at ({x:.2f}, {y:.2f}) in frame {header.frame_id!r} rejected: {reason} '
                f'({self.estimator.rejected[reason]} so far)')

    def _on_click(self, msg):
        self._click(msg.point.x, msg.point.y, msg.header, 'click')

    def _on_goal_pose(self, msg):
        self._click(msg.pose.position.x, msg.pose.position.y, msg.header, 'goal_pose')

    def _on_set_goals(self, raw):
        try:
            msg, count = read_poses(raw, PoseArray, self.params['max_goals'])
        except ValueError as exc:
            self._reject('goal_set_invalid', f'ignored a goal set on intent/set_goals: {exc}')
            return
        if msg is None:
            self._reject('goal_set_too_large', f'ignored a goal set of {count} goals on '
                         f"intent/set_goals (max_goals {self.params['max_goals']})")
            return
        if not self._frame_ok(msg.header.frame_id, 'goal_set'):
            return
        try:
            goals = GoalSet.from_points([(p.position.x, p.position.y) for p in msg.poses])
        except GoalSetError as exc:
            self._reject('goal_set_invalid', f'ignored a goal set on intent/set_goals: {exc}')
            return
        self._set_goals(goals, 'intent/set_goals')

    def _on_set_parameters(self, changes):
        for change in changes:
            if change.name != 'goals_file':
                continue
            try:
                goals = load_goals(resolve_config_path(change.value))
            except (GoalSetError, ValueError) as exc:
                return SetParametersResult(successful=False, reason=str(exc))
            self._set_goals(goals, change.value)
        return SetParametersResult(successful=True)

    # ----- goals and distance fields ------------------------------------------------------

    def _set_goals(self, goals, source):
        self.estimator.set_goals(goals)
        self._published_estimate = None
        self.get_logger().info(f'{len(goals)} goals from {source}: '
                               f'{", ".join(goals.names[:10])}'
                               + (' ...' if len(goals) > 10 else '') + '; belief reset')
        if self.params['path_model'] == 'euclidean' or self._grid is not None:
            self._build()
        else:
            self.get_logger().info('waiting for /map to build the distance fields')

    def _build(self):
        goals = self.estimator.goals
        if goals is None:
            return
        self._generation += 1
        generation, started = self._generation, time.monotonic()
        future = self._builder.submit(build_paths, goals.xy, self._grid,
                                      self.params['path_model'], self._field_cfg,
                                      self._l_norm_auto, self.estimator.params.l_norm)
        future.add_done_callback(
            lambda f: self._built.append((generation, goals, f, time.monotonic() - started)))

    def _take_built(self):
        while self._built:
            generation, goals, future, seconds = self._built.popleft()
            if generation != self._generation:
                continue
            try:
                paths = future.result()
            except Exception as exc:  # the worker's error, reported and counted
                self._reject('path_model_failed', f'could not build the path model: {exc}')
                continue
            if not self.estimator.set_paths(paths, goals):
                continue
            self.get_logger().info(f'{self.params["path_model"]} path lengths for {len(goals)} '
                                   f'goals ready in {seconds:.2f} s (L_norm {paths.l_norm:.2f} m)')
            for i in paths.unreachable:
                self.get_logger().warning(f'goal {goals.names[i]} cannot be reached from the '
                                          f'main free space: its path length reads '
                                          f'{self._field_cfg.unreachable_length:g} m')

    # ----- outputs ------------------------------------------------------------------------

    def _publish_latest(self):
        made = self.estimator.take_updates()
        if made:
            # A pose's update made before a click stamped after it is followed at once by
            # the click made again: the belief without the click was never current, and
            # publishing it would make the belief go back and forth at each update.
            self._publish(made[-1])

    def _publish(self, update):
        goals, p = self.estimator.goals, self.params
        stamp = to_stamp(update.t)
        if self._announced_start != self.estimator.started:
            self._announced_start = self.estimator.started
            self._next_markers = -math.inf
            # The goal set, stamped with the time the filter (re)started: replay aligns on it.
            arr = PoseArray()
            arr.header.frame_id = p['map_frame']
            arr.header.stamp = to_stamp(self.estimator.started)
            arr.poses = [Pose() for _ in range(len(goals))]
            for pose, (x, y) in zip(arr.poses, goals.xy):
                pose.position.x, pose.position.y, pose.orientation.w = float(x), float(y), 1.0
            self.pub_goals.publish(arr)
            self.pub_names.publish(String(data='\n'.join(goals.names)))
        belief = Float32MultiArray()
        belief.layout.dim = [MultiArrayDimension(label='goals', size=len(goals),
                                                 stride=len(goals))]
        belief.data = typed_array(update.belief, 'f')
        self.pub_belief.publish(belief)
        self.updates += 1
        if update.estimate != self._published_estimate:
            self._published_estimate = update.estimate
            self.pub_goal.publish(Int32(data=update.estimate))
            goal = PoseStamped()
            goal.header.frame_id, goal.header.stamp = p['map_frame'], stamp
            gx, gy = goals.xy[update.estimate]
            goal.pose.position.x, goal.pose.position.y = float(gx), float(gy)
            goal.pose.orientation = yaw_to_quaternion(0.0)
            self.pub_goal_pose.publish(goal)
            self.get_logger().info(f't={update.t:.2f} s: estimate {goals.names[update.estimate]}'
                                   f' (p={update.belief[update.estimate]:.2f})')
        # Paced on the poses' time: a click stamped ahead of it would hold the markers back.
        now = min(update.t, self.estimator.now)
        if p['marker_rate'] > 0 and now >= self._next_markers:
            self._next_markers = now + 1.0 / p['marker_rate']
            self.pub_markers.publish(self._markers(update, stamp))

    def _markers(self, update, stamp):
        """Goals as spheres sized and coloured by belief, with name and probability."""
        goals = self.estimator.goals
        if self._marker_cache is None or self._marker_cache[0] is not goals:
            out = MarkerArray()
            for i, (x, y) in enumerate(goals.xy):
                for ns, kind in (('goals', Marker.SPHERE), ('labels', Marker.TEXT_VIEW_FACING)):
                    m = Marker(ns=ns, id=i, type=kind, action=Marker.ADD)
                    m.header.frame_id = self.params['map_frame']
                    m.pose.position.x, m.pose.position.y = float(x), float(y)
                    m.pose.position.z = 1.2 if kind == Marker.TEXT_VIEW_FACING else 0.0
                    m.pose.orientation.w = 1.0
                    m.scale.z = 0.35
                    m.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
                    out.markers.append(m)
            self._marker_cache = (goals, out)
        out = self._marker_cache[1]
        for i, prob in enumerate(update.belief.tolist()):
            sphere, label = out.markers[2 * i], out.markers[2 * i + 1]
            sphere.header.stamp = label.header.stamp = stamp
            sphere.scale.x = sphere.scale.y = sphere.scale.z = 0.3 + 1.2 * prob
            sphere.color = _colour(prob)
            label.text = f'{goals.names[i]} {prob:.2f}'
        return out

    def _status(self):
        est = self.estimator
        estimate = est.last_update.estimate if est.last_update else -1
        name = est.goals.names[estimate] if estimate >= 0 else 'none'
        self.get_logger().info(f'{self.updates} updates, estimate {name}, rejected '
                               f'{dict(sorted(est.rejected.items()))}, adjusted '
                               f'{dict(sorted(est.adjusted.items()))}')

    def destroy_node(self):
        self._builder.shutdown(wait=False, cancel_futures=True)
        return super().destroy_node()


def main(args=None):
    return run_node(IntentFilterNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
