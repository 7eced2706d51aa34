#include "energy_dwa_local_planner/planning/dwa_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/critic_registry.hpp"

namespace edwa {

namespace {
// Standing within this of the goal (m) but outside its tolerance, the SGV turns to face it
// (within kCreepArc, rad) and drives onto it at most kCreepSpeed (m/s). Braking onto the
// goal steers only above kSteerMinSpeed (m/s).
constexpr double kSteerMinSpeed = 0.2;
// The stop at the goal aims inside this share of its tolerance (braking point, arrivals), so the
// plant's tracking error still ends inside the tolerance.
constexpr double kGoalAim = 0.6;
// Stage indices of stageNames(): the critics follow kStageCritics, then the selection.
constexpr int kStageLocalPlan = 0, kStageGoalApproach = 1, kStageTrajectories = 2, kStageCritics = 3;
constexpr double kCreepRadius = 1.0;
constexpr double kCreepArc = 1.0;
constexpr double kCreepSpeed = 0.3;
constexpr double kGridMargin = 0.1;  // m beyond the footprint's reach that the grids keep clear
constexpr double kCommandLeadS = 0.25;  // s at the limits: how far the command may lead the measured velocity
}

const char* toString(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::kFollowing: return "following";
    case PlannerStatus::kStoppingAtGoal: return "stopping at the goal";
    case PlannerStatus::kRotatingToGoal: return "rotating to the goal's yaw";
    case PlannerStatus::kGoalReached: return "goal reached";
    case PlannerStatus::kNoValidTrajectory: return "no valid trajectory";
    case PlannerStatus::kNoPlan: return "no plan";
  }
  return "?";
}

DwaPlanner::DwaPlanner(const PlannerParams& params, const VehicleSpec& vehicle, const SgvConfig& sgv,
                       std::unique_ptr<TorquePredictor> predictor)
    : params_(params), vehicle_(vehicle), sgv_(sgv), generator_(params), predictor_(std::move(predictor)) {
  params_.validate();
  vehicle_.validate();
  if (!predictor_) throw InvalidInput("energy_predictor", "null", "a torque predictor");
  footprint_ = Footprint::fromVehicle(vehicle_, params_.footprint_padding);
  rollouts_.resize(params_.batchSize(), params_.steps());
  cost_.setZero(params_.batchSize());
  load_ = vehicle_.own;
  buildCritics();
}

void DwaPlanner::buildCritics() {
  // The old critics go (reconfigure took the predictor back from the old energy critic); the new
  // ones are the `critics` list's, in its order, each with its weight (critic_registry.hpp).
  critics_.clear();
  energy_ = nullptr;
  const CriticInputs inputs{params_, footprint_, vehicle_, sgv_, predictor_, load_};
  for (const std::string& name : params_.critics) {
    critics_.push_back(makeCritic(name, inputs));
    if (auto* energy = dynamic_cast<EnergyCritic*>(critics_.back().get())) energy_ = energy;
  }
  // (without an energy critic, predictor_ stays here for the next reconfigure)
  stage_names_ = {"local plan", "goal approach", "trajectories"};
  for (const auto& c : critics_) stage_names_.push_back(std::string("critic ") + c->name());
  stage_names_.push_back("selection");
  if (static_cast<int>(stage_names_.size()) > StageTimes::kMaxStages)
    throw InvalidInput("critics", std::to_string(critics_.size()), "at most " + std::to_string(StageTimes::kMaxStages - 4));
  stages_.count = static_cast<int>(stage_names_.size());
  stages_.clear();
}

void DwaPlanner::reconfigure(const PlannerParams& params) {
  params.validate();  // throws before the predictor (and its load) is taken back from the energy critic
  reconfigure(params, energy_ ? energy_->releasePredictor() : std::move(predictor_));
}

