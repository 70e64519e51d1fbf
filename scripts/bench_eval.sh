#!/usr/bin/env bash
# Offline evaluation speed in multiples of real time (SPEC section 6: >= 300x), against
# reading the same bags with rosbags in the same run. Without session folders it first
# records two (about 2 minutes): the main job's session (30 s simulated, MI on) and a long
# S4B one (about 220 s, MI off), at a real-time factor of 8 without the camera.
# Usage: scripts/bench_eval.sh [SESSION_DIR ...] [--repeats N]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
given=0           # session folders (or --help) given: nothing to record
skip=0
for arg; do
  if [ $skip = 1 ]; then skip=0; continue; fi
  case $arg in
    --repeats) skip=1 ;;
    --repeats=*) ;;
    -h|--help|[!-]*) given=1 ;;
  esac
done
if [ $given = 0 ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  export ROS_DOMAIN_ID=${TEST_ROS_DOMAIN_ID:-$((150 + $$ % 50))}
  record() {
    local name=$1; shift
    echo "[bench_eval] recording $name: scripts/run_session.sh $* --rtf 8 --camera off" >&2
    if ! "$root/scripts/run_session.sh" "$@" --rtf 8 --camera off --no-eval --name "$name" \
        --out "$tmp" > "$tmp/$name.log" 2>&1; then
      tail -n 20 "$tmp/$name.log" >&2
      exit 1
    fi
  }
  record main
  record s4b --scenario s4b --profile expert --seed 3 --mi off
  set -- "$tmp/main" "$tmp/s4b" "$@"
fi
"$root/scripts/lib/run_module.sh" teleop_sessions.bench_eval "$@"
