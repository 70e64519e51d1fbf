#!/usr/bin/env bash
# The simulated operator (teleop_operator sim_operator). Example:
#   scripts/run_operator.sh --ros-args -p scenario:=config/scenarios/s1b.yaml -p profile:=expert -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" teleop_operator sim_operator "$@"
