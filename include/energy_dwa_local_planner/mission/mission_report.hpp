// MissionReportWriter: the one writer of mission results, shared by mission_bench (headless) and
// mission_node (through ROS), so scripts/mission_report.py reads both. It writes
//   <stem>.json        {world, energy_scale, repeat, power_model, planner_overrides: ["NAME=VALUE", ...],
//                       runs: [{variant, ..., sections: [...]}], wall_s[, machine, jobs]}
//   <stem>_trace.csv   variant,section,t_s,x_m,y_m,v_mps,omega_rps,power_right_w,power_left_w (10 Hz)
// The JSON is written by close(); the trace as runs are added.
//
// Each section carries "breakdown", where its energy_j went (energy/energy_breakdown.hpp has the
// exact definitions), in J over the section:
//   "breakdown": {"itemised": true,          false under the paper power model (buckets 0)
//                 "total_j",                  = the section's energy_j
//                 "idle_j", "copper_j", "drivetrain_j", "wheel_rolling_j", "caster_rolling_j",
//                 "braking_j", "kinetic_j", "residual_j",     the buckets: they sum to total_j
//                 "turning_j",                the share spent turning (a part of total_j, cross-cutting)
//                 "shaft_work_j",             the motors' mechanical work (not a bucket)
//                 "right": {...}, "left": {...}}  per motor: electrical_j, idle_j, copper_j,
//                                             braking_j, shaft_work_j, drivetrain_j, wheel_rolling_j
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"

namespace edwa {

// Writes `b` as the "breakdown" object above (the value only: call after key("breakdown")).
void writeEnergyBreakdown(JsonWriter& js, const EnergyBreakdown& b);

class MissionReportWriter {
 public:
  // Throws InvalidInput naming `stem` when <stem>_trace.csv cannot be opened for writing.
  // `planner_overrides`: the planner parameters the runs set over config/planner.yaml (mission_bench --param).
  MissionReportWriter(const std::string& stem, const Scenario& scenario, double energy_scale, int repeat,
                      const std::string& power_model, const std::vector<std::string>& planner_overrides = {});
  // Appends one run; its trace goes to the CSV when `with_trace` (mission_bench: the first repetition).
  void add(const MissionResult& run, bool with_trace);
  // add() in two halves, for runs made in other processes (mission_bench -j): the run's JSON
  // record and its trace's CSV lines rendered where it ran, then appended here as add() would.
  static std::string renderRun(const MissionResult& run);
  static std::string renderTrace(const MissionResult& run, const Scenario& scenario);
  void addRendered(const std::string& run_record, const std::string& trace_lines);
  // Writes <stem>.json; throws InvalidInput when it cannot. With `machine` (machineDescription())
  // also "machine" and "jobs": where the runs ran and how many at once (mission_bench -j).
  void close(double wall_s, const std::string& machine = "", int jobs = 0);

 private:
  std::string stem_;
  Scenario scenario_;
  std::ofstream trace_;
  JsonWriter js_;
};

}  // namespace edwa
