// planner_bench: how long one planning cycle takes (issue 6 item 8), measured where it matters —
// on the simulator through the whole warehouse mission, with the lidar marking the unexpected
// obstacles into the LocalGrid. It times DwaPlanner::computeVelocity alone (one thread), for the
// general DWA (energy critic off) and the energy critic with each torque predictor, and prints
// median, 99th percentile and maximum. The MLP case runs once per MLP kernel this CPU has (generic:
// the build's target; avx2/avx512: chosen at run time, the planner's default is the widest), and the
// output names the SIMD the rest of the build was compiled for (EDWA_NATIVE_ARCH). Writes
// <out>/planner_bench.{json,md}. Not a timed test: the figures depend on the machine and its load,
// which the output states.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <thread>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/learning/mlp_evaluator.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"

namespace edwa {
namespace {

int run(int argc, char** argv) {
  std::string out_dir = std::string(EDWA_SOURCE_DIR) + "/report", world = "warehouse";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out-dir" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--world" && i + 1 < argc) world = argv[++i];
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: planner_bench [--world warehouse] [--out-dir DIR]\n";
      return 0;
    } else {
      throw InvalidInput("argument", "'" + a + "'", "--world NAME or --out-dir DIR");
    }
  }
  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams sim = loadSimParams(defaultSimConfigPath());
  const PlannerParams planner = loadPlannerParams(defaultPlannerConfigPath());
  const Scenario sc = loadScenario(scenarioPath(world), sgv);
  const double delta = planner.energy_scale > 0 ? planner.energy_scale : 1.0;
  const MissionRunner runner(sgv, sim, planner, sc, MissionOptions{});
  struct Case {
    std::string name;
    MissionVariant variant;
    std::string mlp_kernel;  // for the mlp predictor
  };
  std::vector<Case> cases;
  const auto add = [&](const std::string& name, const char* variant, double scale, EnergyPredictor predictor,
                       LoadKnowledge load, const std::string& kernel) {
    Case c;
    c.name = name;
    c.variant.name = variant;
    c.variant.energy_scale = scale;
    c.variant.predictor = predictor;
    c.variant.load = load;
    c.mlp_kernel = kernel;
    cases.push_back(c);
  };
  add("energy critic off (E0)", "E0", 0.0, EnergyPredictor::kPhysics, LoadKnowledge::kNominal, "");
  add("energy critic, physics", "E", delta, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated, "");
  const std::vector<MlpKernel> kernels = availableMlpKernels();
  for (auto k = kernels.rbegin(); k != kernels.rend(); ++k)  // the planner's default (widest) first
    if (*k == kernels.back() || *k == MlpKernel::kGeneric)
      add(std::string("energy critic, mlp (") + toString(*k) + " kernel)", "E-mlp", delta, EnergyPredictor::kMlp,
          LoadKnowledge::kEstimated, toString(*k));
  const char* simd = Eigen::SimdInstructionSetsInUse();
  double load[3] = {0, 0, 0};  // the machine may be shared: say how busy it was
  if (getloadavg(load, 3) < 0) load[0] = -1;
  std::printf("planner_bench: %s, %d x %d samples, sim_time %.2f s, sim_dt %.3f s, %s, %u hardware threads\n",
              sc.name.c_str(), planner.vx_samples, planner.vth_samples, planner.sim_time, planner.sim_dt,
              planner.use_dwa ? "dynamic window" : "reachable window", std::thread::hardware_concurrency());
  std::printf("load average at start: %.2f (1 min)\n", load[0]);
  std::printf("compiled for Eigen SIMD %s (EDWA_NATIVE_ARCH %s); the planner's MLP kernel by default: %s\n",
              simd, EDWA_NATIVE_ARCH_BUILD ? "ON" : "OFF", toString(defaultMlpKernel()));
  std::printf("%-26s %8s %10s %10s %10s %8s\n", "case", "cycles", "median ms", "p99 ms", "max ms", "mission");
  std::ostringstream md;
  JsonWriter js;
  js.beginObject()
      .field("world", sc.name)
      .field("vx_samples", planner.vx_samples)
      .field("vth_samples", planner.vth_samples)
      .field("sim_time", planner.sim_time)
      .field("sim_dt", planner.sim_dt)
      .field("use_dwa", planner.use_dwa)
      .field("energy_scale", delta)
      .field("simd", simd)
      .field("native_arch", static_cast<bool>(EDWA_NATIVE_ARCH_BUILD))
      .field("load_average_1min", load[0])
      .field("hardware_threads", static_cast<int>(std::thread::hardware_concurrency()))
      .key("cases")
      .beginArray();
  md << "# planner_bench\n\nOne planning cycle (DwaPlanner::computeVelocity, one thread) over the " << sc.name
     << " mission on the simulator, lidar obstacles in the LocalGrid; " << planner.vx_samples << " x "
     << planner.vth_samples << " samples, sim_time " << planner.sim_time << " s, sim_dt " << planner.sim_dt
     << " s; compiled for Eigen SIMD " << simd << " (EDWA_NATIVE_ARCH " << (EDWA_NATIVE_ARCH_BUILD ? "ON" : "OFF")
     << "), the MLP kernel as named; " << std::thread::hardware_concurrency() << " hardware threads, load average "
     << load[0] << " at start. Target: median <= 2 ms with the MLP energy critic.\n\n"
     << "| case | cycles | median [ms] | p99 [ms] | max [ms] | mission |\n|---|---:|---:|---:|---:|---|\n";
  std::vector<std::pair<std::string, std::vector<CycleProfile::Stage>>> stage_rows;
  for (const Case& c : cases) {
    MissionResult m;
    std::string status;
    try {
      // The MLP kernel is chosen where the predictor builds its evaluator: $EDWA_MLP_KERNEL.
      if (!c.mlp_kernel.empty()) setenv("EDWA_MLP_KERNEL", c.mlp_kernel.c_str(), 1);
      m = runner.run(c.variant, 1);
      unsetenv("EDWA_MLP_KERNEL");
      status = m.failedSections() == 0 ? "all sections ok" : std::to_string(m.failedSections()) + " failed section(s)";
    } catch (const InvalidInput& err) {
      status = std::string("not available: ") + err.what();
    }
    std::printf("%-26s %8zu %10.3f %10.3f %10.3f  %s\n", c.name.c_str(), m.planner_cycles, m.planner_cycle_median_ms,
                m.planner_cycle_p99_ms, m.planner_cycle_max_ms, status.c_str());
    js.beginObject()
        .field("case", c.name)
        .field("mlp_kernel", c.mlp_kernel)
        .field("cycles", m.planner_cycles)
        .field("median_ms", m.planner_cycle_median_ms)
        .field("p99_ms", m.planner_cycle_p99_ms)
        .field("max_ms", m.planner_cycle_max_ms)
        .field("status", status)
        .key("stages")
        .beginArray();
    for (const CycleProfile::Stage& st : m.planner_stages)
      js.beginObject()
          .field("stage", st.name)
          .field("cycles", st.cycles)
          .field("mean_ms", st.mean_ms)
          .field("median_ms", st.median_ms)
          .field("p99_ms", st.p99_ms)
          .field("max_ms", st.max_ms)
          .endObject();
    js.endArray().endObject();
    stage_rows.emplace_back(c.name, m.planner_stages);
    md << "| " << c.name << " | " << m.planner_cycles << " | " << m.planner_cycle_median_ms << " | "
       << m.planner_cycle_p99_ms << " | " << m.planner_cycle_max_ms << " | " << status << " |\n";
  }
  js.endArray().endObject();
  // Where a cycle's time goes: the local grid's update (outside computeVelocity, which the table
  // above times) and each of the planner's stages, median / p99 over the cycles in which it ran.
  md << "\nWhere the time goes, per stage (median / p99 ms over the cycles in which the stage ran; `local grid` is "
        "the LocalGrid's update before computeVelocity, not in the cycle above; `goal approach` runs instead of "
        "the trajectories and critics while stopping and turning at a goal; each critic's figure is its prepare and "
        "score; `–`: the stage never ran, as a critic of weight 0 does not: E0's energy critic, and the velocity and "
        "twirling critics at their shipped weight 0):\n\n| stage |";
  for (const auto& row : stage_rows) md << " " << row.first << " |";
  md << "\n|---|";
  for (std::size_t i = 0; i < stage_rows.size(); ++i) md << "---:|";
  md << "\n";
  const std::size_t n_stages = stage_rows.empty() ? 0 : stage_rows.front().second.size();
  for (std::size_t k = 0; k < n_stages; ++k) {
    md << "| " << stage_rows.front().second[k].name << " |";
    for (const auto& row : stage_rows) {
      char cell[64] = "–";
      if (k < row.second.size() && row.second[k].cycles > 0)
        std::snprintf(cell, sizeof cell, "%.3f / %.3f", row.second[k].median_ms, row.second[k].p99_ms);
      md << " " << cell << " |";
    }
    md << "\n";
  }
  md << "\nFor scale: this is the planner core alone. movebase_bench (report/movebase.md) measures move_base's whole "
        "control cycle, with our plugin and with the real dwa_local_planner at the same sample count and horizon.\n";
  writeTextFile(out_dir + "/planner_bench.json", js.text(), "--out-dir");
  writeTextFile(out_dir + "/planner_bench.md", md.str(), "--out-dir");
  std::printf("wrote %s/planner_bench.{json,md}\n", out_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("planner_bench", edwa::run, argc, argv); }
