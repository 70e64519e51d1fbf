"""rosbag2-compatible MCAP bags that survive the recorder being killed.

A bag is a folder ``<dir>/<name>/`` with split files ``<name>_<k>.mcap`` (ros2 profile,
ros2msg schemas, CDR messages) and a rosbag2 ``metadata.yaml``. A split is closed (index
and footer written) every ``split_seconds`` of log time and the metadata rewritten to list
it, atomically; the open split's chunk is also completed and flushed at every
:meth:`BagWriter.flush` (the recorder calls it twice a second), so a kill loses at most the
messages since the last flush, and :func:`repair_bag` recovers the complete chunks of the
open split. A restarted recorder repairs the bag and adds splits to it. While a writer has
a bag open it holds a lock on ``<dir>/<name>/.recording`` (released by the OS if it is
killed): a second writer, or a repair that would rewrite the split being written, is
refused with :class:`BagInUse`.

Message definitions come from rosbags' typestore (the ROS 2 Jazzy types, in the form
rosbag2 stores them); records are written with the ``mcap`` library. rosbags' own rosbag2
Writer is not used because it is not crash-safe here: killed with SIGKILL after 4 s and
more than 1000 messages, it left a 0-byte .mcap and no metadata.yaml (everything lost),
and it cannot add splits to an existing bag. mcap-ros2-support's writer serialises
message objects itself, while the recorder receives messages already serialised. No rclpy.
"""
from collections import Counter
import contextlib
import fcntl
import heapq
import os
import re

from mcap.exceptions import McapError
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer
from rosbags.typesys import get_typestore, Stores
import yaml

from teleop_common.contract import rosbag2_qos_yaml

_LIBRARY = 'shared_control session_recorder'
_TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def message_definition(type_name):
    """The full ros2msg definition of a type ('pkg/msg/Name'), dependencies appended."""
    if type_name not in _TYPESTORE.types:
        raise LookupError(f'no message definition for {type_name} in the ROS 2 Jazzy types')
    return _TYPESTORE.generate_msgdef(type_name, ros_version=2)[0]


class _Split:
    """One open MCAP file."""

    def __init__(self, path, topics, definitions, chunk_size):
        self.handle = open(path, 'wb')
        self.writer = Writer(self.handle, chunk_size=chunk_size,
                             compression=CompressionType.ZSTD)
        self.writer.start(profile='ros2', library=_LIBRARY)
        self.channels = {}
        for topic, (type_name, qos) in topics.items():
            schema = self.writer.register_schema(type_name, 'ros2msg',
                                                 definitions[type_name].encode())
            self.channels[topic] = self.writer.register_channel(
                topic, 'cdr', schema, {'offered_qos_profiles': rosbag2_qos_yaml(qos)})
        self.path = path
        self.count = 0
        self.start = None
        self.end = None

    def write(self, topic, data, log_time, publish_time=None):
        self.writer.add_message(self.channels[topic], log_time, data,
                                log_time if publish_time is None else publish_time, self.count)
        # Chunks are buffered in memory until complete; a completed one goes to the OS now
        # (a no-op otherwise), so that a killed recorder leaves whole chunks behind.
        self.handle.flush()
        self.count += 1
        self.start = log_time if self.start is None else min(self.start, log_time)
        self.end = log_time if self.end is None else max(self.end, log_time)

    def flush(self):
        self.writer.flush()

    def close(self):
        self.writer.finish()
        self.handle.close()


def _ns(value):
    return int(value or 0)


def write_metadata(directory, topics, files, counts):
    """rosbag2 metadata.yaml (version 5) for the listed split files, written atomically.

    ``topics`` maps a topic to (type name, offered_qos_profiles text).
    """
    starts = [f['start'] for f in files if f['start'] is not None]
    ends = [f['end'] for f in files if f['end'] is not None]
    start = min(starts) if starts else 0
    info = {
        'version': 5,
        'storage_identifier': 'mcap',
        'duration': {'nanoseconds': (max(ends) - start) if ends else 0},
        'starting_time': {'nanoseconds_since_epoch': start},
        'message_count': sum(counts.values()),
        'topics_with_message_count': [
            {'topic_metadata': {'name': topic, 'type': type_name,
                                'serialization_format': 'cdr',
                                'offered_qos_profiles': qos},
             'message_count': counts.get(topic, 0)}
            for topic, (type_name, qos) in sorted(topics.items())],
        'compression_format': '',
        'compression_mode': '',
        'relative_file_paths': [os.path.basename(f['path']) for f in files],
        'files': [{'path': os.path.basename(f['path']),
                   'starting_time': {'nanoseconds_since_epoch': _ns(f['start'])},
                   'duration': {'nanoseconds': _ns(f['end']) - _ns(f['start'])},
                   'message_count': f['count']} for f in files],
    }
    path = os.path.join(directory, 'metadata.yaml')
    with open(path + '.tmp', 'w', encoding='utf-8') as handle:
        yaml.safe_dump({'rosbag2_bagfile_information': info}, handle, sort_keys=False)
    os.replace(path + '.tmp', path)


