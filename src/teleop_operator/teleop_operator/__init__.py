"""teleop_operator."""
