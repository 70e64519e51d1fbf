"""A few fields read straight from CDR-serialized messages, without deserializing the rest.
rclpy is imported only by :func:`read_poses`."""
import math
import struct

# rosbags deserialises a whole message into Python objects: for the messages the
# evaluator reads at length (/pose and /odom at 50 Hz, commands, /expert/path with every
# pose) that is most of a session's load time, and the evaluator wants a few numbers of
# each; rclpy's deserializing of a long path or goal set is what the navigator, the MI, the
# expert and the intent filter spare. These read just those from the CDR bytes
# (little-endian, offsets aligned from the byte after the 4-byte encapsulation header);
# teleop_sessions' test_session_data checks them against rosbags.
ALIGN_BASE = 4


def string_end(raw, pos):
    """Offset after the CDR string at ``pos`` (4-aligned uint32 length, then the bytes)."""
    pos = aligned(pos, 4)
    return pos + 4 + struct.unpack_from('<I', raw, pos)[0]


def aligned(pos, size):
    return pos + (-(pos - ALIGN_BASE) % size)


def odom_stamp_speed(raw):
    """(header stamp in s, twist.twist.linear.x) of a CDR nav_msgs/Odometry."""
    sec, nanosec = struct.unpack_from('<iI', raw, ALIGN_BASE)
    pos = string_end(raw, string_end(raw, ALIGN_BASE + 8))   # frame_id, child_frame_id
    pos = aligned(pos, 8) + 7 * 8 + 36 * 8                   # pose, its covariance
    return sec + nanosec * 1e-9, struct.unpack_from('<d', raw, pos)[0]


def header_frame(raw):
    """(frame_id, the offset after it) of a CDR message that begins with a std_msgs/Header."""
    start = aligned(ALIGN_BASE + 8, 4) + 4
    pos = string_end(raw, ALIGN_BASE + 8)
    return raw[start:pos - 1].decode(), pos                      # without the NUL


def pose_stamped(raw):
    """((stamp in s, x, y, yaw), frame_id) of a CDR geometry_msgs/PoseStamped."""
    sec, nanosec = struct.unpack_from('<iI', raw, ALIGN_BASE)
    frame, pos = header_frame(raw)
    x, y, _, qx, qy, qz, qw = struct.unpack_from('<7d', raw, aligned(pos, 8))
    yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    return (sec + nanosec * 1e-9, x, y, yaw), frame


def twist_drive(raw):
    """(linear.x, angular.z) of a CDR geometry_msgs/Twist."""
    return struct.unpack_from('<d', raw, ALIGN_BASE)[0], \
        struct.unpack_from('<d', raw, ALIGN_BASE + 40)[0]


def _poses(raw):
    """(number of poses, offset after that number) of a CDR nav_msgs/Path or
    geometry_msgs/PoseArray (each a Header, then its pose sequence)."""
    pos = aligned(string_end(raw, ALIGN_BASE + 8), 4)
    return struct.unpack_from('<I', raw, pos)[0], pos + 4


def path_end(raw):
    """(x, y) of the last pose of a CDR nav_msgs/Path, None for an empty path."""
    count, pos = _poses(raw)
    end = None
    unpack = struct.unpack_from
    for _ in range(count):
        # Each pose: 4-aligned stamp (8 bytes) and frame_id length, then 8-aligned doubles
        # (aligned from byte 4, as aligned; for 4 that is the same as from 0). Inlined:
        # this runs for every pose of every path.
        pos += -pos % 4 + 8
        pos += 4 + unpack('<I', raw, pos)[0]
        end = pos + (-(pos - ALIGN_BASE) % 8)
        pos = end + 7 * 8
    return None if end is None else unpack('<2d', raw, end)


def pose_count(raw):
    """Number of poses of a CDR nav_msgs/Path or geometry_msgs/PoseArray, read from before
    the first pose; ``ValueError`` for bytes too short to hold it."""
    try:
        return _poses(raw)[0]
    except struct.error as exc:
        raise ValueError(f'not a CDR Path or PoseArray ({len(raw)} bytes): {exc}') from None


def read_poses(raw, msg_type, limit):
    """(message, number of poses) of a CDR nav_msgs/Path or geometry_msgs/PoseArray
    (``msg_type``); the message is None, and is not deserialized, when it holds more than
    ``limit`` poses: rclpy takes seconds for tens of thousands, and a node's callbacks
    wait meanwhile. ``ValueError`` for bytes that do not deserialize. Imports rclpy."""
    from rclpy.serialization import deserialize_message
    count = pose_count(raw)
    if count > limit:
        return None, count
    try:
        return deserialize_message(raw, msg_type), count
    except RuntimeError as exc:                 # rclpy's RMWError is a RuntimeError
        raise ValueError(f'does not deserialize ({len(raw)} bytes): {exc}') from None


def path_frame_end(raw):
    """(frame_id, (x, y) of the last pose or None) of a CDR nav_msgs/Path, whatever its
    length, without deserializing it; ``ValueError`` for bytes that do not hold one."""
    try:
        return header_frame(raw)[0], path_end(raw)
    except (struct.error, UnicodeDecodeError) as exc:
        raise ValueError(f'not a CDR nav_msgs/Path ({len(raw)} bytes): {exc}') from None
