#!/usr/bin/env bash
# Makes ROS navigation (move_base, nav_core, costmap_2d, navfn, the recoveries and the real
# dwa_local_planner) available to this package's build, tests and benchmarks.
#
#   1. A ROS Noetic install that has navigation (rospack finds move_base): use it, build nothing.
#   2. Otherwise the upstream snapshot (../shared/upstream/navigation-*.tar.gz beside this
#      checkout, or the tarball or source folder given in EDWA_NAVIGATION_SRC): unpack it,
#      unmodified, into .build/nav_ws/src (ignored by git) and build it there with catkin_make.
#      Rebuilt only when the snapshot changes (its SHA-256 is kept in .build/nav_ws/.source).
#   3. Neither: say so once; the plugin and the move_base tests are skipped, the rest builds.
#
# Prints the devel space to source on its last line ("navigation: <setup.bash>"), or
# "navigation: none". Nothing of navigation is ever written into the repository.
set -euo pipefail
source "$(dirname "$0")/env.sh"

NAV_WS="$EDWA_ROOT/.build/nav_ws"

system_navigation() {
  # A Noetic install: /opt/ros/noetic/setup.bash puts move_base on ROS_PACKAGE_PATH.
  local setup
  for setup in /opt/ros/noetic/setup.bash; do
    [ -r "$setup" ] || continue
    if (set +u; source "$setup"; rospack find move_base && rospack find dwa_local_planner) >/dev/null 2>&1; then
      echo "$setup"
      return 0
    fi
  done
  return 1
}

find_snapshot() {
  if [ -n "${EDWA_NAVIGATION_SRC:-}" ]; then
    [ -e "$EDWA_NAVIGATION_SRC" ] || { echo "build_navigation: EDWA_NAVIGATION_SRC='$EDWA_NAVIGATION_SRC' does not exist (expected a navigation tarball or source folder)" >&2; exit 2; }
    echo "$EDWA_NAVIGATION_SRC"
    return 0
  fi
  local f
  for f in "$EDWA_ROOT"/../shared/upstream/navigation-*.tar.gz; do
    [ -r "$f" ] && { echo "$(cd "$(dirname "$f")" && pwd)/$(basename "$f")"; return 0; }
  done
  return 1
}

if setup=$(system_navigation); then
  echo "build_navigation: using the installed ROS navigation ($setup)"
  echo "navigation: $setup"
  exit 0
fi

if ! src=$(find_snapshot); then
  echo "build_navigation: no ROS navigation installed and no snapshot in ../shared/upstream/ (or EDWA_NAVIGATION_SRC):" \
       "the move_base plugin and its tests are skipped"
  echo "navigation: none"
  exit 0
fi

# What the snapshot is: its tarball's hash, or the folder's file list and sizes.
if [ -f "$src" ]; then
  id=$(sha256sum "$src" | cut -d' ' -f1)
else
  id=$(cd "$src" && find . -type f -printf '%p %s %T@\n' | sort | sha256sum | cut -d' ' -f1)
fi

if [ -f "$NAV_WS/devel/setup.bash" ] && [ "$(cat "$NAV_WS/.source" 2>/dev/null)" = "$id" ]; then
  echo "build_navigation: navigation snapshot already built in ${NAV_WS#"$EDWA_ROOT"/}"
  echo "navigation: $NAV_WS/devel/setup.bash"
  exit 0
fi

echo "build_navigation: building ROS navigation from $src into ${NAV_WS#"$EDWA_ROOT"/} (about 10 min on 2 cores, once)"
rm -rf "$NAV_WS"
mkdir -p "$NAV_WS/src"
if [ -f "$src" ]; then
  tar -xzf "$src" -C "$NAV_WS/src" --exclude="*/global_planner"
else
  cp -a "$src/." "$NAV_WS/src/" && rm -rf "$NAV_WS"/src/*/global_planner
fi
start=$(date +%s)
cd "$NAV_WS"
# global_planner is not needed by move_base (navfn is its default global planner); tests of the
# snapshot are not ours to run. The log keeps the compiler's output out of the console.
if ! catkin_make -j"$JOBS" \
    -DCMAKE_BUILD_TYPE=Release \
    -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DPython3_EXECUTABLE=/usr/bin/python3 \
    -DCATKIN_ENABLE_TESTING=OFF \
    -DCATKIN_BLACKLIST_PACKAGES=global_planner > "$NAV_WS/build.log" 2>&1; then
  tail -40 "$NAV_WS/build.log" >&2
  echo "build_navigation: building the navigation snapshot failed; full log: $NAV_WS/build.log" >&2
  exit 1
fi
echo "$id" > "$NAV_WS/.source"
echo "build_navigation: built in $(( $(date +%s) - start )) s"
echo "navigation: $NAV_WS/devel/setup.bash"