# ns of log time: the recorder receives a message at most this long after others sent
# later (its queues lag on a loaded machine: 2 s of simulated time has been seen at a
# real-time factor of 6).
SEND_ORDER_WINDOW = 10_000_000_000


def send_order(records, window=SEND_ORDER_WINDOW):
    """``records`` (tuples whose third and fourth items are the log and publish times, ns;
    in log-time order) in the order they were sent, as far as ``window`` ns of log time
    reaches; unchanged from the first record with no send time on (publish time = log
    time: an earlier recorder's)."""
    records = iter(records)
    heap = []
    for k, record in enumerate(records):
        log_ns, publish_ns = record[2], record[3]
        if publish_ns == log_ns:
            while heap:
                yield heapq.heappop(heap)[2]
            yield record
            yield from records
            return
        while heap and heap[0][2][2] < log_ns - window:
            yield heapq.heappop(heap)[2]
        heapq.heappush(heap, (publish_ns, k, record))
    while heap:
        yield heapq.heappop(heap)[2]


LOCK_FILE = '.recording'


class BagInUse(RuntimeError):
    """The bag is open in a live writer (a session still being recorded)."""


def recording(directory):
    """True while a :class:`BagWriter`, in this process or another, has the bag open."""
    try:
        fd = os.open(os.path.join(directory, LOCK_FILE), os.O_RDONLY)
    except FileNotFoundError:
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)
    return False


