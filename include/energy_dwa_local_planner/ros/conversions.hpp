// Conversions between core types and ROS messages: the only place the two meet.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>

#include "energy_dwa_local_planner/BoxLoad.h"
#include "energy_dwa_local_planner/EnergyBreakdown.h"
#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/dynamics/box_load.hpp"
#include "energy_dwa_local_planner/energy/energy_breakdown.hpp"
#include "energy_dwa_local_planner/sgv_config.hpp"

namespace edwa::ros_conv {

// A message box → a core box; `preset` fills mass and size where the message leaves them 0.
// Throws InvalidInput naming "loads[i].<field>".
BoxLoad fromMsg(const energy_dwa_local_planner::BoxLoad& msg, const SgvConfig& sgv, std::size_t index);
std::vector<BoxLoad> fromMsg(const std::vector<energy_dwa_local_planner::BoxLoad>& msgs, const SgvConfig& sgv);
energy_dwa_local_planner::BoxLoad toMsg(const BoxLoad& load);

// The energy breakdown, field for field (per-motor buckets as *_right_j / *_left_j).
energy_dwa_local_planner::EnergyBreakdown toMsg(const EnergyBreakdown& b);
EnergyBreakdown fromMsg(const energy_dwa_local_planner::EnergyBreakdown& msg);

geometry_msgs::Pose toPose(const Pose2D& p);
geometry_msgs::Transform toTransform(const Pose2D& p);
Pose2D fromPose(const geometry_msgs::Pose& p);  // yaw of the quaternion

// a ∘ b and a⁻¹ for planar poses (frames chain like T_ab · T_bc = T_ac).
Pose2D compose(const Pose2D& a, const Pose2D& b);
Pose2D inverse(const Pose2D& a);

}  // namespace edwa::ros_conv
