// PurePursuit: a plain route follower for simulator checks and benchmarks (steady speed along a
// scenario section's waypoints). Not the planner: it sees no obstacles.
#pragma once

#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/body_motion.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {

class PurePursuit {
 public:
  // Follows `from` → waypoints at `speed_mps`, slowing with `decel_mps2` to stop at the last one.
  PurePursuit(const Pose2D& from, const std::vector<PlanarWaypoint>& waypoints, double speed_mps,
              double lookahead_m = 1.0, double decel_mps2 = 0.5);
  BodyVelocity command(const Pose2D& pose);
  bool done(const Pose2D& pose, double tolerance_m = 0.1) const;
  double lengthM() const { return length_m_; }

 private:
  std::vector<PlanarWaypoint> path_;
  std::vector<double> along_;  // arc length at each vertex
  double speed_, lookahead_, decel_, length_m_;
  std::size_t segment_ = 0;
};

}  // namespace edwa