void DwaPlanner::reconfigure(const PlannerParams& params, std::unique_ptr<TorquePredictor> predictor) {
  params.validate();  // throws before anything changes
  if (!predictor) throw InvalidInput("predictor", "null", "a torque predictor");
  predictor_ = std::move(predictor);
  params_ = params;
  generator_.reconfigure(params_);
  footprint_ = Footprint::fromVehicle(vehicle_, params_.footprint_padding);
  rollouts_.resize(params_.batchSize(), params_.steps());
  cost_.setZero(params_.batchSize());
  buildCritics();  // the old energy critic goes (with a replaced predictor); the new one gets load_
}

const Critic* DwaPlanner::critic(const std::string& name) const {
  for (const auto& c : critics_)
    if (name == c->name()) return c.get();
  return nullptr;
}

bool DwaPlanner::setCriticEnabled(const std::string& name, bool enabled) {
  for (const auto& c : critics_)
    if (name == c->name()) {
      c->setEnabled(enabled);
      return true;
    }
  return false;
}

bool DwaPlanner::setPlan(const std::vector<Pose2D>& plan, std::string* error) {
  plan_.clear();
  plan_s_.clear();
  local_plan_.clear();
  closest_ = furthest_ = 0;
  latched_ = false;
  braking_ = false;
  goal_reached_ = false;
  for (const auto& c : critics_) c->reset();  // (every critic, running or not: a re-enabled one starts afresh)
  if (plan.empty()) {
    if (error) *error = "the plan is empty";
    return false;
  }
  for (std::size_t i = 0; i < plan.size(); ++i)
    if (!std::isfinite(plan[i].x_m) || !std::isfinite(plan[i].y_m) || !std::isfinite(plan[i].yaw_rad)) {
      if (error) *error = "plan pose " + std::to_string(i) + " is not finite";
      return false;
    }
  // Dense enough that every plan cell seeds the path grid (scenario waypoints are metres apart).
  const double step = 0.5 * params_.sim_granularity;
  // Bounded before anything is allocated: a goal 1e7 m away would otherwise fill gigabytes.
  double points = 1.0;
  for (std::size_t i = 1; i < plan.size() && points <= kMaxPlanPoints; ++i)
    points += std::max(1.0, std::ceil(std::hypot(plan[i].x_m - plan[i - 1].x_m, plan[i].y_m - plan[i - 1].y_m) / step));
  if (points > kMaxPlanPoints) {
    double length_m = 0.0;
    for (std::size_t i = 1; i < plan.size(); ++i)
      length_m += std::hypot(plan[i].x_m - plan[i - 1].x_m, plan[i].y_m - plan[i - 1].y_m);
    if (error)
      *error = "plan length = " + formatNumber(length_m) + " m (" + std::to_string(plan.size()) +
               " poses): expected at most " + formatNumber(kMaxPlanPoints * step) + " m (" +
               formatNumber(kMaxPlanPoints) + " points every sim_granularity/2 = " + formatNumber(step) + " m)";
    return false;
  }
  const auto extendTo = [&](const Pose2D& b) {
    const Pose2D a = plan_.back();
    const int n = static_cast<int>(std::ceil(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) / step));  // bounded above
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      plan_.push_back({a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m), a.yaw_rad + t * wrapAngle(b.yaw_rad - a.yaw_rad)});
    }
    plan_.push_back(b);
  };
  plan_.push_back(plan.front());
  for (std::size_t i = 1; i < plan.size(); ++i) extendTo(plan[i]);
  // The heading the plan arrives with: the direction from the point `back_m` before the goal.
  const auto arrivalHeading = [&](double back_m) {
    const Pose2D& g = plan_.back();
    for (std::size_t i = plan_.size() - 1; i-- > 0;)
      if (std::hypot(g.x_m - plan_[i].x_m, g.y_m - plan_[i].y_m) >= back_m)
        return std::atan2(g.y_m - plan_[i].y_m, g.x_m - plan_[i].x_m);
    return plan_.size() > 1 ? std::atan2(g.y_m - plan_[0].y_m, g.x_m - plan_[0].x_m) : g.yaw_rad;
  };
  // Extended past the goal along its heading by the forward point's distance, so the alignment
  // term does not pull the SGV back from a goal it is about to reach. Goal stays plan_[goal_index_].
  goal_index_ = plan_.size() - 1;
  const Pose2D g = plan_.back();
  const double heading = arrivalHeading(0.3);
  for (double d = step; d <= params_.forward_point_distance + step; d += step)
    plan_.push_back({g.x_m + d * std::cos(heading), g.y_m + d * std::sin(heading), g.yaw_rad});
  // Arriving along the plan's last stretch leaves this much to turn in place at the goal.
  context_.goal_yaw_rad = g.yaw_rad;
  context_.yaw_tolerance_rad = params_.yaw_goal_tolerance;
  context_.plan_arrival_turn_rad = std::max(0.0, std::abs(wrapAngle(g.yaw_rad - heading)) - params_.yaw_goal_tolerance);
  plan_s_.reserve(plan_.size());
  plan_s_.push_back(0.0);
  for (std::size_t i = 1; i < plan_.size(); ++i)
    plan_s_.push_back(plan_s_.back() + std::hypot(plan_[i].x_m - plan_[i - 1].x_m, plan_[i].y_m - plan_[i - 1].y_m));
  local_plan_.reserve(plan_.size() + 1);  // the cycle only fills it
  goal_cell_.reserve(1);
  return true;
}

