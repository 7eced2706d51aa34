// energy_floor: per section of a world, the least energy the route allows the SGV with its true
// load (the energy floor) and the least time, so each planner's run can be placed on an
// energy-time plane against them (issue 12, item 2). Writes <out>/floor_<world>.{json,md};
// scripts/floor.py reads the JSON.
//
// How: a hybrid-A* path search over (x, y, yaw, curvature, route gates passed) with clothoid
// drives and turns on the spot, the planner's footprint against the known map plus the section's
// unexpected obstacles, cost = the steady-state energy (or time) per metre the curvature allows;
// then along the path found a dynamic programme over (path sample, speed) for the speed profile
// of least energy (or time) under the planner's limits and the motors' torque limit, with the
// core's inverse dynamics (eq. 6 + resistance) and power model (dc_motor: idle power, copper
// loss, no regeneration). Details, and what the floor leaves out: floor/energy_floor.hpp.
//
// Not a strict lower bound: each figure is the energy of a feasible trajectory of the model found
// on finite grids; --convergence refines the grids and reports how much lower it gets.
//
// --drive also drives each section's floor and least-time trajectories in the ODE simulator
// (floor/floor_drive.hpp: set up as MissionRunner sets a section up, a tracking controller at the
// planners' 20 Hz) and reports what the simulator measures beside the model's figures: how much of
// the floor a vehicle in the simulator can reach at all. --footprint-padding M keeps the floor's
// paths M from the body instead of planner.yaml's footprint_padding (floor_<world>_padding<CM>cm.*),
// for a drive whose tracking error would touch a wall the floor passes at the footprint's limit.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/json_writer.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/common/tool_main.hpp"
#include "energy_dwa_local_planner/floor/energy_floor.hpp"
#include "energy_dwa_local_planner/floor/floor_drive.hpp"
#include "energy_dwa_local_planner/mission/mission_report.hpp"
#include "energy_dwa_local_planner/mission/mission_runner.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

