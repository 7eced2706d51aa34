#!/usr/bin/env bash
# Runs every test of the package (gtest and Python suites side by side, then the rostests one
# after another), then prints one line per suite and the closing line 'N passed, N failed'. Exits
# non-zero on any failure or missing result. TEST_JOBS: suites at once (default the core count).
set -euo pipefail
source "$(dirname "$0")/env.sh"
ws_setup
results="$WS/build/test_results"
rm -rf "$results"
start=$(date +%s)
# The gtest and Python suites run side by side (-j, default the core count: none needs a ROS
# master, a port or a fixed file); the rostests one after another (-j1), as each starts sim_node
# with its own master and the simulator runs against the wall clock.
# The full log goes to .build/ws/build/run_tests.log; the console shows the failures.
jobs="${TEST_JOBS:-$(nproc)}"
pkg=energy_dwa_local_planner
{
  make -C "$WS/build" -j"$jobs" tests &&
    make -C "$WS/build" -j"$jobs" -k "run_tests_${pkg}_gtest" "run_tests_${pkg}_pyunit"
  make -C "$WS/build" -j1 -k "run_tests_${pkg}_rostest"
} > "$WS/build/run_tests.log" 2>&1 || true
grep -E -B3 -A12 'Failure$|\[  FAILED  \] [A-Za-z]|FAILURE|Traceback|Segmentation|Aborted' "$WS/build/run_tests.log" | head -200 || true
echo "tests took $(( $(date +%s) - start )) s"
exec "$PYTHON" "$EDWA_ROOT/scripts/test_summary.py" "$results"
