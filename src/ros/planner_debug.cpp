#include "energy_dwa_local_planner/ros/planner_debug.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include <sensor_msgs/point_cloud2_iterator.h>

#include "energy_dwa_local_planner/planning/energy_critic.hpp"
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

std_msgs::ColorRGBA candidateColour(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  std_msgs::ColorRGBA c;
  c.r = std::min(1.0f, 2.0f * t);           // green → yellow over the first half,
  c.g = std::min(1.0f, 2.0f * (1.0f - t));  // yellow → red over the second
  c.b = 0.0f;
  c.a = 0.9f;
  return c;
}

namespace {

constexpr int kEveryNth = 4;              // candidates drawn: enough to see the fan, not a blur
constexpr int kStepStride = 2;            // rollout steps per drawn segment: smooth, half the points
constexpr double kLineWidthM = 0.03;
constexpr double kLegendHeightM = 0.13;   // text height
constexpr double kLegendBehindM = 2.1;    // legend centre behind base_link, along the heading: the
                                          // way the SGV came is free, and no candidate reverses

}  // namespace

visualization_msgs::MarkerArray candidateMarkers(const DwaPlanner& planner, const std::string& frame,
                                                 const ros::Time& stamp) {
  const Rollouts& r = planner.rollouts();
  const Eigen::ArrayXf& cost = planner.costs();
  visualization_msgs::MarkerArray array;
  if (r.batch == 0 || cost.size() != r.batch) return array;
  const auto* energy = dynamic_cast<const EnergyCritic*>(planner.critic("energy"));
  const EnergyNormalization norm = planner.params().energy_normalization;
  int rejected = 0;
  for (int b = 0; b < r.batch; ++b) rejected += std::isfinite(cost[b]) ? 0 : 1;
  const std::string by = rejectionText(planner.lastResult());
  for (int which = 0; which < 2; ++which) {
    const Eigen::ArrayXf* values = which == 0 ? &cost : (energy ? &energy->lastNormalizedTerm() : nullptr);
    if (!values || values->size() != r.batch) continue;
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = which == 0 ? "cost" : "energy";
    m.id = 0;
    m.type = visualization_msgs::Marker::LINE_LIST;
    m.scale.x = kLineWidthM;
    m.pose.orientation.w = 1.0;
    // Coloured by rank among the cycle's admissible candidates: one dear outlier would otherwise
    // paint all the rest green. The legend gives the values at green, yellow and red.
    std::vector<float> sorted;
    sorted.reserve(r.batch);
    for (int b = 0; b < r.batch; ++b)
      if (std::isfinite(cost[b])) sorted.push_back((*values)[b]);
    std::sort(sorted.begin(), sorted.end());
    const auto rank = [&](float v) {
      const auto at = std::lower_bound(sorted.begin(), sorted.end(), v) - sorted.begin();
      return sorted.size() > 1 ? static_cast<float>(at) / static_cast<float>(sorted.size() - 1) : 0.0f;
    };
    const int shown = (r.batch + kEveryNth - 1) / kEveryNth;
    const int segments = (r.steps + kStepStride - 1) / kStepStride;
    m.points.reserve(2 * shown * segments);
    m.colors.reserve(2 * shown * segments);
    // Rejected candidates first, so the admissible ones are drawn over them.
    for (const bool admissible : {false, true})
      for (int b = 0; b < r.batch; b += kEveryNth) {
        if (std::isfinite(cost[b]) != admissible) continue;
        std_msgs::ColorRGBA c;
        if (!admissible) {
          c.r = c.g = c.b = kRejectedGrey;
          c.a = 0.3f;
        } else {
          c = candidateColour(rank((*values)[b]));
        }
        for (int k = 0; k < r.steps; k += kStepStride) {
          const int k1 = std::min(k + kStepStride, r.steps);
          geometry_msgs::Point a, e;
          a.x = r.x(b, k), a.y = r.y(b, k), e.x = r.x(b, k1), e.y = r.y(b, k1);
          m.points.push_back(a), m.points.push_back(e);
          m.colors.push_back(c), m.colors.push_back(c);
        }
      }
    array.markers.push_back(m);

    // The legend: what green and red stand for in this cycle (the scale is the cycle's own range).
    visualization_msgs::Marker text;
    text.header = m.header;
    text.ns = m.ns;
    text.id = 1;
    text.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    text.scale.z = kLegendHeightM;
    text.color.a = 1.0f;  // black: readable on the map's light free space
    text.pose.orientation.w = 1.0;
    text.pose.position.x = r.x(0, 0) - kLegendBehindM * std::cos(r.yaw(0, 0));
    text.pose.position.y = r.y(0, 0) - kLegendBehindM * std::sin(r.yaw(0, 0)) - (which == 0 ? 0.65 : 0.0);
    // "energy, to_goal (J)": the energy critic's term as the cost uses it (energy_normalization).
    char what[64];
    if (which == 0)
      std::snprintf(what, sizeof what, "total cost");
    else
      std::snprintf(what, sizeof what, "energy, %s (%s)", toString(norm),
                    norm == EnergyNormalization::kPerMetre ? "J/m" : "J");
    char line[200];
    if (!sorted.empty())
      std::snprintf(line, sizeof line, "%s\n%.1f (green) %.1f (yellow) %.1f (red)\nrejected: %d of %d (grey)", what,
                    sorted.front(), sorted[(sorted.size() - 1) / 2], sorted.back(), rejected, r.batch);
    else
      std::snprintf(line, sizeof line, "%s\nall %d candidates rejected (grey)", what, r.batch);
    text.text = line;
    if (rejected > 0 && !by.empty()) text.text += "\n" + by;
    array.markers.push_back(text);
  }
  return array;
}

