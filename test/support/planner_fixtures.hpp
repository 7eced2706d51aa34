// Shared by the planner's tests: the shipped configuration, the physics predictor, an open floor
// as the planner's costmap, a straight plan.
#pragma once

#include <memory>
#include <vector>

#include "open_floor.hpp"
#include "test_config.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"

namespace edwa::test {

inline const SgvConfig& cfg() { return shippedConfig(); }

inline PlannerParams params() { return loadPlannerParams(sourcePath("config/planner.yaml")); }

inline std::unique_ptr<TorquePredictor> physics() {
  return std::make_unique<PhysicsTorquePredictor>(cfg().vehicle("table2_sgv"), cfg().resistance);
}

// An open floor of `w` × `h` m with optional box obstacles, as the planner's costmap.
struct Floor : CostmapView, OpenFloor {
  using OpenFloor::OpenFloor;
  void update(double, double) override {}
  const ObstacleField& field() const override { return f; }
};

inline std::vector<Pose2D> straightPlan(double x0, double x1, double y) {
  std::vector<Pose2D> plan;
  for (double x = x0; x <= x1 + 1e-9; x += 0.05) plan.push_back({x, y, 0.0});
  return plan;
}

}  // namespace edwa::test
