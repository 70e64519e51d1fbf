#!/usr/bin/env bash
# run_module.sh [--own-domain] MODULE [ARGS...]: the set-up (fast when nothing changed),
# the environment, then `python -m MODULE ARGS`. With --own-domain the run gets a
# ROS_DOMAIN_ID of its own, whatever the shell's, so that it never joins a user's graph
# (TEST_ROS_DOMAIN_ID chooses it, as for the tests).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
own_domain=0
if [ "${1:-}" = --own-domain ]; then own_domain=1; shift; fi
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
[ $own_domain = 1 ] && export ROS_DOMAIN_ID=${TEST_ROS_DOMAIN_ID:-$((150 + $$ % 50))}
exec python -m "$@"
