"""Fault injection in a running graph: the nine nodes of a session (simulator, intent
filter, expert, navigator, MI, mixer, simulated operator, a person's task script, recorder)
over real DDS, then

- malformed input on every topic they subscribe to (non-finite fields, empty and huge
  arrays, wrong frames, zero, future and backward stamps, duplicates, out of order, values
  out of range), each node's reaction read from its own log;
- SIGKILL and restart of each node mid-session: how long its output stopped, what it says
  when it comes back;
- a clock jump backwards (the simulator killed and restarted: simulated time starts again);

and a table of the results. ``test_faults.py`` runs it in CI; ``scripts/fault_campaign.sh``
runs it in full and writes docs/results/reliability.md.
"""
import argparse
import math
import os
import signal
import sys
import tempfile
import time

from geometry_msgs.msg import PointStamped, Pose, PoseArray, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry, Path
from rosbags.rosbag2 import Reader
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Bool, Float32MultiArray, Int8

from ros_harness import child_pids, CLOCK, NodeProcess, Probe, still_alive, WORKSPACE
from teleop_common import contract
from teleop_common.node_runner import TEARDOWN_TIMEOUT
from teleop_sessions.bag import repair_bag

SCENARIO = os.path.join(WORKSPACE, 'test', 'scenarios', 'patrol.yaml')
NAN, INF = math.nan, math.inf
DISCOVERY_SETTLE = 1.0    # s

# Who subscribes to what (the recorder takes every topic, as serialized bytes).
SUBSCRIBERS = {
    '/cmd_vel': ['husky_sim'],
    '/map': ['intent_filter', 'expert_planner', 'sim_operator'],
    '/pose': ['intent_filter', 'expert_planner', 'navigator', 'mi_controller', 'sim_operator',
              'task_script'],
    '/clicked_point': ['intent_filter'],
    '/goal_pose': ['intent_filter'],
    '/intent/set_goals': ['intent_filter'],
    '/mi/loa': ['intent_filter', 'mi_controller', 'sim_operator'],
    '/intent/goal_pose': ['expert_planner'],
    '/intent/goals': ['expert_planner', 'mi_controller'],
    '/intent/belief': ['mi_controller'],
    '/expert/path': ['navigator', 'mi_controller'],
    '/expert/cmd_vel': ['mi_controller'],
    '/odom': ['mi_controller'],
    '/scan': ['navigator'],
    '/teleop/cmd_vel': ['intent_filter', 'control_mixer'],
    '/nav/cmd_vel': ['control_mixer'],
    '/mi/loa_request': ['control_mixer'],
    '/mi/loa_change': ['control_mixer'],
}
# The topic whose messages show that a node is working (None: its log and its process).
OUTPUT = {'husky_sim': '/clock', 'intent_filter': '/intent/belief',
          'expert_planner': '/expert/cmd_vel', 'navigator': '/nav/cmd_vel',
          'mi_controller': None, 'control_mixer': '/cmd_vel', 'sim_operator': '/teleop/cmd_vel',
          'task_script': None, 'session_recorder': None}
# What a node must say about a fault (test_faults.py checks it): a huge goal set or path is
# refused by its count, before it is read. Such a message can take seconds to arrive on a
# loaded machine, so the campaign waits for these lines rather than a fixed settle time.
REFUSALS = {('intent_filter', '/intent/set_goals', 'huge'): 'ignored a goal set of 20000 goals',
            ('expert_planner', '/intent/goals', 'huge'): 'ignored a goal set of 20000 goals',
            ('navigator', '/expert/path', 'huge'): 'ignored an /expert/path of 50000 poses'}
REFUSAL_WAIT = 20.0       # s
# Each subscriber keeps only the latest sample, and the graph publishes on some of these
# topics too (the expert its path at 2 Hz): a node busy for a moment takes the graph's next
# message instead of the probe's, as it should. The probe then sends its message again.
REFUSAL_RESEND = 5.0      # s without the line before sending again
OUTPUT_TYPES = {'/clock': Clock, '/intent/belief': Float32MultiArray, '/expert/cmd_vel': Twist,
                '/nav/cmd_vel': Twist, '/cmd_vel': Twist, '/teleop/cmd_vel': Twist}


