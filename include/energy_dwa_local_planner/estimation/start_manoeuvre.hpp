// The standard start manoeuvre (issue 5, item 5): what the SGV drives at the start of a mission so
// the load estimator sees enough excitation — 0.6 m/s (the velocity reference ramps at 1 m/s²),
// then from 1 s a gentle S-turn of ±0.35 rad/s with a 2.5 s period. `t_s` is the time since the
// first moving sample. estimator_bench measures the estimators on it and make_window_dataset
// records it to train the windowed model 1 (mlp_window), which is only valid for this motion.
#pragma once

#include <cmath>

#include "energy_dwa_local_planner/dynamics/body_motion.hpp"

namespace edwa {

inline BodyVelocity startManoeuvre(double t_s) {
  return {0.6, t_s < 1.0 ? 0.0 : 0.35 * std::sin(2.0 * M_PI * (t_s - 1.0) / 2.5)};
}

}  // namespace edwa
