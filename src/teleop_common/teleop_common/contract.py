"""The ROS interface contract (SPEC section 3) as data: every topic, its type and QoS, and
the meaning of the level of autonomy on /mi/loa.

Every node, the recorder and the replay take topic types and QoS from here, so that
there is one table of what the system publishes and one place where QoS profiles are
built. rclpy is imported only by :func:`qos_profile`, so the table is usable without it.
"""
from dataclasses import dataclass
from enum import IntEnum
import importlib


class LOA(IntEnum):
    """Level of autonomy, as on /mi/loa."""

    STOP = 0
    TELEOP = 1
    AUTONOMY = 2


@dataclass(frozen=True)
class QosKind:
    """A QoS profile as plain values (rclpy enums by their numeric values)."""

    name: str
    reliable: bool
    transient_local: bool
    depth: int


SENSOR = QosKind('sensor', False, False, 5)
COMMAND = QosKind('command', True, False, 1)
RELIABLE = QosKind('reliable', True, False, 10)
LATCHED = QosKind('latched', True, True, 1)
CLOCK = QosKind('clock', False, False, 1)

TOPICS = {
    '/cmd_vel': ('geometry_msgs/msg/Twist', COMMAND),
    '/teleop/cmd_vel': ('geometry_msgs/msg/Twist', COMMAND),
    '/nav/cmd_vel': ('geometry_msgs/msg/Twist', COMMAND),
    '/expert/cmd_vel': ('geometry_msgs/msg/Twist', COMMAND),
    '/expert/path': ('nav_msgs/msg/Path', LATCHED),
    '/scan': ('sensor_msgs/msg/LaserScan', SENSOR),
    '/pose': ('geometry_msgs/msg/PoseStamped', SENSOR),
    '/odom': ('nav_msgs/msg/Odometry', SENSOR),
    '/camera/image_raw': ('sensor_msgs/msg/Image', SENSOR),
    '/camera/image_raw/compressed': ('sensor_msgs/msg/CompressedImage', SENSOR),
    '/camera/camera_info': ('sensor_msgs/msg/CameraInfo', SENSOR),
    '/map': ('nav_msgs/msg/OccupancyGrid', LATCHED),
    '/clock': ('rosgraph_msgs/msg/Clock', CLOCK),
    '/clicked_point': ('geometry_msgs/msg/PointStamped', RELIABLE),
    '/goal_pose': ('geometry_msgs/msg/PoseStamped', RELIABLE),
    '/intent/goals': ('geometry_msgs/msg/PoseArray', LATCHED),
    '/intent/goal_names': ('std_msgs/msg/String', LATCHED),
    '/intent/belief': ('std_msgs/msg/Float32MultiArray', RELIABLE),
    '/intent/goal': ('std_msgs/msg/Int32', LATCHED),
    '/intent/goal_pose': ('geometry_msgs/msg/PoseStamped', LATCHED),
    '/intent/markers': ('visualization_msgs/msg/MarkerArray', RELIABLE),
    '/intent/set_goals': ('geometry_msgs/msg/PoseArray', RELIABLE),
    '/mi/loa': ('std_msgs/msg/Int8', LATCHED),
    '/mi/loa_request': ('std_msgs/msg/Int8', RELIABLE),
    '/mi/loa_change': ('std_msgs/msg/Bool', RELIABLE),
    '/mi/error': ('std_msgs/msg/Float64', RELIABLE),
    '/mi/error_ema': ('std_msgs/msg/Float64', RELIABLE),
    '/mi/decision': ('std_msgs/msg/Float64', RELIABLE),
    '/operator/true_goal': ('std_msgs/msg/Int32', LATCHED),
    '/operator/task': ('std_msgs/msg/String', LATCHED),
    '/sim/collisions': ('std_msgs/msg/UInt32', LATCHED),
}

# What a session records unless told otherwise: everything but the raw camera frames (the
# compressed ones carry the same images).
DEFAULT_RECORDED = tuple(t for t in TOPICS if t != '/camera/image_raw')


def message_class(type_name):
    """The Python message class of 'pkg/msg/Type'."""
    package, kind, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), name)


def rosbag2_qos_yaml(kind):
    """The offered_qos_profiles text rosbag2 stores for a publisher with this QoS."""
    infinite = '{sec: 2147483647, nsec: 4294967295}'
    return (f'- history: 1\n  depth: {kind.depth}\n  reliability: {1 if kind.reliable else 2}\n'
            f'  durability: {1 if kind.transient_local else 2}\n  deadline: {infinite}\n'
            f'  lifespan: {infinite}\n  liveliness: 1\n'
            f'  liveliness_lease_duration: {infinite}\n'
            '  avoid_ros_namespace_conventions: false\n')


def qos_profile(kind, depth=None):
    """The rclpy profile of a contract QoS kind; ``depth`` overrides the queue depth (a
    recorder keeps a deeper queue than a live consumer so that bursts are not dropped)."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth or kind.depth,
        reliability=ReliabilityPolicy.RELIABLE if kind.reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if kind.transient_local
        else DurabilityPolicy.VOLATILE)


def topic_qos(topic, depth=None):
    """The contract's QoS for ``topic`` (a relative name is read from the root namespace),
    so that every node publishes and subscribes a topic with the profile SPEC section 3
    gives it."""
    return qos_profile(TOPICS['/' + topic.lstrip('/')][1], depth)
