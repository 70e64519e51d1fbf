# Defaults of the task_script node (teleop_operator): a scenario's task for a person at the
# keyboard or the console; parameters described in
# src/teleop_operator/teleop_operator/task_script_node.py.
task_script:
  ros__parameters:
    scenario: config/scenarios/s1b.yaml
    seed: 1
    rate: 10.0
    linger: 2.0
    map_frame: map
    state_file: ''
    resume_window: 30.0