def graph_spec(tmp):
    sim_time = {'use_sim_time': True}
    return {
        'husky_sim': ('sim_bridge', {'scenario': SCENARIO, 'camera_enabled': False,
                                     'real_time_factor': 1.0, 'status_period': 0.0}),
        'session_recorder': ('teleop_sessions', {**sim_time, 'bag_dir': tmp, 'name': 'faults',
                                                 'ready_topics': ['/clock']}),
        'intent_filter': ('intent_inference', {**sim_time, 'scenario': SCENARIO}),
        'expert_planner': ('mi_control', {**sim_time, 'scenario': SCENARIO,
                                          'target_source': 'intent'}),
        'navigator': ('mi_control', {**sim_time}),
        'mi_controller': ('mi_control', {**sim_time, 'controller': 'fuzzy_intent'}),
        'control_mixer': ('mi_control', {**sim_time, 'initial_loa': 1,
                                         'state_file': os.path.join(tmp, 'mixer.json')}),
        'sim_operator': ('teleop_operator', {**sim_time, 'scenario': SCENARIO,
                                             'profile': 'novice', 'seed': 1,
                                             'state_file': os.path.join(tmp, 'operator.json')}),
        # What a person would be told, leg by leg (it exits `linger` s after the last leg).
        'task_script': ('teleop_operator', {**sim_time, 'scenario': SCENARIO, 'seed': 1,
                                            'linger': 600.0,
                                            'state_file': os.path.join(tmp, 'task.json')}),
    }


def _stamp(msg, t, frame='map'):
    msg.header.frame_id = frame
    msg.header.stamp.sec, msg.header.stamp.nanosec = max(0, int(t)), int((t % 1) * 1e9)
    return msg


def _pose_stamped(t, x=0.5, y=0.5, frame='map', w=1.0):
    msg = _stamp(PoseStamped(), t, frame)
    msg.pose.position.x, msg.pose.position.y, msg.pose.orientation.w = x, y, w
    return msg


def _twist(v, w=0.0):
    msg = Twist()
    msg.linear.x, msg.angular.z = v, w
    return msg


def _poses(n, value=1.0):
    out = []
    for _ in range(n):
        pose = Pose()
        pose.position.x = pose.position.y = value
        pose.orientation.w = 1.0
        out.append(pose)
    return out


def _path(t, n, value=1.0, frame='map'):
    msg = _stamp(Path(), t, frame)
    for pose in _poses(n, value):
        ps = PoseStamped()
        ps.header.frame_id = frame
        ps.pose = pose
        msg.poses.append(ps)
    return msg


def _scan(t, ranges, frame='laser', increment=0.01, angle_min=-1.0):
    msg = _stamp(LaserScan(), t, frame)
    msg.angle_min, msg.angle_increment = angle_min, increment
    msg.angle_max = angle_min + increment * max(0, len(ranges) - 1) if math.isfinite(
        angle_min * increment) else angle_min
    msg.range_min, msg.range_max = 0.1, 30.0
    msg.ranges = ranges
    return msg


def _odom(t, v, frame='odom'):
    msg = _stamp(Odometry(), t, frame)
    msg.child_frame_id = 'base_link'
    msg.twist.twist.linear.x = v
    msg.pose.pose.orientation.w = 1.0
    return msg


def _grid(t, width, height, cells=None, frame='map', yaw=False):
    msg = _stamp(OccupancyGrid(), t, frame)
    msg.info.resolution, msg.info.width, msg.info.height = 0.05, width, height
    if yaw:
        msg.info.origin.orientation.z = msg.info.origin.orientation.w = math.sqrt(0.5)
    else:
        msg.info.origin.orientation.w = 1.0
    msg.data = [0] * (width * height if cells is None else cells)
    return msg


def _array(values):
    return Float32MultiArray(data=[float(v) for v in values])


def _stamped_pose_faults(t):
    return {
        'non-finite': [_pose_stamped(t, NAN, INF)],
        'wrong frame': [_pose_stamped(t, frame='odom'), _pose_stamped(t, frame='')],
        'zero stamp': [_pose_stamped(0.0)],
        'future stamp': [_pose_stamped(t + 1e6)],
        'backward stamp': [_pose_stamped(max(0.0, t - 100.0))],
        'duplicate': [_pose_stamped(t)] * 3,
        'out of order': [_pose_stamped(t + 0.2), _pose_stamped(t + 0.1)],
        'bad value': [_pose_stamped(t, w=0.0)],                  # a zero quaternion
    }


