#!/usr/bin/env bash
# Runs set-up, then every test: package unit tests (src/*/test), workspace integration and
# end-to-end tests (test/), and flake8. Exits non-zero on any failure. Extra arguments go
# to pytest (for example: scripts/test.sh -k laser).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
cd "$root"
export ROS_AUTOMATIC_DISCOVERY_RANGE=${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}
echo "[test] flake8"
flake8 src test
echo "[test] pytest"
shopt -s nullglob
python -m pytest src/*/test test "$@"
