// The critics by name: what the `critics` parameter (PlannerParams::critics) may list, in the order
// they score. Each is made with its own weight from PlannerParams:
//   oscillation   (a guard: rejects only)        obstacle       occdist_scale (a guard: rejects at 0 too)
//   path_distance path_distance_bias             goal_distance  goal_distance_bias
//   path_align    alignment_bias_share × path_distance_bias
//   goal_align    alignment_bias_share × goal_distance_bias
//   velocity      forward_velocity_scale         twirling       twirling_scale
//   energy        energy_scale
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/planning/critic.hpp"
#include "energy_dwa_local_planner/planning/footprint.hpp"
#include "energy_dwa_local_planner/planning/planner_params.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa {

// Every critic name the registry knows, in the default scoring order (PlannerParams' default
// `critics`).
const std::vector<std::string>& criticNames();

// What the critics are made from. `predictor` is taken by the energy critic.
struct CriticInputs {
  const PlannerParams& params;
  const Footprint& footprint;
  const VehicleSpec& vehicle;
  const SgvConfig& sgv;
  std::unique_ptr<TorquePredictor>& predictor;
  const InertialParams& load;
};

// The critic called `name` (one of criticNames()), with its weight; throws InvalidInput naming
// `field` for any other name.
std::unique_ptr<Critic> makeCritic(const std::string& name, const CriticInputs& in, const std::string& field = "critics");

}  // namespace edwa
