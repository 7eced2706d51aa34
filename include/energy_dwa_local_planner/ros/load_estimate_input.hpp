// LoadEstimateInput: which load the energy critic assumes, from the latest LoadEstimate
// (DESIGN.md §7), by the core's rule (estimation/load_trust.hpp: quality GOOD or WEAK, and a load
// the vehicle can carry); until one arrives, and while the latest is not trusted or invalid, the
// nominal unloaded SGV is. The plugin and planner_node both decide through it.
// Each decision says whether it differs from the previous one, so the host logs once per change
// rather than once per (latched, repeated) message.
#pragma once

#include <string>

#include "energy_dwa_local_planner/LoadEstimate.h"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa::ros_conv {

class LoadEstimateInput {
 public:
  enum class Source { kNoneYet, kEstimate, kNotTrusted, kInvalid };
  struct Decision {
    Source source = Source::kNoneYet;
    InertialParams load;  // the estimate when source == kEstimate
    std::string detail;   // the estimate's method and quality, or why it is not used
    bool changed = false;
    bool estimated() const { return source == Source::kEstimate; }
  };

  // The vehicle estimates are checked against; until it is set, every estimate is refused.
  void setVehicle(const VehicleSpec& vehicle) { vehicle_ = vehicle, have_vehicle_ = true; }
  Decision onEstimate(const energy_dwa_local_planner::LoadEstimate& msg);
  const Decision& current() const { return current_; }

 private:
  Decision current_;
  VehicleSpec vehicle_;
  bool have_vehicle_ = false;
};

}  // namespace edwa::ros_conv
