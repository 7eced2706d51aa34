// load_worth: what knowing the load (mass and CoM) is worth to the energy-aware planner (issue 12,
// item 3). Builds symmetric and graded cases from the shipped worlds in code (mission/load_worth.hpp:
// the obstacle world's box passed left or right, free or with the other side closed; the corridor
// turned left and, mirrored, right; each with the load on either side; a centred mass from 0 to
// the motors' limit; the same containers stacked high or laid flat), runs each on the simulator
// with E-nominal (the planner assumes the unloaded vehicle), E (the estimated load) and E-oracle
// (the true load) through MissionRunner, and solves each case's energy floor with the true load
// (EnergyFloor). Writes <out>/load_worth.json; scripts/load_worth_report.py makes
// load_worth.{md,png} of it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/job_runner.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/floor/energy_floor.hpp"
#include "energy_dwa_local_planner/mission/load_worth.hpp"
#include "energy_dwa_local_planner/mission/mission_report.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

void usage() {
  std::cout <<
      "usage: load_worth [--families LIST] [--repeat N] [--seed S] [--variants LIST] [--out-dir DIR] [--work-dir DIR]\n"
      "                  [--masses LIST] [-j N]\n"
      "  --families  comma list of pass, turn, mass, high (default: all)\n"
      "                pass: the obstacle world's box, route free / left side only / right side only (the other side\n"
      "                      closed by an added box), with 3 stacked containers (55.5 kg) or a 100 kg box on the left or\n"
      "                      the right of the deck\n"
      "                turn: the corridor world (a 90 deg left turn) and its mirror image (a right turn), the same loads\n"
      "                      on either side\n"
      "                mass: a centred 0.60 x 0.50 m box of 0 kg up to the motors' limit, obstacle world and corridor\n"
      "                high: 6 containers stacked (top 1.08 m above the deck) or laid flat 3 x 2, the same CoM_l x, y\n"
      "  --repeat    noise seeds per case and variant, S .. S+N-1 (default 2)\n"
      "  --seed      the first seed S (default 1)\n"
      "  --variants  comma list of E-nominal, E, E-oracle, E-norm, E-oracle-norm, E0 (default E-nominal,E,E-oracle);\n"
      "              E-norm, E-oracle-norm: the estimated, the true load with δ × (unloaded mass / the load's mass)\n"
      "              (MissionVariant::energy_scale_per_mass): the energy term weighs against the other critics as\n"
      "              it does unloaded\n"
      "  --masses    the mass family's load masses in kg, comma list; 'limit' is the motors' limit (default\n"
      "              0,50,100,150,200,limit)\n"
      "  --out-dir   where load_worth.json goes (default: the package's report/)\n"
      "  --work-dir  where the mirrored maps go (default: the package's .build/load_worth)\n"
      "  -j, --jobs  cases at once, each a child process (default: the hardware threads, here " +
          std::to_string(defaultJobCount()) + "); the JSON is the\n"
      "              same whatever N (the floors' wall times apart); progress lines are prefixed [case id] when N > 1\n"
      "Then: scripts/load_worth_report.py --json DIR/load_worth.json (writes load_worth.md and load_worth.png beside it)\n";
}

struct Case {
  std::string id, family, world, route = "", load, load_side;
  Scenario sc;
  bool has_obstacle = false;
  double obstacle_x = 0, obstacle_y = 0;
};

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string s; std::getline(ss, s, ',');)
    if (!s.empty()) out.push_back(s);
  return out;
}

bool listed(const std::vector<std::string>& list, const std::string& name) {
  for (const auto& s : list)
    if (s == name) return true;
  return false;
}

// The largest centred load mass (kg, to 0.5 kg) the motors carry by MissionRunner's own check.
double motorLimitLoadKg(const MissionRunner& runner, const VehicleSpec& vehicle) {
  double lo = 0.0, hi = 2000.0;
  if (!runner.overloadReason(composeLoads(vehicle, massBox(hi, 0.0, 0.0))).empty()) {
    while (hi - lo > 0.5) {
      const double mid = 0.5 * (lo + hi);
      (runner.overloadReason(composeLoads(vehicle, massBox(mid, 0.0, 0.0))).empty() ? lo : hi) = mid;
    }
  }
  return std::floor(lo * 2.0) / 2.0;
}

