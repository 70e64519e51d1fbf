"""teleop_sessions."""
