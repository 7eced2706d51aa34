#include "energy_dwa_local_planner/planning/critic_registry.hpp"

#include <functional>
#include <utility>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"
#include "energy_dwa_local_planner/planning/energy_critic.hpp"
#include "energy_dwa_local_planner/planning/grid_distance_critic.hpp"
#include "energy_dwa_local_planner/planning/obstacle_critic.hpp"
#include "energy_dwa_local_planner/planning/oscillation_critic.hpp"
#include "energy_dwa_local_planner/planning/twirling_critic.hpp"
#include "energy_dwa_local_planner/planning/velocity_critic.hpp"

namespace edwa {

// The alignment pair weighs alignment_bias_share of each bias; dwa_local_planner the whole (its
// reconfigure sets alignment_costs_ and goal_front_costs_ to path_distance_bias and
// goal_distance_bias). Headless with the whole (2026-12-19, commit 4a21df9 otherwise): warehouse E
// 8792 / 8791 J against 8874 / 8798 (seeds 1, 2), E0 9616 / 9658 against 9634 / 9570, lab seed 1 E
// 28478 against 28525, E0 30847 against 30898: within the seeds' spread, so the choice is not
// settled by energy; the default stays at half until the real move_base has measured both.

namespace {

using Factory = std::function<std::unique_ptr<Critic>(const CriticInputs&)>;
using Target = GridDistanceCritic::Target;

const std::vector<std::pair<std::string, Factory>>& registry() {
  static const std::vector<std::pair<std::string, Factory>> list = {
      {"oscillation", [](const CriticInputs& in) { return std::make_unique<OscillationCritic>(in.params); }},
      {"obstacle",
       [](const CriticInputs& in) { return std::make_unique<ObstacleCritic>(in.params, in.footprint, in.params.occdist_scale); }},
      {"path_distance",
       [](const CriticInputs& in) { return std::make_unique<GridDistanceCritic>(Target::kPlan, in.params.path_distance_bias, 0.0); }},
      {"goal_distance",
       [](const CriticInputs& in) { return std::make_unique<GridDistanceCritic>(Target::kGoal, in.params.goal_distance_bias, 0.0); }},
      {"path_align",
       [](const CriticInputs& in) {
         return std::make_unique<GridDistanceCritic>(Target::kPlan, in.params.alignment_bias_share * in.params.path_distance_bias,
                                                     in.params.forward_point_distance);
       }},
      {"goal_align",
       [](const CriticInputs& in) {
         return std::make_unique<GridDistanceCritic>(Target::kGoal, in.params.alignment_bias_share * in.params.goal_distance_bias,
                                                     in.params.forward_point_distance);
       }},
      {"velocity",
       [](const CriticInputs& in) { return std::make_unique<VelocityCritic>(in.params.forward_velocity_scale, in.params.max_vel_x); }},
      {"twirling", [](const CriticInputs& in) { return std::make_unique<TwirlingCritic>(in.params.twirling_scale); }},
      {"energy",
       [](const CriticInputs& in) {
         if (!in.predictor) throw InvalidInput("energy_predictor", "null", "a torque predictor");
         return std::make_unique<EnergyCritic>(in.params, PowerModel(in.sgv.power_model, in.sgv.motor), in.vehicle.drive,
                                               std::move(in.predictor), in.load, in.params.energy_scale);
       }},
  };
  return list;
}

}  // namespace

const std::vector<std::string>& criticNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& entry : registry()) n.push_back(entry.first);
    return n;
  }();
  return names;
}

std::unique_ptr<Critic> makeCritic(const std::string& name, const CriticInputs& in, const std::string& field) {
  for (const auto& [known, make] : registry())
    if (known == name) return make(in);
  std::string list;
  for (const std::string& n : criticNames()) list += (list.empty() ? "" : ", ") + n;
  throw InvalidInput(field, "'" + name + "'", "a critic name: one of " + list);
}

}  // namespace edwa
