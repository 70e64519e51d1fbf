"""Laser scans: what makes one unusable. No rclpy here."""
import math


def scan_problem(ranges, angle_min, angle_increment, frame_id, expected_frame=None):
    """Why a LaserScan cannot be used, or None if it can: no beams, a non-finite or zero
    angular step, or (when ``expected_frame`` is given) another frame than the laser's."""
    if len(ranges) == 0:
        return 'empty'
    if not (math.isfinite(angle_min) and math.isfinite(angle_increment)) or \
            angle_increment == 0:
        return 'geometry'
    if expected_frame is not None and frame_id != expected_frame:
        return 'frame'
    return None
