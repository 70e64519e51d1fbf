#!/usr/bin/env bash
# The main job: a shared-control session, recorded, then evaluated.
#
# Runs the set-up (fresh machine: venv, packages, build), starts the whole graph for a
# scenario - simulator, intent filter, expert planner, navigator, MI controller, control
# mixer, a simulated operator (or a person at the keyboard or the browser console) and the
# session recorder - on accelerated simulated time, runs to the end of the operator's task
# script (a person: to the end of the task they are given, or Ctrl-C), stops every node, and
# evaluates the bag: a summary table, evaluation.json / evaluation.md and plots (PNG) next
# to the bag in sessions/<name>/.
#
# Usage: scripts/run_session.sh [options]
#   --scenario S        scenario name in config/scenarios/ or a path (default s1b)
#   --profile P         simulated operator: expert | novice | distracted (default novice)
#   --seed N            seed of the operator and the simulator (default 1)
#   --mi C              threshold | fuzzy | fuzzy_intent | off (default fuzzy_intent)
#   --intent P          intent filter profile: progress | boir | thesis (default progress)
#   --params FILE       a ROS 2 parameter file (<node>: ros__parameters: ...) over the nodes'
#                       config/<node>.yaml defaults, e.g. your own operator's speed and
#                       noise, or filter constants; repeatable, later files win; the other
#                       options win over it; checked first (names, types; ranges when the
#                       nodes start), kept in the session's params/
#   --target T          intent | fixed: what the expert serves (default: intent with
#                       fuzzy_intent or off, fixed otherwise)
#   --fixed-goal NAME   goal served with --target fixed (default: the first leg's goal)
#   --loa N             initial LOA: 0, 1 teleoperation, 2 autonomy (default 1)
#   --rtf X             simulator real-time factor (default 4; 1 with --keyboard or --console;
#                       0: as fast as it can)
#   --camera on|off     render the camera (default on)
#   --keyboard          drive yourself with the keyboard instead of the simulated operator;
#                       the session ends at Q or when the task is complete
#   --console           drive yourself from the browser console instead: open the address
#                       it prints; the page shows the scenario's task leg by leg, and the
#                       session ends when the task is complete (or at Ctrl-C, or
#                       --duration), then is evaluated like the others
#   --free              with --keyboard or --console: drive as you like, no task (and no
#                       true goal, so no intent accuracy)
#   --port N            the console's port (default 8080; 0: any free port)
#   --duration S        end a --console session after S wall seconds (default: at Ctrl-C)
#   --name NAME         session name (default <scenario>-<profile>-<mi>-s<seed>)
#   --out DIR           where sessions go (default sessions/)
#   --timeout S         give up after S wall seconds (default 1800)
#   --no-eval           record only
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
scenario=s1b profile=novice seed=1 mi=fuzzy_intent intent=progress target='' fixed_goal=''
loa=1 rtf=''
camera=true keyboard=0 console=0 free=0 port=8080 duration=0 name='' out=$root/sessions timeout=1800 evaluate=1
params=()
while [ $# -gt 0 ]; do
  case $1 in
    --scenario|--profile|--seed|--mi|--intent|--params|--target|--fixed-goal|--loa|--rtf|\
    --camera|--port|--duration|--name|--out|--timeout)
      { [ $# -ge 2 ] && [[ $2 != --* ]]; } || {
        echo "run_session.sh: $1 needs a value (see --help)" >&2; exit 2; } ;;
  esac
  case $1 in
    --scenario) scenario=$2; shift 2 ;;
    --profile) profile=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --mi) mi=$2; shift 2 ;;
    --intent) intent=$2; shift 2 ;;
    --params) params+=("$2"); shift 2 ;;
    --target) target=$2; shift 2 ;;
    --fixed-goal) fixed_goal=$2; shift 2 ;;
    --loa) loa=$2; shift 2 ;;
    --rtf) rtf=$2; shift 2 ;;
    --camera) case $2 in on) camera=true ;; off) camera=false ;; *)
                echo "run_session.sh: --camera expects on or off, got '$2'" >&2; exit 2 ;;
              esac; shift 2 ;;
    --keyboard) keyboard=1; shift ;;
    --console) console=1; shift ;;
    --free) free=1; shift ;;
    --port) port=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --name) name=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --no-eval) evaluate=0; shift ;;
    -h|--help) awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"
               exit 0 ;;
    *) echo "run_session.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
