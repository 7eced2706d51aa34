#include "energy_dwa_local_planner/mission/mission_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/kinetic_model.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/estimation/estimation_session.hpp"
#include "energy_dwa_local_planner/estimation/load_trust.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {

const char* toString(LoadKnowledge k) {
  switch (k) {
    case LoadKnowledge::kNominal: return "nominal";
    case LoadKnowledge::kEstimated: return "estimated";
    case LoadKnowledge::kOracle: return "oracle";
  }
  return "?";
}

namespace {
template <typename T>
T sumOver(const std::vector<SectionResult>& sections, T SectionResult::*field) {
  T s{};
  for (const SectionResult& r : sections) s += r.*field;
  return s;
}
}  // namespace

double MissionResult::totalEnergyJ() const { return sumOver(sections, &SectionResult::energy_j); }
double MissionResult::totalTimeS() const { return sumOver(sections, &SectionResult::time_s); }
double MissionResult::totalDistanceM() const { return sumOver(sections, &SectionResult::distance_m); }
int MissionResult::totalCollisions() const { return sumOver(sections, &SectionResult::collisions); }
int MissionResult::failedSections() const {
  int s = 0;
  for (const auto& r : sections) s += !r.success;
  return s;
}

MissionRunner::MissionRunner(const SgvConfig& sgv, const SimParams& sim, const PlannerParams& planner,
                             const Scenario& scenario, const MissionOptions& options)
    : sgv_(sgv), sim_(sim), planner_(planner), scenario_(scenario), options_(options) {
  planner_.validate();
  options_.grid.validate();
  options_.estimator.validate();
  options_.session.validate();
  requirePositive(options_.controller_frequency_hz, "mission.controller_frequency_hz");
  requirePositive(options_.section_timeout_factor, "mission.section_timeout_factor");
  requirePositive(options_.via_handover_m, "mission.via_handover_m");
  if (options_.via_handover_m <= planner_.xy_goal_tolerance)
    throw InvalidInput("mission.via_handover_m", formatNumber(options_.via_handover_m),
                       "more than the planner's xy_goal_tolerance (" + formatNumber(planner_.xy_goal_tolerance) + ")");
  if (std::abs(1000.0 / options_.controller_frequency_hz - std::round(1000.0 / options_.controller_frequency_hz)) > 1e-9)
    throw InvalidInput("mission.controller_frequency_hz", formatNumber(options_.controller_frequency_hz),
                       "a rate whose period is a whole number of milliseconds");
}

std::string MissionRunner::overloadReason(const LoadedVehicle& lv) const {
  const VehicleSpec& vehicle = sgv_.vehicle(scenario_.vehicle);
  const KineticModel model(lv.inertial, vehicle.drive, Resistance::fromStaticLoads(sgv_.resistance, vehicle, lv.inertial));
  const double limit = sgv_.motor.torque_limit_nm;
  const WheelPair cruise = model.inverse({planner_.max_vel_x, 0.0}, {0.0, 0.0});
  const WheelPair accel = model.inverse({0.5 * planner_.max_vel_x, 0.0}, {planner_.acc_lim_x, 0.0});
  const auto need = [](const WheelPair& t) { return std::max(std::abs(t.right), std::abs(t.left)); };
  const auto reason = [&](double torque, const std::string& doing) {
    return "overload: " + formatNumber(std::round(lv.inertial.mass_kg)) + " kg needs " +
           formatNumber(std::round(torque * 10) / 10) + " N·m per wheel to " + doing + "; the motors give " +
           formatNumber(limit) + " N·m";
  };
  if (need(cruise) > limit) return reason(need(cruise), "cruise at " + formatNumber(planner_.max_vel_x) + " m/s");
  if (need(accel) > limit) return reason(need(accel), "accelerate at " + formatNumber(planner_.acc_lim_x) + " m/s²");
  return "";
}

