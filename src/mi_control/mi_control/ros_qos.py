"""rclpy QoS profiles for the contract's QoS kinds (mi_control.contract)."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def qos_profile(kind, depth=None):
    """The rclpy profile of a contract QoS kind; ``depth`` overrides the queue depth (a
    recorder keeps a deeper queue than a live consumer so that bursts are not dropped)."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=depth or kind.depth,
        reliability=ReliabilityPolicy.RELIABLE if kind.reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if kind.transient_local
        else DurabilityPolicy.VOLATILE)