geometry_msgs::PolygonStamped footprintPolygon(const Footprint& footprint, const Pose2D& robot, const std::string& frame,
                                               const ros::Time& stamp) {
  geometry_msgs::PolygonStamped poly;
  poly.header.frame_id = frame;
  poly.header.stamp = stamp;
  const double a = 0.5 * footprint.length_m, b = 0.5 * footprint.width_m;
  const double c = std::cos(robot.yaw_rad), s = std::sin(robot.yaw_rad);
  for (const auto& [x, y] : {std::pair{a, b}, std::pair{a, -b}, std::pair{-a, -b}, std::pair{-a, b}}) {
    geometry_msgs::Point32 p;
    p.x = static_cast<float>(robot.x_m + c * x - s * y);
    p.y = static_cast<float>(robot.y_m + s * x + c * y);
    poly.polygon.points.push_back(p);
  }
  return poly;
}

std::string rejectionText(const PlanningResult& result) {
  std::string text;
  for (int i = 0; i < result.n_critics; ++i)
    if (result.rejected_by[i] > 0)
      text += (text.empty() ? "by " : ", ") + std::string(result.critics[i]) + " " + std::to_string(result.rejected_by[i]);
  return text;
}

sensor_msgs::PointCloud2 trajectoryCloud(const DwaPlanner& planner, const std::string& frame, const ros::Time& stamp) {
  const Rollouts& r = planner.rollouts();
  const Eigen::ArrayXf& cost = planner.costs();
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = frame;
  cloud.header.stamp = stamp;
  sensor_msgs::PointCloud2Modifier modifier(cloud);
  modifier.setPointCloud2Fields(5, "x", 1, sensor_msgs::PointField::FLOAT32, "y", 1, sensor_msgs::PointField::FLOAT32, "z", 1,
                                sensor_msgs::PointField::FLOAT32, "theta", 1, sensor_msgs::PointField::FLOAT32, "cost", 1,
                                sensor_msgs::PointField::FLOAT32);
  int admissible = 0;
  for (int b = 0; b < r.batch && cost.size() == r.batch; ++b) admissible += std::isfinite(cost[b]) ? 1 : 0;
  modifier.resize(static_cast<std::size_t>(admissible) * (r.steps + 1));
  sensor_msgs::PointCloud2Iterator<float> it(cloud, "x");
  for (int b = 0; b < r.batch && admissible > 0; ++b) {
    if (!std::isfinite(cost[b])) continue;
    for (int k = 0; k <= r.steps; ++k, ++it) {
      it[0] = r.x(b, k), it[1] = r.y(b, k), it[2] = 0.0f, it[3] = r.yaw(b, k), it[4] = cost[b];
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