namespace edwa {
namespace {

void usage() {
  std::cout <<
      "usage: energy_floor [--world warehouse|lab|obstacle|corridor|PATH] [--section NAME[,NAME...]] [--config-dir DIR]\n"
      "                    [--out-dir DIR] [--route waypoints|free] [--gate-radius M] [--lattice-scale F]\n"
      "                    [--profile-scale F] [--convergence all|NAME[,NAME...]] [--drive] [--seed N]\n"
      "                    [--footprint-padding M]\n"
      "  --world          the world (a folder of worlds/ or a scenario.yaml; default warehouse)\n"
      "  --section        only these sections (default: all)\n"
      "  --config-dir     read DIR/sgv.yaml, DIR/planner.yaml and DIR/sim.yaml (default: the package's config/)\n"
      "  --out-dir        where floor_<world>.{json,md} go (floor_<world>_free.* with --route free; default: the\n"
      "                   package's report/)\n"
      "  --route          waypoints (default): pass every waypoint of the section's global path within the gate\n"
      "                   radius, in order (the planners' route, any line through it); free: only its via points\n"
      "  --gate-radius    the gates' radius in m (default: mission_bench's via handover, 1.5 m)\n"
      "  --lattice-scale  the path search's resolutions times F (default 1; 0.5 is twice as fine and slower)\n"
      "  --profile-scale  the speed profile's sample step and speed step times F (default 1)\n"
      "  --convergence    also re-solve these sections (all: every one) with the profile refined 2x and 4x on the\n"
      "                   same paths, and with the lattice refined 2x (slower: 5-20x the section's default run, and\n"
      "                   up to ~1.5 GB on a lab loop), and report the change\n"
      "  --drive          also drive each section's floor and least-time trajectories in the ODE simulator (set up\n"
      "                   as mission_bench sets a section up, tracked at 20 Hz) and report what it measures beside\n"
      "                   the model's figures\n"
      "  --seed           the simulator's seed for --drive (default 1, as mission_bench)\n"
      "  --footprint-padding  the floor's paths keep this padding round the body instead of planner.yaml's\n"
      "                   footprint_padding; writes floor_<world>_padding<CM>cm.*\n";
}

struct Refinement {
  std::string what;
  double energy_j = NAN, time_s = NAN, least_time_s = NAN, wall_s = NAN;
  bool ok = false;
};

FloorOptions scaledProfile(FloorOptions o, double f) {
  o.drive_step_m *= f;
  o.profile.speed_levels = static_cast<int>(std::lround(o.profile.speed_levels / f));
  return o;
}

// Every 4th sample of the floor path (and the last) as [x, y, v, t], for figures.
void writePath(JsonWriter& js, const FloorProfile& p) {
  js.key("path").beginArray();
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    if (i % 4 != 0 && i + 1 != p.samples.size()) continue;
    const PathSample& s = p.samples[i];
    js.beginArray()
        .value(std::round(s.x_m * 1000) / 1000)
        .value(std::round(s.y_m * 1000) / 1000)
        .value(std::round(s.drive_v * p.profile.qdot[i] * 1000) / 1000)
        .value(std::round(p.profile.t_s[i] * 100) / 100)
        .endArray();
  }
  js.endArray();
}

// What the simulator measured driving a profile (FloorDriver), in the profile's object.
void writeDriven(JsonWriter& js, const FloorDrive& d) {
  js.key("driven").beginObject()
      .field("ok", d.ok).field("reason", d.reason)
      .field("energy_j", d.energy_j).field("time_s", d.time_s).field("distance_m", d.distance_m)
      .field("ratio_to_model", d.ratio()).field("settle_s", d.settle_s)
      .key("tracking").beginObject()
      .field("lateral_max_m", d.lateral_max_m).field("lateral_rms_m", d.lateral_rms_m)
      .field("along_max_m", d.along_max_m).field("heading_max_rad", d.heading_max_rad)
      .field("end_offset_m", d.end_offset_m).field("goal_distance_m", d.goal_distance_m)
      .field("goal_yaw_error_rad", d.goal_yaw_error_rad).field("within_goal_tolerance", d.within_goal_tolerance)
      .endObject()
      .field("collisions", d.collisions);
  js.key("breakdown");
  writeEnergyBreakdown(js, d.breakdown);
  js.field("wall_s", d.wall_s).endObject();
}

void writeProfile(JsonWriter& js, const std::string& name, const FloorProfile& p, bool with_path,
                  const FloorDrive* driven = nullptr) {
  js.key(name).beginObject()
      .field("energy_j", p.energy_j)
      .field("time_s", p.time_s)
      .field("length_m", p.length_m)
      .field("j_per_m", p.length_m > 0 ? p.energy_j / p.length_m : NAN)
      .field("turned_on_spot_rad", p.turned_on_spot_rad)
      .field("stops", p.stops)
      .field("max_speed_mps", p.max_speed_mps)
      .field("max_torque_nm", p.profile.max_torque_nm)
      .field("path_from", p.path_from)
      .field("objective", toString(p.objective));
  if (driven) writeDriven(js, *driven);
  if (with_path) writePath(js, p);
  js.endObject();
}

void writeSearch(JsonWriter& js, const std::string& name, const LatticeResult& r) {
  js.key(name).beginObject()
      .field("found", r.found)
      .field("reason", r.reason)
      .field("cost", r.cost)
      .field("expansions", static_cast<std::uint64_t>(r.expansions))
      .field("states", static_cast<std::uint64_t>(r.states))
      .field("wall_s", r.wall_s)
      .endObject();
}

std::string num(double x, int digits) {
  if (!std::isfinite(x)) return "–";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

int run(int argc, char** argv) {
  std::string world = "warehouse", out_dir = std::string(EDWA_SOURCE_DIR) + "/report", config_dir, only;
  FloorOptions opt;
  opt.gate_radius_m = MissionOptions{}.via_handover_m;
  double lattice_scale = 1.0, profile_scale = 1.0;
  std::string convergence;  // sections to refine: '', 'all' or a comma list
  bool drive = false;
  FloorDriveOptions drive_opt;
  double padding_m = NAN;  // --footprint-padding: NaN keeps planner.yaml's
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw InvalidInput(a, "missing", "a value");
      return argv[++i];
    };
    const auto number = [&](const std::string& text) {
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0') throw InvalidInput(a, "'" + text + "'", "a number");
      return v;
    };
    if (a == "--world") world = next();
    else if (a == "--section") only = next();
    else if (a == "--config-dir") config_dir = next();
    else if (a == "--out-dir") out_dir = next();
    else if (a == "--route") opt.route = parseRouteConstraint(next(), "--route");
    else if (a == "--gate-radius") opt.gate_radius_m = number(next());
    else if (a == "--lattice-scale") lattice_scale = number(next());
    else if (a == "--profile-scale") profile_scale = number(next());
    else if (a == "--convergence") convergence = next();
    else if (a == "--drive") drive = true;
    else if (a == "--footprint-padding") {
      padding_m = number(next());
      requireInRange(padding_m, 0.0, 0.5, "--footprint-padding");
    }
    else if (a == "--seed") {
      const double seed = number(next());
      if (!(seed >= 0 && seed == std::floor(seed) && seed < 9.0e15)) throw InvalidInput(a, formatNumber(seed), "a whole number >= 0");
      drive_opt.seed = static_cast<std::uint64_t>(seed);
    }
    else if (a == "-h" || a == "--help") return usage(), 0;
    else throw InvalidInput("argument", "'" + a + "'", "one of the options of --help");
  }
  requireInRange(lattice_scale, 0.1, 4.0, "--lattice-scale");
  requireInRange(profile_scale, 0.05, 4.0, "--profile-scale");
  opt.lattice = opt.lattice.scaled(lattice_scale);
  opt = scaledProfile(opt, profile_scale);
  const SgvConfig sgv = loadSgvConfig(config_dir.empty() ? defaultSgvConfigPath() : config_dir + "/sgv.yaml");
  PlannerParams planner = loadPlannerParams(config_dir.empty() ? defaultPlannerConfigPath() : config_dir + "/planner.yaml");
  if (!std::isnan(padding_m)) planner.footprint_padding = padding_m;
  const Scenario sc = loadScenario(scenarioPath(world), sgv);
  const EnergyFloor floor(sgv, planner, sc, opt);
  std::unique_ptr<FloorDriver> driver;
  if (drive)
    driver = std::make_unique<FloorDriver>(
        sgv, loadSimParams(config_dir.empty() ? defaultSimConfigPath() : config_dir + "/sim.yaml"), planner, sc, drive_opt);

