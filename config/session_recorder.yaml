# Defaults of the session_recorder node (teleop_sessions); parameters described in
# src/teleop_sessions/teleop_sessions/session_recorder_node.py. The topics are the contract's
# (teleop_common/contract.py) except the raw camera frames.
session_recorder:
  ros__parameters:
    bag_dir: sessions
    name: ''
    topics:
      - '/cmd_vel'
      - '/teleop/cmd_vel'
      - '/nav/cmd_vel'
      - '/expert/cmd_vel'
      - '/expert/path'
      - '/scan'
      - '/pose'
      - '/odom'
      - '/camera/image_raw/compressed'
      - '/camera/camera_info'
      - '/map'
      - '/clock'
      - '/clicked_point'
      - '/goal_pose'
      - '/intent/goals'
      - '/intent/goal_names'
      - '/intent/belief'
      - '/intent/goal'
      - '/intent/goal_pose'
      - '/intent/markers'
      - '/mi/loa'
      - '/mi/loa_request'
      - '/mi/loa_change'
      - '/mi/error'
      - '/mi/error_ema'
      - '/mi/decision'
      - '/operator/true_goal'
      - '/operator/task'
      - '/sim/collisions'
    ready_topics: ['/clock', '/pose', '/scan', '/odom', '/intent/goals', '/intent/belief',
                   '/mi/loa']
    split_seconds: 10.0
    chunk_kb: 64
    flush_period: 0.5
    resume: true
    status_period: 0.0
