#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "../support/test_config.hpp"
#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"
#include "energy_dwa_local_planner/learning/mlp_model.hpp"
#include "energy_dwa_local_planner/sim/sim_params.hpp"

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

std::string fileText(const std::string& relative) {
  std::ifstream in(test::sourcePath(relative));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InvalidInput& err) {
    return err.what();
  }
  return "<no error>";
}

TEST(YamlReader, ARepeatedKeyIsAnErrorNotTheFirstOneWinning) {
  const std::string text = shippedText();
  std::string msg = loadError(replaced(text, "    mass_kg: 82.0\n", "    mass_kg: 82.0\n    mass_kg: 820.0\n"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.mass_kg = repeated (line 11)"), std::string::npos) << msg;
  msg = errorOf([] { YamlReader::fromString("a: 1\nb: {c: 2, c: 3}\n", "t.yaml"); });
  EXPECT_NE(msg.find("t.yaml: b.c = repeated (line 2): expected each key once per mapping"), std::string::npos) << msg;
  EXPECT_NO_THROW(YamlReader::fromString("a: {c: 2}\nb: {c: 3}\n", "t.yaml"));  // the same key in two mappings
}

TEST(YamlReader, AFractionForAnIntegerFieldIsAnError) {
  const std::string text = fileText("config/sim.yaml");
  char name[] = "/tmp/edwa_sim_XXXXXX";
  const int fd = mkstemp(name);
  std::ofstream(name) << replaced(text, "rays: 181", "rays: 2.5");
  const std::string msg = errorOf([&] { loadSimParams(name); });
  std::remove(name);
  close(fd);
  EXPECT_NE(msg.find("lidar.rays = 2.5: expected a whole number"), std::string::npos) << msg;  // was read as 2
  EXPECT_NE(errorOf([] { YamlReader::fromString("n: 3e10\n", "t").integer("n"); }).find("t: n = 3e+10: expected a whole number"),
            std::string::npos);
  EXPECT_EQ(YamlReader::fromString("n: -7\n", "t").integer("n"), -7);
}

TEST(YamlReader, AliasAmplificationAndHugeFilesAreBounded) {
  // Nine levels of nine aliases: 9^9 = 387 million nodes from under 1 KB of text.
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 9; ++k) {
    const std::string prev = "*a" + std::to_string(k - 1);
    bomb += "a" + std::to_string(k) + ": &a" + std::to_string(k) + " [" + prev;
    for (int n = 1; n < 9; ++n) bomb += ", " + prev;
    bomb += "]\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  const std::string msg = errorOf([&] { YamlReader::fromString(bomb, "bomb.yaml"); });
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  EXPECT_NE(msg.find("bomb.yaml: document = more than"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nodes once its aliases are expanded"), std::string::npos) << msg;
  // A few aliases, as configs use them, are fine.
  EXPECT_NO_THROW(YamlReader::fromString("base: &b {x: 1, y: 2}\none: *b\ntwo: *b\n", "ok.yaml"));
  // A file larger than the bound is refused before it is parsed.
  char name[] = "/tmp/edwa_big_XXXXXX";
  const int fd = mkstemp(name);
  {
    std::ofstream out(name);
    out << "casters:\n";
    const std::string line = "  - {x_m: 0.65, y_m: 0.28}\n";
    for (std::size_t n = 0; n * line.size() <= YamlReader::kMaxBytes; ++n) out << line;
  }
  const std::string big = errorOf([&] { YamlReader::fromFile(name); });
  std::remove(name);
  close(fd);
  EXPECT_NE(big.find(": file size = "), std::string::npos) << big;
  EXPECT_NE(big.find("expected at most 16777216 bytes"), std::string::npos) << big;
}

// (Passes without this change too: yaml-cpp 0.7 reports an unclosed flow mapping itself. Kept as a
// regression case for issue 16's "a model file missing its last brace".)
TEST(YamlReader, AJsonModelMissingItsLastBraceIsCorrupt) {
  std::string text = fileText("models/model2_extended.json");
  ASSERT_NO_THROW(MlpModel::parse(text, "model2_extended.json"));
  for (const std::size_t cut : {text.find_last_of('}'), text.find_last_of('}') - 1, text.size() / 2}) {
    const std::string msg = errorOf([&] { MlpModel::parse(text.substr(0, cut), "cut.json"); });
    EXPECT_NE(msg.find("cut.json: document = corrupt or truncated"), std::string::npos) << msg;
  }
}

TEST(MlpModelFile, ASpreadThatIsZeroInFloat32IsRejected) {
  std::string text = fileText("models/model2_extended.json");
  const auto std_at = text.find("\"std\"", text.find("\"input_normalization\""));
  ASSERT_NE(std_at, std::string::npos);
  const auto first = text.find_first_of("0123456789", text.find('[', std_at));
  const auto end = text.find_first_of(",]", first);
  text.replace(first, end - first, "1e-300");  // was read as 0: the predictor silently gave the physics result
  const std::string msg = errorOf([&] { MlpModel::parse(text, "tiny.json"); });
  EXPECT_NE(msg.find("input_normalization.std[0] = 1e-300: expected a value >= 1.17549435"), std::string::npos) << msg;
}

TEST(SgvConfig, PhysicallyImpossibleValuesNameTheirOwnField) {
  const std::string text = shippedText();
  // Were accepted: ODE assertions (SIGABRT), a pose of 0 in fig4_demo, an error naming another field.
  std::string msg = loadError(replaced(text, "mass_kg: 82.0", "mass_kg: 1e20"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.mass_kg = 1e+20: expected a finite value in [1, 5000]"), std::string::npos) << msg;
  msg = loadError(replaced(text, "inertia_z_kgm2: 5.5", "inertia_z_kgm2: 1e300"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.inertia_z_kgm2 = 1e+300"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mass_kg x ((body_length_m/2)^2 + (body_width_m/2)^2)"), std::string::npos) << msg;
  msg = loadError(replaced(text, "wheel_radius_m: 0.10", "wheel_radius_m: 1e300"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.wheel_radius_m = 1e+300: expected a finite value in [0.01, 1]"), std::string::npos)
      << msg;
  msg = loadError(replaced(text, "com_x_m: -0.04", "com_x_m: 5.0"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.com_x_m = 5: expected a finite value in [-0.825, 0.825] m"), std::string::npos)
      << msg;
  msg = loadError(replaced(text, "com_height_m: 0.19", "com_height_m: 50"));
  EXPECT_NE(msg.find("vehicles.table4_sgv.com_height_m = 50"), std::string::npos) << msg;
  msg = loadError(replaced(text, "torque_limit_nm: 20.0", "torque_limit_nm: 1e300"));
  EXPECT_NE(msg.find("motor.torque_limit_nm = 1e+300: expected a finite value in (0, 10000] N m"), std::string::npos) << msg;
  msg = loadError(replaced(text, "capacity_ah: 24.0", "capacity_ah: 1e300"));
  EXPECT_NE(msg.find("battery.capacity_ah = 1e+300"), std::string::npos) << msg;
  msg = loadError(replaced(text, "    mass_kg: 18.5", "    mass_kg: 1e20"));
  EXPECT_NE(msg.find("load_presets.table5_container.mass_kg = 1e+20"), std::string::npos) << msg;
}

}  // namespace
}  // namespace edwa
