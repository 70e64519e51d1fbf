# Defaults of the navigator node (mi_control); parameters described in
# src/mi_control/mi_control/navigator_node.py. The pursuit parameters match the expert's.
navigator:
  ros__parameters:
    rate: 10.0
    stop_distance: 0.25
    slow_distance: 0.8
    side_margin: 0.05
    look_distance: 1.5
    blind_stop: 0.6
    scan_timeout: 0.3
    corner_clearance: 0.4
    turn_horizon: 0.5
    back_speed: 0.15
    back_distance: 0.4
    laser_mount_x: 0.25
    input_timeout: 0.5
    map_frame: map
    scan_frame: laser
    max_path_poses: 20000
    v_max: 0.4
    w_max: 1.0
    lookahead: 1.0
    heading_gain: 1.5
    rotate_threshold_deg: 75.0
    slow_radius: 1.5
    goal_tolerance: 0.3
