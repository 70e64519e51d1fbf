#!/usr/bin/env bash
# Republish a recorded session over DDS with its /clock, at a chosen rate.
# Usage: scripts/replay.sh SESSION_FOLDER [--rate X] [--topics /a /b ...] [--no-clock]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
exec python -m mi_control.replay "$@"
