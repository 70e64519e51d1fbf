"""A person's session at the keyboard: run_session.sh --keyboard in a real terminal (a pty),
told the task, driven, clicked, ended with Q (or by the end of its task), then recorded and
scored like the others."""
import contextlib
import json
import os
import pty
import select
import subprocess
import time

from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
import yaml

from ros_harness import WORKSPACE


def read_until(master, text, timeout, screen):
    """Append the terminal's output to ``screen`` until ``text`` shows or ``timeout``."""
    deadline = time.monotonic() + timeout
    while text not in screen[0] and time.monotonic() < deadline:
        if select.select([master], [], [], 0.1)[0]:
            try:
                screen[0] += os.read(master, 65536).decode(errors='replace')
            except OSError:
                break
    return text in screen[0]


@contextlib.contextmanager
def keyboard_session(tmp_path, scenario, name):
    """run_session.sh --keyboard in a pty: yields (the terminal's master side, the process);
    the process is killed if it is still running at the end."""
    master, slave = pty.openpty()
    run = subprocess.Popen([os.path.join(WORKSPACE, 'scripts', 'run_session.sh'), '--keyboard',
                            '--scenario', scenario, '--mi', 'off', '--camera', 'off',
                            '--out', str(tmp_path), '--name', name],
                           stdin=slave, stdout=slave, stderr=slave, start_new_session=True)
    os.close(slave)
    try:
        yield master, run
    finally:
        if run.poll() is None:
            run.kill()
        os.close(master)


def test_a_keyboard_session_is_told_its_task_and_scored(tmp_path):
    screen = ['']
    with keyboard_session(tmp_path, 's3b', 'keys') as (master, run):
        assert read_until(master, 'TASK: Leg 1/3: drive to A (click A first)', 120, screen), \
            screen[0][-3000:]
        assert '(goal keys: 1 A  2 B  3 C)' in screen[0]
        assert read_until(master, 'ready: the robot is listening', 60, screen), \
            screen[0][-3000:]
        for _ in range(10):
            os.write(master, b'w')
            time.sleep(0.2)
        os.write(master, b'1')
        assert read_until(master, 'clicked goal 1 A', 10, screen), screen[0][-3000:]
        os.write(master, b'Q')
        assert read_until(master, 'results:', 120, screen), screen[0][-3000:]
        assert run.wait(timeout=60) == 0
    session = tmp_path / 'keys'
    typestore = get_typestore(Stores.ROS2_JAZZY)
    with Reader(session) as reader:
        truth = [typestore.deserialize_cdr(raw, c.msgtype).data
                 for c, _, raw in reader.messages() if c.topic == '/operator/true_goal']
        forward = {topic: [m for m in (typestore.deserialize_cdr(raw, c.msgtype)
                                       for c, _, raw in reader.messages() if c.topic == topic)
                           if m.linear.x > 0] for topic in ('/teleop/cmd_vel', '/cmd_vel')}
    assert truth == [0]                           # A, the first leg: told, not reached
    counts = {topic: len(commands) for topic, commands in forward.items()}
    assert counts['/cmd_vel'] >= 20, f'forward commands (sent, reached the robot): {counts}'
    with open(session / 'evaluation.json', encoding='utf-8') as handle:
        evaluation = json.load(handle)
    assert evaluation['session']['profile'] == 'human'
    assert evaluation['intent']['live']['accuracy'] is not None
    assert 'intent live      accuracy' in screen[0]


def test_a_keyboard_session_ends_by_itself_when_the_task_is_complete(tmp_path):
    spec = yaml.safe_load(open(os.path.join(WORKSPACE, 'config', 'scenarios', 's1b.yaml'),
                               encoding='utf-8'))
    spec['task'] = {'legs': [{'goal': 'C', 'until': {'time': 3.0}}]}
    scenario = tmp_path / 'short.yaml'
    scenario.write_text(yaml.safe_dump(spec))
    screen = ['']
    with keyboard_session(tmp_path, str(scenario), 'short') as (master, run):
        # No key pressed: the task's one leg ends at 3 s, the script lingers and stops.
        assert read_until(master, 'TASK: Task complete (1 legs)', 120, screen), \
            screen[0][-3000:]
        assert read_until(master, 'the session ends', 60, screen), screen[0][-3000:]
        assert read_until(master, 'results:', 120, screen), screen[0][-3000:]
        assert run.wait(timeout=60) == 0
    assert 'Q (shift+q) ends the session (so does the end of the task)' in screen[0]
    assert (tmp_path / 'short' / 'evaluation.json').exists()
