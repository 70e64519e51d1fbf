"""ROS 2 node ``mi_controller``: robot-initiated LOA switches from the goal-directed motion
error (threshold, fuzzy, or intent-aware fuzzy controller).

Samples at ``rate`` (5 Hz) while a navigation task is active: the expert has a path, the
robot is not at its end, and the task has begun (the robot has moved, or autonomy holds
control): an operator who has not started yet is not judged. Publishes /mi/error,
/mi/error_ema, /mi/decision and, to switch, true on /mi/loa_change. The hold-off after a
switch is a deadline checked at each sample, never a sleep.
"""
import math
import sys

from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry, Path
from rclpy.node import Node
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.ros_convert import now_seconds
from teleop_common.ros_params import declare_parameters
from std_msgs.msg import Bool, Float32MultiArray, Float64, Int8, Int32
from teleop_common.contract import LOA, topic_qos

from .mi_core import build_controller, CONTROLLERS, TaskClassifier, TaskStatus

NODE_NAME = 'mi_controller'
BEGUN_SPEED = 0.05    # m/s: the robot moving this fast means the task has begun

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
    Param('exploring_hold', float, 'The operator counts as exploring for this long after '
          'the inferred goal changes (s).', 0.0, 600.0),
    Param('flat_belief', float, 'The operator counts as exploring while the largest belief '
          'is below this.', 0.0, 1.0),
    Param('goal_tolerance', float, 'The task is over within this distance of the path\'s '
          'end (m).', 0.05, 10.0),
    Param('input_timeout', float, 'Inputs older than this (s) are not used.', 0.05, 10.0),
)


class MIControllerNode(Node):
    """Decides when the robot takes or gives back control."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self.mi = build_controller(p['controller'], p['rule_base'], p['alpha'],
                                   p['init_samples'], p['threshold'], p['holdoff'])
        self.tasks = TaskClassifier(p['exploring_hold'], p['flat_belief'])
        self.loa = None
        self.status = TaskStatus.IDLE
        self._expert = self._odom = self._pose = None
        self._goal = None
        self._begun = False
        self.pub = {name: self.create_publisher(Float64, f'mi/{name}', topic_qos(f'mi/{name}'))
                    for name in ('error', 'error_ema', 'decision')}
        self.pub_change = self.create_publisher(Bool, 'mi/loa_change', topic_qos('mi/loa_change'))
        for msg_type, topic, callback in (
                (Twist, 'expert/cmd_vel', self._on_expert), (Odometry, 'odom', self._on_odom),
                (PoseStamped, 'pose', self._on_pose), (Path, 'expert/path', self._on_path),
                (Int8, 'mi/loa', self._on_loa), (Int32, 'intent/goal', self._on_goal),
                (Float32MultiArray, 'intent/belief', lambda m: self.tasks.belief(m.data))):
            self.create_subscription(msg_type, topic, callback, topic_qos(topic))
        self.create_timer(1.0 / p['rate'], self._on_sample)
        self.get_logger().info(f"{p['controller']} controller, {p['rate']:g} Hz, hold-off "
                               f"{p['holdoff']:g} s")

    def _on_expert(self, msg):
        self._expert = (now_seconds(self), msg.linear.x)

    def _on_odom(self, msg):
        self._odom = (now_seconds(self), msg.twist.twist.linear.x)
        if abs(msg.twist.twist.linear.x) > BEGUN_SPEED:
            self._begun = True

    def _on_pose(self, msg):
        self._pose = (msg.pose.position.x, msg.pose.position.y)

    def _on_path(self, msg):
        self._goal = (msg.poses[-1].pose.position.x, msg.poses[-1].pose.position.y) \
            if msg.poses else None

    def _on_goal(self, msg):
        self.tasks.estimate(now_seconds(self), msg.data)

    def _on_loa(self, msg):
        try:
            loa = LOA(msg.data)
        except ValueError:
            self.get_logger().warning(f'ignored /mi/loa {msg.data}')
            return
        if self.loa is not None and loa != self.loa:
            self.mi.loa_changed(now_seconds(self))
        self.loa = loa

    def _task_status(self):
        if self.loa == LOA.AUTONOMY:
            self._begun = True
        if self._goal is None or self._pose is None or not self._begun:
            return TaskStatus.IDLE
        distance = math.hypot(self._goal[0] - self._pose[0], self._goal[1] - self._pose[1])
        return TaskStatus.REACHED if distance <= self.params['goal_tolerance'] \
            else TaskStatus.ACTIVE

    def _on_sample(self):
        now = now_seconds(self)
        status = self._task_status()
        if status != self.status:
            self.get_logger().info(f'task {status.value}')
            self.status = status
        timeout = self.params['input_timeout']
        fresh = all(v is not None and now - v[0] <= timeout for v in (self._expert, self._odom))
        if status != TaskStatus.ACTIVE or not fresh or self.loa in (None, LOA.STOP):
            return
        sample = self.mi.sample(now, self._expert[1], self._odom[1], self.loa,
                                self.tasks.task(now))
        self.pub['error'].publish(Float64(data=sample.error))
        if not math.isnan(sample.ema):
            self.pub['error_ema'].publish(Float64(data=sample.ema))
            self.pub['decision'].publish(Float64(data=sample.decision))
        if sample.switch:
            self.pub_change.publish(Bool(data=True))
            self.get_logger().info(f'robot-initiated switch from {self.loa.name} at t={now:.1f}'
                                   f' s (E={sample.ema:.3f}, decision {sample.decision:.2f})')


def main(args=None):
    return run_node(MIControllerNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
