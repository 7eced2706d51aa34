// sim_bench: the simulator's two benchmarks (issue 3, checks 14-15), printing what they measure.
//  1. Speed: the warehouse world headless with the lidar on (and off), driven along its route;
//     simulated seconds per CPU second of the process (one thread, so one core) and per wall
//     second, the time of each stage of a step, and the machine it ran on.
//  2. Energy sanity: the warehouse route at a steady 0.6 m/s with Table 2's load on each section
//     (no unexpected obstacles: the follower does not avoid them), J per metre beside Table 2.
// Writes report/sim_bench.json and report/sim_bench.md (--out-dir).
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/sim/lidar.hpp"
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

double processCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// One speed run: simulated seconds against wall and process CPU seconds (the process is one
// thread, so CPU time is what one core spent on it whatever else the machine was doing).
struct SpeedRun {
  double sim_s = 0, wall_s = 0, cpu_s = 0;
  double cpuFactor() const { return sim_s / cpu_s; }
  double wallFactor() const { return sim_s / wall_s; }
};

SpeedRun speedRun(const SgvConfig& sgv, SimParams params, const Scenario& sc, std::shared_ptr<const OccupancyMap> map,
                  bool lidar, double sim_seconds, StepProfile* profile = nullptr, bool indexed_broad_phase = true) {
  params.lidar.enabled = lidar;
  SgvSimulator sim(sgv, params, sgv.vehicle(sc.vehicle), map, sc.obstacles);
  sim.reset(sc.start);
  sim.setSection(sc.sections[0].name);
  sim.setLoads(sc.sections[0].loads);
  sim.setStepProfile(profile);
  sim.setIndexedBroadPhase(indexed_broad_phase);
  PurePursuit follower(sc.start, sc.sections[0].waypoints, 0.6);
  const double cpu0 = processCpuS();
  const auto start = std::chrono::steady_clock::now();
  while (sim.time() < sim_seconds) {
    sim.commandVelocity(follower.command(sim.groundTruth().pose));
    sim.run(0.02);
  }
  SpeedRun r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_s = processCpuS() - cpu0;
  r.sim_s = sim.time();
  return r;
}

// The run of median CPU factor, and the best (the least disturbed by other work on the machine).
std::vector<SpeedRun> byCpuFactor(std::vector<SpeedRun> runs) {
  std::sort(runs.begin(), runs.end(), [](const SpeedRun& a, const SpeedRun& b) { return a.cpuFactor() < b.cpuFactor(); });
  return runs;
}
SpeedRun median(const std::vector<SpeedRun>& runs) { return byCpuFactor(runs)[runs.size() / 2]; }
SpeedRun best(const std::vector<SpeedRun>& runs) { return byCpuFactor(runs).back(); }

// The lidar alone: scans from poses every 0.25 m along the route (each section with its
// obstacles), with the slice walk that scan() does and with OcTree::castRay (what it replaced),
// CPU time of each and whether any range differs.
struct LidarTiming {
  int scans = 0, differing_scans = 0;
  double slice_us = 0, octree_us = 0;  // CPU per scan
};

LidarTiming timeLidar(const LidarParams& params, const Scenario& sc, const OccupancyMap& map) {
  Lidar lidar(params, &map, sc.obstacles);
  LidarTiming t;
  LaserScanData a, b;
  Pose2D from = sc.start;
  for (const Section& s : sc.sections) {
    lidar.setSection(s.name);
    std::vector<Pose2D> poses;
    for (const PlanarWaypoint& w : s.waypoints) {
      const double dx = w.x_m - from.x_m, dy = w.y_m - from.y_m, len = std::hypot(dx, dy);
      const double yaw = len > 1e-9 ? std::atan2(dy, dx) : from.yaw_rad;
      for (double d = 0.0; d < len; d += 0.25) poses.push_back({from.x_m + dx * d / len, from.y_m + dy * d / len, yaw});
      from = {w.x_m, w.y_m, yaw};
    }
    std::mt19937_64 rng_a(1), rng_b(1);
    double c0 = processCpuS();
    for (const Pose2D& p : poses) lidar.scan(p, 0.0, rng_a, a);
    double c1 = processCpuS();
    t.slice_us += 1e6 * (c1 - c0);
    for (const Pose2D& p : poses) lidar.scanWithOctreeCastRay(p, 0.0, rng_b, b);
    t.octree_us += 1e6 * (processCpuS() - c1);
    t.scans += static_cast<int>(poses.size());
    // The last pose's ranges, and the noise generators' states after all of them.
    if (std::memcmp(a.ranges.data(), b.ranges.data(), a.ranges.size() * sizeof(float)) != 0 || rng_a() != rng_b())
      ++t.differing_scans;
  }
  t.slice_us /= t.scans;
  t.octree_us /= t.scans;
  return t;
}