case $mi in threshold|fuzzy|fuzzy_intent|off) ;; *)
  echo "run_session.sh: --mi expects threshold, fuzzy, fuzzy_intent or off, got '$mi'" >&2
  exit 2 ;;
esac
case $intent in progress|boir|thesis) ;; *)
  echo "run_session.sh: --intent expects progress, boir or thesis, got '$intent'" >&2
  exit 2 ;;
esac
case $profile in expert|novice|distracted) ;; *)
  echo "run_session.sh: --profile expects expert, novice or distracted, got '$profile'" >&2
  exit 2 ;;
esac
if [ $keyboard = 1 ] && [ $console = 1 ]; then
  echo "run_session.sh: --keyboard and --console are two ways to drive; choose one" >&2
  exit 2
fi
case $port$duration in *[!0-9]*) echo "run_session.sh: --port and --duration expect whole" \
  "numbers, got '$port' and '$duration'" >&2; exit 2 ;;
esac
case $seed in ''|*[!0-9]*) echo "run_session.sh: --seed expects a whole number >= 0, got" \
  "'$seed'" >&2; exit 2 ;;
esac
case $timeout in ''|*[!0-9]*|0) echo "run_session.sh: --timeout expects a whole number of" \
  "seconds > 0, got '$timeout'" >&2; exit 2 ;;
esac
case $loa in 0|1|2) ;; *)
  echo "run_session.sh: --loa expects 0 (stop), 1 (teleoperation) or 2 (autonomy), got" \
       "'$loa'" >&2
  exit 2 ;;
esac
case $target in ''|intent|fixed) ;; *)
  echo "run_session.sh: --target expects intent or fixed, got '$target'" >&2
  exit 2 ;;
esac
# A person drives: keyboard or console.
human=$(( keyboard || console ))
[ -n "$rtf" ] || { [ $human = 1 ] && rtf=1.0 || rtf=4.0; }
case $rtf in ''|*[!0-9.]*) echo "run_session.sh: --rtf expects a number, got '$rtf'" >&2
  exit 2 ;;
esac
[[ $rtf == *.* ]] || rtf=$rtf.0
[ -f "$scenario" ] || scenario=$root/config/scenarios/${scenario%.yaml}.yaml
[ -f "$scenario" ] || { echo "run_session.sh: no scenario $scenario" >&2; exit 2; }
scenario=$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")
scenario_name=$(basename "$scenario" .yaml)
if [ -z "$target" ]; then
  case $mi in fuzzy_intent|off) target=intent ;; *) target=fixed ;; esac
fi

for k in "${!params[@]}"; do
  file=${params[$k]}
  [ -f "$file" ] || { echo "run_session.sh: no parameter file $file" >&2; exit 2; }
  params[$k]=$(cd "$(dirname "$file")" && pwd)/$(basename "$file")
done

"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
# Before anything is replaced: a bad scenario or parameter file must not cost the last
# session of that name.
legs=$(python -m teleop_sessions.session_tool check "$scenario" "$seed" "${params[@]}") || exit 2
if [ $human = 0 ] && [ -z "$legs" ]; then
  echo "run_session.sh: scenario $scenario_name has no task for the simulated operator" \
       "(add one, or drive it yourself: --keyboard or --console)" >&2
  exit 2
fi
# A person is given the scenario's task by the task_script node, which names the true goal.
task=0
[ $human = 1 ] && [ $free = 0 ] && [ -n "$legs" ] && task=1
cd "$root"
name=${name:-$scenario_name-$( [ $human = 1 ] && echo human || echo "$profile")-$mi-s$seed}
mkdir -p "$out"
out=$(cd "$out" && pwd)
session=$out/$name
if [ -e "$session" ]; then
  echo "[session] replacing $session"
  rm -rf "$session"
