// What the planner shows in RViz, for both hosts (the nav_core plugin and planner_node): the
// chosen trajectory as nav_msgs/Path, the candidates as a MarkerArray coloured by total cost
// (namespace "cost") and by predicted energy (namespace "energy"), each with a legend giving the
// range its colours span, the footprint the planner checks collisions with, and
// dwa_local_planner's two point clouds (publish_traj_pc, publish_cost_grid_pc). Messages only;
// the callers decide when to publish. rviz/*.rviz shows them (README, "Seeing it in RViz").
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/PolygonStamped.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "energy_dwa_local_planner/common/pose2d.hpp"
#include "energy_dwa_local_planner/planning/dwa_planner.hpp"

namespace edwa::ros_conv {

// The poses of rollout `chosen` (steps + 1 of them); empty when chosen < 0.
nav_msgs::Path chosenTrajectory(const Rollouts& rollouts, int chosen, const std::string& frame, const ros::Time& stamp);
// Planar poses as a path (e.g. the planner's local plan).
nav_msgs::Path toPath(const std::vector<Pose2D>& poses, const std::string& frame, const ros::Time& stamp);

// The colour of t in [0, 1] on the candidates' scale: green (0, the cheapest of the cycle) through
// yellow to red (1, the dearest). Rejected candidates are kRejectedGrey.
std_msgs::ColorRGBA candidateColour(float t);
constexpr float kRejectedGrey = 0.55f;

// For each namespace ("cost": the total cost of eq. 9; "energy": the energy critic's term as the
// cost adds it, per energy_normalization — with to_goal the rollout's predicted electrical energy
// plus the estimated energy from its end to the goal, minus that estimate from the start, J), id 0
// is every 4th candidate as line segments (one per two rollout steps) coloured by its rank among
// the cycle's admissible candidates (candidateColour(rank / (n - 1)): the cheapest green, the
// median yellow, the dearest red), rejected ones grey underneath; id 1 is a text legend behind the
// SGV with the values at green, yellow and red, the number rejected and, in the cycles that scored
// candidates, which critics rejected them (rejectionText of planner.lastResult()). All in `frame`.
visualization_msgs::MarkerArray candidateMarkers(const DwaPlanner& planner, const std::string& frame,
                                                 const ros::Time& stamp);
// Which critics rejected how many candidates in `result`, in scoring order, those that rejected
// none left out: "by oscillation 3, obstacle 412"; "" when none did.
std::string rejectionText(const PlanningResult& result);
// dwa_local_planner's trajectory_cloud (publish_traj_pc): every pose of every admissible
// candidate, fields x, y, z (0), theta, cost (the candidate's total cost, planner.costs()).
sensor_msgs::PointCloud2 trajectoryCloud(const DwaPlanner& planner, const std::string& frame, const ros::Time& stamp);
// dwa_local_planner's cost_cloud (publish_cost_grid_pc): every cell of the planner's window that
// a rollout could end on, fields x, y, z (0), path_cost and goal_cost (m through free space to
// the local plan and to the local goal), occ_cost (the obstacle critic's 0-252 cost of a footprint
// circle centred there) and total_cost (path_distance_bias·path + goal_distance_bias·goal +
// occdist_scale·occ). Cells that are unreachable or where a circle would hit an obstacle are left out.
sensor_msgs::PointCloud2 costGridCloud(const DwaPlanner& planner, const ObstacleField& field, const std::string& frame,
                                       const ros::Time& stamp);

// The planner's footprint (the SGV's body plus footprint_padding, centred on base_link) at
// `robot`, the pose it planned from, as a rectangle in `frame` (the planner's, like the
// candidates, so RViz draws both from the same pose).
geometry_msgs::PolygonStamped footprintPolygon(const Footprint& footprint, const Pose2D& robot, const std::string& frame,
                                               const ros::Time& stamp);

}  // namespace edwa::ros_conv
