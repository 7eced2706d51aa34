#include "energy_dwa_local_planner/ros/load_estimate_input.hpp"

#include "energy_dwa_local_planner/estimation/load_trust.hpp"

namespace edwa::ros_conv {

LoadEstimateInput::Decision LoadEstimateInput::onEstimate(const energy_dwa_local_planner::LoadEstimate& msg) {
  using energy_dwa_local_planner::LoadEstimate;
  Decision d;
  if (!have_vehicle_) {
    d.source = Source::kInvalid;
    d.detail = "no vehicle to check the estimate against (LoadEstimateInput::setVehicle)";
  } else {
    const EstimateQuality quality = msg.quality == LoadEstimate::QUALITY_GOOD   ? EstimateQuality::kGood
                                    : msg.quality == LoadEstimate::QUALITY_WEAK ? EstimateQuality::kWeak
                                                                                : EstimateQuality::kBad;
    const InertialParams p{msg.mass_kg, msg.com_x_m, msg.com_y_m, msg.inertia_z_kgm2};
    const LoadTrust t = trustEstimate(vehicle_, quality, p, "load_estimate");
    if (t.use()) {
      d.source = Source::kEstimate;
      d.load = p;
      d.detail = msg.method + (quality == EstimateQuality::kWeak ? ", quality WEAK" : ", quality GOOD");
    } else {
      d.source = t.verdict == LoadTrust::Verdict::kNotTrusted ? Source::kNotTrusted : Source::kInvalid;
      d.detail = t.verdict == LoadTrust::Verdict::kNotTrusted ? t.why + ": " + msg.status : t.why;
    }
  }
  d.changed = d.source != current_.source || (d.estimated() && d.load != current_.load);
  current_ = d;
  return d;
}

}  // namespace edwa::ros_conv
