// The one rule every host applies to a load estimate before the energy critic assumes it (the
// plugin and planner_node through ros_conv::LoadEstimateInput, the mission runner directly): an
// estimate of quality GOOD or WEAK that this vehicle can carry (VehicleSpec::validateLoaded:
// physical ranges, at least 0.9 x its own mass, CoM over the wheels and casters). Anything else
// leaves the energy critic on the nominal unloaded SGV.
#pragma once

#include <string>

#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"
#include "energy_dwa_local_planner/estimation/load_estimate.hpp"

namespace edwa {

struct LoadTrust {
  enum class Verdict { kUse, kNotTrusted, kInvalid };
  Verdict verdict = Verdict::kNotTrusted;
  std::string why;  // for kNotTrusted and kInvalid: the quality, or the field, value and range
  bool use() const { return verdict == Verdict::kUse; }
};

// `field` names the estimate in the reason (e.g. "load_estimate").
LoadTrust trustEstimate(const VehicleSpec& vehicle, EstimateQuality quality, const InertialParams& load,
                        const std::string& field);

}  // namespace edwa
