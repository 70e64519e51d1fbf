# Defaults of the husky_sim node (sim_bridge). Every parameter is described, with its
# allowed range, in src/sim_bridge/sim_bridge/husky_sim_node.py (PARAMS).
husky_sim:
  ros__parameters:
    scenario: config/scenarios/wall_and_boxes.yaml
    seed: 1
    real_time_factor: 1.0
    duration: 0.0
    gui: false
    physics_rate: 100.0
    clock_rate: 100.0
    scan_rate: 10.0
    pose_rate: 20.0
    odom_rate: 50.0
    camera_enabled: true
    camera_rate: 10.0
    camera_width: 320
    camera_height: 240
    camera_vfov_deg: 60.0
    jpeg_quality: 80
    laser_beams: 360
    laser_fov_deg: 270.0
    laser_range_min: 0.1
    laser_range_max: 10.0
    laser_mount_x: 0.25
    laser_mount_z: 0.45
    max_linear: 1.0
    max_angular: 2.0
    max_linear_accel: 3.0
    max_angular_accel: 6.0
    max_wheel_speed: 1.5
    deadman_timeout: 0.5
    contact_release: 0.25
    map_resolution: 0.05
    map_frame: map
    odom_frame: odom
    base_frame: base_link
    laser_frame: laser
    camera_frame: camera
    status_period: 5.0
    start_paused: false
    wait_for_subscribers: 0
    wait_timeout: 30.0
