#!/usr/bin/env bash
# Operator -> robot command latency through control_mixer over DDS (median, p99) against a
# bare publisher -> subscriber pair and a bare relay in the same run; fuzzy decision cost.
# Usage: scripts/bench_mi.sh [--count N] [--period SECONDS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$((150 + $$ % 50))}
cd "$root"
exec python -m mi_control.bench_mi "$@"
