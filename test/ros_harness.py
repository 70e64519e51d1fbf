"""Helpers for tests over real DDS: a probe node in its own context, node processes."""
import math
import os
import signal
import subprocess
import tempfile
import threading
import time

from ament_index_python.packages import get_package_prefix
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions
from teleop_common import contract

# The contract's profiles: a test subscribes as any node of the graph does.
SENSOR = contract.qos_profile(contract.SENSOR)
RELIABLE = contract.qos_profile(contract.RELIABLE)
LATCHED = contract.qos_profile(contract.LATCHED)
CLOCK = contract.qos_profile(contract.CLOCK, depth=10)
WORKSPACE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def stamp_seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


class Collector:
    """Messages received on one topic, with their arrival times (monotonic seconds)."""

    def __init__(self, cond):
        self._cond = cond
        self.messages = []
        self.arrivals = []

    def __call__(self, msg):
        with self._cond:
            self.messages.append(msg)
            self.arrivals.append(time.monotonic())
            self._cond.notify_all()

    def __len__(self):
        return len(self.messages)

    @property
    def last(self):
        return self.messages[-1] if self.messages else None


class Probe:
    """A test-side node in a fresh context, spun in a background thread."""

    def __init__(self, name='test_probe'):
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=int(os.environ['ROS_DOMAIN_ID']),
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(name, context=self.context)
        self._cond = threading.Condition()
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._stop = threading.Event()
        # Entities are made and destroyed only between two spins: destroying a publisher
        # (its QoS event handlers are in the executor's wait set) while the executor waits
        # kills the spin thread with InvalidHandle, and the probe then hears nothing.
        self._spin_lock = threading.Lock()
        # Threads waiting for that lock: the spin loop lets them in first. A Lock is not
        # fair, and a loop that takes it again at once starves a waiter for a minute.
        self._queued = 0
        self.error = None
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        try:
            while not self._stop.is_set() and self.context.ok():
                with self._spin_lock:
                    self._executor.spin_once(timeout_sec=0.05)
                with self._cond:
                    self._cond.wait_for(lambda: not self._queued)
        except Exception as exc:      # reported to every wait, not lost
            with self._cond:
                self.error = exc
                self._cond.notify_all()
            raise

    def _between_spins(self, change):
        """Run ``change()`` while the executor does not wait; returns its result."""
        with self._cond:
            self._queued += 1
        try:
            with self._spin_lock:
                return change()
        finally:
            with self._cond:
                self._queued -= 1
                self._cond.notify_all()

    def subscribe(self, topic, msg_type, qos=RELIABLE):
        collector = Collector(self._cond)
        self._between_spins(
            lambda: self.node.create_subscription(msg_type, topic, collector, qos))
        return collector

    def publisher(self, topic, msg_type, qos=RELIABLE):
        return self._between_spins(lambda: self.node.create_publisher(msg_type, topic, qos))

    def client(self, srv_type, name):
        return self._between_spins(lambda: self.node.create_client(srv_type, name))

    def destroy_publisher(self, publisher):
        self._between_spins(lambda: self.node.destroy_publisher(publisher))

    def wait_for(self, predicate, timeout, what='condition', logs=()):
        """Block until ``predicate()`` is true; fail the test after ``timeout`` seconds,
        with the end of the output of the node processes in ``logs``."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while not predicate():
                if self.error is not None:
                    raise AssertionError(f'the probe stopped spinning: {self.error!r}')
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    tails = ''.join(f'\n--- {p.name} (exit {p.proc.poll()}):\n'
                                    f'{p.output()[-3000:]}' for p in logs)
                    raise AssertionError(f'timed out after {timeout} s waiting for {what}'
                                         + tails)
                self._cond.wait(min(remaining, 0.1))

    def wait_matched(self, publisher, timeout=10.0):
        self.wait_for(lambda: publisher.get_subscription_count() > 0, timeout,
                      f'a subscriber on {publisher.topic_name}')

    def close(self):
        # The spin thread must be out of its wait before the executor and the node go.
        self._stop.set()
        self._thread.join(timeout=5.0)
        self._executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def executable(package, name):
    return os.path.join(get_package_prefix(package), 'lib', package, name)


def _stat(pid):
    """The fields of /proc/<pid>/stat after the command name (which may hold spaces and
    parentheses): state, parent pid, ...; None once the process is gone."""
    try:
        with open(f'/proc/{pid}/stat', encoding='ascii', errors='replace') as handle:
            return handle.read().rsplit(')', 1)[1].split()
    except OSError:
        return None


def child_pids(pid):
    """The processes whose parent is ``pid``."""
    return [int(entry) for entry in os.listdir('/proc') if entry.isdigit() and
            (_stat(entry) or [None, None])[1] == str(pid)]


def alive(pid):
    """True while ``pid`` is a running (not zombie) process."""
    fields = _stat(pid)
    return fields is not None and fields[0] != 'Z'


def still_alive(pids, timeout):
    """The processes of ``pids`` still alive after waiting up to ``timeout`` s for them
    all to end."""
    deadline = time.monotonic() + timeout
    while any(alive(pid) for pid in pids) and time.monotonic() < deadline:
        time.sleep(0.1)
    return [pid for pid in pids if alive(pid)]


STARTED = []


class NodeProcess:
    """A node started from its installed executable, output captured to files.

    Every one started is kept in ``STARTED``: a node runs in a session of its own, so one
    a test failed to stop (a fixture that raised after starting it) would outlive the run;
    ``stop_left_running`` stops those.
    """

    def __init__(self, package, name, params=None, extra_args=(), env=None):
        args = [executable(package, name), '--ros-args']
        for key, value in (params or {}).items():
            if isinstance(value, bool):
                value = 'true' if value else 'false'
            args += ['-p', f'{key}:={value}']
        args += list(extra_args)
        self._out = tempfile.NamedTemporaryFile('w+', prefix=name + '-', suffix='.log')
        self.proc = subprocess.Popen(args, cwd=WORKSPACE, stdout=self._out,
                                     stderr=subprocess.STDOUT, env={**os.environ, **(env or {})},
                                     start_new_session=True)
        self.name = name
        STARTED.append(self)

    def output(self):
        self._out.flush()
        with open(self._out.name, encoding='utf-8', errors='replace') as handle:
            return handle.read()

    def wait(self, timeout):
        return self.proc.wait(timeout=timeout)

    def wait_output(self, text, timeout):
        """Wait until ``text`` is in the node's output; fail if it exits or time runs out."""
        deadline = time.monotonic() + timeout
        while text not in self.output():
            assert self.proc.poll() is None, self.output()
            assert time.monotonic() < deadline, f'no {text!r} in:\n{self.output()}'
            time.sleep(0.05)

    def stop(self, sig=signal.SIGINT, timeout=15.0):
        """Signal the process, wait for it, kill it if it hangs; return its exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                # Every node dumps its threads' stacks on SIGUSR1: where it hung, in the log.
                self.proc.send_signal(signal.SIGUSR1)
                time.sleep(1.0)
                try:
                    os.killpg(self.proc.pid, signal.SIGKILL)
                except ProcessLookupError:
                    pass
                self.proc.wait(timeout=5.0)
                raise AssertionError(f'{self.name} did not stop within {timeout} s of '
                                     f'{signal.Signals(sig).name}:\n{self.output()[-3000:]}')
        return self.proc.returncode


def stop_left_running():
    """Stop every node process started here that is still running; return their names."""
    left = [node for node in STARTED if node.proc.poll() is None]
    for node in left:
        try:
            node.stop(timeout=5.0)
        except AssertionError:
            pass  # killed: the caller names it either way
    STARTED.clear()
    return [node.name for node in left]


def steer_toward(pose, target, speed=0.4):
    """A Twist a simple operator would send to drive from ``pose`` (geometry_msgs/Pose)
    toward ``target``: turn on the spot when facing far away, else drive and correct."""
    from geometry_msgs.msg import Twist
    yaw = 2 * math.atan2(pose.orientation.z, pose.orientation.w)
    bearing = math.atan2(target[1] - pose.position.y, target[0] - pose.position.x)
    error = (bearing - yaw + math.pi) % (2 * math.pi) - math.pi
    msg = Twist()
    msg.angular.z = max(-1.5, min(1.5, 2.5 * error))
    msg.linear.x = speed if abs(error) < 0.5 else 0.05
    return msg
