#!/usr/bin/env bash
# The main demonstration (make demo): the warehouse mission of the paper's Table 2, headless on the
# simulator, for the general DWA (E0) and the energy-aware DWA with the estimated (E), the nominal
# unloaded (E-nominal) and the true (E-oracle) load. Writes report/mission.{json,md}, the trace and
# the figures (paths, velocities, motor power, energy breakdown, and the energy-time plane against
# the energy floor, which energy_floor computes first: report/floor_warehouse.{json,md}) and prints
# the table beside the paper's and the energy breakdown.
# MISSION_VARIANTS overrides the variant list (mission_bench --help).
set -euo pipefail
source "$(dirname "$0")/env.sh"
variants="${MISSION_VARIANTS:-E0,E,E-nominal,E-oracle,E-mlp}"
mkdir -p "$EDWA_ROOT/report"
"$WS/devel/lib/$PKG/energy_floor" --world warehouse --drive --out-dir "$EDWA_ROOT/report" 2>"$EDWA_ROOT/report/floor_warehouse_progress.log"
"$PYTHON" "$EDWA_ROOT/scripts/floor.py" --floor "$EDWA_ROOT/report/floor_warehouse.json" --paths "$EDWA_ROOT/report/floor_warehouse_paths.png"
"$WS/devel/lib/$PKG/mission_bench" --variants "$variants" --out-dir "$EDWA_ROOT/report" 2>"$EDWA_ROOT/report/mission_progress.log"
"$PYTHON" "$EDWA_ROOT/scripts/mission_report.py" --stem "$EDWA_ROOT/report/mission"
