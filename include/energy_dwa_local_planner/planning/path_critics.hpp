// The path-following critics of dwa_local_planner, with its weights and meanings, batched:
//   path_distance_bias × distance from the rollout's end to the local plan          (PathDistance)
//   goal_distance_bias × distance from the rollout's end to the local goal          (GoalDistance)
//   path_distance_bias/2 × distance from a point forward_point_distance ahead of the end to the
//                          plan, and goal_distance_bias/2 × from it to the goal    (the alignment
//                          pair: the heading term h of eq. 9, off near the goal as in DWA)
// Distances run through free space (grid_distance.hpp), so a plan blocked by an unexpected
// obstacle is measured around it, as dwa_local_planner's grids do.
#pragma once

#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"

namespace edwa {

// Distance from (x, y) to the polyline `plan` (at least one point).
float distanceToPolyline(const std::vector<Pose2D>& plan, float x, float y);

class PathDistanceCritic final : public Critic {
 public:
  PathDistanceCritic(double scale, double forward_point_m) : scale_(scale), forward_(forward_point_m) {}
  const char* name() const override { return forward_ > 0 ? "path_align" : "path_distance"; }
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  const Eigen::ArrayXf& lastTerm() const override { return term_; }

 private:
  double scale_, forward_;
  bool active_ = true;
  const GridDistance* grid_ = nullptr;
  Eigen::ArrayXf term_;
};

class GoalDistanceCritic final : public Critic {
 public:
  GoalDistanceCritic(double scale, double forward_point_m) : scale_(scale), forward_(forward_point_m) {}
  const char* name() const override { return forward_ > 0 ? "goal_align" : "goal_distance"; }
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  const Eigen::ArrayXf& lastTerm() const override { return term_; }

 private:
  double scale_, forward_;
  bool active_ = true;
  const GridDistance* grid_ = nullptr;
  Eigen::ArrayXf term_;
};

// γ·v_F of eq. 9: γ (1 − v / max_vel_x), preferring faster samples.
class VelocityCritic final : public Critic {
 public:
  VelocityCritic(double scale, double max_vel_x) : scale_(scale), max_v_(max_vel_x) {}
  const char* name() const override { return "velocity"; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;

 private:
  double scale_, max_v_;
};

// dwa_local_planner's twirling cost: twirling_scale × |ω| of the sample, preferring straight
// motion (0, the default, switches it off).
class TwirlingCritic final : public Critic {
 public:
  explicit TwirlingCritic(double scale) : scale_(scale) {}
  const char* name() const override { return "twirling"; }
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;

 private:
  double scale_;
};

// Oscillation guard (as dwa_local_planner's): once the SGV turns in place one way, samples
// turning in place the other way are rejected until it has moved oscillation_reset_dist or
// turned oscillation_reset_angle; likewise forward/backward.
class OscillationCritic final : public Critic {
 public:
  explicit OscillationCritic(const PlannerParams& params) : params_(params) {}
  const char* name() const override { return "oscillation"; }
  void prepare(const PlanningContext& context) override;
  void score(const Rollouts& r, Eigen::Ref<Eigen::ArrayXf> cost) override;
  void debrief(int chosen, const Rollouts& r) override;
  void reset() override { spin_sign_ = 0, drive_sign_ = 0; }

 private:
  PlannerParams params_;
  Pose2D robot_, anchor_;
  int spin_sign_ = 0;   // +1 turning in place left, −1 right, 0 free
  int drive_sign_ = 0;  // +1 forward, −1 backward, 0 free
};

}  // namespace edwa
