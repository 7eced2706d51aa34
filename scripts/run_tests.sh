#!/usr/bin/env bash
# Runs every test of the package (gtest and rostest) one after another, then prints one line per
# suite and the closing line 'N passed, N failed'. Exits non-zero on any failure or missing result.
set -euo pipefail
source "$(dirname "$0")/env.sh"
ws_setup
results="$WS/build/test_results"
rm -rf "$results"
start=$(date +%s)
# Serial on purpose (-j1): rostests start their own masters and the simulator is timing-aware.
# The full log goes to .build/ws/build/run_tests.log; the console shows the failures.
make -C "$WS/build" -j1 run_tests > "$WS/build/run_tests.log" 2>&1 || true
grep -E -B3 -A12 'Failure$|\[  FAILED  \] [A-Za-z]|FAILURE|Traceback|Segmentation|Aborted' "$WS/build/run_tests.log" | head -200 || true
echo "tests took $(( $(date +%s) - start )) s"
exec "$PYTHON" "$EDWA_ROOT/scripts/test_summary.py" "$results"