  std::vector<std::size_t> chosen;
  if (only.empty()) {
    for (std::size_t k = 0; k < sc.sections.size(); ++k) chosen.push_back(k);
  } else {
    std::stringstream ss(only);
    for (std::string name; std::getline(ss, name, ',');) {
      const Section& s = sc.section(name);  // InvalidInput lists the known names
      chosen.push_back(static_cast<std::size_t>(&s - sc.sections.data()));
    }
  }
  if (!convergence.empty() && convergence != "all") {
    std::stringstream ss(convergence);
    for (std::string name; std::getline(ss, name, ',');) sc.section(name);  // InvalidInput lists the known names
  }
  const auto say = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<SectionFloor> results;
  std::vector<std::vector<Refinement>> refinements;
  struct Driven {
    bool done = false;
    FloorDrive floor, least_time;
  };
  std::vector<Driven> driven;
  for (std::size_t n = 0; n < chosen.size(); ++n) {
    const std::size_t k = chosen[n];
    std::fprintf(stderr, "[%zu/%zu] %s section %s (%s -> %s)\n", n + 1, chosen.size(), sc.name.c_str(),
                 sc.sections[k].name.c_str(), sc.sections[k].from.c_str(), sc.sections[k].to.c_str());
    SectionFloor r = floor.solve(k, say);
    std::printf("%-10s %s: floor %7.0f J %6.1f s %6.2f m (%5.1f J/m) | least time %6.1f s %7.0f J | %.1f s wall%s%s\n",
                sc.name.c_str(), r.name.c_str(), r.floor.energy_j, r.floor.time_s, r.floor.length_m,
                r.floor.length_m > 0 ? r.floor.energy_j / r.floor.length_m : 0.0, r.least_time.time_s,
                r.least_time.energy_j, r.wall_s, r.ok ? "" : ": FAILED: ", r.reason.c_str());
    std::fflush(stdout);
    Driven dr;
    if (driver && r.ok) {
      dr.done = true;
      dr.floor = driver->drive(k, r.floor);
      dr.least_time = driver->drive(k, r.least_time);
      for (const FloorDrive* d : {&dr.floor, &dr.least_time})
        std::printf("    driven in the simulator (%s): %7.0f J %6.1f s %6.2f m, %.3f x the model's %.0f J | lateral max %.1f cm, "
                    "RMS %.1f cm | end %.3f m from the goal%s | %.1f s wall%s%s\n",
                    d == &dr.floor ? "floor" : "least time", d->energy_j, d->time_s, d->distance_m, d->ratio(),
                    d->model_energy_j, 100 * d->lateral_max_m, 100 * d->lateral_rms_m, d->goal_distance_m,
                    d->within_goal_tolerance ? "" : " (OUTSIDE the tolerance)", d->wall_s, d->reason.empty() ? "" : ": ",
                    d->reason.c_str());
      std::fflush(stdout);
    }
    driven.push_back(dr);
    std::vector<Refinement> ref;
    const bool refine = convergence == "all" || ("," + convergence + ",").find("," + r.name + ",") != std::string::npos;
    if (refine && r.ok) {
      const auto profileOnly = [&](double f) {
        const EnergyFloor fine(sgv, planner, sc, scaledProfile(opt, f));
        const auto t0 = std::chrono::steady_clock::now();
        const FloorProfile e = fine.profile(k, r.floor.pieces, ProfileObjective::kEnergy);
        const FloorProfile t = fine.profile(k, r.least_time.pieces, ProfileObjective::kTime);
        Refinement x{"profile x" + num(1.0 / f, 0) + " (step " + num(fine.options().drive_step_m * 100, 2) + " cm, " +
                         std::to_string(fine.options().profile.speed_levels) + " speeds), same paths",
                     e.energy_j, e.time_s, t.time_s,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), e.ok && t.ok};
        return x;
      };
      ref.push_back({"as run", r.floor.energy_j, r.floor.time_s, r.least_time.time_s, r.wall_s, true});
      ref.push_back(profileOnly(0.5));
      ref.push_back(profileOnly(0.25));
      FloorOptions fine = opt;
      fine.lattice = opt.lattice.scaled(0.5);
      std::fprintf(stderr, "  %s: lattice refined 2x\n", r.name.c_str());
      const SectionFloor f = EnergyFloor(sgv, planner, sc, fine).solve(k, say);
      ref.push_back({"lattice x2 (" + num(fine.lattice.xy_resolution_m * 100, 1) + " cm, " +
                         num(fine.lattice.yaw_resolution_rad * 180 / M_PI, 1) + "°, " +
                         num(fine.lattice.primitive_length_m, 2) + " m drives)",
                     f.floor.energy_j, f.floor.time_s, f.least_time.time_s, f.wall_s, f.ok});
      for (const Refinement& x : ref)
        std::printf("    %-60s %8.1f J %7.2f s | least time %7.2f s | %6.1f s wall%s\n", x.what.c_str(), x.energy_j,
                    x.time_s, x.least_time_s, x.wall_s, x.ok ? "" : " FAILED");
    }
    results.push_back(std::move(r));
    refinements.push_back(std::move(ref));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  double floor_wall = 0.0;  // the floor itself, without the convergence study
  for (const SectionFloor& r : results) floor_wall += r.wall_s;

