"""ROS 2 node ``session_recorder``: records a session into a rosbag2-compatible MCAP bag.

Subscribes to the configured contract topics as serialized messages (no conversion on the
way to disk) with each topic's own QoS, and writes them with their receive time on the
node's clock (simulated time with use_sim_time). Messages that arrive before the first
/clock are kept and written at the first clock time. See :mod:`teleop_sessions.bag` for the
crash safety.
"""
from datetime import datetime, timezone
import sys
import time

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from teleop_common.contract import message_class, TOPICS
from teleop_common.contract import qos_profile
from teleop_common.drops import Drops
from teleop_common.node_runner import run_node
from teleop_common.param_spec import Param, ParameterError
from teleop_common.queued import queued
from teleop_common.ros_convert import sent_time
from teleop_common.ros_params import declare_parameters

from .bag import BagInUse, BagWriter

NODE_NAME = 'session_recorder'
# Queue depth of every recorded topic: a burst while a chunk is compressed must not drop
# messages (a best-effort writer does not resend them). Each callback takes the whole queue
# (teleop_common.queued): with one message per wait, at a real-time factor of 6 with two
# sessions on two cores, /odom was logged up to 13 s late and /clock lost messages.
RECORD_DEPTH = 1000
# Wall seconds between reports of topics still without a publisher at start.
READY_REPORT = 10.0

PARAMS = (
    Param('bag_dir', str, 'Folder the bag folder is created in.'),
    Param('name', str, 'Bag name (folder <bag_dir>/<name>); empty: session-<UTC time>.'),
    Param('topics', list, 'Contract topics to record (default: all but the raw camera).'),
    Param('split_seconds', float, 'Close a bag file and start the next after this much log '
          'time (s); a kill loses at most the open file\'s last chunk.', 1.0, 3600.0),
    Param('chunk_kb', int, 'MCAP chunk size (KiB).', 1, 65536),
    Param('flush_period', float, 'Wall seconds between flushes of the open chunk to disk: '
          'a kill loses at most this much.', 0.05, 10.0),
    Param('resume', bool, 'When the bag exists (a restarted recorder), repair it and add '
          'new splits to it; false: refuse to start.'),
    Param('ready_topics', list, 'Recorded topics that must have a matched publisher before '
          'the recorder logs that it is ready (scripts start simulated time after that).'),
    Param('status_period', float, 'Wall seconds between status lines; 0 disables them.',
          0.0, 3600.0),
)


