#include "energy_dwa_local_planner/estimation/load_trust.hpp"

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

LoadTrust trustEstimate(const VehicleSpec& vehicle, EstimateQuality quality, const InertialParams& load,
                        const std::string& field) {
  LoadTrust t;
  if (quality != EstimateQuality::kGood && quality != EstimateQuality::kWeak) {
    t.verdict = LoadTrust::Verdict::kNotTrusted;
    t.why = std::string("quality ") + toString(quality);
    return t;
  }
  try {
    vehicle.validateLoaded(load, field);
    t.verdict = LoadTrust::Verdict::kUse;
  } catch (const InvalidInput& err) {
    t.verdict = LoadTrust::Verdict::kInvalid;
    t.why = err.what();
  }
  return t;
}

}  // namespace edwa