void DwaPlanner::setLoad(const InertialParams& load, bool estimated) {
  vehicle_.validateLoaded(load, "load");  // here, not in the next cycle's energy critic
  load_estimated_ = estimated;
  if (load == load_) return;  // a latched estimate again: nothing to relearn
  load_ = load;
  if (energy_) energy_->setLoad(load_);  // straight to the one critic that uses it, not through every cycle's context
}

void DwaPlanner::useNominalLoad() { setLoad(vehicle_.own, false); }

double DwaPlanner::remainingPlanM() const {
  return plan_s_.empty() ? 0.0 : plan_s_[goal_index_] - plan_s_[std::min(furthest_, goal_index_)];
}

bool DwaPlanner::updateLocalPlan(const Pose2D& robot, const ObstacleField& field) {
  if (plan_.empty()) return false;
  // The closest plan point, searched forward from the last one (the plan is pruned as we pass).
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_i = closest_;
  for (std::size_t i = params_.prune_plan ? closest_ : 0; i < plan_.size(); ++i) {
    const double d = std::hypot(plan_[i].x_m - robot.x_m, plan_[i].y_m - robot.y_m);
    if (d < best) best = d, best_i = i;
    if (d > best + 2.0) break;  // far past the closest stretch
  }
  if (params_.prune_plan) closest_ = best_i;
  furthest_ = std::max(furthest_, std::min(best_i, goal_index_));
  local_plan_.clear();
  std::size_t goal_in_local = 0;  // one past the last local point that is not the extension
  for (std::size_t i = std::min(best_i, goal_index_); i < plan_.size(); ++i) {
    const Pose2D& p = plan_[i];
    if (!field.contains(p.x_m, p.y_m)) break;
    local_plan_.push_back(p);
    if (i <= goal_index_) goal_in_local = local_plan_.size();
  }
  if (goal_in_local == 0) return false;
  // Distances through free space: cells closer to an obstacle than the footprint reaches sideways
  // (its circles' cover) plus a margin are walls, so plan points under an unexpected obstacle are
  // not seeds and the goal distance runs round it along a line the SGV can actually drive.
  // Nearer than what the obstacle critic's V_a needs to let the SGV pass at max_vel_x (a
  // clearance of v²/2a less the first step's run), the way costs as much more as V_a slows it
  // there (taken in the middle of that band, where it allows v = √(2a(c + run))), so the
  // shortest way round an obstacle or a corner keeps the clearance to pass at full speed where
  // there is room, and still goes through where there is not.
  const double wall = 0.5 * footprint_.width_m + footprint_.overshoot_m + kGridMargin;
  const double vmax = params_.max_vel_x, run = vmax * params_.stepDt(), a = params_.acc_lim_x;
  const double speed_margin = std::max(kGridMargin, vmax * vmax / (2.0 * a) - run);
  const double near = wall - kGridMargin + speed_margin;
  const double near_factor = std::max(1.0, vmax / std::sqrt(2.0 * a * (0.5 * (kGridMargin + speed_margin) + run)));
  if (path_grid_.compute(field, local_plan_, wall, near, near_factor) == 0) return false;
  // The local goal: the last plan point in the window that the SGV can stand on. The plan is
  // blocked when a point before it cannot be stood on (an obstacle the plan does not know).
  std::size_t g = goal_in_local;
  while (g > 1 && !path_grid_.free(local_plan_[g - 1].x_m, local_plan_[g - 1].y_m)) --g;
  context_.local_goal = local_plan_[g - 1];
  context_.goal_is_final = g == goal_in_local && std::min(best_i, goal_index_) + goal_in_local - 1 == goal_index_;
  context_.goal_tolerance_m = params_.xy_goal_tolerance;
  context_.plan_blocked = false;
  for (std::size_t i = 0; i + 1 < g && !context_.plan_blocked; ++i)
    context_.plan_blocked = !path_grid_.free(local_plan_[i].x_m, local_plan_[i].y_m);
  goal_cell_.assign(1, context_.local_goal);  // capacity reserved in setPlan
  goal_grid_.compute(field, goal_cell_, wall, near, near_factor);
  context_.local_plan = &local_plan_;
  context_.path_distance = &path_grid_;
  context_.goal_distance = &goal_grid_;
  return true;
}

