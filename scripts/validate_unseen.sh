#!/usr/bin/env bash
# Intent recognition on generated maps no parameter was chosen on (office floors,
# warehouses, open rooms from seeds): records sessions with the simulated operator through
# run_session.sh, re-runs the filter profiles offline, writes docs/results/unseen_maps.md.
# Sessions go to sessions/unseen/ (recorded ones are reused). About 20 min on 2 cores.
# With --operators FILE (config/unseen_operators.yaml): the thesis scenarios driven by
# operators that are not the shipped profiles, docs/results/unseen_operators.md, sessions
# in sessions/unseen_operators/.
# --kinds ring pillars generates ring corridors and pillar fields instead (any of the five).
# Usage: scripts/validate_unseen.sh [--seeds N ...] [--kinds KIND ...] [--operators FILE]
#        [--workers N] [--rtf X]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
exec python -m teleop_sessions.unseen --root "$root" "$@"
