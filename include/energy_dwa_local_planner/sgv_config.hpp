// SgvConfig: everything config/sgv.yaml describes: named vehicle and load presets, resistance,
// motors, power model and battery. Loaded and validated once; errors name file, field and value.
#pragma once

#include <map>
#include <string>

#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"
#include "energy_dwa_local_planner/energy/battery.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"

namespace edwa {

struct SgvConfig {
  std::map<std::string, VehicleSpec> vehicles;   // e.g. table4_sgv (paper Table 4)
  std::map<std::string, BoxLoad> load_presets;   // e.g. table5_container; position left at 0
  std::string default_vehicle;
  ResistanceParams resistance;
  MotorParams motor;
  PowerModelKind power_model = PowerModelKind::kDcMotor;
  BatteryParams battery;

  // The named preset (default_vehicle when empty); InvalidInput lists the known names otherwise.
  const VehicleSpec& vehicle(const std::string& name = "") const;
  // A copy of a load preset placed with its centre at (x, y) and z above the deck.
  BoxLoad load(const std::string& preset, double x_m, double y_m, double z_m) const;
};

// Reads and validates a config file; throws InvalidInput (file, field path, value, expectation).
SgvConfig loadSgvConfig(const std::string& path);

// config/sgv.yaml of this package (the source tree's copy, or $EDWA_CONFIG_DIR/sgv.yaml).
std::string defaultSgvConfigPath();

}  // namespace edwa