double DwaPlanner::stopDeceleration() const {
  // The energy-aware planner stops the way its energy model says is cheapest; the general DWA at
  // the acceleration limit.
  return energy_ && energy_->runs() ? energy_->stopDeceleration() : params_.acc_lim_x;
}

bool DwaPlanner::footprintFree(const Pose2D& p, const ObstacleField& field) const {
  const float c = static_cast<float>(std::cos(p.yaw_rad)), s = static_cast<float>(std::sin(p.yaw_rad));
  for (const FootprintCircle& fc : footprint_.circles) {
    const float d = field.clearance(static_cast<float>(p.x_m) + c * fc.x_m - s * fc.y_m,
                                    static_cast<float>(p.y_m) + s * fc.x_m + c * fc.y_m);
    if (d < footprint_.radius_m) return false;
  }
  return true;
}

Pose2D DwaPlanner::brakingEnd(const Pose2D& robot, const BodyVelocity& u) const {
  // Braking from now on at the stop deceleration, the turn rate running down at its limit, in
  // control periods (as approachGoal commands it).
  const double a = stopDeceleration(), period = 1.0 / params_.controller_frequency;
  const double dw = params_.acc_lim_theta * period;
  Pose2D p = robot;
  for (double v = u.v_mps, w = u.omega_rps; v > 0.0;) {
    v = std::max(0.0, v - a * period), w = std::copysign(std::max(0.0, std::abs(w) - dw), w);
    p = {p.x_m + v * period * std::cos(p.yaw_rad + 0.5 * w * period), p.y_m + v * period * std::sin(p.yaw_rad + 0.5 * w * period),
         p.yaw_rad + w * period};
  }
  return p;
}

