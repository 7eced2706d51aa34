// A global plan (nav_core hands one as geometry_msgs::PoseStamped, all in one frame, usually
// `map`) in the planner's frame (the local costmap's global frame, often `odom`). Planar: x, y
// and yaw, as REP-105 navigation is. Every failure returns false with a reason; nothing throws.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <tf2_ros/buffer.h>

#include "energy_dwa_local_planner/common/pose2d.hpp"

namespace edwa::ros_conv {

// The plan's poses in its own frame. False when it is empty, a pose has no frame_id or another
// frame than the first, or a pose is not finite.
bool planFromMsg(const std::vector<geometry_msgs::PoseStamped>& plan, std::vector<Pose2D>& poses, std::string& frame,
                 std::string& error);

// The latest planar transform that maps poses in `source` into `target` (waits up to timeout_s).
// False with the tf error when there is none.
bool lookupPlanar(const tf2_ros::Buffer& tf, const std::string& target, const std::string& source, double timeout_s,
                  Pose2D& source_to_target, std::string& error);

// out[i] = source_to_target ∘ in[i]; `out` is resized.
void transformPoses(const Pose2D& source_to_target, const std::vector<Pose2D>& in, std::vector<Pose2D>& out);

// True when the transforms differ by more than `distance_m` or `angle_rad`.
bool differs(const Pose2D& a, const Pose2D& b, double distance_m, double angle_rad);

}  // namespace edwa::ros_conv
