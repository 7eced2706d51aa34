#include "energy_dwa_local_planner/planning/footprint.hpp"

#include <algorithm>
#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

Footprint Footprint::fromVehicle(const VehicleSpec& vehicle, double padding_m, double max_overshoot_m) {
  requireNonNegative(padding_m, "footprint_padding");
  requirePositive(max_overshoot_m, "footprint max overshoot");
  const double length = vehicle.body_length_m + 2.0 * padding_m;
  const double width = vehicle.body_width_m + 2.0 * padding_m;
  // A circle covering a cell of a × b (half sizes) has radius √(a² + b²); it reaches beyond the
  // cell's sides by r − a and r − b. Rows across: 2 for an SGV-like aspect ratio.
  const int ny = width > 0.5 ? 2 : 1;
  const double b = 0.5 * width / ny;
  int nx = 1;
  for (; nx < 50; ++nx) {
    const double a = 0.5 * length / nx;
    const double r = std::hypot(a, b);
    if (std::max(r - a, r - b) <= max_overshoot_m || a < b) break;
  }
  const double a = 0.5 * length / nx;
  Footprint f;
  f.radius_m = static_cast<float>(std::hypot(a, b));
  f.overshoot_m = static_cast<float>(std::max(f.radius_m - a, f.radius_m - b));
  f.length_m = static_cast<float>(length);
  f.width_m = static_cast<float>(width);
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      f.circles.push_back({static_cast<float>(-0.5 * length + (2 * i + 1) * a), static_cast<float>(-0.5 * width + (2 * j + 1) * b)});
  return f;
}

}  // namespace edwa
