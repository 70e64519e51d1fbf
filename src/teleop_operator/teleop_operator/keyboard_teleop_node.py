"""ROS 2 node ``keyboard_teleop``: a human operator at a terminal.

Publishes /teleop/cmd_vel while a drive key is held (key repeat), clicks goals on
/clicked_point (digits; goals from the scenario or /intent/goals), and asks for LOA changes
on /mi/loa_request; prints the task the operator is given (/operator/task) and, once the
task script has said the task is complete and stopped, ends as Q does. Needs a terminal;
stops the robot when it quits.
"""
import os
import select
import sys
import termios
import time
import tty

from geometry_msgs.msg import PointStamped, PoseArray, Twist
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param, require_at_most
from teleop_common.paths import resolve_config_path
from teleop_common.ros_params import declare_parameters
from teleop_common.scenario import load_scenario
from std_msgs.msg import Int8, String
from teleop_common.contract import topic_qos

from .keyboard import HELP, KeyMap, split_keys
from .publishers import operator_publishers
from .task_script import is_complete

NODE_NAME = 'keyboard_teleop'
READY_NOTICE = 3.0   # s (wall) without the robot listening before the person is told why

PARAMS = (
    Param('scenario', str, 'Scenario whose goals the digit keys click (empty: take the '
          'goals from /intent/goals).'),
    Param('linear', float, 'Starting linear speed (m/s).', 0.05, 2.0),
    Param('angular', float, 'Starting turn rate (rad/s).', 0.1, 4.0),
    Param('max_linear', float, 'Fastest linear speed the + key steps up to (m/s); the '
          'control mixer drops commands above its own max_linear.', 0.05, 2.0),
    Param('max_angular', float, 'Fastest turn rate the + key steps up to (rad/s); the '
          'control mixer drops commands above its own max_angular.', 0.1, 4.0),
    Param('rate', float, 'Commands per (wall) second while driving.', 1.0, 100.0),
    Param('key_timeout', float, 'A drive key holds this long (wall s); covers the delay '
          'before key repeat starts.', 0.05, 5.0),
    Param('map_frame', str, 'Frame of the clicks.'),
    Param('listener', str, 'Node whose subscription to /teleop/cmd_vel means the robot '
          'listens (the mixer); empty: any subscriber.'),
    Param('end_with_task', bool, 'End once the task script has said the task is complete '
          'and stopped (false: only Q ends).'),
)


