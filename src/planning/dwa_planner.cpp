#include "energy_dwa_local_planner/planning/dwa_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/path_critics.hpp"

namespace edwa {

namespace {
constexpr double kGridMargin = 0.1;  // m beyond the footprint's reach that the grids keep clear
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
  context_.load = vehicle_.own;
  buildCritics();
}

void DwaPlanner::buildCritics() {
  critics_.clear();  // (reconfigure took the predictor back from the old energy critic)
  critics_.push_back(std::make_unique<OscillationCritic>(params_));
  critics_.push_back(std::make_unique<ObstacleCritic>(params_, footprint_));
  critics_.push_back(std::make_unique<PathDistanceCritic>(params_.path_distance_bias, 0.0));
  critics_.push_back(std::make_unique<GoalDistanceCritic>(params_.goal_distance_bias, 0.0));
  critics_.push_back(std::make_unique<PathDistanceCritic>(0.5 * params_.path_distance_bias, params_.forward_point_distance));
  critics_.push_back(std::make_unique<GoalDistanceCritic>(0.5 * params_.goal_distance_bias, params_.forward_point_distance));
  critics_.push_back(std::make_unique<VelocityCritic>(params_.forward_velocity_scale, params_.max_vel_x));
  critics_.push_back(std::make_unique<TwirlingCritic>(params_.twirling_scale));
  auto energy = std::make_unique<EnergyCritic>(params_, PowerModel(sgv_.power_model, sgv_.motor), vehicle_.drive,
                                               std::move(predictor_));
  energy_ = energy.get();
  critics_.push_back(std::move(energy));
}

void DwaPlanner::reconfigure(const PlannerParams& params) {
  params.validate();  // throws before the predictor (and its load) is taken back from the energy critic
  reconfigure(params, energy_->releasePredictor());
}

void DwaPlanner::reconfigure(const PlannerParams& params, std::unique_ptr<TorquePredictor> predictor) {
  params.validate();  // throws before anything changes
  if (!predictor) throw InvalidInput("predictor", "null", "a torque predictor");
  predictor_ = std::move(predictor);
  params_ = params;
  generator_.reconfigure(params_);
  footprint_ = Footprint::fromVehicle(vehicle_, params_.footprint_padding);
  rollouts_.resize(params_.batchSize(), params_.steps());
  buildCritics();  // the old energy critic goes (with a replaced predictor); the new one gets the load at prepare()
}

const Critic* DwaPlanner::critic(const std::string& name) const {
  for (const auto& c : critics_)
    if (name == c->name()) return c.get();
  return nullptr;
}

bool DwaPlanner::setPlan(const std::vector<Pose2D>& plan, std::string* error) {
  plan_.clear();
  local_plan_.clear();
  closest_ = 0;
  latched_ = false;
  goal_reached_ = false;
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
  plan_.push_back(plan.front());
  for (std::size_t i = 1; i < plan.size(); ++i) {
    const Pose2D& a = plan[i - 1];
    const Pose2D& b = plan[i];
    const int n = static_cast<int>(std::ceil(std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) / step));
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      plan_.push_back({a.x_m + t * (b.x_m - a.x_m), a.y_m + t * (b.y_m - a.y_m), a.yaw_rad + t * wrapAngle(b.yaw_rad - a.yaw_rad)});
    }
    plan_.push_back(b);
  }
  // Extended past the goal along its heading by the forward point's distance, so the alignment
  // term does not pull the SGV back from a goal it is about to reach. Goal stays plan_[goal_index_].
  goal_index_ = plan_.size() - 1;
  const Pose2D& g = plan_.back();
  const Pose2D& before = plan_.size() > 1 ? plan_[plan_.size() - 2] : g;
  const double heading = plan_.size() > 1 ? std::atan2(g.y_m - before.y_m, g.x_m - before.x_m) : g.yaw_rad;
  for (double d = step; d <= params_.forward_point_distance + step; d += step)
    plan_.push_back({g.x_m + d * std::cos(heading), g.y_m + d * std::sin(heading), g.yaw_rad});
  local_plan_.reserve(plan_.size() + 1);  // the cycle only fills it
  goal_cell_.reserve(1);
  return true;
}

