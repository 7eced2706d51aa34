// Rollouts with the cost buffer a planner keeps beside them (DwaPlanner::costs()): what the critic
// tests score into, as the planner does (the critics read the rollouts, add to the costs).
#pragma once

#include <Eigen/Core>

#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/rollouts.hpp"
#include "energy_dwa_local_planner/planning/trajectory_generator.hpp"

namespace edwa::test {

struct Candidates : Rollouts {
  Eigen::ArrayXf cost;  // per rollout, from TrajectoryGenerator::startingCost
};

inline Candidates generateCandidates(const PlannerParams& p, const Pose2D& pose, const BodyVelocity& u) {
  Candidates c;
  const TrajectoryGenerator gen(p);
  gen.generate(pose, u, c);
  c.cost.resize(c.batch);
  gen.startingCost(c, c.cost);
  return c;
}

}  // namespace edwa::test
