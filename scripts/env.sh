# Sourced by the scripts in this folder: where the catkin workspace is and how ROS is set up.
# shellcheck shell=bash
EDWA_ROOT="${EDWA_ROOT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}"
WS="$EDWA_ROOT/.build/ws"
PKG=energy_dwa_local_planner
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"
export PYTHON=/usr/bin/python3
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
export ROS_HOME="$EDWA_ROOT/.build/ros_home"
export ROS_LOG_DIR="$ROS_HOME/log"
JOBS="${JOBS:-$(nproc)}"

ws_setup() {
  # The devel space's setup script reads unset variables; source it without -u.
  set +u
  # shellcheck disable=SC1091
  source "$WS/devel/setup.bash"
  set -u
}
