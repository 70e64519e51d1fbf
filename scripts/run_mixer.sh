#!/usr/bin/env bash
# The control_mixer node (mi_control). Example:
#   scripts/run_mixer.sh --ros-args -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" mi_control control_mixer "$@"
