// DwaPlanner: the energy-aware DWA core (paper §V, DESIGN.md §8). No ROS: the nav_core plugin and
// planner_node feed it poses, velocities, a plan, a costmap view and the load, and send its
// command. One cycle: generate the rollouts (eq. 7), let every critic score the batch (eq. 9),
// pick the cheapest admissible one (the critics and their order: the `critics` parameter); near the goal, stop and turn to the goal's yaw.
// computeVelocity() never throws and allocates nothing after the first cycle.
#pragma once

#include <array>

#include <memory>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/cycle_profile.hpp"
#include "energy_dwa_local_planner/planning/energy_critic.hpp"
#include "energy_dwa_local_planner/planning/footprint.hpp"
#include "energy_dwa_local_planner/planning/obstacle_critic.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa {

enum class PlannerStatus {
  kFollowing,          // a DWA trajectory was chosen
  kStoppingAtGoal,     // from the braking point, or within the xy tolerance: braking onto the goal
  kRotatingToGoal,     // turning in place to the goal's yaw
  kGoalReached,
  kNoValidTrajectory,  // every candidate collides or is rejected: the command is zero
  kNoPlan,             // no plan, or the robot has left the window around it
};
const char* toString(PlannerStatus s);

struct PlanningResult {
  BodyVelocity command;
  PlannerStatus status = PlannerStatus::kNoPlan;
  int chosen = -1;     // index into rollouts(), or −1
  float cost = 0.0f;
  int admissible = 0;  // candidates not rejected
  // Which critic rejected how many candidates (the first that gave each +inf), in scoring order:
  // critics[i] names the i-th critic (a static string), rejected_by[i] its count (0 for a critic
  // that did not run); n_critics of them. Filled in the cycles that score candidates (status
  // kFollowing or kNoValidTrajectory after scoring), else n_critics is 0.
  static constexpr int kMaxCritics = 16;
  std::array<const char*, kMaxCritics> critics{};
  std::array<int, kMaxCritics> rejected_by{};
  int n_critics = 0;
  bool ok() const { return status != PlannerStatus::kNoValidTrajectory && status != PlannerStatus::kNoPlan; }
};

class DwaPlanner {
 public:
  // `vehicle` is the unloaded SGV (footprint, geometry, nominal load); the predictor turns motion
  // into torques for the energy critic. Throws InvalidInput for bad parameters.
  DwaPlanner(const PlannerParams& params, const VehicleSpec& vehicle, const SgvConfig& sgv,
             std::unique_ptr<TorquePredictor> predictor);

  // Longest plan setPlan accepts, in points of its densified line (every sim_granularity/2:
  // 10 km at the default 0.05 m); a longer one is rejected, naming its length.
  static constexpr double kMaxPlanPoints = 4e5;

  // A new global plan in the planning frame. Returns false with `error` set when it is unusable
  // (empty, non-finite, longer than kMaxPlanPoints); the previous plan is then dropped.
  bool setPlan(const std::vector<Pose2D>& plan, std::string* error);
  // The load the energy critic assumes: the estimate when trusted, else the nominal unloaded SGV.
  // Throws InvalidInput, and keeps the load it had, when this vehicle cannot carry `load`
  // (VehicleSpec::validateLoaded): checked here, so that the control loop never meets it.
  void setLoad(const InertialParams& load, bool estimated);
  void useNominalLoad();
  const InertialParams& load() const { return load_; }
  bool loadEstimated() const { return load_estimated_; }

  // One planning cycle; `view` must already be updated around the robot. `measured` is the
  // odometry's velocity; the host sends the result's command (zero when !ok()).
  PlanningResult computeVelocity(const Pose2D& robot, const BodyVelocity& measured, const CostmapView& view);
  bool goalReached() const { return goal_reached_; }
  // Length of the plan from the furthest point the robot has been closest to, to the goal (m):
  // what a progress watchdog watches (a route that loops away from its goal still progresses).
  double remainingPlanM() const;
  // The deceleration of the stop at the goal (m/s²): the energy model's cheapest with the energy
  // term on, acc_lim_x without.
  double stopDeceleration() const;

