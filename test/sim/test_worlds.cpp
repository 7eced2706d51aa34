// The committed worlds (worlds/*/scenario.yaml, written by scripts/make_worlds.py) read through the
// one scenario loader and composed with the one load composition (eqs 1-5): every load set lies on
// the deck, rests and does not overlap (loadScenario throws otherwise), the warehouse's six
// sections give the paper's Table 2 and the lab's six attempts its Table 3. make_worlds.py places
// the loads and leaves the physics to these; test/scripts/test_make_worlds.py checks that the
// script still writes exactly these files.
#include <initializer_list>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/map/scenario.hpp"

namespace edwa {
namespace {

using test::shippedConfig;

// The numeric columns `names` of row i of a paper table (reference/paper_tables.json: "columns"
// and "rows").
std::map<std::string, double> row(const YAML::Node& table, std::size_t i, std::initializer_list<const char*> names) {
  std::map<std::string, double> out;
  const YAML::Node columns = table["columns"];
  for (const char* name : names)
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c].as<std::string>() == name) out[name] = table["rows"][i][c].as<double>();
  return out;
}

Scenario world(const std::string& name) {
  return loadScenario(test::sourcePath("worlds/" + name + "/scenario.yaml"), shippedConfig());
}

TEST(Worlds, EveryCommittedWorldLoads) {
  for (const char* name : {"obstacle", "corridor", "warehouse", "lab"}) {
    SCOPED_TRACE(name);
    const Scenario sc = world(name);
    EXPECT_EQ(sc.name, name);
    EXPECT_FALSE(sc.sections.empty());
    const VehicleSpec& vehicle = shippedConfig().vehicle(sc.vehicle);
    for (const Section& s : sc.sections) EXPECT_NO_THROW(composeLoads(vehicle, s.loads)) << s.name;
  }
}

// Table 2: one box per section at CoM_l; total mass exact, CoM_g within 1 cm of the real one
// (section f: the paper prints CoM_l y = 4 cm, which cannot give its CoM_g of 4 cm; the world
// uses 14 cm, see test_load_composition).
TEST(Worlds, WarehouseSectionsGiveTable2) {
  const Scenario sc = world("warehouse");
  const YAML::Node table = test::paperTables()["table2_simulation_mission"];
  ASSERT_EQ(sc.sections.size(), table["rows"].size());
  const VehicleSpec& vehicle = shippedConfig().vehicle(sc.vehicle);
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const Section& s = sc.sections[i];
    ASSERT_EQ(s.name, table["rows"][i][0].as<std::string>());
    const auto want = row(table, i, {"total_mass_kg", "rx_l", "rx_g_real", "ry_g_real"});
    const LoadedVehicle got = composeLoads(vehicle, s.loads);
    EXPECT_NEAR(got.inertial.mass_kg, want.at("total_mass_kg"), 1e-9) << s.name;
    EXPECT_NEAR(got.inertial.com_x_m * 100.0, want.at("rx_g_real"), 1.0) << s.name;
    EXPECT_NEAR(got.inertial.com_y_m * 100.0, want.at("ry_g_real"), 1.0) << s.name;
    EXPECT_NEAR(got.load_com_x_m * 100.0, want.at("rx_l"), 1e-9) << s.name;
  }
}

// Table 3: each attempt's stacks of table5_container give its number of loads, total mass and real
// CoM_g within 0.5 cm, with the vehicle's own CoM_i of (-4, -2) cm (eqs 1-2).
TEST(Worlds, LabAttemptsGiveTable3) {
  const Scenario sc = world("lab");
  const YAML::Node table = test::paperTables()["table3_experiments"];
  ASSERT_EQ(sc.sections.size(), table["rows"].size());
  const VehicleSpec& vehicle = shippedConfig().vehicle(sc.vehicle);
  EXPECT_DOUBLE_EQ(vehicle.own.com_x_m, -0.04);
  EXPECT_DOUBLE_EQ(vehicle.own.com_y_m, -0.02);
  for (std::size_t i = 0; i < sc.sections.size(); ++i) {
    const Section& s = sc.sections[i];
    ASSERT_EQ(s.name, "attempt" + table["rows"][i][0].as<std::string>());
    const auto want = row(table, i, {"total_mass_kg", "n_loads", "rx_g_real", "ry_g_real"});
    const LoadedVehicle got = composeLoads(vehicle, s.loads);
    EXPECT_EQ(static_cast<double>(s.loads.size()), want.at("n_loads")) << s.name;
    EXPECT_NEAR(got.inertial.mass_kg, want.at("total_mass_kg"), 1e-9) << s.name;
    EXPECT_NEAR(got.inertial.com_x_m * 100.0, want.at("rx_g_real"), 0.5) << s.name;
    EXPECT_NEAR(got.inertial.com_y_m * 100.0, want.at("ry_g_real"), 0.5) << s.name;
  }
}

}  // namespace
}  // namespace edwa
