#!/usr/bin/env bash
# The operator console (teleop_operator operator_console): a web page to drive from. It
# logs its address with a fresh token ("console: http://127.0.0.1:8080/?token=..."); open
# that in a browser. Example, beside a running session's graph:
#   scripts/run_console.sh --ros-args -p use_sim_time:=true -p port:=8080
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" teleop_operator operator_console "$@"
