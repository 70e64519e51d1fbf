"""MI benchmark: operator-to-robot command latency through the control mixer over real DDS,
and click-to-belief latency through the intent filter, against a bare publisher ->
subscriber pair and a bare relay process in the same run; and the cost of one fuzzy
decision (numpy engine against pyfuzzylite's ``process()``).

The probe publishes /teleop/cmd_vel and listens on /cmd_vel (where the simulator listens),
with the mixer running as its own process. Each command carries its sequence number in
its speed, so every arrival is matched to its send time on one clock. For the clicks the
intent filter runs as its own process on a scenario's goals and map, the probe
publishing the map and a robot standing at the start (poses at 20 Hz): each click on a
goal is timed to the first belief in which that goal's probability rose, which is the
update that took the click (without a click a goal's probability does not rise while the
robot stands still and another goal was clicked last); once with ``click_update`` false
(a click joins the first update 0.2 s after it) and once with the default
``click_update`` (a click is an update of its own). Run through ``scripts/bench_mi.sh``.
"""
import argparse
import os
import statistics
import subprocess
import sys
import threading
import time

from ament_index_python.packages import get_package_prefix
from geometry_msgs.msg import PointStamped, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid
import numpy as np
import rclpy
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import Float32MultiArray
from teleop_common.cli import positive
from teleop_common.contract import topic_qos
from teleop_common.paths import resolve_config_path
from teleop_common.ros_convert import occupancy_to_msg, yaw_to_quaternion
from teleop_common.scenario import load_scenario

# The bare pair uses the operator command's QoS, as the mixer's input does.
QOS = topic_qos('teleop/cmd_vel')


def _code(seq):
    """A speed that identifies command ``seq`` (and stays within the mixer's limits)."""
    return 0.001 * (1 + seq % 900)


class Endpoint:
    """A node in its own context, spun in a thread, recording arrivals by sequence."""

    def __init__(self, name, listen=None):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.arrivals = {}
        self._event = threading.Event()
        if listen is not None:
            self.node.create_subscription(Twist, listen, self._on_msg, QOS)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def _on_msg(self, msg):
        if msg.linear.x > 0:
            self.arrivals.setdefault(round(msg.linear.x * 1000), time.perf_counter())
            self._event.set()

    def wait_arrival(self, key, timeout):
        deadline = time.perf_counter() + timeout
        while key not in self.arrivals and time.perf_counter() < deadline:
            self._event.wait(0.01)
            self._event.clear()
        return key in self.arrivals

    def close(self):
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def measure(send_topic, receive_topic, count, period):
    """Latencies (s) of ``count`` commands sent on one topic and received on another."""
    sender = Endpoint('bench_sender')
    receiver = Endpoint('bench_receiver', receive_topic)
    pub = sender.node.create_publisher(Twist, send_topic, QOS)
    try:
        deadline = time.perf_counter() + 20
        while not receiver.arrivals:          # until the whole chain is matched
            msg = Twist()
            msg.linear.x = _code(899)
            pub.publish(msg)
            time.sleep(0.05)
            if time.perf_counter() > deadline:
                raise RuntimeError(f'nothing arrived on {receive_topic}')
        latencies = []
        for seq in range(count):
            receiver.arrivals.clear()
            msg = Twist()
            msg.linear.x = _code(seq)
            key = round(msg.linear.x * 1000)
            sent = time.perf_counter()
            pub.publish(msg)
            if receiver.wait_arrival(key, 1.0):
                latencies.append(receiver.arrivals[key] - sent)
            time.sleep(period)
        return latencies
    finally:
        sender.close()
        receiver.close()


