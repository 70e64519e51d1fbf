#!/usr/bin/env bash
# The task a person is given (teleop_operator task_script): the scenario's legs on
# /operator/task, the true goal on /operator/true_goal. Example:
#   scripts/run_task.sh --ros-args -p scenario:=config/scenarios/s3b.yaml -p use_sim_time:=true
WRAPPER=$0 exec "$(dirname "${BASH_SOURCE[0]}")/run_node.sh" teleop_operator task_script "$@"
