"""ROS 2 node ``control_mixer``: forwards the command of the source that holds control.

Reacts on arrival (a teleop command is forwarded within its own callback, no timer in
between); a timer only enforces the deadman. /mi/loa is latched so that a restarted node
elsewhere recovers the LOA, and a zero command goes out on every change and at shutdown.

Restarted after a kill (its ``state_file`` left behind), it resumes the LOA it held, but
never autonomy: killed in autonomy it comes back in teleoperation (README, Faults).
"""
import sys

from geometry_msgs.msg import Twist
from rclpy.duration import Duration
from rclpy.node import Node
from teleop_common.crash_state import CrashState, default_path
from teleop_common.drops import Throttle
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.ros_convert import now_seconds
from teleop_common.ros_params import declare_parameters
from std_msgs.msg import Bool, Int8
from teleop_common.contract import LOA, topic_qos

from .mixer import ControlMixer, Source

NODE_NAME = 'control_mixer'

PARAMS = (
    Param('initial_loa', int, 'LOA at start: 0 stop, 1 teleoperation, 2 autonomy.', 0, 2),
    Param('source_timeout', float, 'Seconds of silence from the active source before the '
          'output is zero (deadman).', 0.05, 10.0),
    Param('max_linear', float, 'Commands faster than this (m/s) are dropped.', 0.01, 10.0),
    Param('max_angular', float, 'Commands turning faster than this (rad/s) are dropped.',
          0.01, 20.0),
    Param('deadman_rate', float, 'Deadman checks per second.', 1.0, 200.0),
    Param('state_file', str, 'Where it keeps the LOA while it runs, to resume it after a '
          'kill (empty: a file per ROS domain in the runtime directory).'),
    Param('resume_window', float, 'A state file older than this (wall s) is not resumed; '
          '0: never resume.', 0.0, 86400.0),
)


def _twist(linear, angular):
    msg = Twist()
    msg.linear.x, msg.angular.z = linear, angular
    return msg


class ControlMixerNode(Node):
    """LOA 0: zero; LOA 1: /teleop/cmd_vel; LOA 2: /nav/cmd_vel; out on /cmd_vel."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        timeout = p['source_timeout']
        self.state = CrashState(p['state_file'] or default_path(NODE_NAME), p['resume_window'])
        start, why = self._start_loa(LOA(p['initial_loa']))
        self.mixer = ControlMixer((Source('teleop', LOA.TELEOP, timeout),
                                   Source('nav', LOA.AUTONOMY, timeout)),
                                  start, p['max_linear'], p['max_angular'])
        self._drops_seen = {}
        self._throttle = Throttle(self.get_logger())
        self.state.save({'loa': int(start)})
        self.pub_cmd = self.create_publisher(Twist, 'cmd_vel', topic_qos('cmd_vel'))
        self.pub_loa = self.create_publisher(Int8, 'mi/loa', topic_qos('mi/loa'))
        for source in ('teleop', 'nav'):
            self.create_subscription(Twist, f'{source}/cmd_vel',
                                     lambda m, s=source: self._on_command(s, m),
                                     topic_qos(f'{source}/cmd_vel'))
        self.create_subscription(Int8, 'mi/loa_request', self._on_request,
                                 topic_qos('mi/loa_request'))
        self.create_subscription(Bool, 'mi/loa_change', self._on_change,
                                 topic_qos('mi/loa_change'))
        self.create_timer(1.0 / p['deadman_rate'], self._on_tick)
        self.pub_loa.publish(Int8(data=int(self.mixer.loa)))
        self.get_logger().info(f'LOA {self.mixer.loa.name} at start{why}')

    def _start_loa(self, initial):
        """The LOA to start at (a killed mixer's, never autonomy), and why if not initial."""
        state = self.state.resume(self.get_logger().warning) or {}
        if state.get('loa') not in tuple(LOA):
            return initial, ''
        held = LOA(state['loa'])
        return (LOA.TELEOP if held == LOA.AUTONOMY else held,
                f' (resumed after a restart; it held {held.name})')

    def _send(self, command):
        if command is not None:
            self.pub_cmd.publish(_twist(*command))

    def _on_command(self, source, msg):
        self._send(self.mixer.command(source, msg.linear.x, msg.angular.z, now_seconds(self)))
        self._throttle.new(self.mixer.dropped, self._drops_seen,
                           f'dropped a {source} command (linear.x={msg.linear.x}, angular.z='
                           f'{msg.angular.z}): non-finite or beyond the limits; dropped so far: '
                           f'{dict(self.mixer.dropped)}')

    def _changed(self, zero, who):
        if zero is None:
            return
        self._send(zero)
        self.state.save({'loa': int(self.mixer.loa)})
        self.pub_loa.publish(Int8(data=int(self.mixer.loa)))
        self.get_logger().info(f'LOA {self.mixer.loa.name} ({who})')

    def _on_request(self, msg):
        try:
            loa = LOA(msg.data)
        except ValueError:
            self.mixer.dropped['loa_request_invalid'] += 1
            self.get_logger().warning(f'ignored LOA request {msg.data}: expected 0, 1 or 2')
            return
        self._changed(self.mixer.set_loa(loa), 'operator request')

    def _on_change(self, msg):
        if not msg.data:
            return
        before = self.mixer.loa
        zero = self.mixer.toggle()
        if zero is None:
            self.get_logger().info(f'robot-initiated switch ignored at LOA {before.name}')
        self._changed(zero, 'robot-initiated')

    def _on_tick(self):
        self._send(self.mixer.tick(now_seconds(self)))
        self.state.touch()

    def on_shutdown(self):
        self.pub_cmd.publish(_twist(0.0, 0.0))
        # Let the zero reach the robot before the publisher goes away.
        self.pub_cmd.wait_for_all_acked(Duration(seconds=1.0))
        self.state.clear()


def main(args=None):
    return run_node(ControlMixerNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
