"""rclpy QoS profiles for the contract's QoS kinds (mi_control.contract)."""
from geometry_msgs.msg import PointStamped, Twist
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import Int8

from .contract import TOPICS


def qos_profile(kind, depth=None):
    """The rclpy profile of a contract QoS kind; ``depth`` overrides the queue depth (a
    recorder keeps a deeper queue than a live consumer so that bursts are not dropped)."""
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


def operator_publishers(node):
    """An operator's publishers (keyboard or simulated): teleop command, click, LOA
    request."""
    return (node.create_publisher(Twist, 'teleop/cmd_vel', topic_qos('teleop/cmd_vel')),
            node.create_publisher(PointStamped, 'clicked_point', topic_qos('clicked_point')),
            node.create_publisher(Int8, 'mi/loa_request', topic_qos('mi/loa_request')))