// The energy and time of a given path and speed profile (the nominal floor's) under another
// load's model (`profiler`): what the unloaded vehicle's optimum costs the loaded one. Not ok
// where a step breaks a limit with that load (the motors' torque, most likely).
struct Evaluated {
  bool ok = false;
  std::string reason;
  double energy_j = 0, time_s = 0, max_torque_nm = 0;
};
Evaluated evaluate(const SpeedProfiler& profiler, const std::vector<PathSample>& samples, const SpeedProfile& profile) {
  Evaluated out;
  if (!profile.feasible || profile.qdot.size() != samples.size()) {
    out.reason = "no nominal profile";
    return out;
  }
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (!(samples[i].dq > 0.0)) continue;  // a stop: no time passes on the profile
    const SpeedProfiler::Step st = profiler.step(samples[i - 1], samples[i], profile.qdot[i - 1], profile.qdot[i]);
    if (!st.ok) {
      out.reason = "step " + std::to_string(i) + " breaks a limit with the true load (torque or speed)";
      return out;
    }
    out.energy_j += st.energy_j, out.time_s += st.time_s;
    out.max_torque_nm = std::max(out.max_torque_nm, st.max_torque_nm);
  }
  out.ok = true;
  return out;
}

int run(int argc, char** argv) {
  std::string out_dir = std::string(EDWA_SOURCE_DIR) + "/report", work_dir = std::string(EDWA_SOURCE_DIR) + "/.build/load_worth";
  std::string families_text = "pass,turn,mass,high", variants_text = "E-nominal,E,E-oracle", masses_text = "0,50,100,150,200,limit";
  int repeat = 2, jobs = defaultJobCount();
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidInput(a, "missing", "a value");
      return argv[++i];
    };
    if (a == "--families") families_text = next();
    else if (a == "--repeat") repeat = std::atoi(next().c_str());
    else if (a == "--seed") seed = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--variants") variants_text = next();
    else if (a == "--masses") masses_text = next();
    else if (a == "--out-dir") out_dir = next();
    else if (a == "--work-dir") work_dir = next();
    else if (a == "-j" || a == "--jobs") jobs = std::atoi(next().c_str());
    else if (a == "-h" || a == "--help") return usage(), 0;
    else throw InvalidInput("argument", "'" + a + "'", "one of the options of --help");
  }
  if (repeat < 1) throw InvalidInput("--repeat", std::to_string(repeat), ">= 1");
  if (jobs < 1) throw InvalidInput("-j", std::to_string(jobs), ">= 1");
  const std::vector<std::string> families = splitList(families_text);
  for (const auto& f : families)
    if (f != "pass" && f != "turn" && f != "mass" && f != "high") throw InvalidInput("--families", "'" + f + "'", "pass, turn, mass or high");

  const SgvConfig sgv = loadSgvConfig(defaultSgvConfigPath());
  const SimParams sim = loadSimParams(defaultSimConfigPath());
  const PlannerParams planner = loadPlannerParams(defaultPlannerConfigPath());
  const double delta = planner.energy_scale > 0 ? planner.energy_scale : 1.0;
  std::vector<MissionVariant> variants;
  for (const std::string& name : splitList(variants_text)) {
    if (name == "E-nominal") variants.push_back({name, delta, EnergyPredictor::kPhysics, LoadKnowledge::kNominal});
    else if (name == "E") variants.push_back({name, delta, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated});
    else if (name == "E-oracle") variants.push_back({name, delta, EnergyPredictor::kPhysics, LoadKnowledge::kOracle});
    else if (name == "E0") variants.push_back({name, 0.0, EnergyPredictor::kPhysics, LoadKnowledge::kNominal});
    else if (name == "E-norm") variants.push_back({name, delta, EnergyPredictor::kPhysics, LoadKnowledge::kEstimated, true});
    else if (name == "E-oracle-norm") variants.push_back({name, delta, EnergyPredictor::kPhysics, LoadKnowledge::kOracle, true});
    else throw InvalidInput("--variants", "'" + name + "'", "E-nominal, E, E-oracle, E-norm, E-oracle-norm or E0");
  }

  const Scenario obstacle = loadScenario(scenarioPath("obstacle"), sgv);
  const Scenario corridor = loadScenario(scenarioPath("corridor"), sgv);
  const OccupancyMap obstacle_map = OccupancyMap::load(obstacle.map_path);
  const double map_y0 = obstacle_map.originY(), map_y1 = map_y0 + obstacle_map.height() * obstacle_map.resolution();
  const VehicleSpec& vehicle = sgv.vehicle(obstacle.vehicle);
  const double limit_kg = motorLimitLoadKg(MissionRunner(sgv, sim, planner, obstacle, MissionOptions{}), vehicle);
  std::fprintf(stderr, "motors' limit: a centred load of %.1f kg (%.1f kg in all)\n", limit_kg, limit_kg + vehicle.own.mass_kg);

  // The lateral load sets: (label, loads on the left, loads on the right).
  struct Lateral {
    std::string label;
    std::vector<BoxLoad> left, right;
  };
  const std::vector<Lateral> laterals = {
      {"3 containers stacked (55.5 kg), y ±0.25 m", stackedContainers(sgv, 3, 0.30, 0.25), stackedContainers(sgv, 3, 0.30, -0.25)},
      {"100 kg box 0.40 × 0.30 × 0.25 m, y ±0.22 m", massBox(100.0, 0.30, 0.22, 0.40, 0.30, 0.25), massBox(100.0, 0.30, -0.22, 0.40, 0.30, 0.25)}};
  const std::vector<std::string> lateral_ids = {"stack3", "box100"};

  std::vector<Case> cases;
  const auto addCase = [&](Case c) {
    if (!c.sc.obstacles.empty()) {
      c.has_obstacle = true;
      c.obstacle_x = c.sc.obstacles[0].x_m, c.obstacle_y = c.sc.obstacles[0].y_m;
    }
    cases.push_back(std::move(c));
  };
  if (listed(families, "pass")) {
    for (std::size_t l = 0; l < laterals.size(); ++l)
      for (const std::string side : {"left", "right"})
        for (const std::string route : {"free", "left", "right"}) {
          Case c;
          c.family = "pass", c.world = "obstacle", c.route = route, c.load = laterals[l].label, c.load_side = side;
          c.id = "pass_" + lateral_ids[l] + "_" + side + "_" + route;
          c.sc = withLoads(obstacle, side == "left" ? laterals[l].left : laterals[l].right, "_" + lateral_ids[l] + "_" + side);
          if (route != "free") c.sc = blockSide(c.sc, 0, route == "left" ? Side::kRight : Side::kLeft, map_y0, map_y1);
          addCase(c);
        }
  }
  if (listed(families, "turn")) {
    const Scenario mirrored = mirrorScenario(corridor, work_dir + "/corridor_mirrored");
    for (std::size_t l = 0; l < laterals.size(); ++l)
      for (const std::string turn : {"left", "right"})
        for (const std::string side : {"left", "right"}) {
          Case c;
          c.family = "turn", c.world = turn == "left" ? "corridor" : "corridor_mirrored", c.route = turn;
          c.load = laterals[l].label, c.load_side = side;
          c.id = "turn_" + lateral_ids[l] + "_" + side + "_" + turn;
          // Loads are given in the body frame: mirrorScenario flips the base world's loads, these
          // replace them, so "left" is the vehicle's left in both worlds.
          c.sc = withLoads(turn == "left" ? corridor : mirrored, side == "left" ? laterals[l].left : laterals[l].right,
                           "_" + lateral_ids[l] + "_" + side);
          addCase(c);
        }
  }
  if (listed(families, "mass")) {
    for (const std::string& m : splitList(masses_text)) {
      const double kg = m == "limit" ? limit_kg : std::atof(m.c_str());
      requireInRange(kg, 0.0, limit_kg, "--masses");
      for (const Scenario* base : {&obstacle, &corridor}) {
        Case c;
        c.family = "mass", c.world = base->name, c.route = base == &obstacle ? "free" : "left";
        char label[64];
        std::snprintf(label, sizeof label, "%.1f kg centred box%s", kg, m == "limit" ? " (motors' limit)" : "");
        c.load = label, c.load_side = "centre";
        std::snprintf(label, sizeof label, "mass_%s_%03.0fkg", base->name.c_str(), kg);
        c.id = label;
        c.sc = withLoads(*base, massBox(kg, 0.0, 0.0), "_" + std::string(label));
        addCase(c);
      }
    }
  }
  if (listed(families, "high")) {
    for (const Scenario* base : {&obstacle, &corridor})
      for (const std::string how : {"stacked", "flat"}) {
        Case c;
        c.family = "high", c.world = base->name, c.route = base == &obstacle ? "free" : "left";
        c.load = how == "stacked" ? "6 containers stacked (111 kg, top 1.08 m), CoM_l (0.30, 0.15) m"
                                  : "6 containers flat 3 × 2 (111 kg, 0.18 m), CoM_l (0.30, 0.15) m";
        c.load_side = "left";
        c.id = "high_" + base->name + "_" + how;
        c.sc = withLoads(*base, how == "stacked" ? stackedContainers(sgv, 6, 0.30, 0.15) : flatContainers(sgv, 6, 3, 0.30, 0.15),
                         "_" + how);
        addCase(c);
      }
  }

  JsonWriter js;
  js.beginObject()
      .field("tool", "load_worth")
      .field("energy_scale", delta)
      .field("repeat", repeat)
      .field("seed", static_cast<std::int64_t>(seed))
      .field("power_model", toString(sgv.power_model))
      .field("motor_limit_load_kg", limit_kg)
      .field("vehicle_mass_kg", vehicle.own.mass_kg)
      .field("vehicle_com_x_m", vehicle.own.com_x_m)
      .field("vehicle_com_y_m", vehicle.own.com_y_m)
      .field("max_vel_x", planner.max_vel_x)
      .field("acc_lim_x", planner.acc_lim_x);
  js.key("variants").beginArray();
  for (const auto& v : variants) js.value(v.name);
  js.endArray();
  js.key("cases").beginArray();
  // One job per case (its floors and its runs), in a child process each; the case's JSON object
  // comes back rendered and goes in in case order, so the file is the same whatever -j is.
  const std::string machine = machineDescription();  // its load average before the runs
  const auto wall0 = std::chrono::steady_clock::now();
  const std::size_t runs_per_case = variants.size() * static_cast<std::size_t>(repeat);
  const std::size_t runs_total = cases.size() * runs_per_case;
  const Job job = [&](std::size_t n, const JobContext& ctx) -> std::vector<std::string> {
    const Case& c = cases[n];
    char line[1024];
    const auto say = [&](int size) { ctx.progress(std::string(line, static_cast<std::size_t>(std::min<int>(size, sizeof line - 1)))); };
    say(std::snprintf(line, sizeof line, "[case %zu/%zu] %s", n + 1, cases.size(), c.id.c_str()));
    std::size_t runs_done = n * runs_per_case;
    JsonWriter js(2);  // an element of "cases" (in the top object)
    const LoadedVehicle lv = composeLoads(vehicle, c.sc.sections[0].loads);
    js.beginObject()
        .field("id", c.id).field("family", c.family).field("world", c.world).field("route", c.route)
        .field("load", c.load).field("load_side", c.load_side)
        .field("mass_kg", lv.inertial.mass_kg).field("load_mass_kg", lv.load_mass_kg)
        .field("com_x_m", lv.inertial.com_x_m).field("com_y_m", lv.inertial.com_y_m).field("com_height_m", lv.com_height_m)
        .field("load_com_x_m", lv.load_com_x_m).field("load_com_y_m", lv.load_com_y_m)
        .field("has_obstacle", c.has_obstacle).field("obstacle_x_m", c.obstacle_x).field("obstacle_y_m", c.obstacle_y);

    // The floor with the true load (the core's models; the section's obstacles known).
    const EnergyFloor floor(sgv, planner, c.sc, FloorOptions{});
    const SectionFloor f = floor.solve(0);
    std::vector<double> fx, fy;
    for (const PathSample& s : f.floor.samples) fx.push_back(s.x_m), fy.push_back(s.y_m);
    const Side floor_side = c.has_obstacle ? passSide(fx, fy, c.obstacle_x, c.obstacle_y) : Side::kNone;
    js.key("floor").beginObject()
        .field("ok", f.ok).field("reason", f.reason)
        .field("energy_j", f.floor.energy_j).field("time_s", f.floor.time_s).field("length_m", f.floor.length_m)
        .field("least_time_s", f.least_time.time_s).field("least_time_energy_j", f.least_time.energy_j)
        .field("side", toString(floor_side)).field("wall_s", f.wall_s)
        .endObject();
    // The floor the unloaded vehicle's model would choose (path, side and speed profile for no
    // load), driven with the true load: the model's own price of not knowing the load.
    const Scenario unloaded = withLoads(c.sc, {}, "_unloaded");
    const SectionFloor fn = EnergyFloor(sgv, planner, unloaded, FloorOptions{}).solve(0);
    std::vector<double> nx, ny;
    for (const PathSample& s : fn.floor.samples) nx.push_back(s.x_m), ny.push_back(s.y_m);
    const Evaluated ev = fn.ok ? evaluate(floor.profiler(0), fn.floor.samples, fn.floor.profile) : Evaluated{false, fn.reason};
    js.key("nominal_floor_with_true_load").beginObject()
        .field("ok", ev.ok).field("reason", ev.reason)
        .field("energy_j", ev.energy_j).field("time_s", ev.time_s).field("max_torque_nm", ev.max_torque_nm)
        .field("unloaded_energy_j", fn.floor.energy_j)
        .field("side", toString(c.has_obstacle ? passSide(nx, ny, c.obstacle_x, c.obstacle_y) : Side::kNone))
        .endObject();
    say(std::snprintf(line, sizeof line, "  floor %.1f J %.1f s%s%s; the unloaded floor's choice with the true load: %s %.1f J %.1f s",
                 f.floor.energy_j, f.floor.time_s, c.has_obstacle ? ", passes " : "", c.has_obstacle ? toString(floor_side) : "",
                 ev.ok ? "" : ev.reason.c_str(), ev.energy_j, ev.time_s));

    const MissionRunner runner(sgv, sim, planner, c.sc, MissionOptions{});
    js.key("runs").beginArray();
    for (const MissionVariant& v : variants)
      for (int rep = 0; rep < repeat; ++rep) {
        const MissionResult m = runner.run(v, seed + rep);
        ++runs_done;
        const SectionResult& r = m.sections.at(0);
        std::vector<double> xs, ys;
        for (const TraceSample& t : m.trace)
          if (t.section == 0) xs.push_back(t.x), ys.push_back(t.y);
        const Side side = c.has_obstacle ? passSide(xs, ys, c.obstacle_x, c.obstacle_y) : Side::kNone;
        js.beginObject()
            .field("variant", v.name).field("seed", static_cast<std::int64_t>(seed + rep))
            .field("success", r.success).field("reason", r.reason)
            .field("energy_j", r.energy_j).field("time_s", r.time_s).field("distance_m", r.distance_m)
            .field("energy_right_j", r.energy_right_j).field("energy_left_j", r.energy_left_j)
            .field("collisions", r.collisions).field("side", toString(side))
            .field("est_mass_kg", r.est_mass_kg).field("est_com_x_m", r.est_com_x_m).field("est_com_y_m", r.est_com_y_m)
            .field("est_quality", r.est_quality).field("est_time_s", r.est_time_s)
            .field("peak_v_mps", r.peaks.v_mps);
        js.key("breakdown");
        writeEnergyBreakdown(js, r.breakdown);
        js.endObject();
        say(std::snprintf(line, sizeof line, "  [%zu/%zu] %-9s seed %llu: %s %7.1f J %6.1f s %5.2f m%s%s | estimate %.1f kg (%.3f, %.3f) %s%s%s",
                     runs_done, runs_total, v.name.c_str(), static_cast<unsigned long long>(seed + rep),
                     r.success ? "ok" : "FAILED", r.energy_j, r.time_s, r.distance_m, c.has_obstacle ? ", passed " : "",
                     c.has_obstacle ? toString(side) : "", r.est_mass_kg, r.est_com_x_m, r.est_com_y_m, r.est_quality.c_str(),
                     r.reason.empty() ? "" : ": ", r.reason.c_str()));
      }
    js.endArray();
    js.endObject();
    return {js.text()};
  };
  JobRunnerOptions options;
  options.jobs = jobs;
  if (jobs > 1) options.label = [&](std::size_t n) { return "[" + cases[n].id + "] "; };
  std::size_t failed = 0;
  runJobs(cases.size(), job, [&](std::size_t n, JobOutcome& r) {
    if (r.ok) {
      js.raw(r.parts.at(0));
      return;
    }
    // A case whose child crashed: written with its failure, so the report names it.
    ++failed;
    std::fprintf(stderr, "[case %zu/%zu] %s FAILED: %s\n", n + 1, cases.size(), cases[n].id.c_str(), r.error.c_str());
    js.beginObject().field("id", cases[n].id).field("family", cases[n].family).field("failed", r.error).endObject();
  }, options);
  js.endArray();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  js.field("wall_s", wall).field("jobs", jobs).field("machine", machine).endObject();
  const std::string path = out_dir + "/load_worth.json";
  writeTextFile(path, js.text() + "\n", "load_worth report");
  std::printf("%zu cases, %zu runs in %.1f s wall (-j %d; %s); wrote %s\n", cases.size(), runs_total, wall, jobs,
              machine.c_str(), path.c_str());
  if (failed > 0) std::printf("%zu case(s) failed (above; in the JSON with \"failed\")\n", failed);
  return failed > 0 ? 1 : 0;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("load_worth", edwa::run, argc, argv); }
