// DriveGeometry: wheel radius r and half track b (wheel to P), the two lengths of eqs 6 and 14.
#pragma once

#include <string>

namespace edwa {

struct DriveGeometry {
  double wheel_radius_m = 0.10;  // r (Table 4)
  double half_track_m = 0.38;    // b, each wheel's distance to P (Table 4)

  // Throws InvalidInput naming `prefix`.<field> unless both lengths are finite and > 0.
  void validate(const std::string& prefix = "drive") const;
};

}  // namespace edwa
