// VehicleSpec: an unloaded SGV (paper Table 4 is the `table4_sgv` preset of config/sgv.yaml).
#pragma once

#include <string>
#include <vector>

#include "energy_dwa_local_planner/dynamics/drive_geometry.hpp"
#include "energy_dwa_local_planner/dynamics/inertial_params.hpp"

namespace edwa {

struct PlanarPoint {
  double x_m = 0.0;
  double y_m = 0.0;
};

struct VehicleSpec {
  std::string name;
  InertialParams own;            // its own mass, CoM_i w.r.t. P and I_z about CoM_i
  double com_height_m = 0.0;     // CoM_i height above the ground (simulator only)
  DriveGeometry drive;           // r and b
  double body_length_m = 0.0;    // chassis box, centred on P
  double body_width_m = 0.0;
  double body_height_m = 0.0;
  double deck_height_m = 0.0;    // load deck surface above the ground
  std::vector<PlanarPoint> casters;  // passive support points (body frame)

  // Throws InvalidInput naming `prefix`.<field> for any value out of range.
  void validate(const std::string& prefix = "vehicle") const;
  // Whether this vehicle can carry `loaded` (vehicle plus loads, as an estimate gives it): in the
  // physical ranges, and its CoM over the wheels and casters (staticSupportLoads). Throws
  // InvalidInput naming `field` otherwise.
  void validateLoaded(const InertialParams& loaded, const std::string& field) const;
};

}  // namespace edwa
