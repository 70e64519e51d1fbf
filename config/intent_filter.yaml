# Defaults of the intent_filter node (intent_inference). Every parameter is described,
# with its allowed range, in src/intent_inference/intent_inference/intent_filter_node.py.
# -1 for a filter constant takes the profile's value (boir: the original code).
intent_filter:
  ros__parameters:
    scenario: config/scenarios/wall_and_boxes.yaml
    goals_file: ''
    profile: boir
    likelihood: ''
    w_phi: -1.0
    w_l: -1.0
    l_norm: -1.0
    delta: -1.0
    click_radius: -1.0
    click_window: -1.0
    click_a: -1.0
    click_tb: -1.0
    floor: -1.0
    update_rate: -1.0
    path_model: geodesic
    robot_radius: 0.45
    unknown_blocked: true
    planning_resolution: 0.1
    unreachable_length: 1000.0
    map_frame: map
    marker_rate: 2.0
    status_period: 10.0
