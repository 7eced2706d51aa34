// BoxLoad: one rigid box on the load deck (a container of Table 5, a pallet, a free mass).
#pragma once

#include <string>

namespace edwa {

struct BoxLoad {
  double mass_kg = 0.0;
  double length_m = 0.0;  // along body x
  double width_m = 0.0;   // along body y
  double height_m = 0.0;  // along z
  double x_m = 0.0;       // box centre (= its CoM) w.r.t. P, body frame
  double y_m = 0.0;
  double z_m = 0.0;       // height of the box centre above the deck surface (h/2 when on the deck)

  // Yaw inertia about its own centre, uniform box: m (L² + W²) / 12.
  double inertiaZ() const { return mass_kg * (length_m * length_m + width_m * width_m) / 12.0; }

  // Finite values, mass and sizes > 0, not sunk into the deck. Errors name `prefix`.<field>.
  void validate(const std::string& prefix) const;
};

}  // namespace edwa
