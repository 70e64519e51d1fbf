#!/usr/bin/env bash
# The session recorder (mi_control session_recorder). Example:
#   scripts/run_recorder.sh --ros-args -p name:=my_session -p use_sim_time:=true
exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" mi_control session_recorder "$@"
