#include "energy_dwa_local_planner/energy/battery.hpp"

#include <algorithm>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void BatteryParams::validate(const std::string& prefix) const {
  requirePositive(nominal_voltage_v, prefix + ".nominal_voltage_v");
  requirePositive(capacity_ah, prefix + ".capacity_ah");
  requireInRange(initial_soc, 0.0, 1.0, prefix + ".initial_soc");
}

Battery::Battery(const BatteryParams& params) : params_(params), soc_(params.initial_soc) {
  params_.validate();
}

void Battery::draw(double energy_j) {
  soc_ = std::clamp(soc_ - energy_j / params_.capacityJ(), 0.0, 1.0);
}

}  // namespace edwa
