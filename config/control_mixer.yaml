# Defaults of the control_mixer node (mi_control); parameters described in
# src/mi_control/mi_control/control_mixer_node.py.
control_mixer:
  ros__parameters:
    initial_loa: 1
    source_timeout: 0.5
    max_linear: 1.0
    max_angular: 2.0
    deadman_rate: 20.0
    state_file: ''
    resume_window: 30.0