  // --- JSON
  JsonWriter js;
  const MotionLimits& L = floor.limits();
  const Footprint fp = Footprint::fromVehicle(floor.vehicle(), planner.footprint_padding, opt.footprint_max_overshoot_m);
  js.beginObject()
      .field("world", sc.name)
      .field("tool", "energy_floor")
      .field("route", toString(opt.route))
      .field("gate_radius_m", opt.gate_radius_m)
      .field("power_model", toString(sgv.power_model))
      .field("vehicle", sc.vehicle)
      .key("limits").beginObject()
      .field("max_vel_x", L.max_vel_x_mps).field("min_vel_x", planner.min_vel_x)
      .field("max_vel_theta", L.max_vel_theta_rps).field("acc_lim_x", L.acc_lim_x_mps2)
      .field("acc_lim_theta", L.acc_lim_theta_rps2).field("xy_goal_tolerance", planner.xy_goal_tolerance)
      .field("yaw_goal_tolerance", planner.yaw_goal_tolerance).field("torque_limit_nm", L.torque_limit_nm)
      .endObject()
      .key("footprint").beginObject()
      .field("length_m", static_cast<double>(fp.length_m)).field("width_m", static_cast<double>(fp.width_m))
      .field("padding_m", planner.footprint_padding).field("circles", static_cast<int>(fp.circles.size()))
      .field("overshoot_m", static_cast<double>(fp.overshoot_m))
      .endObject()
      .key("motor").beginObject()
      .field("idle_power_w", sgv.motor.idle_power_w).field("winding_resistance_ohm", sgv.motor.winding_resistance_ohm)
      .field("torque_constant_nm_per_a", sgv.motor.torque_constant_nm_per_a).field("regen_efficiency", sgv.motor.regen_efficiency)
      .endObject()
      .key("lattice").beginObject()
      .field("xy_resolution_m", opt.lattice.xy_resolution_m).field("yaw_resolution_rad", opt.lattice.yaw_resolution_rad)
      .field("primitive_length_m", opt.lattice.primitive_length_m)
      .field("curvature_step_per_m", opt.lattice.curvature_step_per_m)
      .field("curvature_levels", opt.lattice.curvature_levels).field("sample_step_m", opt.lattice.sample_step_m)
      .field("heuristic_resolution_m", opt.lattice.heuristic_resolution_m)
      .endObject()
      .key("profile").beginObject()
      .field("drive_step_m", opt.drive_step_m).field("speed_levels", opt.profile.speed_levels)
      .endObject()
      .key("sections").beginArray();
  double tot_e = 0, tot_t = 0, tot_l = 0, tot_lt = 0, tot_lte = 0;
  // Driven in the simulator (--drive): the floor's and the least-time trajectories, over the sections driven.
  double dr_e = 0, dr_t = 0, dr_m = 0, dr_model = 0, dr_model_t = 0, dlt_e = 0, dlt_t = 0, dlt_model = 0, dlt_model_t = 0;
  double dr_wall = 0;
  bool dr_ok = true;
  std::size_t dr_n = 0;
  bool all_ok = true;
  for (std::size_t n = 0; n < results.size(); ++n) {
    const SectionFloor& r = results[n];
    all_ok = all_ok && r.ok;
    tot_e += r.floor.energy_j, tot_t += r.floor.time_s, tot_l += r.floor.length_m;
    tot_lt += r.least_time.time_s, tot_lte += r.least_time.energy_j;
    js.beginObject()
        .field("section", r.name).field("from", r.from).field("to", r.to)
        .field("ok", r.ok).field("reason", r.reason)
        .key("start").beginArray().value(r.start.x_m).value(r.start.y_m).value(r.start.yaw_rad).endArray()
        .key("goal").beginArray().value(r.goal.x_m).value(r.goal.y_m).value(r.goal.yaw_rad).endArray()
        .field("gates", static_cast<std::uint64_t>(r.gates))
        .key("load").beginObject()
        .field("total_mass_kg", r.load.inertial.mass_kg).field("load_mass_kg", r.load.load_mass_kg)
        .field("com_x_m", r.load.inertial.com_x_m).field("com_y_m", r.load.inertial.com_y_m)
        .field("inertia_com_kgm2", r.load.inertial.inertia_com_kgm2)
        .endObject()
        .field("cruise_j_per_m", r.cruise_j_per_m);
    const Driven& dr = driven[n];
    writeProfile(js, "floor", r.floor, true, dr.done ? &dr.floor : nullptr);
    writeProfile(js, "least_time", r.least_time, true, dr.done ? &dr.least_time : nullptr);
    if (dr.done) {
      dr_e += dr.floor.energy_j, dr_t += dr.floor.time_s, dr_m += dr.floor.distance_m, dr_model += r.floor.energy_j, dr_model_t += r.floor.time_s;
      dlt_e += dr.least_time.energy_j, dlt_t += dr.least_time.time_s, dlt_model += r.least_time.energy_j, dlt_model_t += r.least_time.time_s;
      dr_wall += dr.floor.wall_s + dr.least_time.wall_s;
      dr_ok = dr_ok && dr.floor.ok && dr.floor.within_goal_tolerance && dr.least_time.ok && dr.least_time.within_goal_tolerance;
      ++dr_n;
    }
    js.key("search").beginObject();
    writeSearch(js, "energy", r.energy_search);
    writeSearch(js, "time", r.time_search);
    js.endObject().field("wall_s", r.wall_s);
    js.endObject();
  }
  js.endArray()
      .key("totals").beginObject()
      .field("all_ok", all_ok).field("floor_energy_j", tot_e).field("floor_time_s", tot_t).field("floor_length_m", tot_l)
      .field("least_time_s", tot_lt).field("least_time_energy_j", tot_lte);
  if (dr_n > 0) {
    js.key("driven").beginObject()
        .field("sections", static_cast<std::uint64_t>(dr_n))
        .field("all_ok", dr_ok)
        .field("floor_energy_j", dr_e).field("floor_time_s", dr_t).field("floor_distance_m", dr_m)
        .field("floor_model_energy_j", dr_model).field("floor_model_time_s", dr_model_t).field("floor_ratio", dr_model > 0 ? dr_e / dr_model : NAN)
        .field("least_time_energy_j", dlt_e).field("least_time_s", dlt_t)
        .field("least_time_model_energy_j", dlt_model).field("least_time_model_time_s", dlt_model_t).field("least_time_ratio", dlt_model > 0 ? dlt_e / dlt_model : NAN)
        .field("wall_s", dr_wall)
        .endObject();
  }
  js.endObject()
      .field("floor_wall_s", floor_wall)
      .field("wall_s", wall)
      .field("hardware_threads", static_cast<int>(std::thread::hardware_concurrency()))
      .endObject();
  // The free route's floor (what a global planner that sees only the goals may take) has its own
  // file beside the route's.
  const std::string stem = out_dir + "/floor_" + sc.name + (opt.route == RouteConstraint::kFree ? "_free" : "") +
                           (std::isnan(padding_m) ? "" : "_padding" + formatNumber(std::round(padding_m * 1000) / 10) + "cm");
  writeTextFile(stem + ".json", js.text(), "--out-dir");

