#include "energy_dwa_local_planner/sim/pure_pursuit.hpp"

#include <algorithm>
#include <cmath>

namespace edwa {

PurePursuit::PurePursuit(const Pose2D& from, const std::vector<PlanarWaypoint>& waypoints, double speed_mps,
                         double lookahead_m, double decel_mps2)
    : speed_(speed_mps), lookahead_(lookahead_m), decel_(decel_mps2) {
  path_.push_back({from.x_m, from.y_m});
  path_.insert(path_.end(), waypoints.begin(), waypoints.end());
  along_.push_back(0.0);
  for (std::size_t i = 1; i < path_.size(); ++i)
    along_.push_back(along_.back() + std::hypot(path_[i].x_m - path_[i - 1].x_m, path_[i].y_m - path_[i - 1].y_m));
  length_m_ = along_.back();
}

BodyVelocity PurePursuit::command(const Pose2D& pose) {
  // Progress: the closest point on the current or next segments.
  double best = 1e18, s_here = 0.0;
  for (std::size_t i = segment_; i + 1 < path_.size() && i < segment_ + 3; ++i) {
    const double ax = path_[i].x_m, ay = path_[i].y_m;
    const double dx = path_[i + 1].x_m - ax, dy = path_[i + 1].y_m - ay;
    const double len2 = std::max(dx * dx + dy * dy, 1e-12);
    const double t = std::clamp(((pose.x_m - ax) * dx + (pose.y_m - ay) * dy) / len2, 0.0, 1.0);
    const double d = std::hypot(ax + t * dx - pose.x_m, ay + t * dy - pose.y_m);
    if (d < best) {
      best = d;
      segment_ = i;
      s_here = along_[i] + t * std::sqrt(len2);
    }
  }
  // Look-ahead point along the path.
  const double s_target = std::min(s_here + lookahead_, length_m_);
  std::size_t k = segment_;
  while (k + 1 < path_.size() - 1 && along_[k + 1] < s_target) ++k;
  const double seg = std::max(along_[k + 1] - along_[k], 1e-12);
  const double t = std::clamp((s_target - along_[k]) / seg, 0.0, 1.0);
  const double tx = path_[k].x_m + t * (path_[k + 1].x_m - path_[k].x_m);
  const double ty = path_[k].y_m + t * (path_[k + 1].y_m - path_[k].y_m);
  const double alpha = wrapAngle(std::atan2(ty - pose.y_m, tx - pose.x_m) - pose.yaw_rad);
  const double remaining = std::hypot(path_.back().x_m - pose.x_m, path_.back().y_m - pose.y_m);
  const double v = std::min(speed_, std::sqrt(2.0 * decel_ * std::max(remaining - 0.02, 0.0)));
  const double dist = std::max(std::hypot(tx - pose.x_m, ty - pose.y_m), 0.2);
  return {v * std::max(std::cos(alpha), 0.0), 2.0 * std::max(v, 0.1) * std::sin(alpha) / dist};
}

bool PurePursuit::done(const Pose2D& pose, double tolerance_m) const {
  return std::hypot(path_.back().x_m - pose.x_m, path_.back().y_m - pose.y_m) < tolerance_m;
}

}  // namespace edwa