class SessionRecorderNode(Node):
    """Writes every message of the recorded topics into the bag."""

    def __init__(self, context=None):
        super().__init__(NODE_NAME, context=context)
        p = declare_parameters(self, PARAMS)
        unknown = [t for t in p['topics'] if t not in TOPICS]
        if unknown:
            raise ParameterError(f"parameter 'topics': {unknown} are not contract topics; "
                                 f'expected some of {sorted(TOPICS)}')
        name = p['name'] or 'session-' + datetime.now(timezone.utc).strftime('%Y%m%d-%H%M%S')
        topics = {t: TOPICS[t] for t in p['topics']}
        try:
            self.bag = BagWriter(p['bag_dir'], name, topics, p['split_seconds'],
                                 p['chunk_kb'] * 1024, resume=p['resume'])
        except FileExistsError as exc:
            raise ParameterError(f"parameter 'resume' is false and {exc}") from None
        except BagInUse as exc:
            raise ParameterError(str(exc)) from None
        self.dropped = Drops(self.get_logger())
        if self.bag.recovered is not None:
            self.get_logger().warning(
                f'continuing the bag {self.bag.directory} (a restart): '
                f'{sum(self.bag.counts.values())} messages in {len(self.bag.closed_files)} '
                f'files, {self.bag.recovered} of them recovered from a cut-off split')
        unrecorded = [t for t in p['ready_topics'] if t not in topics]
        if unrecorded:
            raise ParameterError(f"parameter 'ready_topics': {unrecorded} are not recorded; "
                                 f"expected some of the 'topics' parameter")
        self._early = []
        self._subs = {topic: self.create_subscription(
            message_class(type_name), topic,
            lambda data, info, t=topic: self._on_message(t, data, info),
            qos_profile(kind, RECORD_DEPTH), raw=True)
            for topic, (type_name, kind) in topics.items()}
        self._ready_topics = p['ready_topics']
        self._waiting_since, self._next_report = time.monotonic(), READY_REPORT
        self._ready_timer = self.create_timer(0.1, self._check_ready,
                                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.create_timer(p['flush_period'], self._flush,
                          clock=Clock(clock_type=ClockType.STEADY_TIME))
        if p['status_period'] > 0:
            self.create_timer(p['status_period'], self._status,
                              clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'recording {len(topics)} topics into {self.bag.directory}')

    def _unmatched(self):
        """Recorded topics whose publishers are not all matched yet: every ready topic
        needs one, every other topic as many as the graph shows."""
        return sorted(t for t, sub in self._subs.items()
                      if sub.get_publisher_count() < max(int(t in self._ready_topics),
                                                         self.count_publishers(t)))

    def _check_ready(self):
        # A publisher matched late loses what it published before (reliable volatile
        # topics are not resent): the session starts only once every one is matched.
        missing = self._unmatched()
        waited = time.monotonic() - self._waiting_since
        if not missing:
            self._ready_timer.cancel()
            self.get_logger().info(f'publishers matched on every recorded topic after '
                                   f'{waited:.1f} s: ready')
        elif waited >= self._next_report:
            self._next_report += READY_REPORT
            self.get_logger().warning(f'still waiting for publishers on {missing}')

    def _on_message(self, topic, data, info):
        self._record(topic, data, info)
        for data, info in queued(self._subs[topic], RECORD_DEPTH):
            self._record(topic, data, info)

    def _record(self, topic, data, info):
        # The publish time is the DDS source timestamp, as rosbag2 records it: the order in
        # which messages were sent, whatever order they arrived in (the intent filter
        # orders /mi/loa among the poses by it).
        sent = sent_time(info)
        now = self.get_clock().now().nanoseconds
        if now <= 0:
            self._early.append((topic, data, sent))
            return
        for early_topic, early_data, early_sent in self._early:
            self._write(early_topic, early_data, now, early_sent)
        self._early.clear()
        jumps = self.bag.clock_jumps
        self._write(topic, data, now, sent)
        if self.bag.clock_jumps > jumps:
            self.get_logger().warning(f'the clock went back to {now * 1e-9:.2f} s: the bag '
                                      'goes on in a new split')

    def _write(self, topic, data, now, sent):
        # A full disk or a folder taken away must not stop the recording of what still
        # can be written: the message is counted and the bag goes on (a failed metadata
        # write is redone at the next split).
        try:
            self.bag.write(topic, data, now, sent)
        except OSError as exc:
            self.dropped.drop('unwritten', f'could not write a {topic} message: {exc}')

    def _flush(self):
        try:
            self.bag.flush()
        except OSError as exc:
            self.dropped.drop('unflushed', f'could not flush the bag: {exc}')

    def _status(self):
        counts = self.bag.counts
        self.get_logger().info(f'{sum(counts.values())} messages, {len(self.bag.closed_files)}'
                               f' closed files; ' + ', '.join(
                                   f'{t} {n}' for t, n in sorted(counts.items())))

    def on_shutdown(self):
        self.close_bag()

    def close_bag(self):
        if self._early:
            for topic, data, sent in self._early:
                self._write(topic, data, 0, sent)
            self._early.clear()
        try:
            self.bag.close()
        except OSError as exc:
            self.get_logger().error(f'could not close the bag {self.bag.directory}: {exc}')
            return
        counts = self.bag.counts
        self.get_logger().info(f'bag {self.bag.directory}: {sum(counts.values())} messages on '
                               f'{len(counts)} topics'
                               + (f'; not written: {dict(self.dropped)}' if self.dropped else ''))


def main(args=None):
    return run_node(SessionRecorderNode, NODE_NAME, args)


if __name__ == '__main__':
    sys.exit(main())
