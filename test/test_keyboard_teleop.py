"""keyboard_teleop in a real terminal (a pty): keys drive, click, request LOA, quit; the
task the operator is given is printed."""
import os
import pty
import select
import subprocess
import time

from geometry_msgs.msg import PointStamped, Twist
from std_msgs.msg import Int8, String

from ros_harness import executable, LATCHED, Probe, RELIABLE, WORKSPACE

SCENARIO = os.path.join(WORKSPACE, 'config', 'scenarios', 's1b.yaml')


def keyboard(slave, listener):
    """keyboard_teleop on the terminal ``slave``, waiting for ``listener`` to subscribe."""
    proc = subprocess.Popen([executable('teleop_operator', 'keyboard_teleop'), '--ros-args',
                             '-p', f'scenario:={SCENARIO}', '-p', f'listener:={listener}'],
                            stdin=slave, stdout=slave, stderr=subprocess.PIPE,
                            start_new_session=True)
    os.close(slave)
    return proc


def read_for(master, seconds):
    """What the terminal printed within ``seconds``."""
    text, deadline = '', time.monotonic() + seconds
    while time.monotonic() < deadline:
        if select.select([master], [], [], 0.1)[0]:
            text += os.read(master, 65536).decode(errors='replace')
    return text


def test_keys_drive_click_request_and_quit():
    probe = Probe()
    cmd = probe.subscribe('/teleop/cmd_vel', Twist, RELIABLE)
    clicks = probe.subscribe('/clicked_point', PointStamped, RELIABLE)
    requests = probe.subscribe('/mi/loa_request', Int8, RELIABLE)
    task = probe.publisher('/operator/task', String, LATCHED)
    task.publish(String(data='Leg 1/2: drive to B'))
    master, slave = pty.openpty()
    proc = keyboard(slave, 'test_probe')
    try:
        probe.wait_for(lambda: len(cmd) > 0, 20, 'idle commands')
        assert cmd.last.linear.x == 0.0
        os.write(master, b'w')
        probe.wait_for(lambda: cmd.last.linear.x == 0.4, 5, 'forward at 0.4 m/s')
        probe.wait_for(lambda: cmd.last.linear.x == 0.0, 5, 'the key to time out')
        os.write(master, b'\x1b[D')                     # left arrow: turn left
        probe.wait_for(lambda: cmd.last.angular.z > 0, 5, 'a left turn')
        os.write(master, b' ')
        probe.wait_for(lambda: cmd.last.angular.z == 0.0, 5, 'space to stop')
        os.write(master, b'2')
        probe.wait_for(lambda: len(clicks) == 1, 5, 'a click on goal 2')
        assert (clicks.last.point.x, clicks.last.point.y) == (0.0, 3.5)    # B in s1b
        os.write(master, b'g')
        probe.wait_for(lambda: len(requests) == 1 and requests.last.data == 2, 5, 'LOA 2')
        os.write(master, b'9')                          # no goal 9: nothing published
        time.sleep(0.3)
        assert len(clicks) == 1
        os.write(master, b'Q')
        assert proc.wait(timeout=10) == 0
        screen = os.read(master, 65536).decode(errors='replace')
        assert 'no goal 9' in screen and 'clicked goal 2 B' in screen
        assert screen.count('ready: the robot is listening') == 1
        assert screen.count('TASK: Leg 1/2: drive to B   (goal keys: 1 A  2 B  3 C)') == 1
    finally:
        if proc.poll() is None:
            proc.kill()
        os.close(master)
        probe.close()


def test_refuses_to_run_without_a_terminal():
    proc = subprocess.run([executable('teleop_operator', 'keyboard_teleop')],
                          stdin=subprocess.PIPE, capture_output=True, text=True, timeout=30)
    assert proc.returncode != 0 and 'needs a terminal' in proc.stdout + proc.stderr


def test_a_starting_speed_above_its_cap_is_refused_at_start():
    def start(*params):
        args = [executable('teleop_operator', 'keyboard_teleop'), '--ros-args']
        for param in params:
            args += ['-p', param]
        return subprocess.run(args, stdin=subprocess.PIPE, capture_output=True, text=True,
                              timeout=30)
    refused = start('linear:=0.8', 'max_linear:=0.6')
    assert refused.returncode == 1
    assert "parameter 'linear': 0.8 m/s is above max_linear (0.6 m/s)" in refused.stderr
    # Within its cap it gets as far as asking for a terminal.
    allowed = start('linear:=0.6', 'max_linear:=0.6')
    assert 'max_linear' not in allowed.stderr and 'needs a terminal' in allowed.stderr


def test_ready_waits_for_the_listener_not_for_any_subscriber():
    recorder = Probe('recorder_like')
    cmd = recorder.subscribe('/teleop/cmd_vel', Twist, RELIABLE)
    master, slave = pty.openpty()
    proc = keyboard(slave, 'mixer_like')
    mixer = None
    try:
        recorder.wait_for(lambda: len(cmd) > 0, 20, 'idle commands at the recorder')
        screen = read_for(master, 2.0)
        assert 'keyboard' in screen.lower() and 'ready: the robot is listening' not in screen
        # Told why after a few seconds.
        deadline = time.monotonic() + 10
        while 'not ready yet' not in screen and time.monotonic() < deadline:
            screen += read_for(master, 0.2)
        assert ("not ready yet, keys move nothing: /teleop/cmd_vel: node 'mixer_like' "
                '(parameter listener) has not subscribed') in screen, screen[-2000:]
        mixer = Probe('mixer_like')
        mixer.subscribe('/teleop/cmd_vel', Twist, RELIABLE)
        deadline = time.monotonic() + 20
        while 'ready: the robot is listening' not in screen and time.monotonic() < deadline:
            screen += read_for(master, 0.2)
        assert 'ready: the robot is listening' in screen, screen[-2000:]
    finally:
        if proc.poll() is None:
            proc.kill()
        os.close(master)
        recorder.close()
        if mixer is not None:
            mixer.close()
