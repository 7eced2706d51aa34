#!/usr/bin/env bash
# The main demonstration. Until the warehouse mission benchmark exists: the paper's Fig. 4
# open-loop check, printing the three end poses.
set -euo pipefail
source "$(dirname "$0")/env.sh"
mkdir -p "$EDWA_ROOT/.build/demo"
"$WS/devel/lib/$PKG/fig4_demo" --csv "$EDWA_ROOT/.build/demo/fig4_paths.csv"
