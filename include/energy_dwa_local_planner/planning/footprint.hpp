// Footprint: the SGV's rectangular body (length × width, centred on P) covered by circles, so a
// pose is checked with a few look-ups of the obstacle field's distances instead of rasterising
// the rectangle. Two rows of circles keep the cover within ~9 cm of the rectangle.
#pragma once

#include <vector>

#include "energy_dwa_local_planner/dynamics/vehicle_spec.hpp"

namespace edwa {

struct FootprintCircle {
  float x_m;  // centre in base_link
  float y_m;
};

struct Footprint {
  std::vector<FootprintCircle> circles;
  float radius_m = 0.0f;       // every circle's radius (padding included)
  float overshoot_m = 0.0f;    // how far the cover reaches beyond the padded rectangle, at most
  float length_m = 0.0f, width_m = 0.0f;

  // Circles on a nx × ny grid over the rectangle, nx chosen so the overshoot stays ≤ max_overshoot.
  static Footprint fromVehicle(const VehicleSpec& vehicle, double padding_m, double max_overshoot_m = 0.09);
};

}  // namespace edwa