class BagWriter:
    """Writes serialized messages of the given topics into a split, crash-safe bag.

    ``topics`` maps a topic name to (type name, :class:`~teleop_common.contract.QosKind`).
    A kill loses at most the messages written since the last :meth:`flush` (or the chunk
    being filled, ``chunk_size`` bytes, if that comes first). With ``resume``, an existing
    bag of the same topics is repaired and continued in new splits (``recovered`` tells how
    many messages the repair gave back); otherwise an existing bag is refused.
    """

    def __init__(self, directory, name, topics, split_seconds=10.0, chunk_size=64 * 1024,
                 resume=False):
        if not split_seconds > 0:
            raise ValueError(f'split_seconds must be positive, got {split_seconds}')
        self.directory = os.path.join(directory, name)
        self.name = name
        self.topics = dict(topics)
        self._described = {topic: (type_name, rosbag2_qos_yaml(qos))
                           for topic, (type_name, qos) in self.topics.items()}
        self.definitions = {t: message_definition(t) for t, _ in self.topics.values()}
        self.split_ns = int(split_seconds * 1e9)
        self.chunk_size = chunk_size
        self.counts = Counter()
        self.closed_files = []
        self.recovered = None
        self.clock_jumps = 0
        self._split = None
        self._split_started = None
        self._next_index = 0
        if os.path.exists(os.path.join(self.directory, 'metadata.yaml')) and not resume:
            raise FileExistsError(f'{self.directory} already holds a bag')
        os.makedirs(self.directory, exist_ok=True)
        # A file object, so that a writer dropped without close() lets go as a killed
        # recorder does.
        self._lock = open(os.path.join(self.directory, LOCK_FILE), 'a', encoding='utf-8')
        try:
            fcntl.flock(self._lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise BagInUse(f'{self.directory} is being written by another recorder') from None
        try:
            if os.path.exists(os.path.join(self.directory, 'metadata.yaml')):
                self._resume()
            write_metadata(self.directory, self._described, self.closed_files, self.counts)
        except BaseException:
            self._unlock()
            raise

    def _resume(self):
        info = _read_metadata(self.directory)
        theirs = {e['topic_metadata']['name']: e['topic_metadata']['type']
                  for e in info['topics_with_message_count']}
        ours = {topic: type_name for topic, (type_name, _) in self.topics.items()}
        if theirs != ours:
            raise ValueError(f'{self.directory} records other topics ({sorted(theirs)}); '
                             f'cannot continue it with {sorted(ours)}')
        self.recovered = _repair(self.directory)
        info = _read_metadata(self.directory)
        self.counts.update({e['topic_metadata']['name']: e['message_count']
                            for e in info['topics_with_message_count']})
        for f in info['files']:
            start = f['starting_time']['nanoseconds_since_epoch']
            self.closed_files.append({'path': os.path.join(self.directory, f['path']),
                                      'start': start, 'end': start + f['duration']['nanoseconds'],
                                      'count': f['message_count']})
        self._next_index = 1 + max((_split_index(self.name, p) for p in
                                    os.listdir(self.directory)), default=-1)

    def _open_split(self, log_time):
        path = os.path.join(self.directory, f'{self.name}_{self._next_index}.mcap')
        self._next_index += 1
        self._split = _Split(path, self.topics, self.definitions, self.chunk_size)
        self._split_started = log_time

    def _close_split(self):
        split, self._split = self._split, None
        split.close()
        self.closed_files.append({'path': split.path, 'start': split.start, 'end': split.end,
                                  'count': split.count})
        write_metadata(self.directory, self._described, self.closed_files, self.counts)

    def write(self, topic, data, log_time, publish_time=None):
        """Append one serialized message (bytes) of ``topic`` at ``log_time`` (ns), sent at
        ``publish_time`` (ns; None: unknown, recorded as ``log_time``)."""
        if topic not in self.topics:
            raise KeyError(f'topic {topic!r} is not recorded in this bag')
        if self._split is None:
            self._open_split(log_time)
        elif not 0 <= log_time - self._split_started < self.split_ns:
            # Time ran out for this split, or jumped back before its start (a restarted
            # simulator): either way the next messages go into a new split.
            self.clock_jumps += log_time < self._split_started
            self._close_split()
            self._open_split(log_time)
        self._split.write(topic, data, log_time, publish_time)
        self.counts[topic] += 1

    def flush(self):
        """Complete the open split's chunk and hand it to the OS: what a kill would keep."""
        if self._split is not None:
            self._split.flush()

    def close(self):
        if self._split is not None:
            self._close_split()
        else:
            write_metadata(self.directory, self._described, self.closed_files, self.counts)
        self._unlock()

    def _unlock(self):
        if self._lock is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(os.path.join(self.directory, LOCK_FILE))
            self._lock.close()
            self._lock = None


def _read_metadata(directory):
    with open(os.path.join(directory, 'metadata.yaml'), encoding='utf-8') as handle:
        return yaml.safe_load(handle)['rosbag2_bagfile_information']


def _split_index(name, filename):
    """k of '<name>_<k>.mcap', -1 for any other file."""
    match = re.fullmatch(re.escape(name) + r'_(\d+)\.mcap', filename)
    return int(match.group(1)) if match else -1


def _records(path):
    """Schemas, channels and messages of an MCAP file, up to where it is cut off."""
    schemas, channels, messages = {}, {}, []
    try:
        with open(path, 'rb') as handle:
            for record in StreamReader(handle, skip_magic=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Message):
                    messages.append(record)
    except (McapError, EOFError, ValueError, OSError, IndexError):
        pass                     # the cut: everything before it is kept
    return schemas, channels, messages


def repair_bag(directory):
    """Make a bag left by a killed recorder complete: rewrite unlisted or cut-off split
    files from the messages they still hold, then rewrite metadata.yaml.

    Returns the number of messages recovered from such files. Refused (:class:`BagInUse`)
    while a writer has the bag open: its open split is not cut off, only still growing.
    """
    if recording(directory):
        raise BagInUse(f'{directory} is still being recorded; evaluate it once its session '
                       'has ended')
    return _repair(directory)


def _repair(directory):
    info = _read_metadata(directory)
    described = [e['topic_metadata'] for e in info['topics_with_message_count']]
    topics = {m['name']: (m['type'], m.get('offered_qos_profiles', '')) for m in described}
    listed = {f['path']: f for f in info.get('files', [])}
    name = os.path.basename(os.path.normpath(directory))
    files, recovered = [], 0
    counts = Counter()
    splits = sorted((p for p in os.listdir(directory) if _split_index(name, p) >= 0),
                    key=lambda p: _split_index(name, p))
    for split in splits:
        path = os.path.join(directory, split)
        schemas, channels, messages = _records(path)
        for message in messages:
            counts[channels[message.channel_id].topic] += 1
        start = min((m.log_time for m in messages), default=None)
        end = max((m.log_time for m in messages), default=None)
        if split not in listed:
            recovered += len(messages)
            _rewrite(path, schemas, channels, messages)
        if messages or split in listed:
            files.append({'path': path, 'start': start, 'end': end, 'count': len(messages)})
    write_metadata(directory, topics, files, counts)
    return recovered


def _rewrite(path, schemas, channels, messages):
    tmp = path + '.repair'
    with open(tmp, 'wb') as handle:
        writer = Writer(handle, compression=CompressionType.ZSTD)
        writer.start(profile='ros2', library=_LIBRARY + ' (repaired)')
        schema_ids = {sid: writer.register_schema(s.name, s.encoding, s.data)
                      for sid, s in schemas.items()}
        channel_ids = {cid: writer.register_channel(c.topic, c.message_encoding,
                                                    schema_ids[c.schema_id], c.metadata)
                       for cid, c in channels.items()}
        for m in messages:
            writer.add_message(channel_ids[m.channel_id], m.log_time, m.data,
                               m.publish_time, m.sequence)
        writer.finish()
    os.replace(tmp, path)
