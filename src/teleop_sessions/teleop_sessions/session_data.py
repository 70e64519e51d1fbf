"""A recorded session read back from its bag.

:func:`load_session` returns plain timelines (seconds, numpy arrays) of what the
evaluation needs; a bag left by a killed recorder is repaired first. Records are read with
the ``mcap`` library (ten times faster here than rosbags' reader) and decoded with
rosbags' CDR typestore (except the few fields read of /pose, /odom, the commands and
/expert/path, below): nothing of the writer's code is used to read. No rclpy here.
"""
from dataclasses import dataclass, field
import os
import struct

import numpy as np
from mcap.reader import make_reader
from mcap.data_stream import ReadDataStream
from mcap.records import Chunk
from mcap.stream_reader import get_chunk_data_stream
from rosbags.typesys import get_typestore, Stores
import yaml

from teleop_common.cdr import odom_stamp_speed, path_end, pose_stamped, twist_drive
from teleop_common.map_io import OccupancyMap
from teleop_common.scenario import load_scenario

from .bag import repair_bag

NEEDED = ('/pose', '/clicked_point', '/goal_pose', '/intent/goals', '/intent/goal_names',
          '/intent/belief', '/intent/goal', '/operator/true_goal', '/mi/loa',
          '/mi/loa_request', '/mi/loa_change', '/mi/error', '/mi/error_ema', '/mi/decision',
          '/expert/cmd_vel', '/expert/path', '/teleop/cmd_vel', '/odom', '/sim/collisions',
          '/map')
_TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
_LOADER = getattr(yaml, 'CSafeLoader', yaml.SafeLoader)


def _seconds(stamp):
    return stamp.sec + stamp.nanosec * 1e-9


@dataclass
class Session:
    """Timelines of one session; times are seconds of simulated time."""

    path: str
    info: dict
    scenario: object
    poses: np.ndarray = None            # (n, 4): stamp, x, y, yaw
    events: list = field(default_factory=list)   # (kind, log time, payload) in bag order
    mi_inputs: list = field(default_factory=list)  # (kind, log time, payload, sent): MI inputs
    goal_sets: list = field(default_factory=list)   # (stamp, names, xy)
    live_beliefs: list = field(default_factory=list)  # (log time, belief array)
    live_goals: list = field(default_factory=list)    # (log time, goal index the node named)
    truth: list = field(default_factory=list)       # (log time, goal index)
    loa: list = field(default_factory=list)         # (log time, loa)
    loa_requests: list = field(default_factory=list)
    loa_changes: list = field(default_factory=list)
    mi: dict = field(default_factory=dict)          # name -> (n, 2) log time, value
    expert_speed: np.ndarray = None     # (n, 2): log time, linear.x
    teleop_speed: np.ndarray = None
    odom_speed: np.ndarray = None       # (n, 2): stamp, linear.x
    collisions: int = 0
    collision_times: list = field(default_factory=list)   # log time of each new contact
    grid: OccupancyMap = None
    # The live filter's map_frame, as its goal sets were stamped: the frame the poses and
    # clicks it took are in.
    map_frame: str = 'map'
    start: float = 0.0
    end: float = 0.0
    repaired: int = 0

    @property
    def duration(self):
        return self.end - self.start


def _messages(path, listed):
    """(topic, type, log time ns, publish time ns, raw) of the needed topics, split file by
    split file, in the order the recorder wrote them (arrival order: no re-sorting needed,
    or wanted)."""
    for name in listed:
        with open(os.path.join(path, name), 'rb') as handle:
            summary = make_reader(handle).get_summary()
            if summary is None or not summary.chunk_indexes:
                handle.seek(0)
                yield from _messages_generic(handle)
                continue
            wanted = {cid: (ch.topic, summary.schemas[ch.schema_id].name)
                      for cid, ch in summary.channels.items() if ch.topic in NEEDED}
            # Chunk by chunk from the summary's index, in file order, skipping the message
            # index records between them (as long to parse as the messages).
            for index in sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
                handle.seek(index.chunk_start_offset + 9)      # opcode and record length
                chunk = Chunk.read(ReadDataStream(handle))
                stream, size = get_chunk_data_stream(chunk)
                yield from _chunk_messages(stream.read(size), wanted)


def _messages_generic(handle):
    """The same through mcap's message iterator, for a file without a summary section."""
    for schema, channel, message in make_reader(handle).iter_messages(
            topics=list(NEEDED), log_time_order=False):
        yield channel.topic, schema.name, message.log_time, message.publish_time, \
            message.data


_MESSAGE = 0x05


def _chunk_messages(data, wanted):
    """The Message records of ``wanted`` channels in a decompressed chunk. mcap's reader
    builds an object for every record of every topic; a session's bag is mostly topics
    the evaluation does not read (/clock, /scan, the camera), so this walks the records
    by their length prefix and unpacks only the wanted ones (MCAP spec: opcode, uint64
    length; a Message is channel id, sequence, log time, publish time, data)."""
    pos, end = 0, len(data)
    while pos < end:
        opcode, length = struct.unpack_from('<BQ', data, pos)
        body = pos + 9
        if opcode == _MESSAGE:
            channel = struct.unpack_from('<H', data, body)[0]
            if channel in wanted:
                log_time, publish_time = struct.unpack_from('<QQ', data, body + 6)
                yield (*wanted[channel], log_time, publish_time, data[body + 22:body + length])
        pos = body + length


