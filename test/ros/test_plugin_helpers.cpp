// The nav_core plugin's ROS-side helpers, tested without a ROS master and without nav_core or
// costmap_2d: the plan into the costmap's frame, odometry, the load input, the costmap cell copy
// and the RViz messages. (The plugin class itself needs nav_core and costmap_2d to build.)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tf2_ros/buffer.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/planning/torque_predictor_factory.hpp"
#include "energy_dwa_local_planner/ros/conversions.hpp"
#include "energy_dwa_local_planner/ros/cost_grid.hpp"
#include "energy_dwa_local_planner/ros/load_estimate_input.hpp"
#include "energy_dwa_local_planner/ros/odometry_velocity.hpp"
#include "energy_dwa_local_planner/ros/plan_transform.hpp"
#include "energy_dwa_local_planner/ros/planner_debug.hpp"
#include "energy_dwa_local_planner/ros/planner_host.hpp"

namespace edwa::ros_conv {
namespace {

geometry_msgs::PoseStamped stamped(const std::string& frame, double x, double y, double yaw) {
  geometry_msgs::PoseStamped p;
  p.header.frame_id = frame;
  p.pose = toPose({x, y, yaw});
  return p;
}

TEST(PlanFromMsg, ConvertsPosesAndNamesTheirFrame) {
  std::vector<Pose2D> poses;
  std::string frame, error;
  ASSERT_TRUE(planFromMsg({stamped("map", 1, 2, 0.5), stamped("map", 3, 4, -1.0)}, poses, frame, error)) << error;
  EXPECT_EQ(frame, "map");
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_NEAR(poses[1].x_m, 3.0, 1e-12);
  EXPECT_NEAR(poses[1].yaw_rad, -1.0, 1e-12);
}

TEST(PlanFromMsg, RejectsEmptyMixedFramesAndNonFinitePosesWithAReason) {
  std::vector<Pose2D> poses;
  std::string frame, error;
  EXPECT_FALSE(planFromMsg({}, poses, frame, error));
  EXPECT_EQ(error, "the plan is empty");
  EXPECT_FALSE(planFromMsg({stamped("", 0, 0, 0)}, poses, frame, error));
  EXPECT_NE(error.find("empty frame_id"), std::string::npos) << error;
  EXPECT_FALSE(planFromMsg({stamped("map", 0, 0, 0), stamped("odom", 1, 0, 0)}, poses, frame, error));
  EXPECT_NE(error.find("plan pose 1 is in frame 'odom'"), std::string::npos) << error;
  auto bad = stamped("map", 0, 0, 0);
  bad.pose.position.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(planFromMsg({stamped("map", 0, 0, 0), bad}, poses, frame, error));
  EXPECT_EQ(error, "plan pose 1 is not finite");
}

tf2_ros::Buffer& mapToOdom(tf2_ros::Buffer& tf, double x, double y, double yaw) {
  // odom → map: the odom frame's origin sits at (x, y, yaw) in map.
  geometry_msgs::TransformStamped t;
  t.header.frame_id = "map";
  t.child_frame_id = "odom";
  t.transform = toTransform({x, y, yaw});
  tf.setTransform(t, "test", true);
  return tf;
}

TEST(LookupPlanar, PutsAPlanInMapIntoOdom) {
  ros::Time::init();
  tf2_ros::Buffer tf;
  mapToOdom(tf, 2.0, 1.0, M_PI / 2);
  Pose2D map_to_odom;
  std::string error;
  ASSERT_TRUE(lookupPlanar(tf, "odom", "map", 0.0, map_to_odom, error)) << error;
  std::vector<Pose2D> in{{2.0, 2.0, M_PI / 2}}, out;
  transformPoses(map_to_odom, in, out);
  ASSERT_EQ(out.size(), 1u);
  // (2, 2) in map is 1 m along map's y from odom's origin, which is odom's x (odom is turned +90°).
  EXPECT_NEAR(out[0].x_m, 1.0, 1e-9);
  EXPECT_NEAR(out[0].y_m, 0.0, 1e-9);
  EXPECT_NEAR(out[0].yaw_rad, 0.0, 1e-9);
}

TEST(LookupPlanar, AMissingTransformIsFalseWithTheFramesNotAnException) {
  ros::Time::init();
  tf2_ros::Buffer tf;
  mapToOdom(tf, 0, 0, 0);
  Pose2D t;
  std::string error;
  EXPECT_NO_THROW(EXPECT_FALSE(lookupPlanar(tf, "odom", "elsewhere", 0.0, t, error)));
  EXPECT_NE(error.find("elsewhere -> odom"), std::string::npos) << error;
  EXPECT_FALSE(lookupPlanar(tf, "", "map", 0.0, t, error));
}

TEST(Differs, ComparesTranslationAndWrappedRotation) {
  EXPECT_FALSE(differs({0, 0, M_PI - 0.001}, {0, 0, -M_PI + 0.001}, 0.01, 0.01));
  EXPECT_TRUE(differs({0, 0, 0}, {0.02, 0, 0}, 0.01, 0.01));
  EXPECT_TRUE(differs({0, 0, 0}, {0, 0, 0.02}, 0.01, 0.01));
}

nav_msgs::Odometry odom(double v, double w) {
  nav_msgs::Odometry m;
  m.twist.twist.linear.x = v;
  m.twist.twist.angular.z = w;
  return m;
}

TEST(OdometryVelocity, GivesTheLatestTwistOnlyWhileFresh) {
  OdometryVelocity o;
  BodyVelocity u;
  std::string why;
  EXPECT_FALSE(o.latest(ros::Time(10.0), 0.5, u, why));
  EXPECT_EQ(why, "no odometry yet");
  o.onOdometry(odom(0.4, -0.2), ros::Time(10.0));
  ASSERT_TRUE(o.latest(ros::Time(10.3), 0.5, u, why)) << why;
  EXPECT_DOUBLE_EQ(u.v_mps, 0.4);
  EXPECT_DOUBLE_EQ(u.omega_rps, -0.2);
  EXPECT_FALSE(o.latest(ros::Time(10.8), 0.5, u, why));
  EXPECT_EQ(why, "odometry is 0.80 s old (odom_timeout_s 0.50 s)");
  o.onOdometry(odom(std::numeric_limits<double>::quiet_NaN(), 0.0), ros::Time(11.0));
  EXPECT_EQ(o.ignored(), 1);
  EXPECT_FALSE(o.latest(ros::Time(11.0), 0.5, u, why));  // the NaN did not refresh it
}

energy_dwa_local_planner::LoadEstimate estimate(double mass_kg, double com_y_m, std::uint8_t quality) {
  energy_dwa_local_planner::LoadEstimate m;
  m.mass_kg = mass_kg;
  m.com_x_m = 0.01;
  m.com_y_m = com_y_m;
  m.inertia_z_kgm2 = 9.0;
  m.method = "least_squares";
  m.quality = quality;
  m.status = "test";
  return m;
}

TEST(LoadEstimateInput, UsesGoodAndWeakEstimatesAndReportsEachChangeOnce) {
  using energy_dwa_local_planner::LoadEstimate;
  LoadEstimateInput in;
  in.setVehicle(edwa::test::shippedConfig().vehicle());
  EXPECT_EQ(in.current().source, LoadEstimateInput::Source::kNoneYet);
  auto d = in.onEstimate(estimate(115.0, 0.04, LoadEstimate::QUALITY_GOOD));
  EXPECT_TRUE(d.estimated());
  EXPECT_TRUE(d.changed);
  EXPECT_DOUBLE_EQ(d.load.mass_kg, 115.0);
  EXPECT_DOUBLE_EQ(d.load.com_y_m, 0.04);
  EXPECT_FALSE(in.onEstimate(estimate(115.0, 0.04, LoadEstimate::QUALITY_GOOD)).changed);  // latched repeat
  d = in.onEstimate(estimate(130.0, -0.05, LoadEstimate::QUALITY_WEAK));
  EXPECT_TRUE(d.estimated());
  EXPECT_TRUE(d.changed);
  EXPECT_NE(d.detail.find("WEAK"), std::string::npos);
}

TEST(LoadEstimateInput, FallsBackToNominalOnBadOrInvalidEstimates) {
  using energy_dwa_local_planner::LoadEstimate;
  LoadEstimateInput in;
  in.setVehicle(edwa::test::shippedConfig().vehicle());
  in.onEstimate(estimate(115.0, 0.04, LoadEstimate::QUALITY_GOOD));
  auto d = in.onEstimate(estimate(115.0, 0.04, LoadEstimate::QUALITY_BAD));
  EXPECT_FALSE(d.estimated());
  EXPECT_EQ(d.source, LoadEstimateInput::Source::kNotTrusted);
  EXPECT_TRUE(d.changed);
  EXPECT_FALSE(in.onEstimate(estimate(120.0, 0.0, LoadEstimate::QUALITY_BAD)).changed);  // still nominal
  d = in.onEstimate(estimate(-3.0, 0.0, LoadEstimate::QUALITY_GOOD));
  EXPECT_EQ(d.source, LoadEstimateInput::Source::kInvalid);
  EXPECT_NE(d.detail.find("load_estimate.mass_kg"), std::string::npos) << d.detail;
  EXPECT_TRUE(d.changed);
}

// Found by test_hostile_messages: an estimate with its CoM 1 m behind the axle passed
// InertialParams::validate, and the energy critic threw in the next control cycle (planner_node died).
TEST(LoadEstimateInput, RefusesEstimatesTheVehicleCannotCarry) {
  using energy_dwa_local_planner::LoadEstimate;
  LoadEstimateInput in;
  in.setVehicle(edwa::test::shippedConfig().vehicle());
  EXPECT_TRUE(in.onEstimate(estimate(115.0, 0.04, LoadEstimate::QUALITY_GOOD)).estimated());
  auto tipping = estimate(120.0, -0.01, LoadEstimate::QUALITY_GOOD);
  tipping.com_x_m = -1.0;
  auto d = in.onEstimate(tipping);
  EXPECT_EQ(d.source, LoadEstimateInput::Source::kInvalid);
  EXPECT_NE(d.detail.find("load_estimate.com = (-1, -0.01) m"), std::string::npos) << d.detail;
  EXPECT_NE(d.detail.find("it would tip"), std::string::npos) << d.detail;
  for (double mass : {1e9, 1e-300, 10.0}) {
    d = in.onEstimate(estimate(mass, 0.0, LoadEstimate::QUALITY_GOOD));
    EXPECT_EQ(d.source, LoadEstimateInput::Source::kInvalid) << mass;
    EXPECT_NE(d.detail.find("load_estimate.mass_kg"), std::string::npos) << d.detail;
  }
  d = in.onEstimate(estimate(120.0, 1e300, LoadEstimate::QUALITY_GOOD));
  EXPECT_NE(d.detail.find("load_estimate.com_y_m"), std::string::npos) << d.detail;
  // A quality byte that is neither GOOD nor WEAK is not trusted.
  d = in.onEstimate(estimate(120.0, 0.0, 200));
  EXPECT_EQ(d.source, LoadEstimateInput::Source::kNotTrusted) << d.detail;
  // Without a vehicle to check against, nothing is used.
  LoadEstimateInput blind;
  EXPECT_EQ(blind.onEstimate(estimate(115.0, 0.04, LoadEstimate::QUALITY_GOOD)).source, LoadEstimateInput::Source::kInvalid);
}

TEST(OdometryVelocity, IgnoresImplausibleTwistsAndCountsThem) {
  OdometryVelocity o;
  BodyVelocity u;
  std::string why;
  o.onOdometry(odom(1e300, 0.0), ros::Time(5.0));
  o.onOdometry(odom(0.3, 60.0), ros::Time(5.0));
  EXPECT_EQ(o.ignored(), 2);
  EXPECT_FALSE(o.latest(ros::Time(5.0), 0.5, u, why));
  EXPECT_NE(why.find("2 implausible ignored, the last: twist.linear.x 0.3, twist.angular.z 60"), std::string::npos) << why;
  o.onOdometry(odom(19.0, -49.0), ros::Time(5.0));
  ASSERT_TRUE(o.latest(ros::Time(5.1), 0.5, u, why)) << why;
  EXPECT_DOUBLE_EQ(u.v_mps, 19.0);
  // Freshness is the arrival time: a clock far from the stamps cannot throw (ros::Duration would).
  EXPECT_FALSE(o.latest(ros::Time(4294967295u, 0), 0.5, u, why));
}

TEST(CopyLethalCells, OnlyLethalAndUnknownCellsAreObstaclesNotInflation) {
  // costmap_2d's values: 0 free, 253 inscribed, 254 lethal, 255 no information.
  const std::uint8_t cells[4 * 3] = {0, 253, 254, 255,  //
                                     0, 0, 128, 0,      //
                                     0, 0, 0, 0};
  CostGrid g{cells, 4, 3, 0.5, -1.0, 2.0};
  ObstacleField f;
  copyLethalCells(g, 254, f);
  f.recompute();
  ASSERT_EQ(f.width(), 4);
  ASSERT_EQ(f.height(), 3);
  EXPECT_DOUBLE_EQ(f.originX(), -1.0);
  EXPECT_DOUBLE_EQ(f.originY(), 2.0);
  EXPECT_EQ(f.lethal().at<std::uint8_t>(0, 1), 0);    // inscribed: the planner checks the true body
  EXPECT_EQ(f.lethal().at<std::uint8_t>(0, 2), 255);  // lethal
  EXPECT_EQ(f.lethal().at<std::uint8_t>(0, 3), 255);  // unknown (where the costmap tracks it)
  EXPECT_EQ(f.lethal().at<std::uint8_t>(1, 2), 0);
  // Row 0 is the bottom row: the cell at (0.25, 2.25) in the planning frame is lethal.
  EXPECT_FLOAT_EQ(f.clearance(0.25f, 2.25f), 0.0f);
  EXPECT_GT(f.clearance(-0.75f, 3.25f), 0.9f);
}

TEST(CopyLethalCells, FollowsTheCostmapWhenItsSizeOrOriginChanges) {
  std::vector<std::uint8_t> big(10 * 8, 0);
  big[3 * 10 + 4] = 254;
  ObstacleField f;
  copyLethalCells({big.data(), 10, 8, 0.05, 0.0, 0.0}, 254, f);
  copyLethalCells({big.data(), 10, 8, 0.05, 1.0, 1.0}, 254, f);  // rolled: same size, new origin
  EXPECT_EQ(f.width(), 10);
  EXPECT_DOUBLE_EQ(f.originX(), 1.0);
  std::vector<std::uint8_t> small(5 * 4, 254);
  copyLethalCells({small.data(), 5, 4, 0.1, 0.0, 0.0}, 254, f);
  EXPECT_EQ(f.width(), 5);
  EXPECT_EQ(f.height(), 4);
  EXPECT_DOUBLE_EQ(f.resolution(), 0.1);
  EXPECT_EQ(cv::countNonZero(f.lethal()), 20);
  EXPECT_THROW(copyLethalCells({nullptr, 0, 0, 0.05, 0, 0}, 254, f), InvalidInput);
}

// A planner on an open 8 x 8 m floor, the view the plugin would build from a costmap.
struct OpenFloor : CostmapView {
  ObstacleField f;
  OpenFloor() {
    f.resize(160, 160, 0.05);
    f.recompute();
  }
  void update(double, double) override {}
  const ObstacleField& field() const override { return f; }
};

TEST(PlannerDebug, LocalPlanAndCandidatesColouredByCostAndEnergy) {
  const SgvConfig& sgv = test::shippedConfig();
  PlannerParams p = loadPlannerParams(test::sourcePath("config/planner.yaml"));
  p.energy_predictor = EnergyPredictor::kPhysics;
  p.energy_scale = 1.0;
  const VehicleSpec& vehicle = sgv.vehicle("table4_sgv");
  DwaPlanner planner(p, vehicle, sgv, makeTorquePredictor(p, vehicle, sgv));
  std::string why;
  ASSERT_TRUE(planner.setPlan({{2.0, 4.0, 0.0}, {6.0, 4.0, 0.0}}, &why)) << why;
  OpenFloor floor;  // with a wall 0.7 m left of the path: sharp left turns are rejected
  floor.f.lethal()(cv::Rect(40, 94, 120, 6)).setTo(255);
  floor.f.recompute();
  const PlanningResult r = planner.computeVelocity({2.0, 4.0, 0.0}, {0.3, 0.0}, floor);
  ASSERT_EQ(r.status, PlannerStatus::kFollowing);

  const nav_msgs::Path path = chosenTrajectory(planner.rollouts(), r.chosen, "odom", ros::Time(5.0));
  EXPECT_EQ(path.header.frame_id, "odom");
  ASSERT_EQ(static_cast<int>(path.poses.size()), planner.rollouts().steps + 1);
  EXPECT_NEAR(path.poses.front().pose.position.x, 2.0, 1e-6);
  EXPECT_GT(path.poses.back().pose.position.x, 2.0);
  EXPECT_TRUE(chosenTrajectory(planner.rollouts(), -1, "odom", ros::Time(5.0)).poses.empty());
  EXPECT_EQ(toPath(planner.localPlan(), "odom", ros::Time(5.0)).poses.size(), planner.localPlan().size());

  const Rollouts& rollouts = planner.rollouts();
  const visualization_msgs::MarkerArray m = candidateMarkers(planner, "odom", ros::Time(5.0));
  ASSERT_EQ(m.markers.size(), 4u);  // per namespace: the lines (id 0) and their legend (id 1)
  const auto* energy = dynamic_cast<const EnergyCritic*>(planner.critic("energy"));
  ASSERT_NE(energy, nullptr);
  const Eigen::ArrayXf& cost = planner.costs();
  ASSERT_EQ(cost.size(), rollouts.batch);
  const Eigen::ArrayXf* terms[2] = {&cost, &energy->lastNormalizedTerm()};
  // Which critics rejected how many, from the planning result: here the obstacle critic (the wall).
  int obstacle = 0;
  for (int i = 0; i < r.n_critics; ++i)
    if (std::string(r.critics[i]) == "obstacle") obstacle = r.rejected_by[i];
  ASSERT_GT(obstacle, 0);
  const std::string by = rejectionText(r);
  EXPECT_NE(by.find("obstacle " + std::to_string(obstacle)), std::string::npos) << by;
  EXPECT_EQ(by.rfind("by ", 0), 0u) << by;
  EXPECT_EQ(by.find("energy"), std::string::npos) << "critics that rejected none are left out: " << by;
  for (int which = 0; which < 2; ++which) {
    const auto& lines = m.markers[2 * which];
    const auto& legend = m.markers[2 * which + 1];
    EXPECT_EQ(lines.ns, which == 0 ? "cost" : "energy");
    EXPECT_EQ(legend.ns, lines.ns);
    EXPECT_EQ(lines.id, 0);
    EXPECT_EQ(legend.id, 1);
    EXPECT_EQ(lines.header.frame_id, "odom");
    EXPECT_EQ(legend.header.frame_id, "odom");
    EXPECT_EQ(lines.type, visualization_msgs::Marker::LINE_LIST);
    EXPECT_EQ(legend.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
    // Every 4th candidate, one segment (two points) per two steps, one colour per point.
    const int shown = (rollouts.batch + 3) / 4, segments = (rollouts.steps + 1) / 2;
    ASSERT_EQ(static_cast<int>(lines.points.size()), shown * 2 * segments);
    ASSERT_EQ(lines.colors.size(), lines.points.size());
    // Green at the cycle's cheapest admissible candidate, red at its dearest, grey if rejected.
    const Eigen::ArrayXf& v = *terms[which];
    std::vector<float> sorted;  // the admissible candidates' values
    int rejected = 0;
    for (int b = 0; b < rollouts.batch; ++b) {
      if (std::isfinite(cost[b])) sorted.push_back(v[b]);
      else ++rejected;
    }
    std::sort(sorted.begin(), sorted.end());
    ASSERT_GT(sorted.size(), 2u);
    ASSERT_LT(sorted.front(), sorted.back());
    ASSERT_GT(rejected, 0);
    ASSERT_LT(rejected, rollouts.batch);
    // Drawn: every 4th candidate, the rejected ones first (the admissible ones go over them).
    std::vector<int> order;
    for (const bool admissible : {false, true})
      for (int b = 0; b < rollouts.batch; b += 4)
        if (std::isfinite(cost[b]) == admissible) order.push_back(b);
    int drawn_grey = 0;
    for (int i = 0; i < shown; ++i) {
      const int b = order[i];
      const std_msgs::ColorRGBA& c = lines.colors[2 * i * segments];
      // The drawn candidate starts where the rollout does and ends where it ends.
      EXPECT_FLOAT_EQ(lines.points[2 * i * segments].x, rollouts.x(b, 0));
      EXPECT_FLOAT_EQ(lines.points[2 * (i + 1) * segments - 1].x, rollouts.x(b, rollouts.steps));
      EXPECT_FLOAT_EQ(lines.points[2 * (i + 1) * segments - 1].y, rollouts.y(b, rollouts.steps));
      if (!std::isfinite(cost[b])) {
        EXPECT_FLOAT_EQ(c.r, kRejectedGrey);
        EXPECT_FLOAT_EQ(c.g, kRejectedGrey);
        ++drawn_grey;
        continue;
      }
      // By rank: the share of admissible candidates cheaper than this one.
      const float below = static_cast<float>(std::count_if(sorted.begin(), sorted.end(), [&](float x) { return x < v[b]; }));
      const std_msgs::ColorRGBA want = candidateColour(below / static_cast<float>(sorted.size() - 1));
      EXPECT_FLOAT_EQ(c.r, want.r) << lines.ns << " candidate " << b;
      EXPECT_FLOAT_EQ(c.g, want.g) << lines.ns << " candidate " << b;
      EXPECT_EQ(c.b, 0.0f);
    }
    EXPECT_GT(drawn_grey, 0);
    EXPECT_LT(drawn_grey, shown);
    // The legend names the range the colours span and how many were rejected.
    char range[128];
    std::snprintf(range, sizeof range, "\n%.1f (green) %.1f (yellow) %.1f (red)\nrejected: %d of %d (grey)",
                  sorted.front(), sorted[(sorted.size() - 1) / 2], sorted.back(), rejected, rollouts.batch);
    EXPECT_NE(legend.text.find(range), std::string::npos) << legend.text;
    // Then which critics rejected them.
    EXPECT_NE(legend.text.find(std::string(range) + "\n" + by), std::string::npos) << legend.text;
    // Behind the SGV (heading +x), clear of its 1.65 m body.
    EXPECT_LT(legend.pose.position.x, 2.0 - 1.5);
    EXPECT_GT(legend.pose.position.x, 2.0 - 3.0);
  }
  EXPECT_EQ(m.markers[3].text.rfind("energy, to_goal (J)\n", 0), 0u) << m.markers[3].text;
  EXPECT_EQ(m.markers[1].text.rfind("total cost\n", 0), 0u) << m.markers[1].text;
}

TEST(PlannerDebug, RejectionTextNamesTheCriticsThatRejectedInScoringOrder) {
  PlanningResult r;
  EXPECT_EQ(rejectionText(r), "");
  r.n_critics = 3;
  r.critics = {"oscillation", "obstacle", "energy"};
  r.rejected_by = {3, 409, 0};
  EXPECT_EQ(rejectionText(r), "by oscillation 3, obstacle 409");
  r.rejected_by = {0, 0, 0};
  EXPECT_EQ(rejectionText(r), "");
}

TEST(PlannerDebug, CandidateColoursRunGreenThroughYellowToRed) {
  const auto rgb = [](float t) {
    const std_msgs::ColorRGBA c = candidateColour(t);
    return std::array<float, 3>{c.r, c.g, c.b};
  };
  EXPECT_EQ(rgb(0.0f), (std::array<float, 3>{0.0f, 1.0f, 0.0f}));
  EXPECT_EQ(rgb(0.5f), (std::array<float, 3>{1.0f, 1.0f, 0.0f}));
  EXPECT_EQ(rgb(1.0f), (std::array<float, 3>{1.0f, 0.0f, 0.0f}));
  EXPECT_EQ(rgb(-1.0f), rgb(0.0f));  // clamped
  EXPECT_EQ(rgb(2.0f), rgb(1.0f));
  EXPECT_GT(candidateColour(0.25f).r, 0.0f);
  EXPECT_LT(candidateColour(0.25f).r, 1.0f);
}

TEST(PlannerDebug, FootprintIsThePaddedBodyAtThePlanningPose) {
  const VehicleSpec& vehicle = test::shippedConfig().vehicle("table4_sgv");
  const Footprint fp = Footprint::fromVehicle(vehicle, 0.02);
  const double L = vehicle.body_length_m + 0.04, W = vehicle.body_width_m + 0.04;
  // At the origin: the rectangle around base_link.
  geometry_msgs::PolygonStamped poly = footprintPolygon(fp, {0.0, 0.0, 0.0}, "odom", ros::Time(3.0));
  EXPECT_EQ(poly.header.frame_id, "odom");
  EXPECT_EQ(poly.header.stamp, ros::Time(3.0));
  ASSERT_EQ(poly.polygon.points.size(), 4u);
  float x0 = 1e9f, x1 = -1e9f, y0 = 1e9f, y1 = -1e9f;
  for (const auto& p : poly.polygon.points)
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  EXPECT_NEAR(x1 - x0, L, 1e-5);
  EXPECT_NEAR(y1 - y0, W, 1e-5);
  EXPECT_NEAR(x0 + x1, 0.0, 1e-6);
  EXPECT_NEAR(y0 + y1, 0.0, 1e-6);
  // At (5, 2) facing +y: the front-left corner is at (5 - W/2, 2 + L/2).
  poly = footprintPolygon(fp, {5.0, 2.0, M_PI / 2}, "odom", ros::Time(3.0));
  EXPECT_NEAR(poly.polygon.points[0].x, 5.0 - 0.5 * W, 1e-5);
  EXPECT_NEAR(poly.polygon.points[0].y, 2.0 + 0.5 * L, 1e-5);
  EXPECT_NEAR(poly.polygon.points[2].x, 5.0 + 0.5 * W, 1e-5);
  EXPECT_NEAR(poly.polygon.points[2].y, 2.0 - 0.5 * L, 1e-5);
}

// The SGV a host plans for: ~vehicle first, then ~world's preset, then sgv.yaml's default.
TEST(PlannerHost, TheVehicleComesFromVehicleThenWorldThenTheDefault) {
  const SgvConfig& sgv = test::shippedConfig();
  const Scenario warehouse = loadScenario(test::sourcePath("worlds/warehouse/scenario.yaml"), sgv);
  ASSERT_EQ(warehouse.vehicle, "table2_sgv");
  std::string source;
  EXPECT_EQ(hostVehicle(sgv, "fig4_open_loop", &warehouse, &source).name, "fig4_open_loop");
  EXPECT_EQ(source, "from ~vehicle");
  EXPECT_EQ(hostVehicle(sgv, "", &warehouse, &source).name, "table2_sgv");
  EXPECT_EQ(source, "the preset of world warehouse");
  EXPECT_EQ(hostVehicle(sgv, "", nullptr, &source).name, sgv.default_vehicle);
  EXPECT_NE(source.find("default_vehicle"), std::string::npos) << source;
  EXPECT_THROW(hostVehicle(sgv, "no_such_sgv", &warehouse), InvalidInput);
}

// A live reconfigure: a valid request applies (and `fix` has the last word), an invalid one is
// refused naming the parameter, keeps what was in force and shows it, and restore_defaults goes
// back to the start.
TEST(PlannerHost, ReconfigureAppliesValidRequestsAndKeepsThePreviousOnInvalidOnes) {
  const SgvConfig& sgv = test::shippedConfig();
  const VehicleSpec& vehicle = sgv.vehicle();
  const PlannerParams start = loadPlannerParams(test::sourcePath("config/planner.yaml"));
  PlannerParams params = start;
  DwaPlanner planner(params, vehicle, sgv, makeTorquePredictor(params, vehicle, sgv));
  ProgressMonitor monitor(params);
  const auto target = [&]() { return ReconfigureTarget{planner, params, start, monitor, vehicle, sgv}; };
  std::string error;

  energy_dwa_local_planner::EnergyDWAPlannerConfig config = toConfig(params);
  config.energy_scale = 5.0;
  config.max_vel_x = 0.9;
  ASSERT_TRUE(applyReconfigure(config, target(), [](PlannerParams& next) { next.max_vel_x = 0.8; }, &error)) << error;
  EXPECT_DOUBLE_EQ(params.energy_scale, 5.0);
  EXPECT_DOUBLE_EQ(params.max_vel_x, 0.8);  // the fix's
  EXPECT_DOUBLE_EQ(planner.params().energy_scale, 5.0);

  config = toConfig(params);
  config.max_vel_x = -1.0;
  EXPECT_FALSE(applyReconfigure(config, target(), nullptr, &error));
  EXPECT_NE(error.find("max_vel_x"), std::string::npos) << error;
  EXPECT_DOUBLE_EQ(params.max_vel_x, 0.8);       // kept
  EXPECT_DOUBLE_EQ(config.max_vel_x, 0.8);       // and shown
  EXPECT_DOUBLE_EQ(planner.params().max_vel_x, 0.8);

  config.energy_predictor = "mlp";  // a new predictor kind is swapped in
  ASSERT_TRUE(applyReconfigure(config, target(), nullptr, &error)) << error;
  EXPECT_EQ(params.energy_predictor, EnergyPredictor::kMlp);

  config.restore_defaults = true;
  ASSERT_TRUE(applyReconfigure(config, target(), nullptr, &error)) << error;
  EXPECT_DOUBLE_EQ(params.energy_scale, start.energy_scale);
  EXPECT_DOUBLE_EQ(params.max_vel_x, start.max_vel_x);
  EXPECT_EQ(params.energy_predictor, start.energy_predictor);
}

}  // namespace
}  // namespace edwa::ros_conv
