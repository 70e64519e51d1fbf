#!/usr/bin/env bash
# The keyboard teleop (teleop_operator keyboard_teleop): drive from this terminal. Example:
#   scripts/run_keyboard.sh --ros-args -p scenario:=config/scenarios/s1b.yaml -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" teleop_operator keyboard_teleop "$@"
