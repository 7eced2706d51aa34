#include "energy_dwa_local_planner/ros/plan_transform.hpp"

#include <cmath>

#include <tf2/exceptions.h>
#include <tf2/utils.h>

#include "energy_dwa_local_planner/ros/conversions.hpp"

namespace edwa::ros_conv {

bool planFromMsg(const std::vector<geometry_msgs::PoseStamped>& plan, std::vector<Pose2D>& poses, std::string& frame,
                 std::string& error) {
  poses.clear();
  frame.clear();
  if (plan.empty()) {
    error = "the plan is empty";
    return false;
  }
  frame = plan.front().header.frame_id;
  if (frame.empty()) {
    error = "plan pose 0 has an empty frame_id";
    return false;
  }
  poses.reserve(plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const geometry_msgs::PoseStamped& p = plan[i];
    if (p.header.frame_id != frame) {
      error = "plan pose " + std::to_string(i) + " is in frame '" + p.header.frame_id + "', pose 0 in '" + frame + "'";
      return false;
    }
    const auto& q = p.pose.orientation;
    if (!std::isfinite(p.pose.position.x) || !std::isfinite(p.pose.position.y) || !std::isfinite(q.x) ||
        !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
      error = "plan pose " + std::to_string(i) + " is not finite";
      return false;
    }
    poses.push_back(fromPose(p.pose));
  }
  return true;
}

bool lookupPlanar(const tf2_ros::Buffer& tf, const std::string& target, const std::string& source, double timeout_s,
                  Pose2D& out, std::string& error) {
  try {
    // Without a timeout tf2_ros does not wait (nor complain when no thread fills the buffer).
    const geometry_msgs::TransformStamped t =
        timeout_s > 0.0 ? tf.lookupTransform(target, source, ros::Time(0), ros::Duration(timeout_s))
                        : tf.lookupTransform(target, source, ros::Time(0));
    out = {t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
  } catch (const tf2::TransformException& err) {
    error = "no transform " + source + " -> " + target + ": " + err.what();
    return false;
  }
  if (!std::isfinite(out.x_m) || !std::isfinite(out.y_m) || !std::isfinite(out.yaw_rad)) {
    error = "the transform " + source + " -> " + target + " is not finite";
    return false;
  }
  return true;
}

void transformPoses(const Pose2D& t, const std::vector<Pose2D>& in, std::vector<Pose2D>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = compose(t, in[i]);
}

bool differs(const Pose2D& a, const Pose2D& b, double distance_m, double angle_rad) {
  return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) > distance_m || std::abs(wrapAngle(a.yaw_rad - b.yaw_rad)) > angle_rad;
}

}  // namespace edwa::ros_conv
