#include "energy_dwa_local_planner/planning/obstacle_field.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <limits>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {

void ObstacleField::resize(int width, int height, double resolution_m) {
  if (width < 1 || height < 1) throw InvalidInput("obstacle field size", std::to_string(width) + " × " + std::to_string(height), ">= 1 × 1 cells");
  requirePositive(resolution_m, "obstacle field resolution");
  resolution_ = resolution_m;
  inv_res_ = static_cast<float>(1.0 / resolution_m);
  lethal_.create(height, width, CV_8U);
  lethal_.setTo(0);
  distance_.create(height, width, CV_32F);
  distance_data_ = distance_.ptr<float>(0);
  stride_ = distance_.step1();
  width_f_ = static_cast<float>(width), height_f_ = static_cast<float>(height);
  column_sq_.assign(static_cast<std::size_t>(width) * height, 0.0f);
  run_.assign(static_cast<std::size_t>(width), 0.0f);
  apex_.assign(static_cast<std::size_t>(width), 0);
  boundary_.assign(static_cast<std::size_t>(width) + 1, 0.0);
  recompute();
}

void ObstacleField::recompute() {
  const int w = lethal_.cols, h = lethal_.rows;
  const float far = std::numeric_limits<float>::infinity();
  const double dfar = std::numeric_limits<double>::infinity();
  // 1. Up and down the columns, a row at a time: the squared distance (cells²) to the column's
  // nearest lethal cell (infinite where the column has none).
  float* run = run_.data();  // cells since the last lethal one, per column
  std::fill(run, run + w, far);
  for (int j = 0; j < h; ++j) {
    const std::uint8_t* lethal = lethal_.ptr<std::uint8_t>(j);
    float* d = &column_sq_[static_cast<std::size_t>(j) * w];
    for (int i = 0; i < w; ++i) d[i] = run[i] = lethal[i] ? 0.0f : run[i] + 1.0f;
  }
  std::fill(run, run + w, far);
  for (int j = h - 1; j >= 0; --j) {
    float* d = &column_sq_[static_cast<std::size_t>(j) * w];
    for (int i = 0; i < w; ++i) {
      run[i] = d[i] == 0.0f ? 0.0f : run[i] + 1.0f;
      const float c = std::min(d[i], run[i]);
      d[i] = c * c;
    }
  }
  // 2. Along each row: the lower envelope of the parabolas (x − i)² + column_sq[i] of the
  // columns that have a lethal cell, sampled at every cell (squared distances are integers, exact
  // in float; the boundaries between parabolas in double).
  const float res = static_cast<float>(resolution_);
  for (int j = 0; j < h; ++j) {
    const float* f = &column_sq_[static_cast<std::size_t>(j) * w];
    float* out = distance_.ptr<float>(j);
    int k = -1;  // the envelope's last parabola
    for (int q = 0; q < w; ++q) {
      if (f[q] == far) continue;
      const double fq = f[q] + static_cast<double>(q) * q;
      double s = -dfar;
      while (k >= 0) {
        const int v = apex_[static_cast<std::size_t>(k)];
        s = (fq - (f[v] + static_cast<double>(v) * v)) / (2.0 * (q - v));
        if (s > boundary_[static_cast<std::size_t>(k)]) break;
        --k;
      }
      ++k;
      apex_[static_cast<std::size_t>(k)] = q;
      boundary_[static_cast<std::size_t>(k)] = k == 0 ? -dfar : s;
    }
    if (k < 0) {  // no lethal cell in the whole window
      std::fill(out, out + w, kNoObstacleM);
      continue;
    }
    boundary_[static_cast<std::size_t>(k) + 1] = dfar;
    for (int q = 0, e = 0; q < w; ++q) {
      while (boundary_[static_cast<std::size_t>(e) + 1] < q) ++e;
      const int v = apex_[static_cast<std::size_t>(e)];
      out[q] = std::sqrt(static_cast<float>(q - v) * (q - v) + f[v]) * res;
    }
  }
}

}  // namespace edwa
