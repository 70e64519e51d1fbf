#!/usr/bin/env bash
# The mi_controller node (mi_control). Example:
#   scripts/run_mi.sh --ros-args -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" mi_control mi_controller "$@"
