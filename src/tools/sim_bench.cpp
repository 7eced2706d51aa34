// sim_bench: the simulator's two benchmarks (issue 3, checks 14-15), printing what they measure.
//  1. Speed: the warehouse world headless with the lidar on (and off), driven along its route;
//     simulated seconds per wall second on one core.
//  2. Energy sanity: the warehouse route at a steady 0.6 m/s with Table 2's load on each section
//     (no unexpected obstacles: the follower does not avoid them), J per metre beside Table 2.
// Writes report/sim_bench.json and report/sim_bench.md (--out-dir).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/sim/pure_pursuit.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {
namespace {

struct SectionRun {
  std::string name;
  double mass_kg = 0, distance_m = 0, time_s = 0, energy_j = 0;
  WheelPair energy_motor_j;
  int collisions = 0;
  bool reached = false;
};

// Drives every section with the pure-pursuit follower; loads change at each station.
std::vector<SectionRun> driveRoute(SgvSimulator& sim, const Scenario& sc, double speed) {
  std::vector<SectionRun> out;
  sim.reset(sc.start);
  for (std::size_t k = 0; k < sc.sections.size(); ++k) {
    const Section& s = sc.sections[k];
    sim.setSection(s.name);
    sim.setLoads(s.loads);
    SectionRun run;
    run.name = s.name;
    run.mass_kg = sim.loadedVehicle().inertial.mass_kg;
    const double e0 = sim.power().total_energy_j, t0 = sim.time();
    const WheelPair m0 = sim.power().energy_j;
    const int c0 = sim.collisions().events;
    PurePursuit follower(sim.groundTruth().pose, s.waypoints, speed);
    Pose2D last = sim.groundTruth().pose;
    const double limit = t0 + 3.0 * follower.lengthM() / speed + 20.0;
    while (sim.time() < limit && !follower.done(sim.groundTruth().pose, 0.05)) {
      sim.commandVelocity(follower.command(sim.groundTruth().pose));
      sim.run(0.02);
      const Pose2D now = sim.groundTruth().pose;
      run.distance_m += std::hypot(now.x_m - last.x_m, now.y_m - last.y_m);
      last = now;
    }
    sim.commandVelocity({0.0, 0.0});
    sim.run(1.0);  // stand at the station
    run.reached = follower.done(sim.groundTruth().pose, 0.15);
    run.time_s = sim.time() - t0;
    run.energy_j = sim.power().total_energy_j - e0;
    run.energy_motor_j = {sim.power().energy_j.right - m0.right, sim.power().energy_j.left - m0.left};
    run.collisions = sim.collisions().events - c0;
    out.push_back(run);
  }
  return out;
}

double speedRatio(const SgvConfig& sgv, SimParams params, const Scenario& sc, std::shared_ptr<const OccupancyMap> map,
                  bool lidar, double sim_seconds, double* wall_out) {
  params.lidar.enabled = lidar;
  SgvSimulator sim(sgv, params, sgv.vehicle(sc.vehicle), map, sc.obstacles);
  sim.reset(sc.start);
  sim.setSection(sc.sections[0].name);
  sim.setLoads(sc.sections[0].loads);
  PurePursuit follower(sc.start, sc.sections[0].waypoints, 0.6);
  const auto start = std::chrono::steady_clock::now();
  while (sim.time() < sim_seconds) {
    sim.commandVelocity(follower.command(sim.groundTruth().pose));
    sim.run(0.02);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  *wall_out = wall;
  return sim.time() / wall;
}

int run(int argc, char** argv) {
  std::string out_dir = std::string(EDWA_SOURCE_DIR) + "/report";
  double seconds = 60.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out-dir" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: sim_bench [--out-dir DIR] [--seconds S]\n"
                   "  --out-dir  where sim_bench.json/.md go (default: the package's report/)\n"
                   "  --seconds  simulated time of each speed run (default 60)\n";
      return 0;
    } else throw InvalidInput("argument", "'" + a + "'", "--out-dir DIR, --seconds S or --help");
  }
  requirePositive(seconds, "--seconds");
  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams params = loadSimParams(defaultSimConfigPath());
  const Scenario sc = loadScenario(scenarioPath("warehouse"), sgv);
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));

  double wall_on = 0, wall_off = 0;
  std::printf("speed: warehouse, headless, one core, %.0f s of simulated time each\n", seconds);
  const double on = speedRatio(sgv, params, sc, map, true, seconds, &wall_on);
  std::printf("  lidar on  (%d rays at %.0f Hz, %.0f m): %.1f x real time (%.2f s wall)\n", params.lidar.rays,
              params.lidar.rate_hz, params.lidar.range_max_m, on, wall_on);
  const double off = speedRatio(sgv, params, sc, map, false, seconds, &wall_off);
  std::printf("  lidar off: %.1f x real time (%.2f s wall); target >= 50 x with the lidar on: %s\n", off, wall_off,
              on >= 50.0 ? "met" : "NOT met");

  SimParams quiet = params;
  quiet.lidar.enabled = false;
  SgvSimulator sim(sgv, quiet, sgv.vehicle(sc.vehicle), map, {});
  const std::vector<SectionRun> runs = driveRoute(sim, sc, 0.6);
  const YAML::Node table2 = YAML::LoadFile(std::string(EDWA_SOURCE_DIR) + "/reference/paper_tables.json")["table2_simulation_mission"]["rows"];
  std::ostringstream md;
  JsonWriter js;
  md << "# Simulator benchmark (`sim_bench`)\n\n"
     << "Speed, warehouse world headless on one core: **" << std::fixed;
  md.precision(1);
  md << on << "× real time with the lidar on** (" << params.lidar.rays << " rays, " << params.lidar.rate_hz << " Hz, "
     << params.lidar.range_max_m << " m), " << off << "× with it off (target ≥ 50× with the lidar on).\n\n"
     << "Energy at a steady 0.6 m/s along the warehouse route with Table 2's load on each section (pure pursuit, "
        "no unexpected obstacles), `dc_motor` power model:\n\n"
     << "| section | mass kg | distance m | time s | energy J | J/m | paper E0 J/m | collisions |\n|---|---|---|---|---|---|---|---|\n";
  js.beginObject()
      .key("speed")
      .beginObject()
      .field("lidar_on_x_real_time", on)
      .field("lidar_off_x_real_time", off)
      .field("sim_seconds", seconds)
      .field("rays", params.lidar.rays)
      .endObject()
      .key("route_0_6_mps")
      .beginArray();
  double dist = 0, energy = 0, time = 0, paper_e = 0, paper_d = 0;
  std::printf("energy: warehouse route at 0.6 m/s with Table 2's loads\n");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const SectionRun& r = runs[k];
    const double paper_jpm = table2[k][14].as<double>() / table2[k][12].as<double>();
    paper_e += table2[k][14].as<double>();
    paper_d += table2[k][12].as<double>();
    std::printf("  %s: %5.1f kg %6.2f m %6.1f s %7.0f J  %5.1f J/m (paper E0 %5.1f J/m)%s%s\n", r.name.c_str(),
                r.mass_kg, r.distance_m, r.time_s, r.energy_j, r.energy_j / r.distance_m, paper_jpm,
                r.reached ? "" : "  NOT REACHED", r.collisions ? "  COLLISION" : "");
    md.precision(1);
    md << "| " << r.name << " | " << r.mass_kg << " | " << r.distance_m << " | " << r.time_s << " | ";
    md.precision(0);
    md << r.energy_j << " | ";
    md.precision(1);
    md << r.energy_j / r.distance_m << " | " << paper_jpm << " | " << r.collisions << " |\n";
    js.beginObject()
        .field("section", r.name)
        .field("mass_kg", r.mass_kg)
        .field("distance_m", r.distance_m)
        .field("time_s", r.time_s)
        .field("energy_j", r.energy_j)
        .field("energy_right_j", r.energy_motor_j.right)
        .field("energy_left_j", r.energy_motor_j.left)
        .field("reached", r.reached)
        .field("collisions", r.collisions)
        .endObject();
    dist += r.distance_m, energy += r.energy_j, time += r.time_s;
  }
  std::printf("  total: %.1f m, %.0f s, %.0f J = %.1f J/m (paper Table 2 E0: %.0f J / %.1f m = %.1f J/m)\n", dist, time,
              energy, energy / dist, paper_e, paper_d, paper_e / paper_d);
  md << "| total | | " << dist << " | " << time << " | ";
  md.precision(0);
  md << energy << " | ";
  md.precision(1);
  md << energy / dist << " | " << paper_e / paper_d << " | |\n";
  js.endArray()
      .key("route_total")
      .beginObject()
      .field("distance_m", dist)
      .field("time_s", time)
      .field("energy_j", energy)
      .field("j_per_m", energy / dist)
      .field("paper_e0_j_per_m", paper_e / paper_d)
      .endObject()
      .endObject();
  writeTextFile(out_dir + "/sim_bench.md", md.str(), "--out-dir");
  writeTextFile(out_dir + "/sim_bench.json", js.text(), "--out-dir");
  std::printf("wrote %s/sim_bench.{json,md}\n", out_dir.c_str());
  return 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) {
  try {
    return edwa::run(argc, argv);
  } catch (const edwa::InvalidInput& err) {
    std::cerr << "sim_bench: " << err.what() << "\n";
    return 2;
  } catch (const edwa::SimulationDiverged& err) {
    std::cerr << "sim_bench: " << err.what() << "\n";
    return 3;
  }
}
