#include "energy_dwa_local_planner/ros/conversions.hpp"

#include <cmath>

#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa::ros_conv {

BoxLoad fromMsg(const energy_dwa_local_planner::BoxLoad& msg, const SgvConfig& sgv, std::size_t index) {
  const std::string field = "loads[" + std::to_string(index) + "]";
  BoxLoad box = sgv.resolveLoad(LoadRequest::fromMessageFields(msg.preset, msg.mass_kg, msg.length_m, msg.width_m,
                                                               msg.height_m, msg.x_m, msg.y_m, msg.z_m),
                                field);
  box.validate(field);
  return box;
}

std::vector<BoxLoad> fromMsg(const std::vector<energy_dwa_local_planner::BoxLoad>& msgs, const SgvConfig& sgv) {
  std::vector<BoxLoad> out;
  for (std::size_t i = 0; i < msgs.size(); ++i) out.push_back(fromMsg(msgs[i], sgv, i));
  return out;
}

energy_dwa_local_planner::BoxLoad toMsg(const BoxLoad& load) {
  energy_dwa_local_planner::BoxLoad m;
  m.mass_kg = load.mass_kg;
  m.length_m = load.length_m;
  m.width_m = load.width_m;
  m.height_m = load.height_m;
  m.x_m = load.x_m;
  m.y_m = load.y_m;
  m.z_m = load.z_m;
  return m;
}

energy_dwa_local_planner::EnergyBreakdown toMsg(const EnergyBreakdown& b) {
  energy_dwa_local_planner::EnergyBreakdown m;
  m.itemised = b.itemised;
  m.total_j = b.total_j;
  m.idle_j = b.idle_j.sum();
  m.copper_j = b.copper_j.sum();
  m.drivetrain_j = b.drivetrain_j.sum();
  m.wheel_rolling_j = b.wheel_rolling_j.sum();
  m.caster_rolling_j = b.caster_rolling_j;
  m.braking_j = b.braking_j.sum();
  m.kinetic_j = b.kinetic_j;
  m.residual_j = b.residual_j;
  m.turning_j = b.turning_j;
  m.shaft_work_j = b.shaft_work_j.sum();
  m.electrical_right_j = b.electrical_j.right, m.electrical_left_j = b.electrical_j.left;
  m.idle_right_j = b.idle_j.right, m.idle_left_j = b.idle_j.left;
  m.copper_right_j = b.copper_j.right, m.copper_left_j = b.copper_j.left;
  m.drivetrain_right_j = b.drivetrain_j.right, m.drivetrain_left_j = b.drivetrain_j.left;
  m.wheel_rolling_right_j = b.wheel_rolling_j.right, m.wheel_rolling_left_j = b.wheel_rolling_j.left;
  m.braking_right_j = b.braking_j.right, m.braking_left_j = b.braking_j.left;
  m.shaft_work_right_j = b.shaft_work_j.right, m.shaft_work_left_j = b.shaft_work_j.left;
  return m;
}

EnergyBreakdown fromMsg(const energy_dwa_local_planner::EnergyBreakdown& m) {
  EnergyBreakdown b;
  b.itemised = m.itemised;
  b.total_j = m.total_j;
  b.electrical_j = {m.electrical_right_j, m.electrical_left_j};
  b.idle_j = {m.idle_right_j, m.idle_left_j};
  b.copper_j = {m.copper_right_j, m.copper_left_j};
  b.drivetrain_j = {m.drivetrain_right_j, m.drivetrain_left_j};
  b.wheel_rolling_j = {m.wheel_rolling_right_j, m.wheel_rolling_left_j};
  b.braking_j = {m.braking_right_j, m.braking_left_j};
  b.shaft_work_j = {m.shaft_work_right_j, m.shaft_work_left_j};
  b.caster_rolling_j = m.caster_rolling_j;
  b.kinetic_j = m.kinetic_j;
  b.residual_j = m.residual_j;
  b.turning_j = m.turning_j;
  return b;
}

geometry_msgs::Pose toPose(const Pose2D& p) {
  geometry_msgs::Pose out;
  out.position.x = p.x_m;
  out.position.y = p.y_m;
  out.orientation.z = std::sin(0.5 * p.yaw_rad);
  out.orientation.w = std::cos(0.5 * p.yaw_rad);
  return out;
}

geometry_msgs::Transform toTransform(const Pose2D& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x_m;
  t.translation.y = p.y_m;
  t.rotation.z = std::sin(0.5 * p.yaw_rad);
  t.rotation.w = std::cos(0.5 * p.yaw_rad);
  return t;
}

Pose2D fromPose(const geometry_msgs::Pose& p) {
  const auto& q = p.orientation;
  return {p.position.x, p.position.y, std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))};
}

Pose2D compose(const Pose2D& a, const Pose2D& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, wrapAngle(a.yaw_rad + b.yaw_rad)};
}

Pose2D inverse(const Pose2D& a) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {-c * a.x_m - s * a.y_m, s * a.x_m - c * a.y_m, wrapAngle(-a.yaw_rad)};
}

}  // namespace edwa::ros_conv
