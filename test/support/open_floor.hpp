// An open floor of w × h metres (0.05 m cells) with optional box obstacles, as the planner's
// obstacle field: shared by the planner tests.
#pragma once

#include <cmath>
#include <cstdint>

#include "energy_dwa_local_planner/planning/obstacle_field.hpp"

namespace edwa::test {

struct OpenFloor {
  ObstacleField f;
  OpenFloor(double w, double h) {
    f.resize(static_cast<int>(std::lround(w / 0.05)), static_cast<int>(std::lround(h / 0.05)), 0.05);
    f.setOrigin(0, 0);
    f.recompute();
  }
  // Marks the box [x0, x1) × [y0, y1) (m) lethal.
  void box(double x0, double y0, double x1, double y1) {
    for (long j = std::lround(y0 / 0.05); j < std::lround(y1 / 0.05); ++j)
      for (long i = std::lround(x0 / 0.05); i < std::lround(x1 / 0.05); ++i) f.lethal().at<std::uint8_t>(j, i) = 255;
    f.recompute();
  }
};

}  // namespace edwa::test
