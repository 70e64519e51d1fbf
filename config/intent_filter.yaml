# Defaults of the intent_filter node (intent_inference). Every parameter is described,
# with its allowed range, in src/intent_inference/intent_inference/intent_filter_node.py.
# -1 for a filter constant takes the profile's value (progress: the default; boir: the
# original code; thesis: the thesis text's weights).
intent_filter:
  ros__parameters:
    scenario: config/scenarios/wall_and_boxes.yaml
    goals_file: ''
    profile: progress
    likelihood: ''
    angle_model: ''
    w_phi: -1.0
    w_l: -1.0
    l_norm: -1.0
    delta: -1.0
    angle_speed: -1.0
    transition_speed: -1.0
    turn_scale: -1.0
    turn_deadband: -1.0
    turn_releases: ''
    beta: -1.0
    command_beta: -1.0
    command_lookahead: -1.0
    progress_slack: -1.0
    pose_smoothing: -1.0
    near_radius: -1.0
    near_weight: -1.0
    tie_margin: -1.0
    tie_break: ''
    uniform_tie_break: ''
    length_lookup: ''
    evidence_period: -1.0
    click_radius: -1.0
    click_restarts: ''
    click_window: -1.0
    click_a: -1.0
    click_tb: -1.0
    floor: -1.0
    click_latency: 0.2
    click_update: true
    update_rate: -1.0
    path_model: geodesic
    unknown_blocked: true
    planning_resolution: 0.1
    unreachable_length: 1000.0
    map_frame: map
    max_goals: 200
    marker_rate: 2.0
    status_period: 10.0
