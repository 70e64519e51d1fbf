# Defaults of the keyboard_teleop node (mi_control); parameters described in
# src/mi_control/mi_control/keyboard_teleop_node.py.
keyboard_teleop:
  ros__parameters:
    scenario: ''
    linear: 0.4
    angular: 0.8
    rate: 20.0
    key_timeout: 0.6
    map_frame: map
