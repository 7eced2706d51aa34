// SgvConfig: everything config/sgv.yaml describes: named vehicle and load presets, resistance,
// motors, power model and battery. Loaded and validated once; errors name file, field and value.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/dynamics/resistance.hpp"
#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"
#include "energy_dwa_local_planner/energy/battery.hpp"
#include "energy_dwa_local_planner/energy/power_model.hpp"

namespace edwa {

// A box as a scenario file, a ROS message or an LCM message gives it: an optional preset, the
// fields the user set (unset: the preset's; a message cannot leave a field out, so there 0 means
// unset), its centre. z_m unset: standing on the deck (height_m / 2).
struct LoadRequest {
  std::string preset;
  std::optional<double> mass_kg, length_m, width_m, height_m, z_m;
  double x_m = 0.0, y_m = 0.0;
  // From a message's fields, where 0 means unset.
  static LoadRequest fromMessageFields(const std::string& preset, double mass_kg, double length_m, double width_m,
                                       double height_m, double x_m, double y_m, double z_m);
};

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
  // The box a request describes, the one rule of every interface; InvalidInput names
  // `field`.preset (unknown) or the field a box without a preset leaves unset. Not validated
  // against the deck (BoxLoad::validate, composeLoads do that).
  BoxLoad resolveLoad(const LoadRequest& request, const std::string& field) const;
};

// Reads and validates a config file; throws InvalidInput (file, field path, value, expectation).
SgvConfig loadSgvConfig(const std::string& path);

// config/sgv.yaml of this package (the source tree's copy, or $EDWA_CONFIG_DIR/sgv.yaml).
std::string defaultSgvConfigPath();

}  // namespace edwa
