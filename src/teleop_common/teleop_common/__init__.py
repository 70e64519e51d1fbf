"""teleop_common."""
