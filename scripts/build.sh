#!/usr/bin/env bash
# Builds the package in a catkin workspace under .build/ws (src/ links back to this checkout).
# First makes ROS navigation available (scripts/build_navigation.sh: an installed Noetic
# navigation, else the upstream snapshot built into .build/nav_ws, else none); the workspace then
# extends it, so CMake finds nav_core and costmap_2d and builds the move_base plugin.
set -euo pipefail
source "$(dirname "$0")/env.sh"
mkdir -p "$WS/src" "$ROS_LOG_DIR"
# rospack and catkin look for packages below every package folder: not inside .build/ (this
# package is linked into .build/ws/src, and .build/nav_ws/src holds navigation's own).
touch "$EDWA_ROOT/.build/rospack_nosubdirs" "$EDWA_ROOT/.build/CATKIN_IGNORE"
ln -sfn "$EDWA_ROOT" "$WS/src/$PKG"

nav_line=$("$EDWA_ROOT/scripts/build_navigation.sh" | tee /dev/stderr | tail -1)
nav_setup=${nav_line#navigation: }
underlay=none
if [ "$nav_setup" != none ]; then
  underlay=$nav_setup
  set +u
  # shellcheck disable=SC1090
  source "$nav_setup"
  set -u
fi
# The underlay is fixed when the workspace is configured: configure again when it changed.
force=()
if [ "$(cat "$WS/.underlay" 2>/dev/null)" != "$underlay" ]; then
  force=(--force-cmake)
  rm -rf "$WS/build/CMakeCache.txt"
fi

cd "$WS"
# Portable binaries unless asked (EDWA_NATIVE_ARCH=ON make build: -march=native, see CMakeLists.txt);
# passed every time so a cached value of an older configuration does not linger.
catkin_make -j"$JOBS" "${force[@]}" \
  -DCMAKE_BUILD_TYPE=Release \
  -DEDWA_NATIVE_ARCH="${EDWA_NATIVE_ARCH:-OFF}" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON
echo "$underlay" > "$WS/.underlay"
# Test executables are not part of 'all'; build them here so 'make test' only runs them.
make -C "$WS/build" -j"$JOBS" tests
