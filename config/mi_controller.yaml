# Defaults of the mi_controller node (mi_control); parameters described in
# src/mi_control/mi_control/mi_controller_node.py. Rule bases: config/fuzzy/*.fll.
mi_controller:
  ros__parameters:
    controller: fuzzy_intent
    rule_base: ''
    rate: 5.0
    alpha: 0.06
    init_samples: 0
    threshold: 0.07
    holdoff: 10.0
    task_margin: 0.1
    goal_tolerance: 1.0
    input_timeout: 1.0
    input_order: sent
    map_frame: map
    status_period: 10.0
