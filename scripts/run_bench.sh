#!/usr/bin/env bash
# Every benchmark of the project (make bench), each printing its figures and refreshing report/:
#   sim_bench        simulator speed (CPU and wall), its stages,  report/sim_bench.{json,md}
#                    the machine, and route energy
#   estimator_bench  load estimation accuracy (LS and MLP)       report/estimator.{json,md}
#   mlp_bench        MLP inference speed per kernel, against the  report/mlp_bench.{json,md}
#                    core's multiply-add bound measured in the same run
#   planner_bench    planning cycle time over the mission        report/planner_bench.{json,md}
#   trajectory_energy_bench  the energy critic's predictors (physics, report/trajectory_energy.{json,md}
#                    mlp) against the simulator on whole candidate trajectories
#                    of the warehouse missions: energy error and ranking per cycle;
#                    trajectory_energy_model.py: a trajectory-level model tried  report/trajectory_energy_model.md
#   energy_floor     the least energy and time of every section report/floor_<world>.{json,md} + paths figure
#                    of the four worlds, with grid convergence,   (before the missions: their reports compare)
#   mission_bench    the warehouse mission, all variants         report/mission.{json,md} + figures
#                    the lab (Table 3), E0 and E, LAB_REPEAT     report/mission_lab.{json,md} + figures
#                    repetitions (default 3; the paper's 28 take about 45 min here)
#   jobs_speed       the warehouse, E0 and E, 2 repetitions, with   report/jobs_speed.{json,md}
#                    -j 1 and -j BENCH_JOBS: what -j buys, and that it changes no result
#   movebase_bench   the warehouse and the lab through real move_base report/movebase.{json,md},
#                    (dwa_local_planner, E0, E, E-mlp), MOVEBASE_REPEAT  movebase_<world>.json + figures
#                    seeds (default 2; about an hour)
#   movebase_cycle   the same, warehouse, dwa-default beside E-mlp  report/movebase_cycle/movebase.{json,md}
#                    only: move_base's full cycle with the mlp critic
# Table 1 (training) is not a benchmark run here: scripts/run_table1.py retrains (README, "Learning").
# BENCH_JOBS (default: the core count): mission_bench's runs at once, each a child process, the
# same reports whatever the count. movebase_bench stays at MOVEBASE_JOBS=1: its runs are real-time
# ROS stacks, and two of them on two shared cores would slow each other's planning cycles.
set -euo pipefail
source "$(dirname "$0")/env.sh"
bin="$WS/devel/lib/$PKG"
out="$EDWA_ROOT/report"
mkdir -p "$out"
run() { echo; echo "== $*"; local t0; t0=$(date +%s); "$@"; echo "   ($(( $(date +%s) - t0 )) s wall)"; }
run "$bin/sim_bench" --out-dir "$out"
run "$bin/estimator_bench" --out-dir "$out"
run "$bin/mlp_bench" --out-dir "$out"
run "$bin/planner_bench" --out-dir "$out"
run "$bin/trajectory_energy_bench" -j "${BENCH_JOBS:-$(nproc)}" --out-dir "$out" 2>"$out/trajectory_energy_progress.log"
run "$PYTHON" "$EDWA_ROOT/scripts/trajectory_energy_model.py" --report "$out/trajectory_energy.json" --md "$out/trajectory_energy_model.md"
# The lab's loops are the slow ones to refine (~2 min and ~1.3 GB each): its first attempt only.
for spec in warehouse:all lab:attempt1 obstacle:all corridor:all; do
  world=${spec%%:*}
  run "$bin/energy_floor" --world "$world" --drive --convergence "${spec#*:}" --out-dir "$out" 2>"$out/floor_${world}_progress.log"
  run "$PYTHON" "$EDWA_ROOT/scripts/floor.py" --floor "$out/floor_$world.json" --paths "$out/floor_${world}_paths.png"
done
jobs=${BENCH_JOBS:-$(nproc)}
run "$bin/mission_bench" -j "$jobs" --variants "${MISSION_VARIANTS:-E0,E,E-nominal,E-oracle,E-mlp}" --out-dir "$out" 2>"$out/mission_progress.log"
run "$PYTHON" "$EDWA_ROOT/scripts/mission_report.py" --stem "$out/mission"
run "$bin/mission_bench" -j "$jobs" --world lab --variants E0,E --repeat "${LAB_REPEAT:-28}" --out-dir "$out" 2>"$out/mission_lab_progress.log"
run "$PYTHON" "$EDWA_ROOT/scripts/mission_report.py" --stem "$out/mission_lab"
run "$PYTHON" "$EDWA_ROOT/scripts/jobs_speed.py" --jobs "$jobs" --out "$out/jobs_speed"
# The planners inside the real move_base (skipped, saying why, where ROS navigation is absent):
# the warehouse and the lab, dwa_local_planner (two configurations), E0, E and E-mlp,
# MOVEBASE_REPEAT seeds (default 2; about an hour on two cores).
run "$PYTHON" "$EDWA_ROOT/scripts/movebase_bench.py" -j "${MOVEBASE_JOBS:-1}" --out-dir "$out"
# The plugin's whole cycle in move_base with the mlp energy critic (issue 15, item 1), beside
# dwa_local_planner at its default sampling in the same run: the warehouse, two seeds, one run at a
# time (about 6 min), report/movebase_cycle/movebase.{json,md}.
mkdir -p "$out/movebase_cycle"
run "$PYTHON" "$EDWA_ROOT/scripts/movebase_bench.py" --worlds warehouse --variants dwa-default,E-mlp -j 1 --out-dir "$out/movebase_cycle"