PlanningResult DwaPlanner::creepToGoal(const Pose2D& robot, const BodyVelocity& u, const ObstacleField& field) {
  // Standing close to the goal but outside its tolerance (a stop that ended off it), where the
  // DWA may find standing cheapest: drive onto it on the arc through it (pure pursuit) while it
  // lies within kCreepArc of the heading, else first turn in place to face it.
  PlanningResult out;
  const Pose2D& goal = plan_[goal_index_];
  const double period = 1.0 / params_.controller_frequency;
  const double d = std::hypot(goal.x_m - robot.x_m, goal.y_m - robot.y_m);
  const double bearing = wrapAngle(std::atan2(goal.y_m - robot.y_m, goal.x_m - robot.x_m) - robot.yaw_rad);
  const double dw = params_.acc_lim_theta * period;
  double v = 0.0, w = 0.0;
  if (std::abs(bearing) > kCreepArc) {
    w = std::copysign(std::min({params_.max_vel_theta, std::sqrt(2.0 * params_.acc_lim_theta * std::abs(bearing)),
                                std::abs(u.omega_rps) + dw}), bearing);
    out.status = PlannerStatus::kRotatingToGoal;
  } else {
    const double curvature = 2.0 * std::sin(bearing) / std::max(d, 1e-3);
    v = std::min({kCreepSpeed, std::sqrt(2.0 * stopDeceleration() * std::max(0.0, d - 0.5 * params_.xy_goal_tolerance)),
                  std::abs(u.v_mps) + params_.acc_lim_x * period,
                  std::abs(curvature) > 1e-6 ? params_.max_vel_theta / std::abs(curvature) : kCreepSpeed});
    w = std::clamp(v * curvature, u.omega_rps - dw, u.omega_rps + dw);
    out.status = PlannerStatus::kStoppingAtGoal;
  }
  for (int k = 1; k <= 4; ++k) {
    const double t = period * k;
    if (!footprintFree({robot.x_m + v * t * std::cos(robot.yaw_rad), robot.y_m + v * t * std::sin(robot.yaw_rad),
                        robot.yaw_rad + w * t}, field)) {
      out.status = PlannerStatus::kNoValidTrajectory;
      return out;
    }
  }
  out.command = {v, w};
  return out;
}

PlanningResult DwaPlanner::approachGoal(const Pose2D& robot, const BodyVelocity& u, const ObstacleField& field,
                                        bool inside) {
  PlanningResult out;
  const double period = 1.0 / params_.controller_frequency;
  const Pose2D& goal = plan_[goal_index_];
  if (std::abs(u.v_mps) > params_.trans_stopped_vel) {
    if (inside) {  // within the tolerance: stop now, at the limits
      const double v = std::copysign(std::max(0.0, std::abs(u.v_mps) - params_.acc_lim_x * period), u.v_mps);
      const double w = std::copysign(std::max(0.0, std::abs(u.omega_rps) - params_.acc_lim_theta * period), u.omega_rps);
      out.command = {v, w};
      out.status = PlannerStatus::kStoppingAtGoal;
      return out;
    }
    // From the braking point: brake onto the goal on the stop deceleration's envelope over the
    // distance left to it along the heading, v = √(2ad) — feedback, so a plant that brakes harder
    // or softer than planned still stops level with the goal — never faster than now; the turn
    // rate runs down at its limit unless the goal lies off to the side by more than a third of the
    // tolerance (then steered onto it on the arc through it, pure pursuit); the footprint is
    // checked along the stop.
    const double a = stopDeceleration(), dw = params_.acc_lim_theta * period;
    const double c = std::cos(robot.yaw_rad), sn = std::sin(robot.yaw_rad);
    const double gx = goal.x_m - robot.x_m, gy = goal.y_m - robot.y_m;
    const double along = gx * c + gy * sn, side = -gx * sn + gy * c;
    const double tol = params_.xy_goal_tolerance;
    const double v = std::min(u.v_mps, std::sqrt(2.0 * a * std::max(0.0, along)));
    const double d2 = std::max(gx * gx + gy * gy, 1e-6);
    const double w_pursuit = std::abs(side) > tol / 3.0 && v > kSteerMinSpeed ? 2.0 * v * side / d2 : 0.0;
    const double w = std::clamp(std::clamp(w_pursuit, u.omega_rps - dw, u.omega_rps + dw), -params_.max_vel_theta,
                                params_.max_vel_theta);
    Pose2D p = robot;
    for (double vk = v, wk = w; vk > 0.0;) {
      p = {p.x_m + vk * period * std::cos(p.yaw_rad + 0.5 * wk * period),
           p.y_m + vk * period * std::sin(p.yaw_rad + 0.5 * wk * period), p.yaw_rad + wk * period};
      if (!footprintFree(p, field)) {
        out.status = PlannerStatus::kNoValidTrajectory;
        return out;
      }
      vk = std::max(0.0, vk - a * period), wk = std::copysign(std::max(0.0, std::abs(wk) - dw), wk);
    }
    out.command = {v, w};
    out.status = PlannerStatus::kStoppingAtGoal;
    return out;
  }
  if (!inside) return creepToGoal(robot, u, field);
  const double dyaw = wrapAngle(plan_[goal_index_].yaw_rad - robot.yaw_rad);
  if (std::abs(dyaw) <= params_.yaw_goal_tolerance) {
    goal_reached_ = true;
    out.status = PlannerStatus::kGoalReached;
    return out;
  }
  // Turn in place, fast enough to be done, slow enough to stop on the goal's yaw.
  double w = std::min({params_.max_vel_theta, std::sqrt(2.0 * params_.acc_lim_theta * std::abs(dyaw)),
                       std::abs(u.omega_rps) + params_.acc_lim_theta * period});
  w = std::copysign(std::max(w, params_.min_vel_theta), dyaw);
  // The turn must be free: check the footprint at the yaws it sweeps through this period.
  for (int k = 1; k <= 4; ++k)
    if (!footprintFree({robot.x_m, robot.y_m, robot.yaw_rad + w * period * k / 4.0}, field)) {
      out.status = PlannerStatus::kNoValidTrajectory;
      return out;
    }
  out.command = {0.0, w};
  out.status = PlannerStatus::kRotatingToGoal;
  return out;
}

