#!/usr/bin/env bash
# Reproduces the README's RViz picture, doc/rviz_move_base.png (make rviz-screenshot): real
# move_base with this package's plugin drives the obstacle world on the simulator
#   roslaunch energy_dwa_local_planner move_base_sim.launch world:=obstacle planner:=energy \
#       mission:=true rviz:=true realtime_factor:=1
# while RViz (rviz/energy_dwa.rviz) runs on a virtual X display (Xvfb) with Mesa's software
# OpenGL; scripts/rviz_capture.py grabs the display once the SGV is beside the unexpected box.
# Installs rviz and Xvfb first (deps/debian-packages-rviz.txt, not needed by make test) and needs
# the workspace built with ROS navigation (make build).
# Environment: RVIZ_AT_X (m, default 10.4: RViz draws about 0.5-1 m behind on a loaded machine, so
# the picture shows the SGV beside the box at x = 10 m), RVIZ_OUT (default doc/rviz_move_base.png),
# RVIZ_WORLD (default obstacle), ROS_MASTER_PORT (default: a free one).
set -euo pipefail
source "$(dirname "$0")/env.sh"
"$EDWA_ROOT/scripts/install_deps.sh" "$EDWA_ROOT/deps/debian-packages-rviz.txt"
[ -r "$WS/devel/setup.bash" ] || { echo "rviz_screenshot: build first (make build)" >&2; exit 2; }
ws_setup
if ! rospack find move_base >/dev/null 2>&1 || [ ! -e "$WS/devel/lib/libenergy_dwa_planner_ros.so" ]; then
  echo "rviz_screenshot: needs move_base and the plugin (make build with ROS navigation available)" >&2
  exit 2
fi

at_x="${RVIZ_AT_X:-10.4}"
out="${RVIZ_OUT:-$EDWA_ROOT/doc/rviz_move_base.png}"
world="${RVIZ_WORLD:-obstacle}"
free_port() { "$PYTHON" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
port="${ROS_MASTER_PORT:-$(free_port)}"
export ROS_MASTER_URI="http://localhost:$port"
# The window size of rviz/energy_dwa.rviz: the screen is the window (no window manager).
read -r width height < <("$PYTHON" -c 'import sys, yaml; g = yaml.safe_load(open(sys.argv[1]))["Window Geometry"]; print(g["Width"], g["Height"])' "$EDWA_ROOT/rviz/energy_dwa.rviz")

display_num=90
while [ -e "/tmp/.X${display_num}-lock" ] || [ -e "/tmp/.X11-unix/X${display_num}" ]; do display_num=$((display_num + 1)); done
export DISPLAY=":$display_num"
export LIBGL_ALWAYS_SOFTWARE=1  # Mesa's llvmpipe: no GPU needed
log_dir="$ROS_LOG_DIR/rviz_screenshot"
mkdir -p "$log_dir"

xvfb_pid='' launch_pid=''
cleanup() {
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT "$launch_pid" 2>/dev/null || true
    for _ in $(seq 30); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.5; done
    kill -TERM "$launch_pid" 2>/dev/null || true
  fi
  [ -z "$xvfb_pid" ] || kill "$xvfb_pid" 2>/dev/null || true
}
trap cleanup EXIT

Xvfb "$DISPLAY" -screen 0 "${width}x${height}x24" -nolisten tcp >"$log_dir/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${display_num}" ] && break; sleep 0.1; done
kill -0 "$xvfb_pid" 2>/dev/null || { echo "rviz_screenshot: Xvfb did not start (see $log_dir/xvfb.log)" >&2; exit 1; }

echo "rviz_screenshot: display $DISPLAY (${width}x${height}), ROS master port $port, world $world; log in $log_dir"
roslaunch -p "$port" energy_dwa_local_planner move_base_sim.launch world:="$world" planner:=energy mission:=true \
  rviz:=true realtime_factor:=1 >"$log_dir/roslaunch.log" 2>&1 &
launch_pid=$!
"$PYTHON" "$EDWA_ROOT/scripts/rviz_capture.py" --display "$DISPLAY" --at-x "$at_x" --out "$out"
