#!/usr/bin/env bash
# The expert_planner node (mi_control). Example:
#   scripts/run_expert.sh --ros-args -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" mi_control expert_planner "$@"
