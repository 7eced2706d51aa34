#include "energy_dwa_local_planner/ros/load_estimate_input.hpp"

#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa::ros_conv {

namespace {
bool same(const InertialParams& a, const InertialParams& b) {
  return a.mass_kg == b.mass_kg && a.com_x_m == b.com_x_m && a.com_y_m == b.com_y_m &&
         a.inertia_com_kgm2 == b.inertia_com_kgm2;
}
}  // namespace

LoadEstimateInput::Decision LoadEstimateInput::onEstimate(const energy_dwa_local_planner::LoadEstimate& msg) {
  using energy_dwa_local_planner::LoadEstimate;
  Decision d;
  if (msg.quality == LoadEstimate::QUALITY_BAD) {
    d.source = Source::kNotTrusted;
    d.detail = "quality BAD: " + msg.status;
  } else {
    const InertialParams p{msg.mass_kg, msg.com_x_m, msg.com_y_m, msg.inertia_z_kgm2};
    try {
      if (have_vehicle_) vehicle_.validateLoaded(p, "load_estimate");
      else p.validate("load_estimate");
      d.source = Source::kEstimate;
      d.load = p;
      d.detail = msg.method + (msg.quality == LoadEstimate::QUALITY_WEAK ? ", quality WEAK" : ", quality GOOD");
    } catch (const InvalidInput& err) {
      d.source = Source::kInvalid;
      d.detail = err.what();
    }
  }
  d.changed = d.source != current_.source || (d.estimated() && !same(d.load, current_.load));
  current_ = d;
  return d;
}

}  // namespace edwa::ros_conv