def _twist_faults(t):
    return {'non-finite': [_twist(NAN), _twist(0.1, INF)], 'bad value': [_twist(1e308, -1e308)],
            'duplicate': [_twist(0.0)] * 3}


def _point_faults(t):
    bad = _stamp(PointStamped(), t)
    bad.point.x = NAN
    return {'non-finite': [bad], 'wrong frame': [_stamp(PointStamped(), t, 'odom')],
            'zero stamp': [_stamp(PointStamped(), 0.0)],
            'future stamp': [_stamp(PointStamped(), t + 1e6)],
            'duplicate': [_stamp(PointStamped(), t)] * 3}


def _pose_array_faults(t):
    return {'empty': [_stamp(PoseArray(), t)],
            'huge': [_stamp(PoseArray(poses=_poses(20000)), t)],
            'non-finite': [_stamp(PoseArray(poses=_poses(3, NAN)), t)],
            'wrong frame': [_stamp(PoseArray(poses=_poses(3)), t, 'odom')]}


def _loa_faults(t):
    return {'bad value': [Int8(data=7), Int8(data=-1)], 'duplicate': [Int8(data=1)] * 3}


def _loa_change_faults(t):
    return {'duplicate': [Bool(data=False)] * 3}


def _belief_faults(t):
    return {'empty': [_array([])], 'huge': [_array([0.001] * 100000)],
            'non-finite': [_array([NAN, INF, 0.0])], 'bad value': [_array([-1.0, 2.0, 0.5])]}


def _path_faults(t):
    return {'empty': [_path(t, 0)], 'huge': [_path(t, 50000)],
            'non-finite': [_path(t, 5, NAN)], 'wrong frame': [_path(t, 5, 1.0, 'odom')]}


def _odom_faults(t):
    return {'non-finite': [_odom(t, NAN)], 'future stamp': [_odom(t + 1e6, 0.1)],
            'backward stamp': [_odom(max(0.0, t - 100.0), 0.1)],
            'out of order': [_odom(t + 0.2, 0.1), _odom(t + 0.1, 0.1)],
            'zero stamp': [_odom(0.0, 0.1)]}


def _scan_faults(t):
    return {'empty': [_scan(t, [])], 'huge': [_scan(t, [5.0] * 200000, increment=1e-5)],
            'non-finite': [_scan(t, [NAN] * 360), _scan(t, [5.0] * 360, angle_min=NAN)],
            'bad value': [_scan(t, [5.0] * 360, increment=0.0)],
            'wrong frame': [_scan(t, [5.0] * 360, frame='base_link')],
            'future stamp': [_scan(t + 1e6, [5.0] * 360)]}


def _map_faults(t):
    return {'empty': [_grid(t, 0, 0)],
            'bad value': [_grid(t, 100, 100, cells=7), _grid(t, 100, 100, yaw=True)],
            'huge': [_grid(t, 3000, 3000, cells=10)],
            'wrong frame': [_grid(t, 100, 100, frame='odom')]}


# Built per topic when it is injected: the huge messages take seconds to build.
FAULTS = {
    '/cmd_vel': _twist_faults, '/teleop/cmd_vel': _twist_faults, '/nav/cmd_vel': _twist_faults,
    '/expert/cmd_vel': _twist_faults,
    '/pose': _stamped_pose_faults, '/goal_pose': _stamped_pose_faults,
    '/intent/goal_pose': _stamped_pose_faults,
    '/clicked_point': _point_faults,
    '/intent/set_goals': _pose_array_faults, '/intent/goals': _pose_array_faults,
    '/mi/loa': _loa_faults, '/mi/loa_request': _loa_faults, '/mi/loa_change': _loa_change_faults,
    '/intent/belief': _belief_faults, '/expert/path': _path_faults, '/odom': _odom_faults,
    '/scan': _scan_faults, '/map': _map_faults,
}


def malformed(topic, t):
    """[(fault class, [messages])] for ``topic`` at simulated time t: what a buggy or hostile
    publisher might send."""
    return list(FAULTS[topic](t).items())