def _series(rows):
    return np.asarray(rows, dtype=float).reshape(-1, 2)


def load_session(path):
    """Read a session folder (bag + session.yaml + scenario.yaml)."""
    repaired = 0

    def listed_files():
        with open(os.path.join(path, 'metadata.yaml'), encoding='utf-8') as handle:
            return yaml.load(handle, Loader=_LOADER)['rosbag2_bagfile_information'][
                'relative_file_paths']
    listed = listed_files()
    if any(f.endswith('.mcap') and f not in listed for f in os.listdir(path)):
        repaired = repair_bag(path)
        listed = listed_files()
    info = {}
    if os.path.exists(os.path.join(path, 'session.yaml')):
        with open(os.path.join(path, 'session.yaml'), encoding='utf-8') as handle:
            info = yaml.safe_load(handle) or {}
    scenario_file = os.path.join(path, 'scenario.yaml')
    scenario = load_scenario(scenario_file) if os.path.exists(scenario_file) else None
    s = Session(path, info, scenario, repaired=repaired)
    poses, expert, teleop, odom = [], [], [], []
    mi = {'/mi/error': [], '/mi/error_ema': [], '/mi/decision': []}
    names_by_time = []
    times = []
    for topic, msgtype, log_ns, publish_ns, raw in _messages(path, listed):
        t = log_ns * 1e-9
        times.append(t)
        # The recorder writes the DDS source timestamp as the publish time; earlier ones
        # wrote the log time there (no send time known).
        sent = publish_ns if publish_ns != log_ns else None
        if topic == '/pose':
            row, frame = pose_stamped(raw)
            poses.append(row)
            s.events.append(('pose', t, (row, frame, sent)))
            s.mi_inputs.append(('pose', t, row[:3], sent))
            continue
        if topic == '/expert/cmd_vel':
            speed = twist_drive(raw)[0]
            expert.append((t, speed))
            s.mi_inputs.append(('expert', t, speed, sent))
            continue
        if topic == '/teleop/cmd_vel':
            linear, angular = twist_drive(raw)
            teleop.append((t, linear))
            s.events.append(('command', t, (linear, angular, sent)))
            continue
        if topic == '/odom':
            row = odom_stamp_speed(raw)
            odom.append(row)
            s.mi_inputs.append(('odom', t, row, sent))
            continue
        if topic == '/expert/path':
            s.mi_inputs.append(('path', t, path_end(raw), sent))
            continue
        msg = _TYPESTORE.deserialize_cdr(raw, msgtype)
        if topic in ('/clicked_point', '/goal_pose'):
            point = msg.point if topic == '/clicked_point' else msg.pose.position
            s.events.append(('click', t, (point.x, point.y, _seconds(msg.header.stamp),
                                          msg.header.frame_id)))
        elif topic == '/intent/goals':
            xy = np.array([(p.position.x, p.position.y) for p in msg.poses])
            if not s.goal_sets and msg.header.frame_id:
                s.map_frame = msg.header.frame_id
            s.goal_sets.append([_seconds(msg.header.stamp), None, xy])
            s.mi_inputs.append(('goals', t, xy, sent))
        elif topic == '/intent/goal_names':
            names_by_time.append((t, tuple(msg.data.split('\n'))))
        elif topic == '/intent/belief':
            s.live_beliefs.append((t, np.asarray(msg.data, dtype=float)))
            s.mi_inputs.append(('belief', t, s.live_beliefs[-1][1], sent))
        elif topic == '/intent/goal':
            s.live_goals.append((t, int(msg.data)))
        elif topic == '/operator/true_goal':
            s.truth.append((t, int(msg.data)))
        elif topic == '/mi/loa':
            s.loa.append((t, int(msg.data)))
            s.events.append(('loa', t, (int(msg.data), sent)))
            s.mi_inputs.append(('loa', t, int(msg.data), sent))
        elif topic == '/mi/loa_request':
            s.loa_requests.append((t, int(msg.data)))
        elif topic == '/mi/loa_change':
            if msg.data:
                s.loa_changes.append(t)
        elif topic in mi:
            mi[topic].append((t, msg.data))
        elif topic == '/sim/collisions':
            count = int(msg.data)
            s.collision_times += [t] * max(0, count - s.collisions)
            s.collisions = max(s.collisions, count)
        elif topic == '/map' and s.grid is None:
            shape = (msg.info.height, msg.info.width)
            data = np.asarray(msg.data, dtype=np.int8).reshape(shape)
            s.grid = OccupancyMap(data, msg.info.resolution, msg.info.origin.position.x,
                                  msg.info.origin.position.y)
    # Names and positions are published together at each (re)start of the filter.
    for k, entry in enumerate(s.goal_sets):
        entry[1] = names_by_time[k][1] if k < len(names_by_time) else \
            tuple(f'G{i + 1}' for i in range(len(entry[2])))
    s.poses = np.asarray(poses, dtype=float).reshape(-1, 4)
    s.expert_speed, s.teleop_speed, s.odom_speed = _series(expert), _series(teleop), \
        _series(odom)
    s.mi = {k.split('/')[-1]: _series(v) for k, v in mi.items()}
    if s.truth:
        s.start = s.truth[0][0]
    elif len(s.poses):
        s.start = float(s.poses[0, 0])
    s.end = max(times) if times else 0.0
    return s