  // --- Markdown
  std::ostringstream md;
  md << "# Energy floor: " << sc.name << "\n\n"
     << "Per section, the least energy the route allows the SGV with its true load (the floor) and the least time, "
        "from `energy_floor` (" << (only.empty() ? "all sections" : "sections " + only) << ", "
     << num(floor_wall, 1) << " s wall on one core of a " << std::thread::hardware_concurrency()
     << "-thread machine, possibly shared). Route: `" << toString(opt.route) << "`"
     << (opt.route == RouteConstraint::kWaypoints
             ? " (every waypoint of the section's global path passed within " + num(opt.gate_radius_m, 2) + " m, in order)"
             : " (only the via points, within " + num(opt.gate_radius_m, 2) + " m)")
     << ". Limits (config/planner.yaml): max_vel_x " << L.max_vel_x_mps << " m/s, min_vel_x " << planner.min_vel_x
     << ", max_vel_theta " << L.max_vel_theta_rps << " rad/s, acc_lim_x " << L.acc_lim_x_mps2 << " m/s², acc_lim_theta "
     << L.acc_lim_theta_rps2 << " rad/s², goal tolerance " << planner.xy_goal_tolerance << " m / "
     << planner.yaw_goal_tolerance << " rad; torque limit " << L.torque_limit_nm << " N·m; power model `"
     << toString(sgv.power_model) << "` (idle " << sgv.motor.idle_power_w << " W per motor, regeneration "
     << sgv.motor.regen_efficiency << "); footprint " << num(fp.length_m, 2) << " × " << num(fp.width_m, 2)
     << " m (body + footprint_padding " << planner.footprint_padding << " m).\n\n"
     << "| section | from → to | mass kg | CoM_g x, y cm | floor J" << (dr_n > 0 ? " (model)" : "") << " | "
     << (dr_n > 0 ? "floor driven in the simulator J | driven / model | " : "")
     << "floor s | floor m | floor J/m | cruise J/m | least time s | its J | stops, turns on the spot | wall s |\n"
     << "|---|---|---|---|---|" << (dr_n > 0 ? "---|---|" : "") << "---|---|---|---|---|---|---|---|\n";
  const auto drivenCells = [&](const Driven& d, double model_j) -> std::string {
    if (dr_n == 0) return "";
    if (!d.done) return "– | – | ";
    return num(d.floor.energy_j, 0) + (d.floor.ok && d.floor.within_goal_tolerance ? "" : " ⚠") + " | " +
           num(d.floor.energy_j / model_j, 3) + " | ";
  };
  for (std::size_t n = 0; n < results.size(); ++n) {
    const SectionFloor& r = results[n];
    md << "| " << r.name << (r.ok ? "" : " ⚠") << " | " << r.from << " → " << r.to << " | " << num(r.load.inertial.mass_kg, 1)
       << " | " << num(100 * r.load.inertial.com_x_m, 1) << ", " << num(100 * r.load.inertial.com_y_m, 1) << " | "
       << num(r.floor.energy_j, 0) << " | " << drivenCells(driven[n], r.floor.energy_j) << num(r.floor.time_s, 1) << " | "
       << num(r.floor.length_m, 2) << " | " << num(r.floor.length_m > 0 ? r.floor.energy_j / r.floor.length_m : NAN, 1) << " | " << num(r.cruise_j_per_m, 1)
       << " | " << num(r.least_time.time_s, 1) << " | " << num(r.least_time.energy_j, 0) << " | " << r.floor.stops << ", "
       << num(r.floor.turned_on_spot_rad * 180 / M_PI, 0) << "° | " << num(r.wall_s, 1) << " |\n";
  }
  md << "| all | | | | " << num(tot_e, 0) << " | "
     << (dr_n > 0 ? num(dr_e, 0) + " | " + num(dr_model > 0 ? dr_e / dr_model : NAN, 3) + " | " : "") << num(tot_t, 1) << " | " << num(tot_l, 2) << " | "
     << num(tot_l > 0 ? tot_e / tot_l : NAN, 1) << " | | " << num(tot_lt, 1) << " | " << num(tot_lte, 0) << " | | "
     << num(floor_wall, 1) << " |\n\n";
  for (const SectionFloor& r : results)
    if (!r.ok) md << "- ⚠ section " << r.name << ": " << r.reason << "\n";
  md << "Cruise J/m: steady and straight at max_vel_x with the section's load (what every metre costs at least). "
        "Floor J/m above it: starting, stopping, turning.\n\n"
        "How it is solved: a hybrid-A* search over (x, y, yaw, curvature, route gates passed), " +
            num(opt.lattice.xy_resolution_m * 100, 1) + " cm × " + num(opt.lattice.yaw_resolution_rad * 180 / M_PI, 1) +
            "° bins, clothoid drives of " + num(opt.lattice.primitive_length_m, 2) + " m between curvature levels " +
            num(opt.lattice.curvature_step_per_m, 3) + " 1/m apart (up to " +
            num(opt.lattice.curvature_levels * opt.lattice.curvature_step_per_m, 2) +
            " 1/m) and turns on the spot, the footprint checked every " + num(opt.lattice.sample_step_m * 100, 0) +
            " cm against the map plus the section's obstacles; cost = steady-state energy per metre at the speed the "
            "curvature allows (max_vel_x, or max_vel_theta/|κ|), plus turns and stops. Along the path, a dynamic "
            "programme over (path sample every " + num(opt.drive_step_m * 100, 1) + " cm, speed in " +
            std::to_string(opt.profile.speed_levels) +
            " levels) for the profile of least energy: the core's inverse dynamics (eq. 6 with the composed load, "
            "rolling resistance from the static wheel and caster loads, drivetrain friction) and power model (idle "
            "power, copper loss, no regeneration), within max_vel_x, max_vel_theta, acc_lim_x, acc_lim_theta and the "
            "torque limit, from rest to rest. The same with time as the cost gives the least time; each path gets "
            "both profiles, and the floor is the lower energy of the two paths.\n\n"
            "What it leaves out: the lidar's late view of the unexpected obstacles (the floor knows them from the "
            "start), the controller's tracking error, the wheels' spin inertia and ODE's contact compliance, the "
            "planner's sampling and horizon, a joint optimum of path and speed (they are optimised one after the "
            "other), and resolution: the floor is the energy of a feasible trajectory of the model on finite grids, "
            "so the model's true minimum is at most this and lower by about what refining still gains "
            "(`energy_floor --convergence`).\n";
  if (dr_n > 0) {
    const TrackingGains& G = driver->options().gains;
    md << "\n## Driven in the simulator\n\n"
       << "Each section's floor and least-time trajectories driven in the ODE simulator (`energy_floor --drive`, "
          "floor/floor_drive.hpp): the section set up as mission_bench sets it up for the planners (config/sgv.yaml, "
          "config/sim.yaml, the map and the section's obstacles; at the section's start at rest with its loads, the "
          "velocity controller starting from the unloaded vehicle's parameters; noise type "
       << toString(driver->options().noise) << ", seed " << driver->options().seed
       << "), the trajectory tracked at " << num(driver->options().controller_frequency_hz, 0)
       << " Hz from the ground-truth pose by Kanayama's law: the profile's (v, ω) fed forward " << num(G.lead_s * 1000, 0)
       << " ms ahead, v += " << G.k_along_per_s << " e_x, ω += " << G.k_lateral_per_m2 << " v e_y + "
       << G.k_heading_per_s << " sin e_θ, clipped to 0 ≤ v ≤ max_vel_x, |ω| ≤ max_vel_theta. A run ends at the first "
          "control cycle after the profile's end with the vehicle stopped (trans_stopped_vel, theta_stopped_vel) within "
          "the goal tolerance or within " << num(driver->options().end_offset_m * 100, 0)
       << " cm of the trajectory's end, or " << num(driver->options().settle_timeout_s, 0)
       << " s after the profile's end. Energy, time and breakdown are the simulator's (`SgvSimulator::power`, "
          "`energyBreakdown`); the model's are the floor's. Ratio = driven / model. Lateral: P's distance from the "
          "path, every 10 ms; along: P behind or ahead of the reference in time; end: P from the section's goal.\n\n"
       << "| section | trajectory | model J | driven J | ratio | model s | driven s | driven m | lateral max, RMS cm | "
          "along max cm | end: from goal m, yaw rad | within tolerance | idle J | copper J | drivetrain J | "
          "rolling J (wheels, casters) | braking J | kinetic J | residual J | wall s |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t n = 0; n < results.size(); ++n) {
      if (!driven[n].done) continue;
      for (const FloorDrive* d : {&driven[n].floor, &driven[n].least_time}) {
        const EnergyBreakdown& b = d->breakdown;
        md << "| " << results[n].name << " | " << (d == &driven[n].floor ? "floor" : "least time") << " | "
           << num(d->model_energy_j, 0) << " | " << num(d->energy_j, 0) << " | " << num(d->ratio(), 3) << " | "
           << num(d->model_time_s, 1) << " | " << num(d->time_s, 1) << " | " << num(d->distance_m, 2) << " | "
           << num(100 * d->lateral_max_m, 1) << ", " << num(100 * d->lateral_rms_m, 1) << " | "
           << num(100 * d->along_max_m, 1) << " | " << num(d->goal_distance_m, 3) << ", " << num(d->goal_yaw_error_rad, 3)
           << " | " << (d->within_goal_tolerance ? "yes" : "**no**") << (d->ok ? "" : " ⚠") << " | "
           << num(b.idle_j.sum(), 0) << " | " << num(b.copper_j.sum(), 0) << " | " << num(b.drivetrain_j.sum(), 0) << " | "
           << num(b.wheel_rolling_j.sum(), 0) << ", " << num(b.caster_rolling_j, 0) << " | " << num(b.braking_j.sum(), 0)
           << " | " << num(b.kinetic_j, 0) << " | " << num(b.residual_j, 0) << " | " << num(d->wall_s, 1) << " |\n";
      }
    }
    md << "| all | floor | " << num(dr_model, 0) << " | " << num(dr_e, 0) << " | " << num(dr_e / dr_model, 3) << " | "
       << num(dr_model_t, 1) << " | " << num(dr_t, 1) << " | " << num(dr_m, 2) << " | | | | " << (dr_ok ? "all" : "not all")
       << " | | | | | | | | " << num(dr_wall, 1) << " |\n"
       << "| all | least time | " << num(dlt_model, 0) << " | " << num(dlt_e, 0) << " | " << num(dlt_e / dlt_model, 3)
       << " | " << num(dlt_model_t, 1) << " | " << num(dlt_t, 1) << " | | | | | | | | | | | | | |\n\n";
    for (std::size_t n = 0; n < results.size(); ++n)
      for (const FloorDrive* d : {&driven[n].floor, &driven[n].least_time})
        if (driven[n].done && !d->reason.empty())
          md << "- ⚠ section " << results[n].name << ", " << (d == &driven[n].floor ? "floor" : "least time") << ": "
             << d->reason << "\n";
    if (!dr_ok)
      md << "\nA drive that collided or ended outside the goal tolerance is no energy result: the floor's paths keep "
            "footprint_padding (" << num(planner.footprint_padding, 2) << " m) from the walls and the tracking error is of the "
            "order of a centimetre, so a path at the footprint's limit may touch (`--footprint-padding M` keeps them further "
            "off). The contact's energy is in the driven figure (and in the residual column).\n";
    md << "\nThe ratio is what the simulator adds to the model on the model's own best trajectory: the wheels' spin "
          "inertia and the contacts' compliance, the velocity controller's tracking and adaptation, its traction control, "
          "the sensors' noise. So of a planner's gap to the model's floor (both measured in the simulator), about the "
          "driven − model part is the simulator's and not the planner's choices: the driven floor is the model's best "
          "trajectory tracked once, not a bound on what the simulator allows. Where a drive collided, its figure includes "
          "the contact (the residual column: energy no part of the breakdown accounts for).\n";
  }
  md << "\n![floor paths](floor_" << sc.name << "_paths.png)\n\n(The figure: `scripts/floor.py --floor floor_" << sc.name
     << ".json --paths floor_" << sc.name << "_paths.png`; the grid convergence: `floor_" << sc.name
     << "_convergence.md`, from `energy_floor --convergence`.)\n";
  writeTextFile(stem + ".md", md.str(), "--out-dir");
  std::printf("all sections: floor %.0f J %.1f s %.1f m | least time %.1f s %.0f J | %.1f s wall; wrote %s.json and %s.md\n",
              tot_e, tot_t, tot_l, tot_lt, tot_lte, wall, stem.c_str(), stem.c_str());
  if (dr_n > 0)
    std::printf("driven in the simulator (%zu sections): floor %.0f J %.1f s (%.3f x the model's %.0f J) | least time %.0f J "
                "%.1f s (%.3f x %.0f J) | %.1f s wall%s\n",
                dr_n, dr_e, dr_t, dr_e / dr_model, dr_model, dlt_e, dlt_t, dlt_e / dlt_model, dlt_model, dr_wall,
                dr_ok ? "" : " | NOT ALL clean and within the goal tolerance");

  // --- The convergence study, in its own report (a run without it leaves the last one be).
  bool any_ref = false;
  for (const auto& ref : refinements) any_ref = any_ref || !ref.empty();
  if (!any_ref) return all_ok ? 0 : 1;
  JsonWriter cj;
  cj.beginObject().field("world", sc.name).field("tool", "energy_floor --convergence").key("sections").beginArray();
  std::ostringstream cm;
  cm << "# Energy floor: " << sc.name << ", grid convergence\n\n"
     << "The floor (least energy, and its time) and the least time of each section as the grids are refined: the speed "
        "profile's sample step and speed step halved and quartered on the same paths, and the path search's lattice "
        "(cells, yaw bins, drive length, curvature step) halved. Every figure is the energy of a feasible trajectory "
        "of the model, so the model's least energy is at most the lowest of them; how much each refinement still gains "
        "says how far above that minimum the default run lies. Wall times on a "
     << std::thread::hardware_concurrency() << "-thread machine, possibly shared.\n\n"
     << "| section | grid | floor J | change vs as run | floor s | least time s | wall s |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t n = 0; n < results.size(); ++n) {
    if (refinements[n].empty()) continue;
    cj.beginObject().field("section", results[n].name).key("runs").beginArray();
    const double base = refinements[n].front().energy_j;
    for (const Refinement& x : refinements[n]) {
      cj.beginObject().field("what", x.what).field("ok", x.ok).field("energy_j", x.energy_j).field("time_s", x.time_s)
          .field("least_time_s", x.least_time_s).field("wall_s", x.wall_s).endObject();
      cm << "| " << results[n].name << " | " << x.what << (x.ok ? "" : " ⚠") << " | " << num(x.energy_j, 1) << " | "
         << (&x == &refinements[n].front() ? std::string("–") : num(100 * (x.energy_j - base) / base, 2) + " %")
         << " | " << num(x.time_s, 2) << " | " << num(x.least_time_s, 2) << " | " << num(x.wall_s, 1) << " |\n";
    }
    cj.endArray().endObject();
  }
  cj.endArray().endObject();
  writeTextFile(stem + "_convergence.json", cj.text(), "--out-dir");
  writeTextFile(stem + "_convergence.md", cm.str(), "--out-dir");
  std::printf("wrote %s_convergence.json and %s_convergence.md\n", stem.c_str(), stem.c_str());
  return all_ok ? 0 : 1;
}

}  // namespace
}  // namespace edwa

int main(int argc, char** argv) { return edwa::runTool("energy_floor", edwa::run, argc, argv); }
