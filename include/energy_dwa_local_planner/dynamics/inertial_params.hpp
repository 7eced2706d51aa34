// InertialParams: the four load-dependent parameters of eq. 6 (m, r_x, r_y, I_G).
#pragma once

#include <string>

namespace edwa {

struct InertialParams {
  double mass_kg = 0.0;           // m_g
  double com_x_m = 0.0;           // r_x: CoM ahead of P along body x
  double com_y_m = 0.0;           // r_y: CoM left of P along body y
  double inertia_com_kgm2 = 0.0;  // I_G: yaw inertia about the CoM

  // I_P = I_G + m (r_x² + r_y²): yaw inertia about P (eq. 6's lower-right mass-matrix entry).
  double inertiaAboutP() const { return inertia_com_kgm2 + mass_kg * (com_x_m * com_x_m + com_y_m * com_y_m); }

  // Throws InvalidInput naming `prefix`.<field>: mass and inertia in (0, physical_range's bound],
  // CoM within ±physical_range::kMaxSizeM.
  void validate(const std::string& prefix = "inertial") const;

  bool operator==(const InertialParams& o) const {
    return mass_kg == o.mass_kg && com_x_m == o.com_x_m && com_y_m == o.com_y_m && inertia_com_kgm2 == o.inertia_com_kgm2;
  }
  bool operator!=(const InertialParams& o) const { return !(*this == o); }
};

}  // namespace edwa
