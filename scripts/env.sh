# Source me: activates .venv, sources the colcon install, keeps DDS discovery on this host.
# Usage: source scripts/env.sh   (after scripts/setup.sh)
_sc_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ ! -f "$_sc_root/.venv/bin/activate" ] || [ ! -f "$_sc_root/install/setup.bash" ]; then
  echo "scripts/env.sh: run scripts/setup.sh first" >&2
  return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
source "$_sc_root/.venv/bin/activate"
# colcon's setup scripts reference unset variables; source them without nounset.
_sc_nounset=$(set +o | grep nounset)
set +u
# shellcheck disable=SC1091
source "$_sc_root/install/setup.bash"
eval "$_sc_nounset"
export SHARED_CONTROL_ROOT="$_sc_root"
export ROS_AUTOMATIC_DISCOVERY_RANGE=${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}
# Faster DDS discovery (config/fastdds_discovery.xml says why), unless you have a profile.
export FASTRTPS_DEFAULT_PROFILES_FILE=${FASTRTPS_DEFAULT_PROFILES_FILE:-$_sc_root/config/fastdds_discovery.xml}
unset _sc_root _sc_nounset