class ClickProbe(Endpoint):
    """The intent filter's surroundings: its map, a robot standing at the start and clicks;
    records each belief's arrival time."""

    def __init__(self, scenario):
        super().__init__('bench_clicker')
        node = self.node
        self.beliefs = []
        self._arrived = threading.Condition()
        grid = scenario.world.rasterise(0.05)
        self.map = node.create_publisher(OccupancyGrid, 'map', topic_qos('map'))
        self.map.publish(occupancy_to_msg(grid, 'map'))
        self.pose = node.create_publisher(PoseStamped, 'pose', topic_qos('pose'))
        self.click = node.create_publisher(PointStamped, 'clicked_point',
                                           topic_qos('clicked_point'))
        self._start = scenario.start
        node.create_subscription(Float32MultiArray, 'intent/belief', self._on_belief,
                                 topic_qos('intent/belief'))
        node.create_timer(0.05, self._publish_pose)

    def _publish_pose(self):
        msg = PoseStamped()
        msg.header.frame_id = 'map'
        msg.header.stamp = self.node.get_clock().now().to_msg()
        x, y, yaw = self._start
        msg.pose.position.x, msg.pose.position.y = x, y
        msg.pose.orientation = yaw_to_quaternion(yaw)
        self.pose.publish(msg)

    def _on_belief(self, msg):
        with self._arrived:
            self.beliefs.append((time.perf_counter(), np.asarray(msg.data, dtype=float)))
            self._arrived.notify_all()

    def belief_after(self, start, sent, goal, before, timeout):
        """Arrival time of the first belief from the ``start``-th on, arrived after
        ``sent``, that raised ``goal`` above ``before`` (its probability in the last belief
        before the click), or None.
        It waits on arrivals rather than polling, so that the probe's spinning thread,
        which stamps each arrival, never waits for the GIL behind a scan."""
        deadline = time.perf_counter() + timeout
        with self._arrived:
            while True:
                for arrived, belief in self.beliefs[start:]:
                    if arrived > sent and belief[goal] > before * (1 + 1e-3):
                        return arrived
                start = len(self.beliefs)
                left = deadline - time.perf_counter()
                if left <= 0 or not self._arrived.wait(left):
                    return None

    def last_belief(self):
        """The last belief and how many have arrived."""
        with self._arrived:
            return (self.beliefs[-1][1] if self.beliefs else None), len(self.beliefs)


