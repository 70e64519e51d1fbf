#!/usr/bin/env bash
# The operator-intent filter (intent_inference intent_filter). Example:
#   scripts/run_intent.sh --ros-args -p scenario:=config/scenarios/erl_arena.yaml -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" intent_inference intent_filter "$@"
