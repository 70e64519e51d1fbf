"""Conversions between plain values and standard ROS messages (no rclpy needed)."""
from array import array
import math

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Quaternion
from nav_msgs.msg import OccupancyGrid
import numpy as np

from .map_io import OccupancyMap


def typed_array(values, typecode):
    """An array.array for a message sequence field; a memory copy, not per-item checks."""
    out = array(typecode)
    out.frombytes(np.ascontiguousarray(values, dtype=np.dtype(typecode)).tobytes())
    return out


def to_stamp(seconds):
    """A builtin_interfaces/Time from seconds (rounded to the nanosecond)."""
    total = int(round(seconds * 1e9))
    return Time(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)


def from_stamp(stamp):
    """Seconds from a builtin_interfaces/Time."""
    return stamp.sec + stamp.nanosec * 1e-9


def yaw_to_quaternion(yaw):
    return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))


def quaternion_to_yaw(q):
    """Yaw (rotation about z) of a quaternion; the roll and pitch are ignored."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def occupancy_to_msg(grid, frame_id, stamp_seconds=0.0):
    """A nav_msgs/OccupancyGrid from an :class:`OccupancyMap`."""
    msg = OccupancyGrid()
    msg.header.frame_id = frame_id
    msg.header.stamp = to_stamp(stamp_seconds)
    msg.info.map_load_time = msg.header.stamp
    msg.info.resolution = float(grid.resolution)
    msg.info.width = grid.width
    msg.info.height = grid.height
    msg.info.origin.position.x = float(grid.origin_x)
    msg.info.origin.position.y = float(grid.origin_y)
    msg.info.origin.orientation.w = 1.0
    msg.data = typed_array(grid.data.ravel(), 'b')
    return msg


def msg_to_occupancy(msg):
    """An :class:`OccupancyMap` from a nav_msgs/OccupancyGrid; ValueError if unusable."""
    info = msg.info
    if info.width == 0 or info.height == 0:
        raise ValueError('map has no cells')
    if len(msg.data) != info.width * info.height:
        raise ValueError(f'map data has {len(msg.data)} cells, expected '
                         f'{info.width} x {info.height}')
    yaw = quaternion_to_yaw(info.origin.orientation)
    if abs(yaw) > 1e-6:
        raise ValueError(f'a rotated map origin (yaw {yaw:.3f}) is not supported')
    data = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    return OccupancyMap(data, float(info.resolution), float(info.origin.position.x),
                        float(info.origin.position.y))


def planar_pose(msg, frame_id):
    """(x, y, yaw) of a geometry_msgs/PoseStamped in ``frame_id``; None if it is in another
    frame or not finite."""
    if msg.header.frame_id != frame_id:
        return None
    pose = (msg.pose.position.x, msg.pose.position.y, quaternion_to_yaw(msg.pose.orientation))
    return pose if all(math.isfinite(v) for v in pose) else None


def usable_pose(msg, frame_id, dropped):
    """:func:`planar_pose`, or None with the refusal counted in ``dropped`` (a Drops)."""
    pose = planar_pose(msg, frame_id)
    if pose is None:
        dropped.drop('pose', f'ignored a /pose in frame {msg.header.frame_id!r} or not finite')
    return pose


def now_seconds(node):
    """The node's clock (simulated time with use_sim_time) in seconds."""
    return node.get_clock().now().nanoseconds * 1e-9


def sent_time(info):
    """The DDS source timestamp (ns) in the message info rclpy passes to a two-argument
    callback; None where the middleware gives none."""
    return info.get('source_timestamp') or None