MissionResult MissionRunner::run(const MissionVariant& variant, std::uint64_t seed,
                                 const std::function<void(const std::string&)>& progress) const {
  const auto wall_start = std::chrono::steady_clock::now();
  MissionResult out;
  out.variant = variant;
  out.seed = seed;
  const VehicleSpec& vehicle = sgv_.vehicle(scenario_.vehicle);
  auto map = std::make_shared<const OccupancyMap>(OccupancyMap::load(scenario_.map_path));
  requireFreePoses(scenario_, *map, vehicle);
  SimParams sp = sim_;
  sp.seed = seed;
  sp.sensors.noise = options_.noise;
  sp.lidar.enabled = true;
  SgvSimulator sim(sgv_, sp, vehicle, map, scenario_.obstacles);
  PlannerParams pp = planner_;
  pp.energy_scale = variant.energy_scale;
  pp.energy_predictor = variant.predictor;
  pp.controller_frequency = options_.controller_frequency_hz;
  DwaPlanner planner(pp, vehicle, sgv_, makeTorquePredictor(pp, vehicle, sgv_));
  LocalGrid grid(map, options_.grid);
  EstimationSession session(options_.session,
                            std::make_unique<LeastSquaresEstimator>(options_.estimator, vehicle, sgv_.resistance));
  std::vector<double> cycle_ms;
  cycle_ms.reserve(8192);
  // Where each cycle's time goes: the local grid's update (scan and map, clearance transform),
  // then the planner's own stages.
  CycleProfile profile;
  {
    std::vector<std::string> names{"local grid"};
    for (const std::string& n : planner.stageNames()) names.push_back(n);
    profile.configure(names);
  }
  StageTimes stages;
  stages.count = static_cast<int>(profile.names().size());
  StageClock grid_clock;

  // Chunks of 10 ms: the estimator samples every 20 ms (the controller's rate), the planner runs
  // every 1/f (50 ms at 20 Hz), the physics at 1 kHz inside.
  constexpr double kChunk = 0.01;
  const int plan_every = static_cast<int>(std::lround(1.0 / (options_.controller_frequency_hz * kChunk)));
  const int sample_every = static_cast<int>(std::lround(1.0 / (sp.control.rate_hz * kChunk)));
  const double rho = sp.lidar.x_m, lidar_y = sp.lidar.y_m;

  sim.reset(scenario_.start);
  for (std::size_t k = 0; k < scenario_.sections.size(); ++k) {
    const Section& s = scenario_.sections[k];
    SectionResult r;
    r.name = s.name, r.from = s.from, r.to = s.to;
    const Pose2D start = scenario_.sectionStart(k);
    r.route_length_m = s.routeLengthM(start);
    if (k > 0 && std::hypot(sim.groundTruth().pose.x_m - start.x_m, sim.groundTruth().pose.y_m - start.y_m) > 0.5) {
      sim.placeAt(start);  // the previous section failed away from its station: start this one there
    }
    sim.setSection(s.name);
    try {
      sim.setLoads(s.loads);
    } catch (const InvalidInput& err) {
      r.success = false;
      r.reason = std::string("invalid load set: ") + err.what();
      out.sections.push_back(r);
      continue;
    }
    const LoadedVehicle& lv = sim.loadedVehicle();
    r.total_mass_kg = lv.inertial.mass_kg;
    r.load_com_x_m = lv.load_com_x_m, r.load_com_y_m = lv.load_com_y_m;
    r.real_com_x_m = lv.inertial.com_x_m, r.real_com_y_m = lv.inertial.com_y_m;
    // A load the motors cannot carry: the kinetic model says what cruising at max_vel_x and
    // accelerating at acc_lim_x need; the section is reported failed instead of timing out.
    const std::string overload = overloadReason(lv);
    if (!overload.empty()) {
      r.reason = overload;
      out.sections.push_back(r);
      continue;
    }
    // The planner's load, and with energy_scale_per_mass its δ for that load (reconfigure keeps the
    // plan; it rebuilds the critics, so the load is set after it).
    const auto assumeLoad = [&](const InertialParams* load) {
      if (variant.energy_scale_per_mass) {
        PlannerParams q = pp;
        q.energy_scale = variant.energy_scale * vehicle.own.mass_kg / (load ? load->mass_kg : vehicle.own.mass_kg);
        planner.reconfigure(q);
      }
      if (load) planner.setLoad(*load, true);  // the oracle's true load, or an estimate trustEstimate took
      else planner.useNominalLoad();
    };
    switch (variant.load) {
      case LoadKnowledge::kOracle: assumeLoad(&lv.inertial); break;
      case LoadKnowledge::kNominal:
      case LoadKnowledge::kEstimated: assumeLoad(nullptr); break;
    }
    session.start();

    // Legs: the route to the first via point, from there to the next, ..., to the goal. Each via
    // leg is handed over to the next one within via_handover_m of its end, before the planner
    // would brake for it, so a loop back to the station is driven without stopping on the way.
    std::vector<std::size_t> leg_end = s.via;
    leg_end.push_back(s.waypoints.size() - 1);
    std::size_t leg = 0;
    const auto legPlan = [&](std::size_t l, const Pose2D& from) {
      std::vector<Pose2D> plan{from};
      for (std::size_t i = l == 0 ? 0 : leg_end[l - 1]; i <= leg_end[l]; ++i)
        plan.push_back({s.waypoints[i].x_m, s.waypoints[i].y_m, 0.0});
      if (l + 1 == leg_end.size()) {
        plan.back() = s.goal;
      } else {
        const PlanarWaypoint &a = s.waypoints[leg_end[l]], &b = s.waypoints[leg_end[l] + 1];
        plan.back().yaw_rad = std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);  // the way on
      }
      return plan;
    };
    std::string why;
    if (!planner.setPlan(legPlan(0, sim.groundTruth().pose), &why)) {
      r.reason = "unusable plan: " + why;
      out.sections.push_back(r);
      continue;
    }
    grid.clearObstacles();
    const double t0 = sim.time(), e0 = sim.power().total_energy_j;
    const WheelPair m0 = sim.power().energy_j;
    const EnergyBreakdown b0 = sim.energyBreakdown();
    const int c0 = sim.collisions().events;
    sim.resetSpeedPeaks();
    const double timeout = options_.section_timeout_factor * r.route_length_m / 0.5 + 20.0;
    Pose2D last = sim.groundTruth().pose;
    std::uint64_t last_scan = sim.scanSequence();
    double invalid_since = -1.0;
    BodyVelocity command{};
    bool done = false;
    for (int chunk = 0; !done; ++chunk) {
      if (chunk % plan_every == 0) {
        const GroundTruth g = sim.groundTruth();
        grid_clock.start();
        if (sim.scanSequence() != last_scan) {
          last_scan = sim.scanSequence();
          const double c = std::cos(g.pose.yaw_rad), sn = std::sin(g.pose.yaw_rad);
          grid.addScan({g.pose.x_m + c * rho - sn * lidar_y, g.pose.y_m + sn * rho + c * lidar_y, g.pose.yaw_rad + sp.lidar.yaw_rad},
                       sim.scan());
        }
        grid.update(g.pose.x_m, g.pose.y_m);
        stages.clear();
        grid_clock.mark(stages, 0);
        if (leg + 1 < leg_end.size()) {
          const PlanarWaypoint& via = s.waypoints[leg_end[leg]];
          if (std::hypot(g.pose.x_m - via.x_m, g.pose.y_m - via.y_m) < options_.via_handover_m &&
              !planner.setPlan(legPlan(++leg, g.pose), &why)) {
            r.reason = "unusable plan after via point " + std::to_string(leg) + ": " + why;
            break;
          }
        }
        const auto t_plan = std::chrono::steady_clock::now();
        const PlanningResult res = planner.computeVelocity(g.pose, sim.odometry().velocity, grid);
        cycle_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_plan).count());
        const StageTimes& planner_stages = planner.lastStages();
        for (int i = 0; i < planner_stages.count && i + 1 < StageTimes::kMaxStages; ++i)
          stages.ms[static_cast<std::size_t>(i) + 1] = planner_stages.ms[static_cast<std::size_t>(i)];
        profile.add(stages);
        if (options_.cycle_observer) options_.cycle_observer({s, sim.time() - t0, sim, planner, grid, res});
        if (res.status == PlannerStatus::kGoalReached) {
          r.success = true;
          done = true;
        } else if (!res.ok()) {
          command = {};
          if (invalid_since < 0) invalid_since = sim.time();
          if (sim.time() - invalid_since > pp.no_valid_patience_s) {
            r.reason = std::string(toString(res.status)) + " for " + formatNumber(pp.no_valid_patience_s) + " s at (" +
                       formatNumber(std::round(g.pose.x_m * 100) / 100) + ", " + formatNumber(std::round(g.pose.y_m * 100) / 100) + ")";
            done = true;
          }
        } else {
          invalid_since = -1.0;
          command = res.command;
        }
        if (sim.time() - t0 > timeout) {
          r.reason = "timeout after " + formatNumber(std::round(timeout)) + " s";
          done = true;
        }
        if (done) command = {};
        sim.commandVelocity(command);
      }
      if (done) break;
      try {
        sim.run(kChunk);
      } catch (const SimulationDiverged& err) {
        r.reason = err.what();
        break;
      }
      const GroundTruth g = sim.groundTruth();
      r.distance_m += std::hypot(g.pose.x_m - last.x_m, g.pose.y_m - last.y_m);
      last = g.pose;
      if (chunk % sample_every == sample_every - 1 && session.state() != EstimationSession::State::kDone) {
        if (session.add({sim.time(), sim.odometry().velocity, sim.wheels().effort_nm})) {
          const LoadEstimate& e = session.result();
          r.est_mass_kg = e.inertial.mass_kg, r.est_com_x_m = e.inertial.com_x_m, r.est_com_y_m = e.inertial.com_y_m;
          r.est_quality = toString(e.quality);
          r.est_time_s = session.motionTime();
          if (variant.load == LoadKnowledge::kEstimated && trustEstimate(vehicle, e.quality, e.inertial, "estimate").use())
            assumeLoad(&e.inertial);  // the hosts' rule (estimation/load_trust.hpp)
        }
      }
      if (chunk % 10 == 0) {
        const PowerReadout p = sim.power();
        out.trace.push_back({static_cast<float>(sim.time()), static_cast<float>(g.pose.x_m), static_cast<float>(g.pose.y_m),
                             static_cast<float>(g.velocity.v_mps), static_cast<float>(g.velocity.omega_rps),
                             static_cast<float>(p.power_w.right), static_cast<float>(p.power_w.left), static_cast<int>(k)});
      }
    }
    r.time_s = sim.time() - t0;
    r.peaks = sim.speedPeaks();
    const PowerReadout p = sim.power();
    r.energy_j = p.total_energy_j - e0;
    r.energy_right_j = p.energy_j.right - m0.right, r.energy_left_j = p.energy_j.left - m0.left;
    r.breakdown = sim.energyBreakdown() - b0;
    r.dod_end = p.depth_of_discharge;
    r.collisions = sim.collisions().events - c0;
    if (r.collisions > 0) {
      const CollisionReadout& c = sim.collisions();
      r.reason += std::string(r.reason.empty() ? "" : "; ") + std::to_string(r.collisions) + " collision(s), the last with " +
                  c.last_with + " at (" + formatNumber(std::round(c.last_x_m * 100) / 100) + ", " +
                  formatNumber(std::round(c.last_y_m * 100) / 100) + ")";
    }
    // Stand at the station: brake to rest (not counted in the section).
    sim.commandVelocity({0.0, 0.0});
    sim.run(1.0);
    out.sections.push_back(r);
    if (progress) {
      char line[256];
      std::snprintf(line, sizeof line, "  %s %s: %s %.1f s %.1f m %.0f J%s%s", variant.name.c_str(), r.name.c_str(),
                    r.success ? "ok" : "FAILED", r.time_s, r.distance_m, r.energy_j, r.reason.empty() ? "" : ": ",
                    r.reason.c_str());
      progress(line);
    }
  }
  if (!cycle_ms.empty()) {
    std::sort(cycle_ms.begin(), cycle_ms.end());
    out.planner_cycles = cycle_ms.size();
    out.planner_cycle_median_ms = cycle_ms[cycle_ms.size() / 2];
    out.planner_cycle_p99_ms = cycle_ms[std::min(cycle_ms.size() - 1, cycle_ms.size() * 99 / 100)];
    out.planner_cycle_max_ms = cycle_ms.back();
  }
  out.planner_stages = profile.summary();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return out;
}

}  // namespace edwa