fi
mkdir -p "$session/logs"
log_dir=$session/logs quiet=1
assigned=$(python -m teleop_sessions.session_tool prepare "$scenario" "$seed" "$session" \
  name="$name" scenario="$scenario_name" \
  profile="$( [ $human = 1 ] && echo human || echo "$profile")" seed="$seed" mi="$mi" \
  intent_profile="$intent" target="$target" fixed_goal="$fixed_goal" initial_loa="$loa" real_time_factor="$rtf" \
  camera="$camera")
fixed_goal=${fixed_goal:-$assigned}
# The nodes read the session's copies, so that the session folder says what ran.
extra_params=()
if [ ${#params[@]} -gt 0 ]; then
  while read -r copy; do extra_params+=(--params-file "$copy"); done \
    < <(python -m teleop_sessions.session_tool params add "$session" "${params[@]}")
fi

# shellcheck disable=SC1091
source "$root/scripts/lib/graph.sh"
trap 'stop_all; exit 130' INT TERM
trap stop_all EXIT

sim_time=(-p use_sim_time:=true)
operator_text="$profile operator"
[ $keyboard = 1 ] && operator_text='keyboard operator'
[ $console = 1 ] && operator_text='console operator'
echo "[session] $name: scenario $scenario_name, $operator_text (seed $seed), MI $mi (expert target $target), real-time factor $rtf, camera $( [ $camera = true ] && echo on || echo off)"
# The recorder first, so that it is listening when the others come up. It starts the
# session only once it has matched a publisher on every topic the nodes started here
# publish: one it has not discovered yet would lose its first messages.
ready=(/clock /pose /scan /odom /map /sim/collisions /intent/goals /intent/goal_names
       /intent/belief /intent/goal /intent/goal_pose /intent/markers /cmd_vel /mi/loa)
[ $camera = true ] && ready+=(/camera/image_raw/compressed /camera/camera_info)
[ "$mi" != off ] && ready+=(/expert/cmd_vel /expert/path /nav/cmd_vel /mi/error
                            /mi/error_ema /mi/decision /mi/loa_change)
{ [ $human = 0 ] || [ $task = 1 ]; } && ready+=(/operator/true_goal)
[ $task = 1 ] && ready+=(/operator/task)
[ $keyboard = 0 ] && ready+=(/teleop/cmd_vel /clicked_point /mi/loa_request)
ready_list=$(printf "'%s'," "${ready[@]}")
start_node session_recorder teleop_sessions session_recorder "${sim_time[@]}" -p "bag_dir:=$out" \
  -p "name:=$name" -p "ready_topics:=[${ready_list%,}]"
start_node intent_filter intent_inference intent_filter "${sim_time[@]}" -p "scenario:=$scenario" \
  -p "profile:=$intent"
if [ "$mi" != off ]; then
  start_node expert_planner mi_control expert_planner "${sim_time[@]}" -p "scenario:=$scenario" \
    -p "target_source:=$target" -p "fixed_goal:=$fixed_goal"
  start_node navigator mi_control navigator "${sim_time[@]}"
  start_node mi_controller mi_control mi_controller "${sim_time[@]}" -p "controller:=$mi"
fi
# State files that let a killed mixer or operator resume are the session's own.
start_node control_mixer mi_control control_mixer "${sim_time[@]}" -p "initial_loa:=$loa" \
  -p "state_file:=$log_dir/control_mixer.state.json"

status=0
if [ $console = 1 ]; then
  start_node operator_console teleop_operator operator_console "${sim_time[@]}" \
    -p "port:=$port" -p "url_file:=$session/console.url"
fi
[ $task = 1 ] && quiet=$keyboard start_node task_script teleop_operator task_script "${sim_time[@]}" \
  -p "scenario:=$scenario" -p "seed:=$seed" -p "state_file:=$log_dir/task_script.state.json"
[ $human = 1 ] || quiet=0 start_node sim_operator teleop_operator sim_operator "${sim_time[@]}" \
  -p "scenario:=$scenario" -p "profile:=$profile" -p "seed:=$seed" \
  -p "state_file:=$log_dir/sim_operator.state.json"
# Simulated time starts once every node is up and has what it needs from the map: the
# simulator starts paused, and is resumed when the others say they are ready.
clock_users=$(( ${#names[@]} + keyboard ))
start_node husky_sim sim_bridge husky_sim -p "scenario:=$scenario" -p "real_time_factor:=$rtf" \
  -p "camera_enabled:=$camera" -p "seed:=$seed" -p status_period:=0.0 \
  -p "wait_for_subscribers:=$clock_users" -p start_paused:=true
# The tool that resumes it starts now, so that its own start-up and DDS discovery overlap
# the nodes'; it goes on once the file it waits for exists.
go_file="$log_dir/.ready"
rm -f "$go_file"
python -m teleop_sessions.session_tool resume --when "$go_file" "${names[@]}" &
helpers+=($!)
wait_ready 60 "${names[@]}"
wait_logged 60 intent_filter 'path lengths for'
wait_logged 60 session_recorder 'publishers matched on every recorded topic'
[ $human = 1 ] || wait_logged 60 sim_operator 'task:'
[ $task = 0 ] || wait_logged 60 task_script 'task for scenario'
[ $console = 1 ] && wait_logged 30 operator_console 'console: http'
touch "$go_file"
wait "${helpers[-1]}"
if [ $console = 1 ]; then
  echo "[session] console operator: open $(cat "$session/console.url") in a browser;" \
    "$( [ $task = 1 ] && echo 'the session ends when the task is complete, or at' )" \
    "Ctrl-C here"
  ended=0
  trap 'ended=1' INT TERM
  deadline=$(( duration > 0 ? SECONDS + duration : 0 ))
  while [ $ended = 0 ] && kill -0 "$(pid_of operator_console)" 2>/dev/null; do
    if [ $duration -gt 0 ] && [ $SECONDS -ge $deadline ]; then break; fi
    if [ -n "$(first_exited)" ]; then
      if [ "$(first_exited)" = task_script ] && wait "$(pid_of task_script)"; then
        break
      fi
      echo "[session] $(first_exited) stopped unexpectedly; see $log_dir/$(first_exited).log" >&2
      status=1
      break
    fi
    sleep 0.2
  done
  trap 'stop_all; exit 130' INT TERM
elif [ $keyboard = 1 ]; then
  echo "[session] keyboard operator: drive in this terminal, Q (shift+q) ends the session" \
    "$( [ $task = 1 ] && echo '(so does the end of the task)' )"
  "$root/install/teleop_operator/lib/teleop_operator/keyboard_teleop" --ros-args \
    --params-file "$root/config/keyboard_teleop.yaml" "${extra_params[@]}" "${sim_time[@]}" \
    -p "scenario:=$scenario" || status=$?
  if [ $task = 1 ] && ! kill -0 "$(pid_of task_script)" 2>/dev/null && \
      ! wait "$(pid_of task_script)"; then
    echo "[session] task_script stopped unexpectedly; see $log_dir/task_script.log" >&2
    status=1
  fi
else
  operator=$(pid_of sim_operator)
  deadline=$((SECONDS + timeout))
  while kill -0 "$operator" 2>/dev/null; do
    if [ -n "$(first_exited)" ] && [ "$(first_exited)" != sim_operator ]; then
      echo "[session] $(first_exited) stopped unexpectedly; see $log_dir/$(first_exited).log" >&2
      status=1
      break
    fi
    if [ $SECONDS -ge $deadline ]; then
      echo "[session] the operator did not finish within $timeout s; stopping" >&2
      status=1
      break
    fi
    sleep 0.5
  done
  wait "$operator" 2>/dev/null || status=$?
fi
# The recorder first: the bag then ends with the session, not with nodes shutting down.
stop_pids "$(pid_of session_recorder)"
stop_all
echo "[session] bag: $session"
if [ $evaluate = 1 ] && [ $status = 0 ]; then
  python -m teleop_sessions.evaluate_cli "$session" --summary
fi
exit $status
