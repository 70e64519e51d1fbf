#!/usr/bin/env bash
# Starts one node the way `ros2 run` does, with its defaults from config/<node>.yaml.
# Usage: scripts/run_node.sh <package> <executable> [--ros-args -p name:=value ...]
# Uses `ros2 run` where the ros2 CLI exists, the installed executable otherwise. Runs the
# (idempotent, fast) set-up first so that it works on a fresh clone.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
package=$1 executable=$2
shift 2
case ${1:-} in
  ''|--ros-args) ;;
  -h|--help)
    echo "Usage: $(basename "${WRAPPER:-$0}") [--ros-args -p name:=value ... --params-file FILE]"
    echo "Starts $package $executable with its defaults from config/$executable.yaml."
    echo
    "$root/scripts/setup.sh" >/dev/null
    # shellcheck disable=SC1091
    source "$root/scripts/env.sh"
    exec python -m teleop_common.describe "$executable" "$root/config" ;;
  *)
    echo "$(basename "${WRAPPER:-$0}"): expected --ros-args -p name:=value ... (or --help)," \
         "got '$1'" >&2
    exit 2 ;;
esac
"$root/scripts/setup.sh" >/dev/null
# shellcheck disable=SC1091
source "$root/scripts/env.sh"
params=()
# The checkout's parameter file, so edits apply without a rebuild.
[ -f "$root/config/$executable.yaml" ] && params=(--ros-args --params-file "$root/config/$executable.yaml")
if command -v ros2 >/dev/null 2>&1; then
  exec ros2 run "$package" "$executable" "${params[@]}" "$@"
fi
exec "$root/install/$package/lib/$package/$executable" "${params[@]}" "$@"
