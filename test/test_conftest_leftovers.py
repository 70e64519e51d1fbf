"""A test module that leaves a node process running fails, names it, and it is stopped."""
import os
import shutil
import subprocess
import sys

import pytest

from ros_harness import alive, NodeProcess

HERE = os.path.dirname(os.path.abspath(__file__))

# The node is stopped once it is up: a SIGINT during its imports would be lost when the
# test run inherited SIGINT ignored (as a background job of a non-interactive shell does),
# and the mixer would then run on.
INNER = '''
from ros_harness import NodeProcess


def test_starts_the_mixer():
    node = NodeProcess('mi_control', 'control_mixer')
    with open({pid_file!r}, 'w') as handle:
        handle.write(str(node.proc.pid))
    node.wait_output('at start', 30.0)
    {stop}
'''


def run_inner(tmp_path, stop):
    """Run a one-test module with the workspace conftest; its result and the node's pid."""
    shutil.copy(os.path.join(HERE, 'conftest.py'), tmp_path / 'conftest.py')
    pid_file = tmp_path / 'pid'
    (tmp_path / 'test_inner.py').write_text(
        INNER.format(pid_file=str(pid_file), stop='node.stop()' if stop else 'pass'))
    env = {**os.environ, 'PYTHONPATH': HERE + os.pathsep + os.environ.get('PYTHONPATH', '')}
    run = subprocess.run([sys.executable, '-m', 'pytest', '-p', 'no:cacheprovider', '-q',
                          str(tmp_path / 'test_inner.py')], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=120)
    return run, int(pid_file.read_text())


def test_a_node_left_running_fails_the_module_and_is_stopped(tmp_path):
    run, pid = run_inner(tmp_path, stop=False)
    assert run.returncode != 0, run.stdout
    assert 'test_inner left node processes running (now stopped): control_mixer' in run.stdout
    assert not alive(pid)


def test_a_node_its_test_stopped_passes(tmp_path):
    run, pid = run_inner(tmp_path, stop=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert 'left node processes running' not in run.stdout
    assert not alive(pid)


def test_a_node_that_does_not_stop_is_killed_and_its_stacks_are_in_the_failure():
    node = NodeProcess('mi_control', 'control_mixer')
    node.wait_output('at start', 30.0)
    # A zero timeout: the mixer cannot have stopped yet, as a hung one would not.
    with pytest.raises(AssertionError, match='did not stop') as failure:
        node.stop(timeout=0.0)
    # faulthandler's dump: "Thread 0x..." or "Current thread 0x...", then the frames.
    assert 'thread 0x' in str(failure.value).lower() and 'in run_node' in str(failure.value)
    assert not alive(node.proc.pid)
