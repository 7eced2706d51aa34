#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"

namespace edwa {
namespace {

std::string shippedText() {
  std::ifstream in(test::sourcePath("config/sgv.yaml"));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Writes `text` to a temporary file and returns the error message loading it produces.
std::string loadError(const std::string& text) {
  char name[] = "/tmp/edwa_cfg_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  std::ofstream(name) << text;
  std::string message;
  try {
    loadSgvConfig(name);
    message = "<loaded without error>";
  } catch (const InvalidInput& err) {
    message = err.what();
  }
  std::remove(name);
  close(fd);
  return message;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(SgvConfig, ShipsTable4SgvAndTable5ContainerPresets) {
  const SgvConfig& cfg = test::shippedConfig();
  const VehicleSpec& sgv = cfg.vehicle("table4_sgv");
  EXPECT_DOUBLE_EQ(sgv.own.mass_kg, 82.0);
  EXPECT_DOUBLE_EQ(sgv.own.inertia_com_kgm2, 5.5);
  EXPECT_DOUBLE_EQ(sgv.own.com_x_m, -0.04);
  EXPECT_DOUBLE_EQ(sgv.own.com_y_m, -0.02);
  EXPECT_DOUBLE_EQ(sgv.drive.half_track_m, 0.38);
  EXPECT_DOUBLE_EQ(sgv.drive.wheel_radius_m, 0.10);
  EXPECT_DOUBLE_EQ(sgv.body_length_m, 1.65);
  EXPECT_DOUBLE_EQ(sgv.body_width_m, 0.76);
  EXPECT_DOUBLE_EQ(sgv.body_height_m, 0.23);
  EXPECT_EQ(cfg.vehicle().name, "table4_sgv");  // the default
  const BoxLoad c = cfg.load("table5_container", 0.1, 0.2, 0.09);
  EXPECT_DOUBLE_EQ(c.mass_kg, 18.5);
  EXPECT_DOUBLE_EQ(c.length_m, 0.30);
  EXPECT_DOUBLE_EQ(c.width_m, 0.21);
  EXPECT_DOUBLE_EQ(c.height_m, 0.18);
  EXPECT_DOUBLE_EQ(c.x_m, 0.1);
  // Presets built on a base inherit what they do not override.
  const VehicleSpec& t2 = cfg.vehicle("table2_sgv");
  EXPECT_DOUBLE_EQ(t2.own.com_x_m, 0.0);
  EXPECT_DOUBLE_EQ(t2.own.mass_kg, 82.0);
  EXPECT_EQ(t2.casters.size(), sgv.casters.size());
  const VehicleSpec& f4 = cfg.vehicle("fig4_open_loop");
  EXPECT_DOUBLE_EQ(f4.own.mass_kg, 150.0);
  EXPECT_DOUBLE_EQ(f4.drive.half_track_m, 0.4);
  EXPECT_EQ(cfg.power_model, PowerModelKind::kDcMotor);
  EXPECT_DOUBLE_EQ(cfg.motor.torque_limit_nm, 20.0);
}

TEST(SgvConfig, UnknownPresetNamesTheKnownOnes) {
  try {
    test::shippedConfig().vehicle("tabel4_sgv");
    FAIL();
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("'tabel4_sgv'"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("table4_sgv"), std::string::npos) << err.what();
  }
  EXPECT_THROW(test::shippedConfig().load("pallet", 0, 0, 0), InvalidInput);
}

TEST(SgvConfig, MissingFileNamesThePath) {
  try {
    loadSgvConfig("/nonexistent/sgv.yaml");
    FAIL();
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/sgv.yaml"), std::string::npos) << err.what();
  }
}

TEST(SgvConfig, MalformedYamlNamesTheLine) {
  const std::string msg = loadError("vehicles:\n  a: [1, 2\n");
  EXPECT_NE(msg.find("YAML syntax"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line"), std::string::npos) << msg;
  EXPECT_NE(loadError("").find("empty"), std::string::npos);
}

TEST(SgvConfig, BadValuesNameFieldAndValue) {
  const std::string text = shippedText();
  std::string msg = loadError(replaced(text, "mass_kg: 82.0", "mass_kg: -1"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.mass_kg = -1"), std::string::npos) << msg;
  msg = loadError(replaced(text, "winding_resistance_ohm: 0.3", "winding_resistance_ohm: abc"));
  EXPECT_NE(msg.find("motor.winding_resistance_ohm = 'abc'"), std::string::npos) << msg;
  msg = loadError(replaced(text, "regen_efficiency: 0.0", "regen_efficiency: 1.5"));
  EXPECT_NE(msg.find("motor.regen_efficiency = 1.5"), std::string::npos) << msg;
  msg = loadError(replaced(text, "capacity_ah: 24.0", "capacity_ah: .nan"));
  EXPECT_NE(msg.find("battery.capacity_ah"), std::string::npos) << msg;
  msg = loadError(replaced(text, "power_model: dc_motor", "power_model: magic"));
  EXPECT_NE(msg.find("power_model = 'magic'"), std::string::npos) << msg;
  msg = loadError(replaced(text, "coulomb_nm: 0.2", "coulomb_nm: 0.2\n  colomb_typo: 1"));
  EXPECT_NE(msg.find("resistance.colomb_typo = unknown field"), std::string::npos) << msg;
  msg = loadError(replaced(text, "default_vehicle: table4_sgv", "default_vehicle: nope"));
  EXPECT_NE(msg.find("default_vehicle = 'nope'"), std::string::npos) << msg;
  msg = loadError(replaced(text, "base: table4_sgv\n    com_x_m: 0.0", "base: nothing\n    com_x_m: 0.0"));
  EXPECT_NE(msg.find("'nothing'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace edwa