// What the figures were measured on.
struct Machine {
  std::string cpu_model = "unknown";
  unsigned logical_cpus = 0;
  int cpus_allowed = 0;  // this process's affinity mask
  std::string load_before, load_after;  // /proc/loadavg: 1, 5, 15 min
  std::string compiler = std::string("GCC ") + __VERSION__;
  bool native_arch = false;  // built with -march=native (EDWA_NATIVE_ARCH)
};

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string one, five, fifteen;
  if (!(f >> one >> five >> fifteen)) return "unknown";
  return one + " " + five + " " + fifteen;
}

Machine describeMachine() {
  Machine m;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon != std::string::npos) m.cpu_model = line.substr(line.find_first_not_of(" \t", colon + 1));
    break;
  }
  m.logical_cpus = std::thread::hardware_concurrency();
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) m.cpus_allowed = CPU_COUNT(&set);
  m.load_before = loadAverage();
#if defined(__AVX2__)
  m.native_arch = true;
#endif
  return m;
}

int run(int argc, char** argv) {
  std::string out_dir = std::string(EDWA_SOURCE_DIR) + "/report";
  double seconds = 60.0;
  int repeat = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out-dir" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--seconds" && i + 1 < argc) seconds = std::atof(argv[++i]);
    else if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else if (a == "-h" || a == "--help") {
      std::cout << "usage: sim_bench [--out-dir DIR] [--seconds S] [--repeat N]\n"
                   "  --out-dir  where sim_bench.json/.md go (default: the package's report/)\n"
                   "  --seconds  simulated time of each speed run (default 60)\n"
                   "  --repeat   speed runs of each kind, lidar on and off in turn; the median is reported (default 5)\n";
      return 0;
    } else throw InvalidInput("argument", "'" + a + "'", "--out-dir DIR, --seconds S, --repeat N or --help");
  }
  requirePositive(seconds, "--seconds");
  if (repeat < 1 || repeat > 100) throw InvalidInput("--repeat", std::to_string(repeat), "1..100");
  Machine machine = describeMachine();
  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams params = loadSimParams(defaultSimConfigPath());
  const Scenario sc = loadScenario(scenarioPath("warehouse"), sgv);
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(sc.map_path));

  std::printf("speed: warehouse, headless, one thread, %.0f s of simulated time each, %d runs each\n", seconds, repeat);
  std::printf("  machine: %s, %u logical CPUs (%d allowed), load average %s\n", machine.cpu_model.c_str(),
              machine.logical_cpus, machine.cpus_allowed, machine.load_before.c_str());
  std::vector<SpeedRun> runs_on, runs_off;
  for (int k = 0; k < repeat; ++k) {  // in turn, so both kinds see the same machine load
    runs_on.push_back(speedRun(sgv, params, sc, map, true, seconds));
    runs_off.push_back(speedRun(sgv, params, sc, map, false, seconds));
  }
  const SpeedRun on = median(runs_on), off = median(runs_off), on_best = best(runs_on), off_best = best(runs_off);
  std::printf("  lidar on  (%d rays at %.0f Hz, %.0f m): %.1f x real time per CPU second (%.1f x per wall second)\n",
              params.lidar.rays, params.lidar.rate_hz, params.lidar.range_max_m, on.cpuFactor(), on.wallFactor());
  std::printf("  lidar off: %.1f x real time per CPU second (%.1f x per wall second)\n", off.cpuFactor(), off.wallFactor());
  std::printf("  best of %d: %.1f x with the lidar on, %.1f x off (per CPU second)\n", repeat, on_best.cpuFactor(), off_best.cpuFactor());
  std::printf("  target >= 200 x with the lidar on, on one core: %s\n", on.cpuFactor() >= 200.0 ? "met" : "NOT met");
  // Where the time goes: one more lidar-on run with the stage clocks on (their own cost included).
  StepProfile profile;
  const SpeedRun timed = speedRun(sgv, params, sc, map, true, seconds, &profile);
  // The same with ODE's own broad phase (dSpaceCollide2 over every map box): what the grid saves.
  StepProfile ode_profile;
  const SpeedRun ode_timed = speedRun(sgv, params, sc, map, true, seconds, &ode_profile, false);
  const double collision_us = 1e6 * timed.cpu_s * profile.seconds[StepProfile::kCollision] / timed.wall_s / static_cast<double>(profile.steps);
  const double ode_collision_us =
      1e6 * ode_timed.cpu_s * ode_profile.seconds[StepProfile::kCollision] / ode_timed.wall_s / static_cast<double>(ode_profile.steps);
  const double per_step_us = 1e6 * timed.cpu_s / static_cast<double>(profile.steps);
  // Shares of the run's wall time by the stage clocks (steady clock: a preemption lands in a
  // stage in proportion to its length), and the CPU time of a step split by those shares.
  std::array<double, StepProfile::kStages + 1> share{};
  for (int k = 0; k < StepProfile::kStages; ++k)
    share[static_cast<std::size_t>(k)] = profile.seconds[static_cast<std::size_t>(k)] / timed.wall_s;
  share[StepProfile::kStages] = 1.0 - profile.totalS() / timed.wall_s;  // outside step(): the follower, the loop
  const auto stageName = [](int k) { return k < StepProfile::kStages ? StepProfile::name(k) : "outside"; };
  std::printf("  stages (lidar on, %.2f us CPU per %g ms step with the clocks, %.1f x):\n", per_step_us,
              1e3 * params.physics.step_s, timed.cpuFactor());
  for (int k = 0; k <= StepProfile::kStages; ++k)
    std::printf("    %-10s %5.1f %%  %6.2f us CPU per step\n", stageName(k), 100.0 * share[static_cast<std::size_t>(k)],
                share[static_cast<std::size_t>(k)] * per_step_us);
  std::printf("  collision: %.2f us CPU per step with the grid broad phase, %.2f us with dSpaceCollide2 over every box\n",
              collision_us, ode_collision_us);
  const LidarTiming lidar_timing = timeLidar(params.lidar, sc, *map);
  std::printf("  lidar alone: %.1f us CPU per scan with the slice walk, %.1f us with OcTree::castRay (%.1f x), %d scans, "
              "%d sections differing\n",
              lidar_timing.slice_us, lidar_timing.octree_us, lidar_timing.octree_us / lidar_timing.slice_us,
              lidar_timing.scans, lidar_timing.differing_scans);
  machine.load_after = loadAverage();

  SimParams quiet = params;
  quiet.lidar.enabled = false;
  SgvSimulator sim(sgv, quiet, sgv.vehicle(sc.vehicle), map, {});
  const std::vector<SectionRun> runs = driveRoute(sim, sc, 0.6);
  const YAML::Node table2 = YAML::LoadFile(std::string(EDWA_SOURCE_DIR) + "/reference/paper_tables.json")["table2_simulation_mission"]["rows"];
  std::ostringstream md;
  JsonWriter js;
  md << "# Simulator benchmark (`sim_bench`)\n\n" << std::fixed;
  md.precision(1);
  md << "Speed, warehouse world headless, one thread: **" << on.cpuFactor() << "× real time with the lidar on** ("
     << params.lidar.rays << " rays, " << params.lidar.rate_hz << " Hz, " << params.lidar.range_max_m << " m), "
     << off.cpuFactor() << "× with it off, simulated seconds per second of the process's CPU time (target ≥ 200× with "
     << "the lidar on, issue 15: " << (on.cpuFactor() >= 200.0 ? "met" : "NOT met") << "). Per wall second, on a machine "
     << "shared with other work: " << on.wallFactor() << "× and " << off.wallFactor() << "×. Median of " << repeat
     << " runs of " << seconds << " s each (best: " << on_best.cpuFactor() << "× and " << off_best.cpuFactor()
     << "×), the pure-pursuit follower on section a at 0.6 m/s, " << formatNumber(1e3 * params.physics.step_s)
     << " ms physics steps (`dWorldStep`), the " << formatNumber(params.control.rate_hz) << " Hz controller and the "
     << formatNumber(params.lidar.rate_hz) << " Hz lidar.\n\n"
     << "| run | simulated s | CPU s | wall s | × real time (CPU) | × real time (wall) |\n|---|---|---|---|---|---|\n";
  for (int k = 0; k < repeat; ++k)
    for (const auto* r : {&runs_on[static_cast<std::size_t>(k)], &runs_off[static_cast<std::size_t>(k)]}) {
      md.precision(1);
      md << "| " << (r == &runs_on[static_cast<std::size_t>(k)] ? "lidar on " : "lidar off ") << k + 1 << " | " << r->sim_s
         << " | ";
      md.precision(3);
      md << r->cpu_s << " | " << r->wall_s << " | ";
      md.precision(1);
      md << r->cpuFactor() << " | " << r->wallFactor() << " |\n";
    }
  md.precision(2);
  md << "\nWhere the time goes (one more lidar-on run with stage clocks around each part of `SgvSimulator::step`, "
     << "steady clock, their own cost included: " << per_step_us << " µs of CPU per " << formatNumber(1e3 * params.physics.step_s) << " ms step, ";
  md.precision(1);
  md << timed.cpuFactor() << "×; a stage's µs are its share of that):\n\n| stage | what | share | µs of CPU per step |\n"
     << "|---|---|---|---|\n";
  const long control_every = std::lround(1.0 / (params.control.rate_hz * params.physics.step_s));
  const long lidar_every = std::lround(1.0 / (params.lidar.rate_hz * params.physics.step_s));
  const std::string control_what = "the " + formatNumber(params.control.rate_hz) +
                                   " Hz velocity controller and sensor readouts (every " + std::to_string(control_every) + "th step)";
  const std::string lidar_what = "the lidar scan (every " + std::to_string(lidar_every) + "th step, " +
                                 std::to_string(params.lidar.rays) + " rays)";
  const std::string what[StepProfile::kStages + 1] = {
      "motor torques, drivetrain friction, caster drag, power and energy accounting",
      "contact generation: the vehicle's geoms against the ground, walls and obstacles (`nearCallback`)",
      "ODE `dWorldStep`: the constraint rows of two hinges and the contacts, LCP (Dantzig) and integration",
      "contact forces read back, wheel loads, energy breakdown, kinetic energy, collision bookkeeping, finiteness",
      control_what,
      lidar_what,
      "outside `step()`: the follower, the bench loop, `run()`"};
  for (int k = 0; k <= StepProfile::kStages; ++k) {
    md.precision(1);
    md << "| " << stageName(k) << " | " << what[k] << " | " << 100.0 * share[static_cast<std::size_t>(k)] << " % | ";
    md.precision(2);
    md << share[static_cast<std::size_t>(k)] * per_step_us << " |\n";
  }
  const double solver_us = share[StepProfile::kSolver] * per_step_us;
  md.precision(2);
  md << "\nThe collision stage takes " << collision_us << " µs of CPU a step with the grid over the world's boxes, "
     << ode_collision_us << " µs with ODE's `dSpaceCollide2` over every one of them (the same contacts in the same "
     << "order: `Simulator.IndexedBroadPhaseGivesOdesContactsBitForBit`).\n";
  md << "\nODE's `dWorldStep` alone, " << solver_us << " µs a step, caps the speed at ";
  md.precision(0);
  md << 1e6 * params.physics.step_s / solver_us << "× real time whatever the rest costs: the exact LCP of two hinges (5 rows each) and six "
     << "ground contacts (two wheels with normal, two friction and three rolling rows, two of those with zero bounds; four "
     << "frictionless casters with one), 26 rows, factorised and pivoted every " << formatNumber(1e3 * params.physics.step_s)
     << " ms step.\n";  md.precision(2);
  md << "\nThe lidar alone, " << lidar_timing.scans << " scans from poses every 0.25 m along the route: "
     << lidar_timing.slice_us << " µs of CPU per scan of " << params.lidar.rays << " rays with the walk over the octree's "
     << "flat slice that `Lidar::scan` does, " << lidar_timing.octree_us << " µs with OctoMap's `OcTree::castRay` (what it "
     << "replaced; ";
  md.precision(1);
  md << lidar_timing.octree_us / lidar_timing.slice_us << "× slower), "
     << (lidar_timing.differing_scans == 0 ? "the same ranges" : "RANGES DIFFERING") << " (`test_lidar` compares "
     << "them bit for bit on every world).\n\n"
     << "Machine: " << machine.cpu_model << ", " << machine.logical_cpus << " logical CPUs (" << machine.cpus_allowed
     << " allowed to this process), load average " << machine.load_before << " before and " << machine.load_after
     << " after (1, 5, 15 min); " << machine.compiler << (machine.native_arch ? ", -march=native" : ", portable build")
     << ".\n\n"
     << "Energy at a steady 0.6 m/s along the warehouse route with Table 2's load on each section (pure pursuit, "
        "no unexpected obstacles), `dc_motor` power model:\n\n"
     << "| section | mass kg | distance m | time s | energy J | J/m | paper E0 J/m | collisions |\n|---|---|---|---|---|---|---|---|\n";
  const auto speedJson = [&](const SpeedRun& r) {
    js.beginObject()
        .field("sim_s", r.sim_s)
        .field("cpu_s", r.cpu_s)
        .field("wall_s", r.wall_s)
        .field("x_real_time_cpu", r.cpuFactor())
        .field("x_real_time_wall", r.wallFactor())
        .endObject();
  };
  js.beginObject()
      .key("machine")
      .beginObject()
      .field("cpu_model", machine.cpu_model)
      .field("logical_cpus", static_cast<int>(machine.logical_cpus))
      .field("cpus_allowed", machine.cpus_allowed)
      .field("load_average_before", machine.load_before)
      .field("load_average_after", machine.load_after)
      .field("compiler", machine.compiler)
      .field("native_arch", machine.native_arch)
      .endObject()
      .key("speed")
      .beginObject()
      .field("lidar_on_x_real_time", on.cpuFactor())
      .field("lidar_off_x_real_time", off.cpuFactor())
      .field("lidar_on_x_real_time_wall", on.wallFactor())
      .field("lidar_off_x_real_time_wall", off.wallFactor())
      .field("lidar_on_x_real_time_best", on_best.cpuFactor())
      .field("lidar_off_x_real_time_best", off_best.cpuFactor())
      .field("basis", "simulated s per CPU s of the process (one thread); the _wall figures per wall s")
      .field("target_x_real_time", 200.0)
      .field("sim_seconds", seconds)
      .field("repeat", repeat)
      .field("rays", params.lidar.rays)
      .key("runs_lidar_on")
      .beginArray();
  for (const SpeedRun& r : runs_on) speedJson(r);
  js.endArray().key("runs_lidar_off").beginArray();
  for (const SpeedRun& r : runs_off) speedJson(r);
  js.endArray()
      .key("stages_lidar_on")
      .beginObject()
      .field("cpu_us_per_step", per_step_us)
      .field("steps", profile.steps)
      .field("scans", profile.scans);
  for (int k = 0; k <= StepProfile::kStages; ++k) {
    js.field(std::string(stageName(k)) + "_share", share[static_cast<std::size_t>(k)]);
    js.field(std::string(stageName(k)) + "_cpu_us_per_step", share[static_cast<std::size_t>(k)] * per_step_us);
  }
  js.endObject()
      .key("lidar_alone")
      .beginObject()
      .field("scans", lidar_timing.scans)
      .field("slice_walk_cpu_us_per_scan", lidar_timing.slice_us)
      .field("octree_castray_cpu_us_per_scan", lidar_timing.octree_us)
      .field("sections_differing", lidar_timing.differing_scans)
      .endObject()
      .key("broad_phase")
      .beginObject()
      .field("grid_collision_cpu_us_per_step", collision_us)
      .field("ode_dspacecollide2_collision_cpu_us_per_step", ode_collision_us)
      .endObject()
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
