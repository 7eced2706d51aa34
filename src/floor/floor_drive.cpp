#include "energy_dwa_local_planner/floor/floor_drive.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/floor/floor_trajectory.hpp"
#include "energy_dwa_local_planner/sim/sgv_simulator.hpp"

namespace edwa {

void FloorDriveOptions::validate() const {
  requireInRange(controller_frequency_hz, 1.0, 100.0, "floor_drive.controller_frequency_hz");
  if (std::abs(100.0 / controller_frequency_hz - std::round(100.0 / controller_frequency_hz)) > 1e-9)
    throw InvalidInput("floor_drive.controller_frequency_hz", formatNumber(controller_frequency_hz),
                       "a rate whose period is a whole number of 10 ms");
  gains.validate("floor_drive.gains");
  requireInRange(settle_timeout_s, 0.0, 60.0, "floor_drive.settle_timeout_s");
  requireNonNegative(end_offset_m, "floor_drive.end_offset_m");
}

FloorDriver::FloorDriver(const SgvConfig& sgv, const SimParams& sim, const PlannerParams& planner, const Scenario& scenario,
                         const FloorDriveOptions& options, std::shared_ptr<const OccupancyMap> map)
    : sgv_(sgv), planner_(planner), scenario_(scenario), options_(options) {
  planner_.validate();
  options_.validate();
  if (!map) map = std::make_shared<const OccupancyMap>(OccupancyMap::load(scenario_.map_path));
  SimParams sp = sim;
  sp.seed = options_.seed;
  sp.sensors.noise = options_.noise;
  sp.lidar.enabled = false;  // nothing here looks: the trajectory knows the obstacles (the physics is the same)
  sim_ = std::make_unique<SgvSimulator>(sgv_, sp, sgv_.vehicle(scenario_.vehicle), std::move(map), scenario_.obstacles);
}

FloorDriver::~FloorDriver() = default;

FloorDrive FloorDriver::drive(std::size_t k, const FloorProfile& profile) {
  const auto wall0 = std::chrono::steady_clock::now();
  const Section& s = scenario_.sections.at(k);
  FloorDrive out;
  out.model_energy_j = profile.energy_j;
  out.model_time_s = profile.time_s;
  const FloorTrajectory ref(profile.samples, profile.profile);
  const TrackingController control(options_.gains, planner_.max_vel_x, planner_.max_vel_theta);
  const double T = ref.durationS();

  // As MissionRunner sets a section up: at its start, at rest, with its obstacles and its loads
  // (the velocity controller restarts from the unloaded vehicle's parameters).
  SgvSimulator& sim = *sim_;
  sim.reset(ref.startPose());
  sim.setSection(s.name);
  sim.setLoads(s.loads);
  const double t0 = sim.time(), e0 = sim.power().total_energy_j;
  const EnergyBreakdown b0 = sim.energyBreakdown();
  const int c0 = sim.collisions().events;

  constexpr double kChunk = 0.01;  // the error is sampled every 10 ms, the command held for 1/f
  const int command_every = static_cast<int>(std::lround(1.0 / (options_.controller_frequency_hz * kChunk)));
  const Pose2D end = ref.endPose();
  std::size_t hint = 0;
  double sum_sq = 0.0;
  int samples = 0;
  Pose2D last = sim.groundTruth().pose;
  const auto goalError = [&](const Pose2D& p, double& dist, double& yaw) {
    dist = std::hypot(p.x_m - s.goal.x_m, p.y_m - s.goal.y_m);
    yaw = std::abs(wrapAngle(p.yaw_rad - s.goal.yaw_rad));
  };
  for (int chunk = 0;; ++chunk) {
    const double t = sim.time() - t0;
    const GroundTruth g = sim.groundTruth();
    if (chunk % command_every == 0) {
      if (t >= T) {
        const bool stopped = std::abs(g.velocity.v_mps) < planner_.trans_stopped_vel &&
                             std::abs(g.velocity.omega_rps) < planner_.theta_stopped_vel;
        double dist, yaw;
        goalError(g.pose, dist, yaw);
        const bool in_goal = dist <= planner_.xy_goal_tolerance && yaw <= planner_.yaw_goal_tolerance;
        const bool at_end = std::hypot(g.pose.x_m - end.x_m, g.pose.y_m - end.y_m) <= options_.end_offset_m;
        if ((stopped && (in_goal || at_end)) || t >= T + options_.settle_timeout_s) break;
      }
      sim.commandVelocity(control.command(ref, t, g.pose));
    }
    try {
      sim.run(kChunk);
    } catch (const SimulationDiverged& err) {
      out.reason = err.what();
      break;
    }
    const GroundTruth h = sim.groundTruth();
    out.distance_m += std::hypot(h.pose.x_m - last.x_m, h.pose.y_m - last.y_m);
    last = h.pose;
    const double lateral = ref.pathDistanceM(h.pose.x_m, h.pose.y_m, hint);
    out.lateral_max_m = std::max(out.lateral_max_m, lateral);
    sum_sq += lateral * lateral;
    ++samples;
    const TrackingError e = TrackingController::error(ref.at(sim.time() - t0).pose, h.pose);
    out.along_max_m = std::max(out.along_max_m, std::abs(e.along_m));
    out.heading_max_rad = std::max(out.heading_max_rad, std::abs(e.heading_rad));
  }
  sim.commandVelocity({0.0, 0.0});

  out.time_s = sim.time() - t0;
  out.settle_s = std::max(0.0, out.time_s - T);
  out.energy_j = sim.power().total_energy_j - e0;
  out.breakdown = sim.energyBreakdown() - b0;
  out.lateral_rms_m = samples > 0 ? std::sqrt(sum_sq / samples) : 0.0;
  const Pose2D p = sim.groundTruth().pose;
  out.end_offset_m = std::hypot(p.x_m - end.x_m, p.y_m - end.y_m);
  goalError(p, out.goal_distance_m, out.goal_yaw_error_rad);
  out.within_goal_tolerance = out.goal_distance_m <= planner_.xy_goal_tolerance && out.goal_yaw_error_rad <= planner_.yaw_goal_tolerance;
  out.collisions = sim.collisions().events - c0;
  out.ok = out.reason.empty() && out.collisions == 0;
  const auto note = [&](const std::string& what) { out.reason += (out.reason.empty() ? "" : "; ") + what; };
  if (out.collisions > 0) {
    const CollisionReadout& c = sim.collisions();
    note(std::to_string(out.collisions) + " collision(s), the first " +
         formatNumber(std::round((c.first_time_s - t0) * 10) / 10) + " s in, the last with " + c.last_with + " at (" +
         formatNumber(std::round(c.last_x_m * 100) / 100) + ", " + formatNumber(std::round(c.last_y_m * 100) / 100) + ") " +
         formatNumber(std::round((c.last_time_s - t0) * 10) / 10) + " s in");
  }
  if (!out.within_goal_tolerance)
    note("ended " + formatNumber(std::round(out.goal_distance_m * 1000) / 1000) + " m, " +
         formatNumber(std::round(out.goal_yaw_error_rad * 1000) / 1000) + " rad from the goal (tolerance " +
         formatNumber(planner_.xy_goal_tolerance) + " m, " + formatNumber(planner_.yaw_goal_tolerance) + " rad)");
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace edwa
