#!/usr/bin/env bash
# Starts the shared-control graph: husky_sim, intent_filter, expert_planner, navigator,
# mi_controller and control_mixer, all on simulated time and the same scenario. Ctrl-C (or
# SIGTERM) stops every node cleanly; a node that dies stops the rest. Output of each node is
# shown with its name and kept in <log-dir>/<node>.log.
#
# Usage: scripts/run_graph.sh [options] [-- extra ros args for every node]
#   --scenario PATH     scenario file (default config/scenarios/wall_and_boxes.yaml)
#   --rtf X             simulator real-time factor (default 1.0; 0 as fast as possible)
#   --controller C      threshold | fuzzy | fuzzy_intent (default fuzzy_intent)
#   --target T          intent | fixed: what the expert serves (default intent)
#   --fixed-goal NAME   the goal served with --target fixed (default A)
#   --loa N             initial LOA: 0 stop, 1 teleoperation, 2 autonomy (default 1)
#   --camera on|off     render the camera (default on)
#   --seed N            simulator seed (default 1)
#   --log-dir DIR       where the node logs go (default log/graph)
#   --quiet             do not echo node output, only write the logs
#   --duration S        stop after S simulated seconds (default: run until Ctrl-C)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scenario=config/scenarios/wall_and_boxes.yaml rtf=1.0 controller=fuzzy_intent target=intent
fixed_goal=A loa=1 camera=true seed=1 log_dir=$root/log/graph quiet=0 duration=0.0
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --scenario) scenario=$2; shift 2 ;;
    --rtf) rtf=$2; shift 2 ;;
    --controller) controller=$2; shift 2 ;;
    --target) target=$2; shift 2 ;;
    --fixed-goal) fixed_goal=$2; shift 2 ;;
    --loa) loa=$2; shift 2 ;;
    --camera) [ "$2" = off ] && camera=false || camera=true; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --log-dir) log_dir=$2; shift 2 ;;
    --quiet) quiet=1; shift ;;
    --duration) duration=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"
               exit 0 ;;
    *) echo "run_graph.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
case $rtf in ''|*[!0-9.]*) echo "run_graph.sh: --rtf expects a number, got '$rtf'" >&2; exit 2 ;; esac
[[ $rtf == *.* ]] || rtf=$rtf.0
[[ $duration == *.* ]] || duration=$duration.0
[ -f "$scenario" ] || { echo "run_graph.sh: no scenario file $scenario" >&2; exit 2; }
scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")

"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
mkdir -p "$log_dir"

# shellcheck disable=SC1091
source "$root/scripts/lib/graph.sh"
trap 'stop_all; exit 130' INT TERM
trap stop_all EXIT

common=(-p use_sim_time:=true -p "scenario:=$scenario")
start_node husky_sim sim_bridge husky_sim -p "scenario:=$scenario" -p "real_time_factor:=$rtf" \
  -p "camera_enabled:=$camera" -p "seed:=$seed" -p "duration:=$duration" "${extra[@]}"
start_node intent_filter intent_inference intent_filter "${common[@]}" "${extra[@]}"
start_node expert_planner mi_control expert_planner "${common[@]}" -p "target_source:=$target" \
  -p "fixed_goal:=$fixed_goal" "${extra[@]}"
start_node navigator mi_control navigator -p use_sim_time:=true "${extra[@]}"
start_node mi_controller mi_control mi_controller -p use_sim_time:=true \
  -p "controller:=$controller" "${extra[@]}"
start_node control_mixer mi_control control_mixer -p use_sim_time:=true -p "initial_loa:=$loa" \
  "${extra[@]}"
echo "[run_graph] ${#pids[@]} nodes started (ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-0}); logs in $log_dir; Ctrl-C stops them"

# Wait until any node exits (the simulator at the end of --duration, or a failure).
status=0
wait -n "${pids[@]}" || status=$?
echo "[run_graph] $(first_exited) exited; stopping the others" >&2
exit $status
