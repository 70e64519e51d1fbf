#!/usr/bin/env bash
# The PyBullet Husky simulator (sim_bridge husky_sim). Example:
#   scripts/run_sim.sh --ros-args -p scenario:=config/scenarios/erl_arena.yaml -p real_time_factor:=4.0
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" sim_bridge husky_sim "$@"