PlanningResult DwaPlanner::computeVelocity(const Pose2D& robot, const BodyVelocity& measured, const CostmapView& view) {
  // Plan from the velocity the SGV is commanded to: its velocity controller's reference follows
  // the last command and the measured velocity lags behind it. Planning from the measured one
  // re-commands what is already under way, and the SGV accelerates (and brakes) at a fraction of
  // the limits. Within kCommandLeadS of the limits of the measured velocity, so a robot that does
  // not follow (blocked, slipping, a host that sent nothing) is planned from where it is.
  BodyVelocity velocity = measured;
  if (have_command_) {
    const double lead_v = params_.acc_lim_x * kCommandLeadS, lead_w = params_.acc_lim_theta * kCommandLeadS;
    velocity.v_mps = std::clamp(last_command_.v_mps, measured.v_mps - lead_v, measured.v_mps + lead_v);
    velocity.omega_rps = std::clamp(last_command_.omega_rps, measured.omega_rps - lead_w, measured.omega_rps + lead_w);
  }
  last_result_ = plan(robot, velocity, measured, view);
  last_command_ = last_result_.ok() ? last_result_.command : BodyVelocity{};
  have_command_ = true;
  return last_result_;
}

PlanningResult DwaPlanner::plan(const Pose2D& robot, const BodyVelocity& velocity, const BodyVelocity& measured,
                                const CostmapView& view) {
  PlanningResult out;
  stages_.clear();
  clock_.start();
  const ObstacleField& field = view.field();
  const bool have_local_plan = updateLocalPlan(robot, field);
  clock_.mark(stages_, kStageLocalPlan);
  if (!have_local_plan) {
    out.status = PlannerStatus::kNoPlan;
    return out;
  }
  const Pose2D& goal = plan_[goal_index_];
  const double to_goal = std::hypot(goal.x_m - robot.x_m, goal.y_m - robot.y_m);
  if (to_goal <= params_.xy_goal_tolerance && params_.latch_xy_goal_tolerance) latched_ = true;
  const bool inside = to_goal <= params_.xy_goal_tolerance || latched_;
  // The braking point: braking from here at the stop deceleration ends inside the tolerance (as
  // Rollouts::endAtGoal has it, straight on; here with the turn rate running down). Once braking
  // it brakes on until it stands (no flicker at the tolerance's edge). A stop that ends off the
  // goal leaves the SGV standing near it: creepToGoal.
  const double v0 = velocity.v_mps;
  braking_ = braking_ && v0 > params_.trans_stopped_vel;
  if (!braking_ && context_.goal_is_final && v0 > params_.trans_stopped_vel && to_goal < kCreepRadius + v0 * v0) {
    const Pose2D end = brakingEnd(robot, velocity);
    braking_ = std::hypot(end.x_m - goal.x_m, end.y_m - goal.y_m) <= kGoalAim * params_.xy_goal_tolerance;
  }
  const bool near_standing = context_.goal_is_final && std::abs(v0) <= params_.trans_stopped_vel && to_goal < kCreepRadius;
  if (inside || braking_ || near_standing) {
    // Stopping and turning at the goal go from the slower of the commanded and the measured
    // velocity: a stop never commands more than the SGV has, and it turns only once it stands.
    const auto slower = [](double a, double b) { return a * b <= 0.0 ? 0.0 : std::abs(a) < std::abs(b) ? a : b; };
    const PlanningResult approach = approachGoal(
        robot, {slower(velocity.v_mps, measured.v_mps), slower(velocity.omega_rps, measured.omega_rps)}, field, inside);
    clock_.mark(stages_, kStageGoalApproach);
    return approach;
  }
  goal_reached_ = false;

  context_.robot = robot;
  context_.velocity = velocity;
  context_.field = &field;
  generator_.generate(robot, velocity, rollouts_);
  generator_.startingCost(rollouts_, cost_);
  clock_.mark(stages_, kStageTrajectories);
  // A critic that does not run (weight 0, disabled) is skipped entirely: no prepare, score or
  // debrief, and its stage time stays unset.
  const int n_critics = static_cast<int>(critics_.size());
  for (int i = 0; i < n_critics; ++i) {
    Critic& c = *critics_[static_cast<std::size_t>(i)];
    if (!c.runs()) continue;
    c.prepare(context_);
    clock_.mark(stages_, kStageCritics + i);
  }
  // Trajectories that reach their braking point for the plan's goal end there (the SGV brakes to
  // the goal from it): every critic scores them up to that point, so a fast approach is not judged
  // by where it would be after the goal.
  const double a_stop = stopDeceleration();
  const double reach = rollouts_.arc_length.maxCoeff() + params_.max_vel_x * params_.max_vel_x / (2.0 * a_stop) +
                       params_.xy_goal_tolerance;
  if (context_.goal_is_final && to_goal <= reach)
    rollouts_.endAtGoal(static_cast<float>(goal.x_m), static_cast<float>(goal.y_m),
                        static_cast<float>(kGoalAim * params_.xy_goal_tolerance), static_cast<float>(a_stop));
  clock_.accumulate(stages_, kStageTrajectories);
  out.n_critics = std::min(n_critics, PlanningResult::kMaxCritics);
  // (the minimum velocities may have excluded some before the critics: counted by none of them)
  int rejected = static_cast<int>(cost_.isInf().count());
  for (int i = 0; i < n_critics; ++i) {
    Critic& c = *critics_[static_cast<std::size_t>(i)];
    if (i < PlanningResult::kMaxCritics) out.critics[i] = c.name(), out.rejected_by[i] = 0;
    if (!c.runs()) continue;
    c.score(rollouts_, cost_);
    const int now = static_cast<int>(cost_.isInf().count());
    if (i < PlanningResult::kMaxCritics) out.rejected_by[i] = now - rejected;
    rejected = now;
    clock_.accumulate(stages_, kStageCritics + i);
  }
  int best = -1;
  float best_cost = std::numeric_limits<float>::infinity();
  for (int b = 0; b < rollouts_.batch; ++b) {
    const float c = cost_[b];
    if (std::isfinite(c)) {
      ++out.admissible;
      if (c < best_cost) best_cost = c, best = b;
    }
  }
  for (const auto& c : critics_)
    if (c->runs()) c->debrief(best, rollouts_);
  clock_.mark(stages_, kStageCritics + n_critics);  // selection
  if (best < 0) {
    out.status = PlannerStatus::kNoValidTrajectory;
    return out;
  }
  out.chosen = best;
  out.cost = best_cost;
  // The rollouts are in float: a sample at a limit may round past it (0.8f = 0.800000012).
  out.command = {std::min<double>(rollouts_.commandV(best), params_.maxSpeed()),
                 std::clamp<double>(rollouts_.commandW(best), -params_.max_vel_theta, params_.max_vel_theta)};
  out.status = PlannerStatus::kFollowing;
  return out;
}

}  // namespace edwa
