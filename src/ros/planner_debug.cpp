#include "energy_dwa_local_planner/ros/planner_debug.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "energy_dwa_local_planner/ros/conversions.hpp"

namespace edwa::ros_conv {

nav_msgs::Path chosenTrajectory(const Rollouts& r, int chosen, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.stamp = stamp;
  path.header.frame_id = frame;
  if (chosen < 0 || chosen >= r.batch) return path;
  path.poses.reserve(r.steps + 1);
  for (int k = 0; k <= r.steps; ++k) {
    geometry_msgs::PoseStamped p;
    p.header = path.header;
    p.pose = toPose({r.x(chosen, k), r.y(chosen, k), r.yaw(chosen, k)});
    path.poses.push_back(p);
  }
  return path;
}

nav_msgs::Path toPath(const std::vector<Pose2D>& poses, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.stamp = stamp;
  path.header.frame_id = frame;
  path.poses.reserve(poses.size());
  for (const Pose2D& q : poses) {
    geometry_msgs::PoseStamped p;
    p.header = path.header;
    p.pose = toPose(q);
    path.poses.push_back(p);
  }
  return path;
}

visualization_msgs::MarkerArray candidateMarkers(const DwaPlanner& planner, const std::string& frame,
                                                 const ros::Time& stamp) {
  const Rollouts& r = planner.rollouts();
  visualization_msgs::MarkerArray array;
  const Critic* energy = planner.critic("energy");
  for (int which = 0; which < 2; ++which) {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = which == 0 ? "cost" : "energy";
    m.type = visualization_msgs::Marker::LINE_LIST;
    m.scale.x = 0.01;
    m.pose.orientation.w = 1.0;
    const Eigen::ArrayXf* values = which == 0 ? &r.cost : (energy ? &energy->lastTerm() : nullptr);
    if (!values || values->size() != r.batch) continue;
    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
    for (int b = 0; b < r.batch; ++b)
      if (std::isfinite(r.cost[b])) lo = std::min(lo, (*values)[b]), hi = std::max(hi, (*values)[b]);
    for (int b = 0; b < r.batch; b += 4) {
      std_msgs::ColorRGBA c;
      c.a = 0.8f;
      if (!std::isfinite(r.cost[b])) {
        c.r = c.g = c.b = 0.5f;
      } else {
        const float t = hi > lo ? ((*values)[b] - lo) / (hi - lo) : 0.0f;
        c.r = t, c.g = 1.0f - t, c.b = 0.0f;
      }
      for (int k = 0; k < r.steps; ++k) {
        geometry_msgs::Point a, e;
        a.x = r.x(b, k), a.y = r.y(b, k), e.x = r.x(b, k + 1), e.y = r.y(b, k + 1);
        m.points.push_back(a), m.points.push_back(e);
        m.colors.push_back(c), m.colors.push_back(c);
      }
    }
    array.markers.push_back(m);
  }
  return array;
}

}  // namespace edwa::ros_conv
