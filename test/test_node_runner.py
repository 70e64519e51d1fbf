"""run_node's signal handling, in a process of its own: a SIGINT or SIGTERM that arrives
while a callback runs lets the callback finish, then the node shuts down with code 0; a
teardown that hangs ends after TEARDOWN_TIMEOUT, saying so (and one that holds the GIL
after TEARDOWN_BACKSTOP more, with every thread's stack); a node stuck in a callback is
killed by the scripts' stop_pids, its log showing where it was stuck; one whose shutdown work
fails exits with code 1, and stop_pids names it."""
import os
import subprocess
import sys
import textwrap
import time

from teleop_common.node_runner import TEARDOWN_BACKSTOP, TEARDOWN_TIMEOUT

from ros_harness import WORKSPACE

NODE = textwrap.dedent('''
    import ctypes, os, signal, sys, time
    from rclpy.node import Node
    from teleop_common.node_runner import run_node

    class Busy(Node):
        def __init__(self):
            super().__init__('busy')
            if {bad_start}:
                raise ValueError('bad parameter at start')
            self.steps = 0
            self.create_timer(0.01, self.tick)

        def tick(self):
            if self.steps == 3:
                os.kill(os.getpid(), signal.{sig})
            # Work after the signal: a handler that raised would cut this step short.
            self.steps += sum(1 for _ in range(100000)) // 100000

        def on_shutdown(self):
            print('shutdown after', self.steps, 'steps', flush=True)

        def destroy_node(self):
            if {hang} == 'gil':
                # As a middleware call that blocks in C and keeps the GIL.
                ctypes.PyDLL(None).sleep(120)
            elif {hang}:
                time.sleep(120)     # as a middleware that never returns
            super().destroy_node()

    sys.exit(run_node(Busy, 'busy'))
''')


def run(sig='SIGINT', bad_start=False, hang=False):
    proc = subprocess.run(
        [sys.executable, '-c', NODE.format(sig=sig, bad_start=bad_start, hang=hang)],
        capture_output=True, text=True, timeout=60)
    return proc.returncode, proc.stdout + proc.stderr


def test_signal_during_a_callback_ends_cleanly():
    for sig in ('SIGINT', 'SIGTERM'):
        code, out = run(sig)
        assert code == 0, out
        assert 'shutdown after 4 steps' in out, out
        assert 'Traceback' not in out, out


def test_a_start_up_error_gives_code_1_and_names_it():
    code, out = run(bad_start=True)
    assert code == 1, out
    assert 'bad parameter at start' in out
    assert 'shutdown after' not in out


def test_a_teardown_that_hangs_ends_the_process_and_names_the_step():
    started = time.monotonic()
    code, out = run(hang=True)
    took = time.monotonic() - started
    # The node's own shutdown ran; the process did not wait out the 120 s sleep.
    assert code == 0, out
    assert 'shutdown after 4 steps' in out, out
    assert 'destroying the node did not finish within' in out, out
    assert TEARDOWN_TIMEOUT <= took < 60, took
    # Without a hang the watchdog says nothing.
    code, out = run()
    assert code == 0 and 'did not finish' not in out, out


def test_a_teardown_that_hangs_holding_the_gil_ends_the_process_showing_where():
    started = time.monotonic()
    code, out = run(hang="'gil'")
    took = time.monotonic() - started
    # The watchdog thread cannot run; faulthandler's C thread writes the stacks and exits.
    assert code == 1, out
    assert 'shutdown after 4 steps' in out, out
    assert 'in destroy_node' in out and 'in run_node' in out, out
    assert TEARDOWN_TIMEOUT + TEARDOWN_BACKSTOP <= took < 60, took


STUCK = textwrap.dedent('''
    import sys, time
    from rclpy.node import Node
    from teleop_common.node_runner import run_node

    class Stuck(Node):
        def __init__(self):
            super().__init__('stuck')
            self.create_timer(0.01, self.wait_forever)

        def wait_forever(self):
            print('in the callback', flush=True)
            while {stuck}:
                time.sleep(0.1)     # as a call that never returns

        def on_shutdown(self):
            if {fails}:
                raise OSError('the bag could not be closed')

    sys.exit(run_node(Stuck, 'stuck'))
''')


def stop_with_the_scripts(tmp_path, stuck, fails=False):
    """Start the node as the scripts do, stop it with graph.sh's stop_pids (1 s allowed);
    returns (what the script said, the node's log)."""
    log = tmp_path / 'stuck.log'
    script = f'''
        root={WORKSPACE} log_dir={tmp_path} quiet=1 stop_wait=1
        source {WORKSPACE}/scripts/lib/graph.sh
        {sys.executable} -c "$1" > {log} 2>&1 &
        pids+=($!) names+=(stuck)
        until grep -q 'in the callback' {log}; do sleep 0.1; done
        stop_pids "${{pids[@]}}"
    '''
    run = subprocess.run(['bash', '-c', script, 'stop', STUCK.format(stuck=stuck, fails=fails)],
                         capture_output=True, text=True, timeout=60, env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    return run.stderr, log.read_text()


def test_a_node_that_does_not_stop_is_killed_and_its_log_shows_where_it_was(tmp_path):
    said, log = stop_with_the_scripts(tmp_path, True)
    assert 'stuck did not stop within 1 s, killing it' in said
    assert f'the end of {tmp_path}/stuck.log' in said
    assert 'most recent call first' in log and 'in wait_forever' in log, log
    # A node that stops is not killed, and writes no stacks.
    said, log = stop_with_the_scripts(tmp_path, False)
    assert said == '' and 'most recent call first' not in log, (said, log)


def test_a_node_whose_shutdown_fails_is_named_with_its_log(tmp_path):
    said, log = stop_with_the_scripts(tmp_path, False, fails=True)
    assert f'stuck exited with code 1 as it stopped; see {tmp_path}/stuck.log' in said, said
    assert 'shutdown failed' in log and 'the bag could not be closed' in log, log
    assert 'did not finish' not in log, log
