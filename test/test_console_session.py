"""A person's session: run_session.sh --console, driven from the page in a real browser
(Debian's chromium via Playwright), recorded and evaluated like the simulated ones."""
import json
import math
import os
import shutil
import subprocess
import time

from playwright.sync_api import sync_playwright
import pytest
import yaml
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores

from ros_harness import WORKSPACE

CHROMIUM = shutil.which('chromium')
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason='no chromium (scripts/setup.sh '
                                'installs it with apt)')


def short_s1b(tmp_path, legs):
    """The s1b room with a task of ``legs``, written to a scenario file in ``tmp_path``."""
    spec = yaml.safe_load(open(os.path.join(WORKSPACE, 'config', 'scenarios', 's1b.yaml'),
                               encoding='utf-8'))
    spec['task'] = {'legs': legs}
    scenario = tmp_path / 'short.yaml'
    scenario.write_text(yaml.safe_dump(spec))
    return scenario


def test_a_console_session_is_recorded_evaluated_and_ends_with_its_task(tmp_path):
    session = tmp_path / 'human'
    # s1b's task (B for 10 s, then A), ended 3 s after the change; --duration only bounds
    # the test.
    scenario = short_s1b(tmp_path, [{'goal': 'B', 'until': {'time': 10.0}},
                                    {'goal': 'A', 'until': {'time': 3.0}}])
    began = time.monotonic()
    run = subprocess.Popen([os.path.join(WORKSPACE, 'scripts', 'run_session.sh'), '--console',
                            '--port', '0', '--duration', '120', '--scenario', str(scenario),
                            '--mi', 'fuzzy_intent', '--out', str(tmp_path), '--name', 'human'],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    url_file = session / 'console.url'
    try:
        deadline = time.monotonic() + 120
        while not (url_file.exists() and url_file.stat().st_size) and run.poll() is None:
            assert time.monotonic() < deadline, 'the console never logged its address'
            time.sleep(0.2)
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, headless=True)
            page = browser.new_page(viewport={'width': 1400, 'height': 850})
            page.goto(url_file.read_text().strip())
            page.wait_for_function('window.consoleView.ready()', timeout=60000)
            # The person is told the task: the first leg of s1b is B.
            page.wait_for_function("document.getElementById('task').innerText === "
                                   "'Task: Leg 1/2: drive to B'", timeout=30000)
            page.screenshot(path=str(tmp_path / 'console-task.png'))
            page.keyboard.down('w')
            time.sleep(3.0)
            page.keyboard.up('w')
            goal_b = page.evaluate('window.consoleStats.lastState.goals[1]')
            x, y = page.evaluate(f'window.consoleView.clientOf({goal_b[0]}, {goal_b[1]})')
            page.mouse.click(x, y)
            time.sleep(1.0)
            browser.close()
        output, _ = run.communicate(timeout=180)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 0, output[-3000:]
    assert 'console operator: open http://127.0.0.1:' in output
    assert 'the session ends when the task is complete' in output
    assert 'task complete at t=13.' in output
    assert time.monotonic() - began < 120
    with Reader(session) as reader:
        typestore = get_typestore(Stores.ROS2_JAZZY)
        commands, clicks, truth, told = [], [], [], []
        for connection, _, raw in reader.messages():
            if connection.topic == '/operator/true_goal':
                truth.append(typestore.deserialize_cdr(raw, connection.msgtype).data)
            elif connection.topic == '/operator/task':
                told.append(typestore.deserialize_cdr(raw, connection.msgtype).data)
            elif connection.topic == '/teleop/cmd_vel':
                commands.append(typestore.deserialize_cdr(raw, connection.msgtype))
            elif connection.topic == '/clicked_point':
                clicks.append(typestore.deserialize_cdr(raw, connection.msgtype))
    forward = [c for c in commands if c.linear.x > 0]
    assert len(forward) >= 45, f'{len(forward)} forward commands in 3 s of holding W'
    assert commands[-1].linear.x == 0.0
    assert len(clicks) == 1
    assert math.hypot(clicks[0].point.x - goal_b[0], clicks[0].point.y - goal_b[1]) <= 0.2
    with open(session / 'evaluation.json', encoding='utf-8') as handle:
        evaluation = json.load(handle)
    assert evaluation['session']['profile'] == 'human'
    # B for 10 s, then A: both legs are scored.
    assert truth == [1, 0]
    assert [text for i, text in enumerate(told) if text not in told[:i]][-3:] == [
        'Leg 1/2: drive to B', 'Leg 2/2: drive to A',
        'Task complete (2 legs): stop the robot']
    live = evaluation['intent']['live']
    assert live['accuracy'] is not None and len(live['segments']) == 2


def test_a_free_console_session_has_no_task_and_runs_its_whole_duration(tmp_path):
    scenario = short_s1b(tmp_path, [{'goal': 'C', 'until': {'time': 3.0}}])
    began = time.monotonic()
    run = subprocess.run([os.path.join(WORKSPACE, 'scripts', 'run_session.sh'), '--console',
                          '--port', '0', '--duration', '8', '--scenario', str(scenario),
                          '--mi', 'off', '--camera', 'off', '--out', str(tmp_path),
                          '--name', 'free', '--free'],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         timeout=240)
    assert run.returncode == 0, run.stdout[-3000:]
    # The scenario's task would end 3 s in.
    assert 'task_script' not in run.stdout
    assert 'task complete' not in run.stdout
    assert time.monotonic() - began >= 8
    with open(tmp_path / 'free' / 'evaluation.json', encoding='utf-8') as handle:
        unscored = json.load(handle)
    assert unscored['intent']['live']['accuracy'] is None