class Graph:
    """The nine nodes as processes, a probe watching their outputs."""

    def __init__(self, tmp):
        self.tmp = tmp
        self.spec = graph_spec(tmp)
        self.procs = {}
        self.probe = Probe('fault_probe')
        self.clock = self.probe.subscribe('/clock', Clock, CLOCK)
        self.outputs = {topic: self.probe.subscribe(topic, kind, contract.qos_profile(
            contract.TOPICS[topic][1], 10)) for topic, kind in OUTPUT_TYPES.items()}
        for name in self.spec:
            self.start(name)

    def start(self, name):
        package, params = self.spec[name]
        self.procs[name] = NodeProcess(package, name, params)

    def now(self):
        if self.probe.error is not None:
            raise RuntimeError(f'the probe stopped spinning: {self.probe.error!r}')
        last = self.clock.last
        return last.clock.sec + last.clock.nanosec * 1e-9 if last else 0.0

    def output_count(self, name):
        topic = OUTPUT[name]
        return len(self.outputs[topic]) if topic else None

    def alive(self, name):
        return self.procs[name].proc.poll() is None

    def log(self, name):
        return self.procs[name].output()

    def wait_outputs(self, names, timeout):
        """True once every node of ``names`` with an output topic has published again."""
        counts = {n: self.output_count(n) for n in names}
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if all(counts[n] is None or self.output_count(n) > counts[n] for n in names):
                return True
            time.sleep(0.05)
        return False

    def close(self):
        """SIGINT every node; returns the exit codes and the nodes whose DDS teardown was
        cut short (run_node's watchdog)."""
        codes = {}
        for name in reversed(list(self.procs)):
            try:
                codes[name] = self.procs[name].stop()
            except AssertionError as exc:
                # What it printed last says where it hung.
                codes[name] = f'hung: {str(exc)[-1500:]}'
        self.probe.close()
        cut = [name for name in self.procs if 'did not finish within' in self.log(name)]
        return codes, cut


def _new_warnings(text, since):
    lines = [line for line in text[since:].splitlines() if '[WARN]' in line or
             '[ERROR]' in line or '[FATAL]' in line or 'Traceback' in line]
    return lines


def _short(line, width=110):
    line = line.split(']: ', 1)[-1] if ']: ' in line else line
    return line if len(line) <= width else line[:width - 3] + '...'


def inject(graph, settle, each=False):
    """Malformed input on every subscribed topic; one row per (topic, fault, node). With
    ``each``, every fault's rows wait for the nodes to publish again (slower, but a warning
    a huge message delayed is not read as the next fault's)."""
    rows = []
    pubs = {}
    for topic, nodes in SUBSCRIBERS.items():
        kind = contract.message_class(contract.TOPICS[topic][0])
        pubs[topic] = pub = graph.probe.publisher(
            topic, kind, contract.qos_profile(contract.TOPICS[topic][1]))
        graph.probe.wait_for(lambda: pub.get_subscription_count() >= len(nodes), 20,
                             f'the subscribers of {topic}')
    # The publisher sees a subscriber before that subscriber has matched it; a sample sent
    # in between is lost on a best-effort topic (no log line, no row to read).
    time.sleep(DISCOVERY_SETTLE)
    for topic, nodes in SUBSCRIBERS.items():
        pub = pubs[topic]
        for fault, messages in malformed(topic, graph.now()):
            marks = {n: len(graph.log(n)) for n in nodes}
            sent = graph.now()
            for msg in messages:
                pub.publish(msg)
            time.sleep(settle)
            # Simulated time must pass as well: the nodes' timers (and their timeouts) run on it.
            deadline = time.monotonic() + 10.0
            while graph.now() < sent + settle and time.monotonic() < deadline:
                time.sleep(0.05)
            # rclpy takes seconds to deserialize a huge message (a 50 000-pose path: 2 s on an
            # idle core), during which the node publishes nothing and says nothing.
            if each:
                graph.wait_outputs(nodes, 20.0)
            deadline = time.monotonic() + REFUSAL_WAIT
            resend, sends = time.monotonic() + REFUSAL_RESEND, 1
            for node in nodes:
                said = REFUSALS.get((node, topic, fault))
                while (said and said not in graph.log(node)[marks[node]:] and
                       time.monotonic() < deadline):
                    if time.monotonic() > resend:
                        for msg in messages:
                            pub.publish(msg)
                        resend, sends = time.monotonic() + REFUSAL_RESEND, sends + 1
                    time.sleep(0.05)
                seen = _new_warnings(graph.log(node), marks[node])
                seen = [line for line in seen if said and said in line] or seen
                rows.append({'node': node, 'topic': topic, 'fault': fault,
                             'messages': len(messages) * sends, 'survived': graph.alive(node),
                             'log': _short(seen[0]) if seen else ''})
        # A latched sample of the probe would reach nodes that start later: gone with it.
        graph.probe.destroy_publisher(pub)
        working = graph.wait_outputs(nodes, 20.0)
        for row in rows:
            if row['topic'] == topic:
                row['working'] = working and graph.alive(row['node'])
    return rows