void DwaPlanner::setLoad(const InertialParams& load, bool estimated) {
  context_.load = load;
  context_.load_estimated = estimated;
}

void DwaPlanner::useNominalLoad() { setLoad(vehicle_.own, false); }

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
  const double wall = 0.5 * footprint_.width_m + footprint_.overshoot_m + kGridMargin;
  if (path_grid_.compute(field, local_plan_, wall) == 0) return false;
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
  goal_grid_.compute(field, goal_cell_, wall);
  context_.local_plan = &local_plan_;
  context_.path_distance = &path_grid_;
  context_.goal_distance = &goal_grid_;
  return true;
}

PlanningResult DwaPlanner::approachGoal(const Pose2D& robot, const BodyVelocity& u, const ObstacleField& field) {
  PlanningResult out;
  const double period = 1.0 / params_.controller_frequency;
  if (std::abs(u.v_mps) > params_.trans_stopped_vel) {  // brake first, at the limits
    const double v = std::copysign(std::max(0.0, std::abs(u.v_mps) - params_.acc_lim_x * period), u.v_mps);
    const double w = std::copysign(std::max(0.0, std::abs(u.omega_rps) - params_.acc_lim_theta * period), u.omega_rps);
    out.command = {v, w};
    out.status = PlannerStatus::kStoppingAtGoal;
    return out;
  }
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
  for (int k = 1; k <= 4; ++k) {
    const double yaw = robot.yaw_rad + w * period * k / 4.0;
    const float c = static_cast<float>(std::cos(yaw)), s = static_cast<float>(std::sin(yaw));
    for (const FootprintCircle& fc : footprint_.circles) {
      const float d = field.clearance(static_cast<float>(robot.x_m) + c * fc.x_m - s * fc.y_m,
                                      static_cast<float>(robot.y_m) + s * fc.x_m + c * fc.y_m);
      if (d < footprint_.radius_m) {
        out.status = PlannerStatus::kNoValidTrajectory;
        return out;
      }
    }
  }
  out.command = {0.0, w};
  out.status = PlannerStatus::kRotatingToGoal;
  return out;
}

PlanningResult DwaPlanner::computeVelocity(const Pose2D& robot, const BodyVelocity& velocity, const CostmapView& view) {
  PlanningResult out;
  const ObstacleField& field = view.field();
  if (!updateLocalPlan(robot, field)) {
    out.status = PlannerStatus::kNoPlan;
    return out;
  }
  const Pose2D& goal = plan_[goal_index_];
  const double to_goal = std::hypot(goal.x_m - robot.x_m, goal.y_m - robot.y_m);
  if (to_goal <= params_.xy_goal_tolerance && params_.latch_xy_goal_tolerance) latched_ = true;
  if (to_goal <= params_.xy_goal_tolerance || latched_) return approachGoal(robot, velocity, field);
  goal_reached_ = false;

  context_.robot = robot;
  context_.velocity = velocity;
  context_.field = &field;
  generator_.generate(robot, velocity, rollouts_);
  for (const auto& c : critics_) c->prepare(context_);
  for (const auto& c : critics_) c->score(rollouts_, rollouts_.cost);
  int best = -1;
  float best_cost = std::numeric_limits<float>::infinity();
  for (int b = 0; b < rollouts_.batch; ++b) {
    const float c = rollouts_.cost[b];
    if (std::isfinite(c)) {
      ++out.admissible;
      if (c < best_cost) best_cost = c, best = b;
    }
  }
  for (const auto& c : critics_) c->debrief(best, rollouts_);
  if (best < 0) {
    out.status = PlannerStatus::kNoValidTrajectory;
    return out;
  }
  out.chosen = best;
  out.cost = best_cost;
  out.command = {rollouts_.commandV(best), rollouts_.commandW(best)};
  out.status = PlannerStatus::kFollowing;
  return out;
}

}  // namespace edwa
