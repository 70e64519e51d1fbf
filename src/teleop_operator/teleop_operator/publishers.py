"""What every operator tool publishes (keyboard, simulated operator, console)."""
from geometry_msgs.msg import PointStamped, Twist
from std_msgs.msg import Int8
from teleop_common.contract import topic_qos


def operator_publishers(node):
    """An operator's publishers: teleop command, click, LOA request."""
    return (node.create_publisher(Twist, 'teleop/cmd_vel', topic_qos('teleop/cmd_vel')),
            node.create_publisher(PointStamped, 'clicked_point', topic_qos('clicked_point')),
            node.create_publisher(Int8, 'mi/loa_request', topic_qos('mi/loa_request')))
