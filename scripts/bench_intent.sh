#!/usr/bin/env bash
# Intent-filter latency and distance-field build time on the ERL arena for N goals, against
# one planner call per goal per update (the original's way) in the same run.
# Usage: scripts/bench_intent.sh [--goals 3 10 100 1000] [--updates N] [--baseline-seconds S]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$((150 + $$ % 50))}
cd "$root"
exec python -m intent_inference.bench_intent "$@"