def click_latencies(count, period, scenario, scenario_path, click_update=False):
    """Latencies (s) of ``count`` clicks, ``period`` s apart plus a random part of a
    second (so that they fall at every phase of the filter's update period), on the
    scenario's goals in turn (``scenario``, loaded from ``scenario_path``), to the belief
    that took each; the filter runs with its ``click_update`` parameter as given."""
    exe = os.path.join(get_package_prefix('intent_inference'), 'lib', 'intent_inference',
                       'intent_filter')
    proc = subprocess.Popen([exe, '--ros-args', '-p', f'scenario:={scenario_path}', '-p',
                             f'click_update:={str(click_update).lower()}'],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    probe = ClickProbe(scenario)
    goals = [(x, y) for _, x, y in scenario.goals]
    rng = np.random.default_rng(0)
    try:
        deadline = time.perf_counter() + 60
        while probe.last_belief()[0] is None or probe.click.get_subscription_count() == 0:
            if time.perf_counter() > deadline or proc.poll() is not None:
                raise RuntimeError('no belief from intent_filter (or no click subscriber)')
            time.sleep(0.05)
        latencies = []
        for seq in range(count + 1):
            goal = seq % len(goals)
            last, start = probe.last_belief()
            before = last[goal]
            msg = PointStamped()
            msg.header.frame_id = 'map'
            msg.header.stamp = probe.node.get_clock().now().to_msg()
            msg.point.x, msg.point.y = goals[goal]
            sent = time.perf_counter()
            probe.click.publish(msg)
            arrived = probe.belief_after(start, sent, goal, before, 2.0)
            if arrived is not None and seq > 0:       # the first only starts the pattern
                latencies.append(arrived - sent)
            wait = period + rng.uniform(0.0, 1.0)
            time.sleep(max(wait - (time.perf_counter() - sent), 0.0))
        return latencies
    finally:
        probe.close()
        proc.send_signal(subprocess.signal.SIGINT)
        proc.wait(timeout=10)


def relay_main():
    """A bare relay: /bench/relay_in -> /bench/relay_out, nothing else."""
    rclpy.init()
    node = rclpy.create_node('bench_relay')
    pub = node.create_publisher(Twist, 'bench/relay_out', QOS)
    node.create_subscription(Twist, 'bench/relay_in', pub.publish, QOS)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def fuzzy_costs(calls):
    import fuzzylite as fl

    from teleop_common.paths import resolve_config_path

    from mi_control.fuzzy import FuzzyEngine
    path = resolve_config_path('config/fuzzy/mi_fuzzy_intent.fll')
    engine = FuzzyEngine.from_fll(path)
    ref = fl.FllImporter().from_file(path)
    rng = np.random.default_rng(0)
    samples = np.column_stack([rng.uniform(0, 0.1, calls), rng.uniform(-0.4, 0.4, calls)])
    ours, vectorised, theirs = [], [], []
    for e, s in samples:
        start = time.perf_counter()
        engine.decide(error=e, speed=s, current_loa=1, task=0)
        ours.append(time.perf_counter() - start)
        start = time.perf_counter()
        engine.evaluate(error=e, speed=s, current_loa=1, task=0)
        vectorised.append(time.perf_counter() - start)
    for e, s in samples[:max(calls // 10, 50)]:
        start = time.perf_counter()
        for name, value in (('error', e), ('speed', s), ('current_loa', 1), ('task', 0)):
            ref.input_variable(name).value = value
        ref.process()
        theirs.append(time.perf_counter() - start)
    batch = np.tile(samples, (10, 1))
    start = time.perf_counter()
    engine.evaluate(error=batch[:, 0], speed=batch[:, 1], current_loa=np.ones(len(batch)),
                    task=np.zeros(len(batch)))
    per_batched = (time.perf_counter() - start) / len(batch)
    return (statistics.median(ours), float(np.percentile(ours, 99)),
            statistics.median(vectorised), statistics.median(theirs), per_batched)


def row(name, lat, base):
    ms = np.asarray(lat) * 1e3
    return (f'| {name} | {len(lat)} | {np.median(ms):.3f} | {np.percentile(ms, 99):.3f} | '
            f'{np.median(ms) / np.median(np.asarray(base) * 1e3):.2f} |')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--count', type=positive(int), default=1000, help='commands per path')
    parser.add_argument('--period', type=positive(float), default=0.01,
                        help='seconds between commands')
    parser.add_argument('--clicks', type=positive(int), default=60, help='clicks timed')
    parser.add_argument('--click-period', type=positive(float), default=1.0,
                        help='seconds between clicks')
    parser.add_argument('--scenario', default='config/scenarios/s1a.yaml',
                        help='the goals and map the intent filter runs on, for the clicks')
    parser.add_argument('--relay', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.relay:
        relay_main()
        return 0
    scenario_path = resolve_config_path(args.scenario)
    try:
        scenario = load_scenario(scenario_path)
    except ValueError as exc:
        parser.error(f'--scenario: {exc}')
    exe = os.path.join(get_package_prefix('mi_control'), 'lib', 'mi_control', 'control_mixer')
    procs = [subprocess.Popen([exe, '--ros-args', '-p', 'initial_loa:=1', '-p',
                               'deadman_rate:=1.0', '-p', 'source_timeout:=10.0'],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL),
             subprocess.Popen([sys.executable, '-m', 'teleop_sessions.bench_mi', '--relay'],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        print(f'{args.count} commands per path, one every {args.period * 1e3:g} ms', flush=True)
        direct = measure('bench/direct', 'bench/direct', args.count, args.period)
        relay = measure('bench/relay_in', 'bench/relay_out', args.count, args.period)
        mixer = measure('teleop/cmd_vel', 'cmd_vel', args.count, args.period)
        clicks = click_latencies(args.clicks, args.click_period, scenario, scenario_path)
        own = click_latencies(args.clicks, args.click_period, scenario, scenario_path, True)
    finally:
        for proc in procs:
            proc.send_signal(subprocess.signal.SIGINT)
        for proc in procs:
            proc.wait(timeout=10)
    print()
    print('| path | received | median (ms) | p99 (ms) | median / direct |')
    print('|---|---:|---:|---:|---:|')
    print(row('direct publisher -> subscriber (1 hop)', direct, direct))
    print(row('bare Python relay process (2 hops)', relay, direct))
    print(row('/teleop/cmd_vel -> control_mixer -> /cmd_vel (2 hops)', mixer, direct))
    print(row('/clicked_point -> intent_filter -> /intent/belief, click_update false: the '
              'update that takes the click (2 hops)', clicks, direct))
    print(row('/clicked_point -> intent_filter -> /intent/belief, the default (click_update): '
              'the click\'s own update (2 hops)', own, direct))
    ours, ours99, vectorised, theirs, batched = fuzzy_costs(5000)
    print()
    print('| fuzzy decision, intent-aware rule base | median (us) | against pyfuzzylite |')
    print('|---|---:|---:|')
    print(f'| one sample, the MI\'s path (FuzzyEngine.decide; p99 {ours99 * 1e6:.0f} us) | '
          f'{ours * 1e6:.1f} | {theirs / ours:.0f}x faster |')
    print(f'| one sample through the array path (FuzzyEngine.evaluate) | '
          f'{vectorised * 1e6:.1f} | {theirs / vectorised:.0f}x faster |')
    print(f'| per sample of a 50000-sample batch (evaluate) | {batched * 1e6:.2f} | '
          f'{theirs / batched:.0f}x faster |')
    print(f'| baseline: pyfuzzylite process(), one sample | {theirs * 1e6:.0f} | 1x |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
