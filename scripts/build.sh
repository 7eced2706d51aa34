#!/usr/bin/env bash
# Builds the package in a catkin workspace under .build/ws (src/ links back to this checkout).
set -euo pipefail
source "$(dirname "$0")/env.sh"
mkdir -p "$WS/src" "$ROS_LOG_DIR"
ln -sfn "$EDWA_ROOT" "$WS/src/$PKG"
cd "$WS"
catkin_make -j"$JOBS" \
  -DCMAKE_BUILD_TYPE=Release \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 \
  -DCATKIN_ENABLE_TESTING=ON
# Test executables are not part of 'all'; build them here so 'make test' only runs them.
make -C "$WS/build" -j"$JOBS" tests