class KeyboardTeleopNode(Node):
    """Reads keys from the terminal; publishes commands, clicks and LOA requests."""

    def __init__(self, context=None, stream=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        require_at_most(p, 'linear', 'max_linear', 'm/s')
        require_at_most(p, 'angular', 'max_angular', 'rad/s')
        self.stream = stream if stream is not None else sys.stdin
        if not self.stream.isatty():
            raise ValueError('keyboard_teleop needs a terminal on its standard input')
        self.keys = KeyMap(p['linear'], p['angular'], p['max_linear'], p['max_angular'])
        self.goals, self.goal_names = [], []
        if p['scenario']:
            scenario = load_scenario(resolve_config_path(p['scenario']))
            self.goals = [(x, y) for _, x, y in scenario.goals]
            self.goal_names = [n for n, _, _ in scenario.goals]
        self.finished = False
        self._task_complete = False
        self._command = (0.0, 0.0)
        self._held_until = 0.0
        self._saved = termios.tcgetattr(self.stream.fileno())
        tty.setcbreak(self.stream.fileno())
        self.pub_cmd, self.pub_click, self.pub_loa = operator_publishers(self)
        if not self.goals:
            self.create_subscription(PoseArray, 'intent/goals', self._on_goals,
                                     topic_qos('intent/goals'))
            self.create_subscription(String, 'intent/goal_names', self._on_names,
                                     topic_qos('intent/goal_names'))
        self.create_subscription(String, 'operator/task', self._on_task,
                                 topic_qos('operator/task'))
        self.create_timer(1.0 / p['rate'], self._on_tick,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._waiting_since = time.monotonic()
        self._ready_timer = self.create_timer(0.1, self._check_ready,
                                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._say(HELP)

    def _say(self, text):
        sys.stdout.write(text.replace('\n', '\r\n') + '\r\n')
        sys.stdout.flush()

    def _listened(self):
        """(True once the listener subscribes and every subscriber seen has matched, what
        is missing otherwise)."""
        seen = self.get_subscriptions_info_by_topic(self.pub_cmd.topic_name)
        wanted = self.params['listener']
        matched = self.pub_cmd.get_subscription_count()
        if wanted and not any(s.node_name == wanted for s in seen):
            return False, f'node {wanted!r} (parameter listener) has not subscribed'
        if not seen or matched < len(seen):
            return False, f'{matched} of {len(seen)} subscribers matched'
        return True, ''

    def _check_ready(self):
        # Keys pressed before the mixer listens, or while simulated time has not started,
        # move nothing: the person is told when driving works. The recorder subscribes
        # too, and often matches first: its subscription alone moves nothing.
        listened, missing = self._listened()
        started = self.get_clock().now().nanoseconds > 0
        if listened and started:
            self._ready_timer.cancel()
            self._say('ready: the robot is listening, drive')
        elif self._waiting_since is not None and \
                time.monotonic() - self._waiting_since >= READY_NOTICE:
            self._waiting_since = None
            self._say('not ready yet, keys move nothing: ' +
                      (f'{self.pub_cmd.topic_name}: {missing}' if not listened
                       else 'simulated time has not started'))

    def _on_task(self, msg):
        self._task_complete = is_complete(msg.data)
        keys = '  '.join(f'{k + 1} {name}' for k, name in enumerate(self.goal_names[:9]))
        self._say(f'TASK: {msg.data}' + (f'   (goal keys: {keys})' if keys else ''))

    def _on_goals(self, msg):
        self.goals = [(p.position.x, p.position.y) for p in msg.poses]

    def _on_names(self, msg):
        self.goal_names = msg.data.split('\n')

    def _read_keys(self):
        fd = self.stream.fileno()
        text = ''
        while select.select([fd], [], [], 0)[0]:
            chunk = os.read(fd, 64)
            if not chunk:
                break
            text += chunk.decode(errors='ignore')
        return split_keys(text)

    def _on_tick(self):
        now = time.monotonic()
        if self._task_complete and self.params['end_with_task'] and \
                self.count_publishers('operator/task') == 0:
            self._say('the task script has stopped after the task: the session ends')
            self.finished = True
            return
        for key in self._read_keys():
            self._handle(self.keys.action(key), now)
        if now > self._held_until:
            self._command = (0.0, 0.0)
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = self._command
        self.pub_cmd.publish(cmd)

    def _handle(self, action, now):
        if action.kind == 'drive':
            self._command = (action.linear, action.angular)
            self._held_until = now + self.params['key_timeout']
        elif action.kind == 'stop':
            self._command, self._held_until = (0.0, 0.0), 0.0
        elif action.kind == 'speed':
            self._say(f'speed {action.linear:.2f} m/s, turn {action.angular:.2f} rad/s')
        elif action.kind == 'click':
            if action.goal >= len(self.goals):
                self._say(f'no goal {action.goal + 1} (there are {len(self.goals)})')
                return
            click = PointStamped()
            click.header.frame_id = self.params['map_frame']
            click.header.stamp = self.get_clock().now().to_msg()
            click.point.x, click.point.y = self.goals[action.goal]
            self.pub_click.publish(click)
            name = self.goal_names[action.goal] if action.goal < len(self.goal_names) else ''
            self._say(f'clicked goal {action.goal + 1} {name}')
        elif action.kind == 'loa':
            self.pub_loa.publish(Int8(data=action.loa))
            self._say(f'requested LOA {action.loa}')
        elif action.kind == 'help':
            self._say(HELP)
        elif action.kind == 'quit':
            self.finished = True

    def on_shutdown(self):
        self.pub_cmd.publish(Twist())

    def destroy_node(self):
        termios.tcsetattr(self.stream.fileno(), termios.TCSADRAIN, self._saved)
        return super().destroy_node()


def main(args=None):
    return run_node(KeyboardTeleopNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
