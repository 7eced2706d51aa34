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

// The alignment pair weighs alignment_bias_share of each bias, by default half; dwa_local_planner
// the whole (its reconfigure sets alignment_costs_ and goal_front_costs_ to path_distance_bias and
// goal_distance_bias). Kept at half because energy in the real move_base says so
// (scripts/movebase_bench.py, 2026-12-20, -j 1, seeds 1 / 2, report/alignment_share.md; half
// against whole, alignment_bias_share 1):
//   warehouse E0  8775 / 8759 J against 9039 / 9085 J (+3.0 / +3.7 %, and 7-12 s slower)
//   warehouse E   8442 / 8439 J against 8419 / 8484 J (-0.3 / +0.5 %)
//   lab E0       28057 / 28047 J against 28386 / 28172 J (+1.2 / +0.4 %)
//   lab E        27377 / 27286 J against 27362 / 27321 J (-0.1 / +0.1 %)
// The whole costs the general DWA (E0) 0.4-3.7 % more, beyond the ~1 % two sessions of the same
// runs differ by, and leaves E within it. (Headless, 2026-12-19, the whole was within the seeds'
// spread for both.) A dwa_local_planner configuration that wants its own weighting sets
// alignment_bias_share 1.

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
