"""ROS 2 node ``task_script``: the scenario's task for a person at the keyboard or console.

Publishes the instruction of the current leg on /operator/task ("Leg 1/2: drive to B";
latched, the console and the keyboard teleop show it) and the goal the operator was told
on /operator/true_goal (latched; ground truth for evaluation only), moving on to the next
leg when the scenario says the leg is over. Steps at ``rate`` on simulated time; exits
with code 0 ``linger`` seconds after the task is complete.
"""
import sys

from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from std_msgs.msg import Int32, String
from teleop_common.contract import topic_qos
from teleop_common.crash_state import CrashState, default_path
from teleop_common.drops import Drops
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param
from teleop_common.ros_convert import now_seconds, usable_pose
from teleop_common.ros_params import declare_parameters
from teleop_common.timeline import jump_notice

from .task_script import resumable, task_scenario, TaskScript

NODE_NAME = 'task_script'

PARAMS = (
    Param('scenario', str, 'Scenario file whose task the operator is given.'),
    Param('seed', int, 'Seed of the random legs (as the simulated operator\'s).', 0,
          2**31 - 1),
    Param('rate', float, 'Checks of the leg\'s end per simulated second.', 1.0, 100.0),
    Param('linger', float, 'Seconds (simulated) it stays after the task is complete, before '
          'it exits.', 0.0, 600.0),
    Param('map_frame', str, 'Frame of /pose.'),
    Param('state_file', str, 'Where it keeps its place in the task while it runs, to resume '
          'it after a kill (empty: a file per ROS domain in the runtime directory).'),
    Param('resume_window', float, 'A state file older than this (wall s) is not resumed; '
          '0: never resume.', 0.0, 86400.0),
)


class TaskScriptNode(Node):
    """Tells the operator the scenario's task, leg by leg, and names the true goal."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        self.params = p
        self.scenario = task_scenario(p['scenario'], 'the task')
        self.script = TaskScript(self.scenario, p['seed'])
        self.finished = False
        self._pose = None
        self._text = None
        self.dropped = Drops(self.get_logger())
        self.state = CrashState(p['state_file'] or default_path(NODE_NAME), p['resume_window'])
        self._resume = resumable(self.state, self.get_logger().warning, self.scenario,
                                 p['seed'])
        self.pub_task = self.create_publisher(String, 'operator/task', topic_qos('operator/task'))
        self.pub_truth = self.create_publisher(Int32, 'operator/true_goal',
                                               topic_qos('operator/true_goal'))
        self.create_subscription(PoseStamped, 'pose', self._on_pose, topic_qos('pose'))
        self.create_timer(1.0 / p['rate'], self._on_step)
        self._publish_text(self.script.instruction())
        legs = ', '.join(self.script.names[g] for g, _, _ in self.script.legs)
        self.get_logger().info(f'task for scenario {self.scenario.name!r}: {legs}')

    def _on_pose(self, msg):
        pose = usable_pose(msg, self.params['map_frame'], self.dropped)
        if pose is None:
            return
        self._pose = pose

    def _publish_text(self, text):
        if text != self._text:
            self._text = text
            self.pub_task.publish(String(data=text))

    def _on_step(self):
        now = now_seconds(self)
        if self._pose is None or now <= 0.0:
            return
        if self._resume is not None:
            r, self._resume = self._resume, None
            try:
                self.script.resume(int(r['leg']), float(r['started']), r.get('timeline'))
                self.pub_truth.publish(Int32(data=self.script.legs[self.script.leg][0]))
                self.get_logger().warning(f"resuming leg {r['leg'] + 1} of the task")
            except (KeyError, TypeError, ValueError) as exc:
                self.get_logger().warning(f'cannot resume {r}: {exc}; starting afresh')
        jumps = self.script.timeline.jumps
        step = self.script.step(now, self._pose[0], self._pose[1])
        jumped = self.script.timeline.jumps > jumps
        if jumped:
            self.get_logger().warning(jump_notice(now))
        if not step.done:
            # Also written every quarter second: see SimOperatorNode._save_state.
            self.state.keep({'scenario': self.scenario.path, 'seed': self.params['seed'],
                             'leg': step.leg, 'started': self.script.started,
                             'timeline': self.script.timeline.state()},
                            step.changed or jumped)
        else:
            self.state.touch()
        if step.changed and not step.done:
            self.pub_truth.publish(Int32(data=step.goal))
            self.get_logger().info(f'{step.text} at t={now:.1f} s')
        elif step.changed:
            self.get_logger().info(f'task complete at t={now:.1f} s')
        self._publish_text(step.text)
        if step.done and self.script.timeline.now - self.script.done_at >= self.params['linger']:
            self.finished = True

    def on_shutdown(self):
        self.state.clear()


def main(args=None):
    return run_node(TaskScriptNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
