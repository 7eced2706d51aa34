// Pose2D: a planar pose (x, y, yaw) in some frame, SI units.
#pragma once

#include <cmath>

namespace edwa {

struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// Angle wrapped to (−π, π].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace edwa
