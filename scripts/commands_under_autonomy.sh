#!/usr/bin/env bash
# The operator's own commands while autonomy drives: records scenario
# m4_change_under_autonomy for the three operator profiles on seeds 1-5, each twice (the
# default filter, which reads the operator's steering meanwhile, and command_beta 0, which
# holds the belief), through run_session.sh, then writes
# docs/results/commands_under_autonomy.md. Sessions go to sessions/under_autonomy/
# (recorded ones are reused; --force records them again). About 11 min on 2 cores.
# Usage: scripts/commands_under_autonomy.sh [--seeds N] [--workers N] [--rtf X]
#        [--out DIR] [--results DIR] [--force]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
exec python -m teleop_sessions.under_autonomy --root "$root" "$@"
