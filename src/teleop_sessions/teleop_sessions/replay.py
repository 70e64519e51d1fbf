"""Republish a recorded session over DDS with its clock (scripts/replay.sh).

Messages go out in the order they were sent (their publish time, the DDS source
timestamp the recorder keeps; log-time order for a bag from an earlier recorder, which
kept none) with each topic's contract QoS, paced at ``--rate`` times the recorded speed;
/clock is republished as recorded (or generated from the log times every 10 ms if the bag
has none), so nodes with use_sim_time run on the session's time. A live node can then be
re-run: the intent filter with the session's parameters publishes the beliefs it
published live (it orders an LOA change among the poses by when each was sent), or, with
other parameters, what they would have given.
"""
import argparse
import os
import sys
import time

from mcap.reader import make_reader
import rclpy
from rclpy.duration import Duration
from rclpy.executors import ExternalShutdownException
from rosgraph_msgs.msg import Clock
from teleop_common.ros_convert import to_stamp
import yaml

from teleop_common.contract import message_class, TOPICS
from teleop_common.contract import qos_profile
from teleop_sessions.bag import send_order

CLOCK_STEP = 0.01     # s of log time between generated /clock messages
ACK_TIMEOUT = 5.0     # s the reliable subscribers get to acknowledge the last messages
REPLAY_DEPTH = 100    # history of a volatile topic (see publisher())


def bag_info(path):
    with open(os.path.join(path, 'metadata.yaml'), encoding='utf-8') as handle:
        return yaml.safe_load(handle)['rosbag2_bagfile_information']


def bag_records(path, topics=None):
    """(topic, type name, log time ns, publish time ns, raw) in log-time order over the
    bag's files."""
    for name in bag_info(path)['relative_file_paths']:
        with open(os.path.join(path, name), 'rb') as handle:
            for schema, channel, message in make_reader(handle).iter_messages(
                    topics=topics, log_time_order=True):
                yield (channel.topic, schema.name, message.log_time, message.publish_time,
                       message.data)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('bag', help='session folder (with metadata.yaml)')
    parser.add_argument('--rate', type=float, default=1.0, help='speed factor (default 1)')
    parser.add_argument('--topics', nargs='*', help='only these topics (default: all)')
    parser.add_argument('--no-clock', action='store_true', help='do not publish /clock')
    parser.add_argument('--delay', type=float, default=1.0,
                        help='seconds to wait for subscribers before the first message; '
                        'the wait ends once every replayed topic has one (default 1)')
    args = parser.parse_args(argv)
    if not args.rate > 0:
        parser.error('--rate must be positive')
    if not args.delay >= 0:
        parser.error('--delay must be >= 0')
    if not os.path.exists(os.path.join(args.bag, 'metadata.yaml')):
        parser.error(f'{args.bag} is not a bag folder (no metadata.yaml)')
    recorded = {t['topic_metadata']['name']: (t['topic_metadata']['type'], t['message_count'])
                for t in bag_info(args.bag)['topics_with_message_count']}
    absent = [t for t in args.topics or () if t not in recorded]
    if absent:
        parser.error(f"{args.bag} did not record {', '.join(absent)}; it has: "
                     + ', '.join(sorted(recorded)))
    rclpy.init()
    node = rclpy.create_node('session_replay')
    clock_pub = None if args.no_clock else node.create_publisher(
        Clock, '/clock', qos_profile(TOPICS['/clock'][1]))
    generate_clock = clock_pub is not None and not recorded.get('/clock', (None, 0))[1]

    def publisher(topic, type_name):
        kind = TOPICS[topic][1] if topic in TOPICS else TOPICS['/intent/belief'][1]
        # Faster than real time a reader can fall behind: a depth-1 command history would
        # drop what it has not taken yet. A latched topic keeps its depth (late joiners).
        depth = None if kind.transient_local else max(kind.depth, REPLAY_DEPTH)
        return node.create_publisher(message_class(type_name), topic, qos_profile(kind, depth))

    # Made before the first message goes out, so that subscribers match them meanwhile.
    publishers = {topic: publisher(topic, type_name)
                  for topic, (type_name, n) in recorded.items()
                  if n and topic != '/clock' and (args.topics is None or topic in args.topics)}
    clock_used = clock_pub is not None and (generate_clock or args.topics is None
                                            or '/clock' in args.topics)
    records = send_order(bag_records(args.bag, args.topics))
    count, last_clock = 0, None
    wall0 = log0 = None
    try:
        # Messages sent before a subscriber matches are lost to it (the poses, say).
        deadline = time.monotonic() + args.delay
        waiting = [*publishers.values(), *([clock_pub] if clock_used else [])]
        while time.monotonic() < deadline and \
                any(pub.get_subscription_count() == 0 for pub in waiting):
            time.sleep(0.05)
        for topic, type_name, log_ns, _, raw in records:
            t = log_ns * 1e-9
            if wall0 is None:
                wall0, log0 = time.monotonic(), t
            # A message sent before others it was logged after goes out at once.
            delay = (t - log0) / args.rate - (time.monotonic() - wall0)
            if delay > 0:
                time.sleep(delay)
            if topic == '/clock':
                if clock_pub is not None:
                    clock_pub.publish(raw)
                    count += 1
                continue
            if generate_clock and (last_clock is None or t - last_clock >= CLOCK_STEP):
                clock_pub.publish(Clock(clock=to_stamp(t)))
                last_clock = t
            if topic not in publishers:
                # Listed with no messages in a metadata.yaml that is behind its files.
                publishers[topic] = publisher(topic, type_name)
            publishers[topic].publish(raw)
            count += 1
        # The last messages (a latched map, say) reach their subscribers before the
        # publishers go.
        unacked = [topic for topic, pub in publishers.items()
                   if not pub.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT))]
        node.get_logger().info(f'replayed {count} messages of {args.bag} at {args.rate}x'
                               + (f'; not acknowledged on {unacked}' if unacked else ''))
    except (KeyboardInterrupt, ExternalShutdownException):
        node.get_logger().info(f'stopped after {count} messages')
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
