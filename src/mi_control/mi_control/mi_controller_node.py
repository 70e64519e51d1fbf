"""ROS 2 node ``mi_controller``: robot-initiated LOA switches from the goal-directed motion
error (threshold, fuzzy, or intent-aware fuzzy controller).

Thin wrapper around :class:`~mi_control.mi_core.MISampler` (the loop the offline
evaluator runs too): converts the inputs; samples fall due at ``rate`` (5 Hz) on the
stamps of /odom and take the other inputs in the order they were sent (their DDS source
timestamps), so that a recorded session replays to the same decisions. Publishes
/mi/error, /mi/error_ema, /mi/decision and, to switch, true on /mi/loa_change. The
hold-off after a switch is a deadline checked at each sample, never a sleep.
"""
import math
import sys

from geometry_msgs.msg import PoseArray, PoseStamped, Twist
from nav_msgs.msg import Odometry, Path
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Bool, Float32MultiArray, Float64, Int8
from teleop_common.cdr import path_frame_end
from teleop_common.contract import topic_qos
from teleop_common.drops import Throttle
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.queued import queued
from teleop_common.ros_convert import from_stamp, now_seconds, sent_time
from teleop_common.ros_params import declare_parameters

from .mi_core import build_controller, CONTROLLERS, MISampler, TaskClassifier

NODE_NAME = 'mi_controller'
# /odom queue depth: 2 s of the simulator's 50 Hz, so that a busy moment loses none.
ODOM_DEPTH = 100
# Most messages of an input taken at once before an odometry message.
INPUT_DEPTH = 100

PARAMS = (
    Param('controller', str, 'threshold, fuzzy, or fuzzy_intent (adds current_loa and task).',
          choices=CONTROLLERS),
    Param('rule_base', str, 'FLL rule base; empty: config/fuzzy/mi_fuzzy.fll or '
          'mi_fuzzy_intent.fll by controller.'),
    Param('rate', float, 'Samples per second.', 0.5, 100.0),
    Param('alpha', float, 'EMA weight a of the newest error.', 0.001, 1.0),
    Param('init_samples', int, 'Samples averaged to start the EMA; 0: the controller\'s '
          'own (16 fuzzy, 25 threshold).', 0, 1000),
    Param('threshold', float, 'Threshold controller: switch when E exceeds this (m/s).',
          0.0, 0.1),
    Param('holdoff', float, 'Seconds without a robot-initiated switch after any switch.',
          0.0, 600.0),
    Param('task_margin', float, 'The operator counts as navigating when the goal the expert '
          'serves is the inferred goal and its belief leads the next by this.', 0.0, 1.0),
    Param('goal_tolerance', float, 'The task is over within this distance of the path\'s '
          'end (m).', 0.05, 10.0),
    Param('input_timeout', float, 'Inputs older than this (s) are not used.', 0.05, 10.0),
    Param('input_order', str, 'sent: the inputs as of the time each was sent (the DDS '
          'source timestamp, as the offline evaluator reads a bag); arrival: as of when each '
          'arrived (a middleware without source timestamps).', choices=MISampler.ORDERS),
    Param('map_frame', str, 'Frame of /pose, /expert/path and /intent/goals; others are '
          'dropped.'),
    Param('status_period', float, 'Wall seconds between status lines; 0 disables them.',
          0.0, 3600.0),
)


