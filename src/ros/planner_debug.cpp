#include "energy_dwa_local_planner/ros/planner_debug.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <sensor_msgs/point_cloud2_iterator.h>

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

sensor_msgs::PointCloud2 trajectoryCloud(const Rollouts& r, const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame;
  cloud.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(5, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                sensor_msgs::PointField::FLOAT32, "theta", 1, sensor_msgs::PointField::FLOAT32, "cost", 1,
                                sensor_msgs::PointField::FLOAT32);
  int admissible = 0;
  for (int b = 0; b < r.batch; ++b) admissible += std::isfinite(r.cost[b]) ? 1 : 0;
  modifier.resize(static_cast<std::size_t>(admissible) * (r.steps + 1));
  sensor_msgs::PointCloud2Iterator<float> it(cloud, "x");
  for (int b = 0; b < r.batch; ++b) {
    if (!std::isfinite(r.cost[b])) continue;
    for (int k = 0; k <= r.steps; ++k, ++it) {
      it[0] = r.x(b, k), it[1] = r.y(b, k), it[2] = 0.0f, it[3] = r.yaw(b, k), it[4] = r.cost[b];
    }
  }
  return cloud;
}

sensor_msgs::PointCloud2 costGridCloud(const DwaPlanner& planner, const ObstacleField& field, const std::string& frame,
                                       const ros::Time& stamp) {
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame;
  cloud.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(7, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                sensor_msgs::PointField::FLOAT32, "path_cost", 1, sensor_msgs::PointField::FLOAT32,
                                "goal_cost", 1, sensor_msgs::PointField::FLOAT32, "occ_cost", 1,
                                sensor_msgs::PointField::FLOAT32, "total_cost", 1, sensor_msgs::PointField::FLOAT32);
  const PlannerParams& p = planner.params();
  const GridDistance &path = planner.pathGrid(), &goal = planner.goalGrid();
  const float radius = planner.footprint().radius_m;
  const double res = field.resolution();
  modifier.resize(static_cast<std::size_t>(field.width()) * field.height());
  sensor_msgs::PointCloud2Iterator<float> it(cloud, "x");
  std::size_t n = 0;
  for (int j = 0; j < field.height(); ++j)
    for (int i = 0; i < field.width(); ++i) {
      const float x = static_cast<float>(field.originX() + (i + 0.5) * res), y = static_cast<float>(field.originY() + (j + 0.5) * res);
      const float pc = path.cell(x, y), gc = goal.cell(x, y), clear = field.clearance(x, y) - radius;
      if (pc >= path.unreachable() || gc >= goal.unreachable() || clear < 0.0f) continue;
      const float occ = clear < p.inflation_radius ? static_cast<float>(252.0 * std::exp(-p.cost_scaling_factor * clear)) : 0.0f;
      it[0] = x, it[1] = y, it[2] = 0.0f, it[3] = pc, it[4] = gc, it[5] = occ;
      it[6] = static_cast<float>(p.path_distance_bias * pc + p.goal_distance_bias * gc + p.occdist_scale * occ);
      ++it, ++n;
    }
  modifier.resize(n);
  return cloud;
}

}  // namespace edwa::ros_conv