RECOVERY_WORDS = ('resum', 'continu', 'restarted', 'at start', 'ready', 'task:', 'loaded',
                  'recording', 'following', 'path lengths')


def kill_and_restart(graph, name, timeout=40.0):
    """SIGKILL ``name``, start it again; how long its output stopped and what it said."""
    topic = OUTPUT[name]
    proc = graph.procs[name]
    children = child_pids(proc.proc.pid)
    killed = time.monotonic()
    proc.proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)
    count = graph.output_count(name)
    graph.start(name)
    deadline = killed + timeout
    resumed = None
    while time.monotonic() < deadline:
        if topic is not None and graph.output_count(name) > count:
            resumed = time.monotonic()
            break
        if topic is None and graph.log(name).strip():      # it has started and said so
            resumed = time.monotonic()
            break
        time.sleep(0.05)
    # Its output can be counted back before its log says how it recovered: a message of
    # the killed process delivered late counts too (once on a fresh clone the mixer's log
    # was still empty then), so the log is read once it has a recovery line, or at the
    # deadline.
    while True:
        said = graph.log(name).splitlines()
        lines = [_short(line) for line in said if any(w in line for w in RECOVERY_WORDS)]
        if lines or resumed is None or time.monotonic() >= deadline:
            break
        time.sleep(0.05)
    # Processes the killed node had started (workers) must not outlive it.
    left = still_alive(children, max(0.0, killed + 10.0 - time.monotonic()))
    return {'node': name, 'survived': graph.alive(name), 'children': len(children),
            'left_behind': len(left),
            'gap': None if resumed is None else resumed - killed,
            'log': (lines or [_short(line) for line in said[:1]] or [''])[0]}


def clock_jump(graph, timeout=40.0):
    """The simulator killed and restarted: simulated time starts again from zero."""
    before = graph.now()
    others = [n for n in graph.procs if n != 'husky_sim']
    marks = {n: len(graph.log(n)) for n in others}
    row = kill_and_restart(graph, 'husky_sim', timeout)
    graph.probe.wait_for(lambda: graph.now() > 3.0, timeout, 'simulated time again')
    working = graph.wait_outputs(others, 15.0)
    rows = [dict(row, fault=f'clock {before:.0f} s -> 0 s', working=working)]
    for name in others:
        seen = _new_warnings(graph.log(name), marks[name])
        seen = [line for line in seen if 'clock' in line or 'time' in line] or seen
        rows.append({'node': name, 'survived': graph.alive(name), 'working':
                     graph.alive(name) and graph.wait_outputs([name], 10.0),
                     'log': _short(seen[0]) if seen else ''})
    return rows


def run(tmp, full=False):
    """Run the campaign in ``tmp``; returns the results as a dict."""
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    graph = Graph(tmp)
    results = {}
    try:
        graph.probe.wait_for(lambda: 'ready' in graph.log('session_recorder') and
                             graph.now() > 5.0, 90, 'the graph')
        if not graph.wait_outputs([n for n in graph.procs], 60.0):
            raise AssertionError('the graph did not come up: ' + ', '.join(
                n for n in graph.procs if graph.output_count(n) == 0))
        # Full: longer than the nodes' 2 s warning throttle (and the time a huge message
        # takes to arrive), so that each fault shows its own line.
        results['injections'] = inject(graph, 3.0 if full else 0.3, each=full)
        results['restarts'] = [kill_and_restart(graph, name) for name in graph.procs
                               if name != 'husky_sim']
        results['clock_jump'] = clock_jump(graph)
    finally:
        results['exit_codes'], results['teardown_cut_short'] = graph.close()
    path = os.path.join(tmp, 'faults')
    results['repaired'] = repair_bag(path)
    with Reader(path) as reader:
        results['bag_messages'] = reader.message_count
        results['bag_readable'] = sum(1 for _ in reader.messages()) == reader.message_count
    return results


