#!/usr/bin/env bash
# Simulator real-time factor headless (camera on and off, empty room and ERL arena), with
# the simulation core without ROS and the ERL arena as separate boxes as baselines.
# Usage: scripts/bench_sim.sh [--repeats N] [--duration SECONDS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
# Benchmarks never join a user's graph: a domain of their own unless told otherwise.
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-$((150 + $$ % 50))}
cd "$root"
exec python -m sim_bridge.bench_sim "$@"
