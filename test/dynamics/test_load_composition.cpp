#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/dynamics/support_loads.hpp"

namespace edwa {
namespace {

using test::shippedConfig;

BoxLoad box(double mass, double x, double y, double z = 0.09) {
  BoxLoad b = shippedConfig().load("table5_container", x, y, z);
  b.mass_kg = mass;
  return b;
}

// Throws and the message names every given fragment (the field, the value, ...).
template <typename F>
void expectInvalid(F&& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& err) {
    for (const std::string& frag : fragments)
      EXPECT_NE(std::string(err.what()).find(frag), std::string::npos) << err.what() << " lacks '" << frag << "'";
  }
}

TEST(LoadComposition, EmptyLoadSetIsTheVehicleItself) {
  const VehicleSpec& sgv = shippedConfig().vehicle("table4_sgv");
  const LoadedVehicle out = composeLoads(sgv, {});
  EXPECT_DOUBLE_EQ(out.inertial.mass_kg, 82.0);
  EXPECT_DOUBLE_EQ(out.inertial.com_x_m, -0.04);
  EXPECT_DOUBLE_EQ(out.inertial.com_y_m, -0.02);
  EXPECT_DOUBLE_EQ(out.inertial.inertia_com_kgm2, 5.5);
  EXPECT_DOUBLE_EQ(out.load_mass_kg, 0.0);
}

TEST(LoadComposition, ParallelAxisInertiaAboutCompositeCom) {
  // CoM_i at P, I 5.5; two 18.5 kg containers at (±0.4, 0): CoM stays at P, and
  // I = 5.5 + 2 (m (L² + W²)/12 + m 0.4²).
  const VehicleSpec& sgv = shippedConfig().vehicle("table2_sgv");
  const LoadedVehicle out = composeLoads(sgv, {box(18.5, 0.4, 0.0), box(18.5, -0.4, 0.0)});
  const double own = 18.5 * (0.30 * 0.30 + 0.21 * 0.21) / 12.0;
  EXPECT_NEAR(out.inertial.com_x_m, 0.0, 1e-12);
  EXPECT_NEAR(out.inertial.inertia_com_kgm2, 5.5 + 2.0 * (own + 18.5 * 0.16), 1e-12);

  // One container off-centre: the SGV's own term moves with the composite CoM too.
  const LoadedVehicle one = composeLoads(sgv, {box(18.5, 0.4, 0.2)});
  const double m = 100.5, gx = 18.5 * 0.4 / m, gy = 18.5 * 0.2 / m;
  const double expected = 5.5 + 82.0 * (gx * gx + gy * gy) + own +
                          18.5 * ((0.4 - gx) * (0.4 - gx) + (0.2 - gy) * (0.2 - gy));
  EXPECT_NEAR(one.inertial.inertia_com_kgm2, expected, 1e-12);
  // Height: SGV CoM at 0.19 m, container centre at deck 0.30 + 0.09 m.
  EXPECT_NEAR(one.com_height_m, (82.0 * 0.19 + 18.5 * 0.39) / m, 1e-12);
}

// Paper Table 2: real CoM_g follows from the load's CoM_l and the total mass (82 kg SGV, CoM_i at
// P), eqs 1-2. Section f prints CoM_l y = 4 cm but CoM_g y = 4 cm, which eq. 2 cannot give
// (it gives 1.15 cm); we use CoM_l y = 14 cm, the likely intent (DESIGN.md §9).
TEST(LoadComposition, Table2RealComFollowsFromLoadsAndTotalMass) {
  const VehicleSpec& sgv = shippedConfig().vehicle("table2_sgv");
  const YAML::Node rows = test::paperTables()["table2_simulation_mission"]["rows"];
  ASSERT_EQ(rows.size(), 6u);
  for (const YAML::Node& row : rows) {
    const std::string section = row[0].as<std::string>();
    const double total = row[3].as<double>();
    const double rx_l = row[4].as<double>() / 100.0;
    const double ry_l = (section == "f" ? 14.0 : row[5].as<double>()) / 100.0;
    const LoadedVehicle out = composeLoads(sgv, {box(total - 82.0, rx_l, ry_l)});
    EXPECT_NEAR(out.inertial.mass_kg, total, 1e-9) << section;
    EXPECT_NEAR(out.inertial.com_x_m * 100.0, row[6].as<double>(), 0.5) << "section " << section;
    EXPECT_NEAR(out.inertial.com_y_m * 100.0, row[7].as<double>(), 0.5) << "section " << section;
    EXPECT_NEAR(out.load_com_x_m, rx_l, 1e-12);
  }
  // The printed section-f value is indeed inconsistent with eq. 2:
  const LoadedVehicle printed = composeLoads(sgv, {box(33.0, -0.28, 0.04)});
  EXPECT_NEAR(printed.inertial.com_y_m * 100.0, 1.148, 0.01);
}

// Paper Table 3: the experimental attempts use CoM_i = (-4, -2) cm; attempts 1 and 6 stack
// containers at two positions.
TEST(LoadComposition, Table3RealComFollowsFromContainers) {
  const VehicleSpec& sgv = shippedConfig().vehicle("table4_sgv");
  struct Group { int n; double x_cm, y_cm; bool turned = false; };
  struct Attempt { std::vector<Group> groups; double rx_cm, ry_cm; };
  const Attempt attempts[] = {
      {{{2, 5.5, 12, true}, {3, 34.5, 12, true}}, 10.3, 5.5}, {{{4, 30.5, -11.5}}, 12.5, -6.5},
      {{{4, -27, 11.5}}, -15, 4.5},               {{{5, -15, -10}}, -9.8, -6.3},
      {{{5, 5, 4}}, 0.8, 1.2},                    {{{2, 12, -11}, {2, 50, -11}}, 12.6, -6.3}};
  for (const Attempt& a : attempts) {
    std::vector<BoxLoad> loads;
    for (const Group& g : a.groups)
      for (int k = 0; k < g.n; ++k) {  // stacked: container k's centre 0.09 + 0.18 k above the deck
        BoxLoad b = box(18.5, g.x_cm / 100.0, g.y_cm / 100.0, 0.09 + 0.18 * k);
        // Attempt 1's stacks stand 29 cm apart: the 30 cm containers must be turned 90°.
        if (g.turned) std::swap(b.length_m, b.width_m);
        loads.push_back(b);
      }
    const LoadedVehicle out = composeLoads(sgv, loads);
    EXPECT_NEAR(out.inertial.com_x_m * 100.0, a.rx_cm, 0.5);
    EXPECT_NEAR(out.inertial.com_y_m * 100.0, a.ry_cm, 0.5);
  }
}

TEST(LoadComposition, RejectsNonPositiveOrNonFiniteMass) {
  const VehicleSpec& sgv = shippedConfig().vehicle();
  expectInvalid([&] { composeLoads(sgv, {box(1.0, 0, 0), box(-2.0, 0.4, 0)}); },
                {"loads[1].mass_kg", "-2", "(0, 2000] kg"});
  expectInvalid([&] { composeLoads(sgv, {box(0.0, 0, 0)}); }, {"loads[0].mass_kg", "= 0"});
  expectInvalid([&] { composeLoads(sgv, {box(NAN, 0, 0)}); }, {"loads[0].mass_kg", "nan"});
  BoxLoad inf = box(5.0, 0, 0);
  inf.y_m = INFINITY;
  expectInvalid([&] { composeLoads(sgv, {inf}); }, {"loads[0].y_m", "inf", "finite"});
}

TEST(LoadComposition, RejectsLoadOffThePlatform) {
  const VehicleSpec& sgv = shippedConfig().vehicle();  // deck 1.65 × 0.76 m centred on P
  expectInvalid([&] { composeLoads(sgv, {box(10.0, 0.70, 0.0)}); }, {"loads[0].x_m", "0.7", "0.825"});
  expectInvalid([&] { composeLoads(sgv, {box(10.0, 0.0, -0.30)}); }, {"loads[0].y_m", "-0.3", "0.38"});
  EXPECT_NO_THROW(composeLoads(sgv, {box(10.0, 0.675, 0.275)}));  // exactly at the edge
}

TEST(LoadComposition, RejectsOverlappingButAcceptsStackedLoads) {
  const VehicleSpec& sgv = shippedConfig().vehicle();
  expectInvalid([&] { composeLoads(sgv, {box(5, 0, 0), box(5, 0.1, 0.05)}); }, {"loads[1]", "overlap", "loads[0]"});
  EXPECT_NO_THROW(composeLoads(sgv, {box(5, 0, 0, 0.09), box(5, 0, 0, 0.27)}));  // stacked
  EXPECT_NO_THROW(composeLoads(sgv, {box(5, 0, 0), box(5, 0.30, 0)}));          // side by side
  expectInvalid([&] { composeLoads(sgv, {box(5, 0, 0, 0.05)}); }, {"loads[0].z_m", "0.05", "0.09"});
}

TEST(LoadComposition, RejectsPhysicallyImpossibleLoadsNamingTheField) {
  const VehicleSpec& sgv = shippedConfig().vehicle();
  // Was accepted: the simulator diverged (exit 3, and with it the whole stack).
  expectInvalid([&] { composeLoads(sgv, {box(1e20, 0, 0)}); }, {"loads[0].mass_kg = 1e+20", "(0, 2000] kg"});
  expectInvalid([&] { composeLoads(sgv, {box(10000, 0, 0)}); }, {"loads[0].mass_kg = 10000"});
  expectInvalid([&] { composeLoads(sgv, {box(1500, 0, 0), box(1500, 0.30, 0)}); },
                {"loads = a payload of 3000 kg", "at most 2000 kg"});
  BoxLoad huge = box(5, 0, 0);
  huge.height_m = 1e300;
  huge.z_m = 1e300;
  expectInvalid([&] { composeLoads(sgv, {huge}); }, {"loads[0].height_m = 1e+300", "(0, 10] m"});
  // Floating: nothing under it (was accepted, and the chassis tipped in the simulator).
  expectInvalid([&] { composeLoads(sgv, {box(5, 0, 0, 50.0)}); }, {"loads[0].z_m = 50", "resting on the top of a box"});
  expectInvalid([&] { composeLoads(sgv, {box(5, 0, 0, 0.27)}); }, {"loads[0].z_m = 0.27"});
  // On a box beside it, not under it.
  expectInvalid([&] { composeLoads(sgv, {box(5, 0, 0, 0.09), box(5, 0.4, 0, 0.27)}); }, {"loads[1].z_m = 0.27"});
  EXPECT_NO_THROW(composeLoads(sgv, {box(5, 0, 0, 0.27), box(5, 0.05, 0, 0.09)}));  // on the one listed after it
  EXPECT_NO_THROW(composeLoads(sgv, {box(2000, 0, 0)}));                         // the heaviest allowed
}

TEST(SupportLoads, BalanceForceAndMomentsAndShiftToTheLoadedSide) {
  const VehicleSpec& sgv = shippedConfig().vehicle();
  const double m = 150.0, g = 9.81;
  for (double ry : {-0.15, 0.0, 0.1}) {
    const SupportLoads n = staticSupportLoads(sgv, m, 0.2, ry, g);
    double sum = n.right_wheel_n + n.left_wheel_n, mx = 0.0;
    double my = (n.left_wheel_n - n.right_wheel_n) * sgv.drive.half_track_m;
    for (std::size_t i = 0; i < n.caster_n.size(); ++i) {
      EXPECT_GE(n.caster_n[i], 0.0);
      sum += n.caster_n[i];
      mx += n.caster_n[i] * sgv.casters[i].x_m;
      my += n.caster_n[i] * sgv.casters[i].y_m;
    }
    EXPECT_NEAR(sum, m * g, 1e-9);
    EXPECT_NEAR(mx, m * g * 0.2, 1e-9);
    EXPECT_NEAR(my, m * g * ry, 1e-9);
    if (ry > 0) { EXPECT_GT(n.left_wheel_n, n.right_wheel_n); }
    if (ry < 0) { EXPECT_LT(n.left_wheel_n, n.right_wheel_n); }
  }
  // Far to the side, the right wheel lifts off and the rest still carry the weight.
  const SupportLoads far = staticSupportLoads(sgv, m, 0.0, 0.33, g);
  EXPECT_DOUBLE_EQ(far.right_wheel_n, 0.0);
  EXPECT_THROW(staticSupportLoads(sgv, m, 0.0, 0.5, g), InvalidInput);  // outside: tips over
}

}  // namespace
}  // namespace edwa
