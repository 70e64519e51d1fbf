"""task_script as a process over DDS: a person is told the task leg by leg on
/operator/task, the true goal follows on /operator/true_goal, a pose it cannot use moves
nothing on, and a killed script resumes its leg."""
import math
import signal
import threading
import time

from geometry_msgs.msg import PoseStamped
from std_msgs.msg import Int32, String

from ros_harness import LATCHED, NodeProcess, Probe, SENSOR

# config/scenarios/s3b.yaml: A (-6.5, 3.5), B (0, 4.5), C (6.5, 3.5), every leg clicked.
AT = {'start': (0.0, -4.0), 'A': (-6.5, 3.5), 'B': (0.0, 4.5), 'C': (6.5, 3.5)}


def start(state_file, resume_window=0.0):
    return NodeProcess('teleop_operator', 'task_script', {
        'scenario': 'config/scenarios/s3b.yaml', 'seed': 3, 'rate': 20.0, 'linger': 0.5,
        'state_file': str(state_file), 'resume_window': resume_window})


class Robot:
    """Publishes the robot's pose at 20 Hz, where and in which frame the test says."""

    def __init__(self, probe):
        self.pub = probe.publisher('/pose', PoseStamped, SENSOR)
        self.where, self.frame = AT['start'], 'map'
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        while not self._stop.is_set():
            msg = PoseStamped()
            msg.header.frame_id = self.frame
            msg.pose.position.x, msg.pose.position.y = self.where
            msg.pose.orientation.w = 1.0
            self.pub.publish(msg)
            time.sleep(0.05)

    def stop(self):
        self._stop.set()
        self._thread.join(timeout=2.0)


def texts(collector):
    return [m.data for m in collector.messages]


def test_the_task_is_told_leg_by_leg_and_the_true_goal_follows_it(tmp_path):
    node = start(tmp_path / 'task.json')
    probe = Probe('task_probe')
    robot = None
    try:
        task = probe.subscribe('/operator/task', String, LATCHED)
        truth = probe.subscribe('/operator/true_goal', Int32, LATCHED)
        probe.wait_for(lambda: task.messages, 20.0, 'the task before any pose', [node])
        assert not truth.messages
        robot = Robot(probe)
        probe.wait_for(lambda: truth.messages and
                       task.last.data.startswith('Leg 1/3'), 20.0, 'the first leg', [node])
        assert task.last.data == 'Leg 1/3: drive to A (click A first)'
        assert [m.data for m in truth.messages] == [0]
        # At B before A: nothing moves on (the leg ends at its own goal).
        robot.where = AT['B']
        time.sleep(1.0)
        assert [m.data for m in truth.messages] == [0]
        # At A, but in another frame: the script cannot use the pose.
        robot.where, robot.frame = AT['A'], 'odom'
        time.sleep(1.0)
        assert [m.data for m in truth.messages] == [0]
        robot.where, robot.frame = (math.nan, math.nan), 'map'
        time.sleep(0.5)
        assert [m.data for m in truth.messages] == [0] and node.proc.poll() is None
        robot.where = AT['A']
        probe.wait_for(lambda: [m.data for m in truth.messages] == [0, 1], 10.0, 'leg 2',
                       [node])
        probe.wait_for(lambda: task.last.data.startswith('Leg 2/3: drive to B'), 5.0,
                       'leg 2 told', [node])
        robot.where = AT['B']
        probe.wait_for(lambda: [m.data for m in truth.messages] == [0, 1, 2], 10.0, 'leg 3',
                       [node])
        robot.where = AT['C']
        probe.wait_for(lambda: task.last.data.startswith('Task complete'), 10.0,
                       'the task complete', [node])
        assert node.wait(timeout=15.0) == 0, node.output()[-2000:]
        assert [m.data for m in truth.messages] == [0, 1, 2]
        assert texts(task) == ['Waiting for the task to start',
                               'Leg 1/3: drive to A (click A first)',
                               'Leg 2/3: drive to B (click B first)',
                               'Leg 3/3: drive to C (click C first)',
                               'Task complete (3 legs): stop the robot']
        assert "pose in frame 'odom'" in node.output()
        assert not (tmp_path / 'task.json').exists()
    finally:
        if robot is not None:
            robot.stop()
        probe.close()
        node.stop()


def test_a_killed_script_resumes_its_leg_and_a_fresh_one_starts_over(tmp_path):
    state = tmp_path / 'task.json'
    node = start(state, resume_window=30.0)
    probe = Probe('task_resume_probe')
    robot = None
    try:
        robot = Robot(probe)
        truth = probe.subscribe('/operator/true_goal', Int32, LATCHED)
        probe.wait_for(lambda: truth.messages, 20.0, 'the first leg', [node])
        robot.where = AT['A']
        probe.wait_for(lambda: truth.last.data == 1, 10.0, 'leg 2', [node])
        robot.where = AT['start']
        node.stop(signal.SIGKILL)
        assert state.exists()
        node = start(state, resume_window=30.0)
        after = probe.subscribe('/operator/true_goal', Int32, LATCHED)
        task = probe.subscribe('/operator/task', String, LATCHED)
        probe.wait_for(lambda: after.messages and task.messages and
                       task.last.data.startswith('Leg'), 20.0, 'the resumed leg', [node])
        assert [m.data for m in after.messages][-1] == 1
        assert task.last.data.startswith('Leg 2/3: drive to B')
        assert 'resuming leg 2' in node.output()
        # A clean stop leaves nothing to resume: the next start is leg 1 again.
        assert node.stop() == 0
        assert not state.exists()
        node = start(state, resume_window=30.0)
        fresh = probe.subscribe('/operator/task', String, LATCHED)
        probe.wait_for(lambda: fresh.messages and fresh.last.data.startswith('Leg'), 20.0,
                       'a fresh first leg', [node])
        assert fresh.last.data.startswith('Leg 1/3: drive to A')
    finally:
        if robot is not None:
            robot.stop()
        probe.close()
        node.stop()