class MIControllerNode(Node):
    """Decides when the robot takes or gives back control."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self._drops_seen = {}
        self._throttle = Throttle(self.get_logger())
        mi = build_controller(p['controller'], p['rule_base'], p['alpha'], p['init_samples'],
                              p['threshold'], p['holdoff'])
        self.sampler = MISampler(mi, TaskClassifier(p['task_margin']), p['goal_tolerance'],
                                 p['input_timeout'], p['rate'], order=p['input_order'])
        self._status = self.sampler.status
        self.pub = {name: self.create_publisher(Float64, f'mi/{name}', topic_qos(f'mi/{name}'))
                    for name in ('error', 'error_ema', 'decision')}
        self.pub_change = self.create_publisher(Bool, 'mi/loa_change', topic_qos('mi/loa_change'))
        # The path raw: its end read from its bytes, as offline (no deserializing 50 000 poses).
        self._inputs = [
            (self.create_subscription(msg_type, topic, callback, topic_qos(topic),
                                      raw=msg_type is Path), callback)
            for msg_type, topic, callback in (
                (Twist, 'expert/cmd_vel', self._on_expert), (PoseStamped, 'pose', self._on_pose),
                (Path, 'expert/path', self._on_path), (Int8, 'mi/loa', self._on_loa),
                (PoseArray, 'intent/goals', self._on_goals),
                (Float32MultiArray, 'intent/belief', self._on_belief))]
        # Every odometry message counts (a sample is the first stamped at or after its due
        # time, as the offline re-run takes it): a deep queue, taken whole at each callback.
        self._odom = self.create_subscription(Odometry, 'odom', self._on_odom_queue,
                                              topic_qos('odom', ODOM_DEPTH))
        if p['status_period'] > 0:
            self.create_timer(p['status_period'], self._report,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"{p['controller']} controller, {p['rate']:g} Hz, hold-off "
                               f"{p['holdoff']:g} s")

    def _framed(self, msg, what):
        """True for a message in the map frame; else it is dropped and counted."""
        if msg.header.frame_id == self.params['map_frame']:
            return True
        self.sampler.dropped[f'{what}_frame'] += 1
        return False

    def _check_drops(self, what):
        self._throttle.new(self.sampler.dropped, self._drops_seen,
                           f'dropped {what} (not finite, another frame, not an LOA, out of '
                           f'order or without a send time): {dict(self.sampler.dropped)}')

    def _on_expert(self, msg, info):
        self.sampler.expert(now_seconds(self), msg.linear.x, sent_time(info))
        self._check_drops('an expert suggestion')

    def _on_pose(self, msg, info):
        if self._framed(msg, 'pose'):
            self.sampler.pose(from_stamp(msg.header.stamp), msg.pose.position.x,
                              msg.pose.position.y)
        self._check_drops('a /pose')

    def _on_path(self, raw, info):
        try:
            frame, end = path_frame_end(raw)
        except ValueError:
            self.sampler.dropped['path_invalid'] += 1
        else:
            if end is None or frame == self.params['map_frame']:
                self.sampler.path_end(now_seconds(self), end, sent_time(info))
            else:
                self.sampler.dropped['path_frame'] += 1
        self._check_drops('an /expert/path')

    def _on_goals(self, msg, info):
        if self._framed(msg, 'goals'):
            self.sampler.goals(now_seconds(self), [(p.position.x, p.position.y)
                                                   for p in msg.poses], sent_time(info))
        self._check_drops('an /intent/goals')

    def _on_belief(self, msg, info):
        self.sampler.belief(now_seconds(self), msg.data, sent_time(info))
        self._check_drops('an /intent/belief')

    def _on_loa(self, msg, info):
        self.sampler.set_loa(now_seconds(self), msg.data, sent_time(info))
        self._check_drops(f'/mi/loa {msg.data}')

    def _on_odom_queue(self, msg, info):
        # Before each odometry message, every input that has arrived is taken (the executor
        # would hand it over later): the sample then has what was sent before the odometry,
        # as the offline re-run, which takes a bag in send order, has it.
        self._take_inputs()
        self._on_odom(msg, info)
        for msg, info in queued(self._odom, ODOM_DEPTH):
            self._take_inputs()
            self._on_odom(msg, info)

    def _take_inputs(self):
        for subscription, callback in self._inputs:
            for msg, info in queued(subscription, INPUT_DEPTH):
                callback(msg, info)

    def _on_odom(self, msg, info):
        now = from_stamp(msg.header.stamp)
        jumps = self.sampler.clock_jumps
        sample = self.sampler.odom(now, msg.twist.twist.linear.x, sent_time(info))
        self._check_drops('an /odom')
        if self.sampler.clock_jumps > jumps:
            self.get_logger().warning(f'/odom stamped {now:.2f} s, before the last: the clock '
                                      'went back; sampling restarts on the new timeline')
        if self.sampler.status != self._status:
            self._status = self.sampler.status
            self.get_logger().info(f'task {self._status.value}')
        if sample is None:
            return
        self.pub['error'].publish(Float64(data=sample.error))
        if not math.isnan(sample.ema):
            self.pub['error_ema'].publish(Float64(data=sample.ema))
            self.pub['decision'].publish(Float64(data=sample.decision))
        if sample.switch:
            self.pub_change.publish(Bool(data=True))
            self.get_logger().info(f'robot-initiated switch from {self.sampler.loa.name} at '
                                   f't={now:.1f} s (E={sample.ema:.3f}, decision '
                                   f'{sample.decision:.2f})')

    def _report(self):
        dropped = dict(self.sampler.dropped)
        if dropped:
            self.get_logger().warning(f'inputs dropped (not finite or not an LOA): {dropped}')
        if self.sampler.late:
            self.get_logger().info(f'inputs that arrived after a sample sent later had been '
                                   f'taken (an offline re-run may differ there): '
                                   f'{dict(self.sampler.late)}')


def main(args=None):
    return run_node(MIControllerNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
