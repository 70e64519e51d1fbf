#!/usr/bin/env bash
# The session recorder (teleop_sessions session_recorder). Example:
#   scripts/run_recorder.sh --ros-args -p name:=my_session -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" teleop_sessions session_recorder "$@"
