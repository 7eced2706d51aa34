#include "energy_dwa_local_planner/sgv_config.hpp"

#include <cstdlib>
#include <set>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"

#ifndef EDWA_SOURCE_DIR
#define EDWA_SOURCE_DIR "."
#endif

namespace edwa {
namespace {

template <typename Map>
std::string names(const Map& map) {
  std::string out;
  for (const auto& kv : map) out += (out.empty() ? "" : ", ") + kv.first;
  return out;
}

// A vehicle preset may start from another (`base: table4_sgv`) and override fields.
VehicleSpec readVehicle(const YamlReader& all, const std::string& name, std::set<std::string>& visiting) {
  if (!all.has(name)) {
    std::string known;
    for (const std::string& k : all.keys()) known += (known.empty() ? "" : ", ") + k;
    throw InvalidInput(all.where("<base>"), "'" + name + "'", "a vehicle preset, one of: " + known);
  }
  if (!visiting.insert(name).second)
    throw InvalidInput(all.where(name + ".base"), "'" + name + "'", "no cycle of base presets");
  const YamlReader v = all.child(name);
  v.allowOnly({"base", "mass_kg", "inertia_z_kgm2", "com_x_m", "com_y_m", "com_height_m",
               "wheel_radius_m", "half_track_m", "body_length_m", "body_width_m", "body_height_m",
               "deck_height_m", "casters"});
  VehicleSpec spec;
  if (v.has("base")) spec = readVehicle(all, v.text("base"), visiting);
  spec.name = name;
  spec.own.mass_kg = v.number("mass_kg", spec.own.mass_kg);
  spec.own.inertia_com_kgm2 = v.number("inertia_z_kgm2", spec.own.inertia_com_kgm2);
  spec.own.com_x_m = v.number("com_x_m", spec.own.com_x_m);
  spec.own.com_y_m = v.number("com_y_m", spec.own.com_y_m);
  spec.com_height_m = v.number("com_height_m", spec.com_height_m);
  spec.drive.wheel_radius_m = v.number("wheel_radius_m", spec.drive.wheel_radius_m);
  spec.drive.half_track_m = v.number("half_track_m", spec.drive.half_track_m);
  spec.body_length_m = v.number("body_length_m", spec.body_length_m);
  spec.body_width_m = v.number("body_width_m", spec.body_width_m);
  spec.body_height_m = v.number("body_height_m", spec.body_height_m);
  spec.deck_height_m = v.number("deck_height_m", spec.deck_height_m);
  if (v.has("casters")) {
    spec.casters.clear();
    for (const YamlReader& c : v.sequence("casters")) {
      c.allowOnly({"x_m", "y_m"});
      spec.casters.push_back({c.number("x_m"), c.number("y_m")});
    }
  }
  visiting.erase(name);
  return spec;
}

}  // namespace

const VehicleSpec& SgvConfig::vehicle(const std::string& name) const {
  const std::string key = name.empty() ? default_vehicle : name;
  const auto it = vehicles.find(key);
  if (it == vehicles.end()) throw InvalidInput("vehicle", "'" + key + "'", "one of: " + names(vehicles));
  return it->second;
}

BoxLoad SgvConfig::load(const std::string& preset, double x_m, double y_m, double z_m) const {
  const auto it = load_presets.find(preset);
  if (it == load_presets.end())
    throw InvalidInput("load preset", "'" + preset + "'", "one of: " + names(load_presets));
  BoxLoad out = it->second;
  out.x_m = x_m;
  out.y_m = y_m;
  out.z_m = z_m;
  return out;
}

LoadRequest LoadRequest::fromMessageFields(const std::string& preset, double mass_kg, double length_m, double width_m,
                                           double height_m, double x_m, double y_m, double z_m) {
  const auto set = [](double v) { return v != 0.0 ? std::optional<double>(v) : std::nullopt; };
  LoadRequest r;
  r.preset = preset;
  r.mass_kg = set(mass_kg), r.length_m = set(length_m), r.width_m = set(width_m), r.height_m = set(height_m);
  r.z_m = set(z_m);
  r.x_m = x_m, r.y_m = y_m;
  return r;
}

BoxLoad SgvConfig::resolveLoad(const LoadRequest& request, const std::string& field) const {
  BoxLoad box;
  if (!request.preset.empty()) {
    try {
      box = load(request.preset, 0.0, 0.0, 0.0);
    } catch (const InvalidInput& err) {
      throw InvalidInput(field + ".preset", "'" + request.preset + "'", std::string("a load preset (") + err.what() + ")");
    }
  }
  const auto take = [&](const std::optional<double>& given, double& out, const char* name) {
    if (given) out = *given;
    else if (request.preset.empty()) throw InvalidInput(field + "." + name, "missing", "a value, or a preset that gives it");
  };
  take(request.mass_kg, box.mass_kg, "mass_kg");
  take(request.length_m, box.length_m, "length_m");
  take(request.width_m, box.width_m, "width_m");
  take(request.height_m, box.height_m, "height_m");
  box.x_m = request.x_m;
  box.y_m = request.y_m;
  box.z_m = request.z_m ? *request.z_m : 0.5 * box.height_m;
  return box;
}

SgvConfig loadSgvConfig(const std::string& path) {
  const YamlReader root = YamlReader::fromFile(path);
  root.allowOnly({"default_vehicle", "vehicles", "load_presets", "resistance", "motor",
                  "power_model", "battery"});
  SgvConfig cfg;

  const YamlReader vehicles = root.child("vehicles");
  for (const std::string& name : vehicles.keys()) {
    std::set<std::string> visiting;
    VehicleSpec spec = readVehicle(vehicles, name, visiting);
    spec.validate(path + ": vehicles." + name);
    cfg.vehicles.emplace(name, std::move(spec));
  }
  cfg.default_vehicle = root.text("default_vehicle");
  if (!cfg.vehicles.count(cfg.default_vehicle))
    throw InvalidInput(root.where("default_vehicle"), "'" + cfg.default_vehicle + "'",
                       "one of the vehicles: " + names(cfg.vehicles));

  const YamlReader loads = root.child("load_presets");
  for (const std::string& name : loads.keys()) {
    const YamlReader l = loads.child(name);
    l.allowOnly({"mass_kg", "length_m", "width_m", "height_m"});
    BoxLoad box;
    box.mass_kg = l.number("mass_kg");
    box.length_m = l.number("length_m");
    box.width_m = l.number("width_m");
    box.height_m = l.number("height_m");
    box.z_m = 0.5 * box.height_m;
    box.validate(path + ": load_presets." + name);
    cfg.load_presets.emplace(name, box);
  }

  const YamlReader r = root.child("resistance");
  r.allowOnly({"gravity_mps2", "wheel_rolling_coeff", "caster_rolling_coeff", "viscous_nm_s_per_rad",
               "coulomb_nm", "wheel_speed_smoothing_rps", "caster_speed_smoothing_mps"});
  cfg.resistance.gravity_mps2 = r.number("gravity_mps2");
  cfg.resistance.wheel_rolling_coeff = r.number("wheel_rolling_coeff");
  cfg.resistance.caster_rolling_coeff = r.number("caster_rolling_coeff");
  cfg.resistance.viscous_nm_s_per_rad = r.number("viscous_nm_s_per_rad");
  cfg.resistance.coulomb_nm = r.number("coulomb_nm");
  cfg.resistance.wheel_speed_smoothing_rps = r.number("wheel_speed_smoothing_rps", cfg.resistance.wheel_speed_smoothing_rps);
  cfg.resistance.caster_speed_smoothing_mps = r.number("caster_speed_smoothing_mps", cfg.resistance.caster_speed_smoothing_mps);
  cfg.resistance.validate(path + ": resistance");

  const YamlReader m = root.child("motor");
  m.allowOnly({"torque_limit_nm", "torque_constant_nm_per_a", "winding_resistance_ohm", "idle_power_w",
               "regen_efficiency", "paper_voltage_v"});
  cfg.motor.torque_limit_nm = m.number("torque_limit_nm");
  cfg.motor.torque_constant_nm_per_a = m.number("torque_constant_nm_per_a");
  cfg.motor.winding_resistance_ohm = m.number("winding_resistance_ohm");
  cfg.motor.idle_power_w = m.number("idle_power_w");
  cfg.motor.regen_efficiency = m.number("regen_efficiency");
  cfg.motor.paper_voltage_v = m.number("paper_voltage_v");
  cfg.motor.validate(path + ": motor");

  cfg.power_model = parsePowerModelKind(root.text("power_model"), root.where("power_model"));

  const YamlReader b = root.child("battery");
  b.allowOnly({"nominal_voltage_v", "capacity_ah", "initial_soc"});
  cfg.battery.nominal_voltage_v = b.number("nominal_voltage_v");
  cfg.battery.capacity_ah = b.number("capacity_ah");
  cfg.battery.initial_soc = b.number("initial_soc");
  cfg.battery.validate(path + ": battery");
  return cfg;
}

std::string defaultSgvConfigPath() {
  const char* dir = std::getenv("EDWA_CONFIG_DIR");
  return std::string(dir && *dir ? dir : EDWA_SOURCE_DIR "/config") + "/sgv.yaml";
}

}  // namespace edwa
