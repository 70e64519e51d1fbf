"""rclpy QoS profiles for the contract's QoS kinds (mi_control.contract)."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def qos_profile(kind):
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST, depth=kind.depth,
        reliability=ReliabilityPolicy.RELIABLE if kind.reliable else ReliabilityPolicy.BEST_EFFORT,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if kind.transient_local
        else DurabilityPolicy.VOLATILE)