def markdown(results):
    inj = results['injections']
    crashed = [r for r in inj if not r['survived']]
    lines = ['# Reliability: faults in a running graph', '',
             'Written by `scripts/fault_campaign.sh` (`test/fault_campaign.py`; CI runs the '
             'same campaign, with shorter waits, in `test/test_faults.py`). The nine nodes of a '
             'session run as processes over real DDS on simulated time (scenario '
             '`test/scenarios/patrol.yaml`, a novice simulated operator, the intent-aware fuzzy '
             'MI, the expert serving the inferred goal); a probe publishes malformed messages on '
             'every topic they subscribe to, kills and restarts each node, and restarts the '
             'simulator (simulated time jumps back to zero).', '',
             f"Malformed input: {len(inj)} (node, topic, fault) cases, "
             f"{sum(r['messages'] for r in inj)} messages published; "
             f"{len(crashed)} crashes; every node kept working afterwards: "
             f"{'yes' if all(r.get('working') for r in inj) else 'no'}. The recorder takes every "
             'message as bytes and is not listed per topic; its bag was read back with rosbags at '
             f"the end ({results['bag_messages']} messages, readable: "
             f"{'yes' if results['bag_readable'] else 'no'}).", '',
             '## Malformed input', '',
             'What the user sees is the node\'s first warning after the injection (warnings are '
             'rate-limited, so a second fault of the same kind within a second or two may show '
             'none); "accepted" means the node took the message as valid input (a duplicate, a '
             'value inside its range) or it had no effect worth a warning.', '',
             '| node | topic | fault | messages | survived | still working | what the user sees |',
             '|---|---|---|---:|---|---|---|']
    for r in inj:
        lines.append(f"| {r['node']} | `{r['topic']}` | {r['fault']} | {r['messages']} | "
                     f"{'yes' if r['survived'] else '**no**'} | "
                     f"{'yes' if r.get('working') else '**no**'} | "
                     f"{r['log'].replace('|', '/') or 'accepted (no warning)'} |")
    lines += ['', '## SIGKILL and restart', '',
              'Each node killed with SIGKILL mid-session and started again with the same '
              'parameters; "output back after" runs from the kill to its first output message '
              '(or its first log line, for the MI and the recorder): what was lost is that '
              'stretch of its output. "Left running" counts the processes the killed node had '
              'started (its field-building worker and multiprocessing\'s resource tracker) still '
              'alive 10 s after the kill.', '',
              '| node | restarted | output back after (s) | its processes left running | '
              'what it says |', '|---|---|---:|---:|---|']
    for r in results['restarts']:
        gap = '-' if r['gap'] is None else f"{r['gap']:.1f}"
        lines.append(f"| {r['node']} | {'yes' if r['survived'] else '**no**'} | {gap} | "
                     f"{r['left_behind']} of {r['children']} | {r['log'].replace('|', '/')} |")
    lines += ['', '## Clock jump backwards', '',
              'The simulator killed and started again: simulated time goes back to zero and the '
              'world to its start.', '',
              '| node | survived | working after | what the user sees |', '|---|---|---|---|']
    for r in results['clock_jump']:
        lines.append(f"| {r['node']} | {'yes' if r['survived'] else '**no**'} | "
                     f"{'yes' if r.get('working') else '**no**'} | "
                     f"{r['log'].replace('|', '/') or 'no warning'} |")
    lines += ['', f"Exit codes at the end (SIGINT): {results['exit_codes']}; messages "
              f"recovered from the recorder's open split by the repair: {results['repaired']}; "
              f"teardowns cut short after {TEARDOWN_TIMEOUT:g} s (the middleware hung): "
              f"{', '.join(results['teardown_cut_short']) or 'none'}.", '']
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out', default=os.path.join(WORKSPACE, 'docs', 'results',
                                                      'reliability.md'))
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix='faults-') as tmp:
        results = run(tmp, full=True)
    with open(args.out, 'w', encoding='utf-8') as handle:
        handle.write(markdown(results))
    print(f'wrote {args.out}')
    crashed = [r for r in results['injections'] if not r['survived']]
    return 1 if crashed else 0


if __name__ == '__main__':
    sys.exit(main())