  // New parameters (dynamic_reconfigure). Validates first; on InvalidInput nothing changes.
  void reconfigure(const PlannerParams& params);
  // The same with a new torque predictor (a change of energy_predictor); plan and load are kept.
  void reconfigure(const PlannerParams& params, std::unique_ptr<TorquePredictor> predictor);
  const PlannerParams& params() const { return params_; }
  const Rollouts& rollouts() const { return rollouts_; }
  // The last cycle's cost of each rollout (+inf: rejected), the buffer the critics add to: 0, or
  // +inf for a sample below the minimum velocities, then each running critic's weighted term.
  const Eigen::ArrayXf& costs() const { return cost_; }
  // What the last computeVelocity() returned.
  const PlanningResult& lastResult() const { return last_result_; }
  const std::vector<Pose2D>& localPlan() const { return local_plan_; }
  const std::vector<std::unique_ptr<Critic>>& critics() const { return critics_; }
  // The critic called `name` among those the `critics` parameter made; nullptr if none.
  const Critic* critic(const std::string& name) const;
  // Switches a critic on or off until the next reconfigure (which makes the critics afresh, all
  // enabled); false if there is none of that name. A disabled critic is not run at all.
  bool setCriticEnabled(const std::string& name, bool enabled);
  const Footprint& footprint() const { return footprint_; }
  const GridDistance& pathGrid() const { return path_grid_; }
  const GridDistance& goalGrid() const { return goal_grid_; }
  const PlanningContext& context() const { return context_; }
  // The last cycle's stage times (ms, negative where a stage did not run) and the stages' names:
  // "local plan" (window, distance grids), "goal approach", "trajectories", one per critic
  // ("critic <name>": its prepare and score), "selection".
  const StageTimes& lastStages() const { return stages_; }
  const std::vector<std::string>& stageNames() const { return stage_names_; }

 private:
  void buildCritics();
  // The cycle from the commanded velocity (`velocity`), with the measured one for stopping.
  PlanningResult plan(const Pose2D& robot, const BodyVelocity& velocity, const BodyVelocity& measured, const CostmapView& view);
  bool updateLocalPlan(const Pose2D& robot, const ObstacleField& field);
  // Near the goal: from the braking point brake onto it (inside = false), inside the tolerance
  // stop, then turn in place to its yaw; standing near it outside the tolerance, creep onto it.
  PlanningResult approachGoal(const Pose2D& robot, const BodyVelocity& velocity, const ObstacleField& field, bool inside);
  PlanningResult creepToGoal(const Pose2D& robot, const BodyVelocity& velocity, const ObstacleField& field);
  Pose2D brakingEnd(const Pose2D& robot, const BodyVelocity& velocity) const;
  bool footprintFree(const Pose2D& pose, const ObstacleField& field) const;

  PlannerParams params_;
  VehicleSpec vehicle_;
  SgvConfig sgv_;
  Footprint footprint_;
  TrajectoryGenerator generator_;
  std::unique_ptr<TorquePredictor> predictor_;  // handed to the energy critic when built (kept if there is none)
  EnergyCritic* energy_ = nullptr;  // the energy critic, if the critics list has one
  InertialParams load_;  // what the energy critic assumes (setLoad)
  bool load_estimated_ = false;
  std::vector<std::unique_ptr<Critic>> critics_;
  Rollouts rollouts_;
  Eigen::ArrayXf cost_;  // per rollout: what the critics add to (costs())
  PlanningResult last_result_;
  PlanningContext context_;
  std::vector<Pose2D> plan_, local_plan_, goal_cell_;
  GridDistance path_grid_, goal_grid_;
  std::vector<double> plan_s_;  // arc length along plan_ (m)
  std::size_t closest_ = 0;
  std::size_t furthest_ = 0;  // the furthest plan point the robot was closest to
  std::size_t goal_index_ = 0;  // the goal in plan_ (followed by a short extension)
  bool latched_ = false, goal_reached_ = false;
  bool braking_ = false;  // braking onto the goal from the braking point
  BodyVelocity last_command_;  // what the last cycle commanded (zero when it had nothing valid)
  bool have_command_ = false;
  std::vector<std::string> stage_names_;
  StageTimes stages_;
  StageClock clock_;
};

}  // namespace edwa
