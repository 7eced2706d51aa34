// Battery: state of charge and depth of discharge (Table 3's DoD) integrated from motor energy.
#pragma once

#include <string>

namespace edwa {

struct BatteryParams {
  double nominal_voltage_v = 24.0;
  double capacity_ah = 24.0;
  double initial_soc = 1.0;  // 0..1

  void validate(const std::string& prefix = "battery") const;
  double capacityJ() const { return nominal_voltage_v * capacity_ah * 3600.0; }
};

class Battery {
 public:
  explicit Battery(const BatteryParams& params);

  // Energy drawn (> 0) or returned (< 0). SoC is clamped to [0, 1]; DoD counts from full charge.
  void draw(double energy_j);
  double stateOfCharge() const { return soc_; }
  double depthOfDischarge() const { return 1.0 - soc_; }
  double currentA(double power_w) const { return power_w / params_.nominal_voltage_v; }
  const BatteryParams& params() const { return params_; }

 private:
  BatteryParams params_;
  double soc_;
};

}  // namespace edwa
