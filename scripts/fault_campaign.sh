#!/usr/bin/env bash
# The full fault campaign (test/fault_campaign.py): malformed input on every topic of a
# running graph, SIGKILL and restart of every node, a clock jump backwards; writes
# docs/results/reliability.md. About 5 minutes. CI runs it with shorter waits
# (test/test_faults.py).
# Usage: scripts/fault_campaign.sh [--out FILE]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
# A domain of its own, whatever the shell's: malformed messages must not reach a user's graph.
export ROS_DOMAIN_ID=${TEST_ROS_DOMAIN_ID:-$((150 + $$ % 50))}
cd "$root/test"
exec python fault_campaign.py "$@"
