#include "energy_dwa_local_planner/energy/battery.hpp"

#include <algorithm>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa {

void BatteryParams::validate(const std::string& prefix) const {
  using namespace physical_range;
  if (!(nominal_voltage_v > 0.0 && nominal_voltage_v <= kMaxVoltageV))
    throw InvalidInput(prefix + ".nominal_voltage_v", formatNumber(nominal_voltage_v),
                       "a finite value in (0, " + formatNumber(kMaxVoltageV) + "] V");
  if (!(capacity_ah > 0.0 && capacity_ah <= kMaxCapacityAh))
    throw InvalidInput(prefix + ".capacity_ah", formatNumber(capacity_ah),
                       "a finite value in (0, " + formatNumber(kMaxCapacityAh) + "] Ah");
  requireInRange(initial_soc, 0.0, 1.0, prefix + ".initial_soc");
}

Battery::Battery(const BatteryParams& params) : params_(params), soc_(params.initial_soc) {
  params_.validate();
}

void Battery::draw(double energy_j) {
  soc_ = std::clamp(soc_ - energy_j / params_.capacityJ(), 0.0, 1.0);
}

}  // namespace edwa
