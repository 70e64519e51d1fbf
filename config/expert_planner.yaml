# Defaults of the expert_planner node (mi_control); parameters described in
# src/mi_control/mi_control/expert_planner_node.py.
expert_planner:
  ros__parameters:
    scenario: config/scenarios/wall_and_boxes.yaml
    target_source: intent
    fixed_goal: A
    rate: 10.0
    path_rate: 2.0
    pose_timeout: 0.5
    map_frame: map
    max_goals: 200
    v_max: 0.4
    w_max: 1.0
    lookahead: 1.0
    heading_gain: 1.5
    rotate_threshold_deg: 75.0
    slow_radius: 1.5
    goal_tolerance: 0.3
    unknown_blocked: true
    planning_resolution: 0.1
