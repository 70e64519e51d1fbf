# Defaults of the operator_console node (teleop_operator); parameters described in
# src/teleop_operator/teleop_operator/console_node.py.
operator_console:
  ros__parameters:
    host: 127.0.0.1
    port: 8080
    allow_remote: false
    max_linear: 0.8
    max_angular: 1.2
    start_linear: 0.4
    command_rate: 20.0
    deadman_timeout: 0.3
    state_rate: 15.0
    camera_stale: 1.0
    scan_points: 360
    laser_mount_x: 0.25
    map_frame: map
    url_file: ''
    web_dir: ''
