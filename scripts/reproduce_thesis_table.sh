#!/usr/bin/env bash
# Reproduce the thesis' experiment table: every SPEC section 5 trial (intent scenarios for 3
# operator profiles x 5 seeds, MI scenarios for the three controllers), in parallel across
# the cores with separate ROS_DOMAIN_IDs, then the offline evaluation; writes
# docs/results/intent_table.md, intent_ablation.md and mi_table.md with their plots. Sessions go
# to sessions/thesis/ (recorded trials are reused; --force records them again).
# Usage: scripts/reproduce_thesis_table.sh [--workers N] [--seeds N] [--mi-seeds N]
#        [--rtf X] [--only TEXT] [--force] [--scenarios FILE|NAME ...]
# --scenarios records the intent trials of other scenarios instead, without tables (score
# them with scripts/intent_ablation.sh --sessions <out>).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
exec python -m teleop_sessions.reproduce --root "$root" "$@"
