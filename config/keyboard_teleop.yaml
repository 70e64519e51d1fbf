# Defaults of the keyboard_teleop node (teleop_operator); parameters described in
# src/teleop_operator/teleop_operator/keyboard_teleop_node.py.
keyboard_teleop:
  ros__parameters:
    scenario: ''
    linear: 0.4
    angular: 0.8
    max_linear: 1.0
    max_angular: 2.0
    rate: 20.0
    key_timeout: 0.6
    map_frame: map
    listener: control_mixer
    end_with_task: true
