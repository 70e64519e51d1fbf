# Shared by run_graph.sh and run_session.sh (sourced): start nodes as background processes
# with their logs, and stop them all cleanly. Needs $root, $log_dir and $quiet set; the
# parameter files in $extra_params (--params-file FILE ...), if set, go to every node.
pids=() names=() helpers=()
[ -n "${extra_params+set}" ] || extra_params=()

# start_node NAME PACKAGE EXECUTABLE [ros args...]: the installed executable with its
# config/<executable>.yaml, then $extra_params, then the arguments given (ROS takes the
# last value of a parameter), output to $log_dir/NAME.log (and the terminal unless $quiet).
start_node() {
  local name=$1 package=$2 executable=$3
  shift 3
  local cmd=("$root/install/$package/lib/$package/$executable" --ros-args
             --params-file "$root/config/$executable.yaml" "${extra_params[@]}" "$@")
  : > "$log_dir/$name.log"
  if [ "$quiet" = 1 ]; then
    "${cmd[@]}" >> "$log_dir/$name.log" 2>&1 &
  else
    # The log pipe ignores Ctrl-C so that it outlives the node's own clean shutdown.
    "${cmd[@]}" > >(trap '' INT TERM; tee -a "$log_dir/$name.log" | sed -u "s/^/[$name] /") \
      2>&1 &
  fi
  pids+=($!) names+=("$name")
}

# stop_pids PID...: SIGTERM, up to $stop_wait s (default 10) for a clean exit, then SIGKILL.
# Not SIGINT: a script starts its background processes with SIGINT ignored, and a node hears
# it only once it has set its own handler, a second into its start; until then SIGTERM ends
# it at once. After that the nodes handle both alike (teleop_common.node_runner). A node
# that does not stop is first sent SIGUSR1, on which it writes where each of its threads is
# to its log, so that a hang can be found afterwards. A node that exits with an error as it
# stops (its shutdown work failed, or its DDS teardown hung) is named, with its log.
stop_pids() {
  local pid name code stuck=() running=()
  for pid in "$@"; do kill -0 "$pid" 2>/dev/null && running+=("$pid"); done
  for pid in "$@"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq $(( ${stop_wait:-10} * 10 ))); do
    local alive=0
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ $alive = 0 ] && break
    sleep 0.1
  done
  for pid in "$@"; do
    kill -0 "$pid" 2>/dev/null || continue
    name=$(name_of "$pid")
    if pid_of "$name" > /dev/null; then
      kill -USR1 "$pid" 2>/dev/null || true
      echo "[graph] $name did not stop within ${stop_wait:-10} s, killing it (where its" \
        "threads were: the end of $log_dir/$name.log)" >&2
    else
      echo "[graph] $name did not stop within ${stop_wait:-10} s, killing it" >&2
    fi
    stuck+=("$pid")
  done
  [ ${#stuck[@]} -gt 0 ] && sleep 0.5      # time to write the stacks
  for pid in "${stuck[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  for pid in "${running[@]}"; do
    code=0
    wait "$pid" 2>/dev/null || code=$?
    # 127: not a child of this shell; 130, 143: ended by the signal before its handler;
    # 137: killed above, already named.
    case $code in 0|127|130|137|143) continue ;; esac
    name=$(name_of "$pid")
    if pid_of "$name" > /dev/null; then
      echo "[graph] $name exited with code $code as it stopped; see $log_dir/$name.log" >&2
    else
      echo "[graph] $name exited with code $code as it stopped" >&2
    fi
  done
  return 0
}

# stop_all: the nodes, and the helper processes (not nodes) listed in $helpers.
stop_all() {
  trap - INT TERM EXIT
  [ ${#helpers[@]} -gt 0 ] && stop_pids "${helpers[@]}"
  [ ${#pids[@]} -gt 0 ] && stop_pids "${pids[@]}"
  wait 2>/dev/null || true
}

# pid_of NAME: the PID of a started node.
pid_of() {
  local i
  for i in "${!names[@]}"; do
    [ "${names[$i]}" = "$1" ] && { echo "${pids[$i]}"; return 0; }
  done
  return 1
}

# name_of PID: the name of a started node, or the PID of a helper.
name_of() {
  local i
  for i in "${!pids[@]}"; do
    [ "${pids[$i]}" = "$1" ] && { echo "${names[$i]}"; return 0; }
  done
  echo "process $1"
}

# first_exited: the name of a node that is no longer running (empty if all run).
first_exited() {
  local i
  for i in "${!pids[@]}"; do
    kill -0 "${pids[$i]}" 2>/dev/null || { echo "${names[$i]}"; return 0; }
  done
}

# stopped_at_start: true (after saying why: the end of its log, where a node names the
# parameter or file it refused) if a started node is no longer running. No node ends on its
# own while the others start, so a node that did has failed and nothing waits for it.
stopped_at_start() {
  local name
  name=$(first_exited)
  [ -n "$name" ] || return 1
  echo "[graph] $name stopped while starting; the end of $log_dir/$name.log:" >&2
  tail -n 3 "$log_dir/$name.log" | sed 's/^/  /' >&2
  return 0
}

# wait_ready TIMEOUT NAME...: until each node has logged its first line (the nodes log when
# their start-up is done), or TIMEOUT seconds.
wait_ready() {
  local deadline=$((SECONDS + $1)) name
  shift
  for name in "$@"; do
    until [ -s "$log_dir/$name.log" ]; do
      stopped_at_start && return 1
      if [ $SECONDS -ge $deadline ]; then
        echo "[graph] $name did not come up within the time allowed" >&2
        return 1
      fi
      sleep 0.1
    done
  done
}

# wait_logged TIMEOUT NAME PATTERN: until NAME's log has a line matching PATTERN.
wait_logged() {
  local deadline=$((SECONDS + $1))
  until grep -q -- "$3" "$log_dir/$2.log" 2>/dev/null; do
    stopped_at_start && return 1
    if [ $SECONDS -ge $deadline ]; then
      echo "[graph] $2 did not log '$3' within the time allowed" >&2
      return 1
    fi
    sleep 0.1
  done
}
