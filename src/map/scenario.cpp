#include "energy_dwa_local_planner/map/scenario.hpp"

#include <cmath>
#include <cstdlib>
#include <set>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"
#include "energy_dwa_local_planner/dynamics/load_composition.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"

#ifndef EDWA_SOURCE_DIR
#define EDWA_SOURCE_DIR "."
#endif

namespace edwa {
namespace {

Pose2D readPose(const YamlReader& y) {
  y.allowOnly({"x_m", "y_m", "yaw_rad"});
  return {y.number("x_m"), y.number("y_m"), y.number("yaw_rad", 0.0)};
}

BoxLoad readLoad(const YamlReader& y, const SgvConfig& sgv) {
  y.allowOnly({"preset", "mass_kg", "length_m", "width_m", "height_m", "x_m", "y_m", "z_m"});
  LoadRequest r;
  if (y.has("preset")) r.preset = y.text("preset");
  const auto optional = [&](const char* key) { return y.has(key) ? std::optional<double>(y.number(key)) : std::nullopt; };
  r.mass_kg = optional("mass_kg"), r.length_m = optional("length_m"), r.width_m = optional("width_m");
  r.height_m = optional("height_m"), r.z_m = optional("z_m");
  r.x_m = y.number("x_m");
  r.y_m = y.number("y_m");
  return sgv.resolveLoad(r, y.where(""));
}

Obstacle readObstacle(const YamlReader& y) {
  y.allowOnly({"shape", "x_m", "y_m", "yaw_rad", "length_m", "width_m", "radius_m", "height_m", "sections"});
  Obstacle o;
  const std::string shape = y.text("shape");
  if (shape == "box") {
    o.shape = Obstacle::Shape::kBox;
    o.length_m = y.number("length_m");
    o.width_m = y.number("width_m");
    requirePositive(o.length_m, y.where("length_m"));
    requirePositive(o.width_m, y.where("width_m"));
  } else if (shape == "cylinder") {
    o.shape = Obstacle::Shape::kCylinder;
    o.radius_m = y.number("radius_m");
    requirePositive(o.radius_m, y.where("radius_m"));
  } else {
    throw InvalidInput(y.where("shape"), "'" + shape + "'", "box or cylinder");
  }
  o.x_m = y.number("x_m");
  o.y_m = y.number("y_m");
  o.yaw_rad = y.number("yaw_rad", 0.0);
  o.height_m = y.number("height_m", 1.0);
  requirePositive(o.height_m, y.where("height_m"));
  if (y.has("sections")) {
    for (const YamlReader& s : y.sequence("sections")) o.sections.push_back(s.scalarText());
  }
  return o;
}

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

bool Obstacle::presentOn(const std::string& section) const {
  if (sections.empty()) return true;
  for (const std::string& s : sections)
    if (s == section) return true;
  return false;
}

bool Obstacle::contains(double x, double y, double margin_m) const {
  const double dx = x - x_m, dy = y - y_m;
  if (shape == Shape::kCylinder) return std::hypot(dx, dy) <= radius_m + margin_m;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  return std::abs(lx) <= 0.5 * length_m + margin_m && std::abs(ly) <= 0.5 * width_m + margin_m;
}

double Section::routeLengthM(const Pose2D& from) const {
  double length = 0.0, x = from.x_m, y = from.y_m;
  for (const PlanarWaypoint& w : waypoints) {
    length += std::hypot(w.x_m - x, w.y_m - y);
    x = w.x_m;
    y = w.y_m;
  }
  return length;
}

const Section& Scenario::section(const std::string& name) const {
  std::string known;
  for (const Section& s : sections) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InvalidInput("section", "'" + name + "'", "one of: " + known);
}

Pose2D Scenario::sectionStart(std::size_t k) const { return k == 0 ? start : sections.at(k - 1).goal; }

Scenario loadScenario(const std::string& path, const SgvConfig& sgv) {
  const YamlReader root = YamlReader::fromFile(path);
  root.allowOnly({"name", "description", "map", "vehicle", "start", "sections", "obstacles"});
  Scenario sc;
  sc.path = path;
  sc.name = root.text("name");
  sc.description = root.text("description", "");
  std::string map = root.text("map");
  sc.map_path = (!map.empty() && map[0] == '/') ? map : directoryOf(path) + "/" + map;
  sc.vehicle = root.text("vehicle", sgv.default_vehicle);
  const VehicleSpec* vehicle = nullptr;
  try {
    vehicle = &sgv.vehicle(sc.vehicle);
  } catch (const InvalidInput& err) {
    throw InvalidInput(root.where("vehicle"), "'" + sc.vehicle + "'", std::string("a vehicle preset (") + err.what() + ")");
  }
  sc.start = readPose(root.child("start"));

  std::set<std::string> names;
  for (const YamlReader& s : root.sequence("sections")) {
    s.allowOnly({"name", "from", "to", "goal", "waypoints", "via", "loads"});
    Section section;
    section.name = s.text("name");
    if (!names.insert(section.name).second) throw InvalidInput(s.where("name"), "'" + section.name + "'", "a unique section name");
    section.from = s.text("from", "");
    section.to = s.text("to", "");
    section.goal = readPose(s.child("goal"));
    for (const YamlReader& w : s.sequence("waypoints")) {
      const std::vector<double> xy = w.asNumbers(2);
      section.waypoints.push_back({xy[0], xy[1]});
    }
    if (section.waypoints.empty()) throw InvalidInput(s.where("waypoints"), "[]", "at least the goal");
    if (s.has("via"))
      for (const YamlReader& v : s.sequence("via")) {
        const std::vector<double> xy = v.asNumbers(2);
        // The next waypoint at this point, after the previous via point; never the goal.
        std::size_t i = section.via.empty() ? 0 : section.via.back() + 1;
        while (i + 1 < section.waypoints.size() &&
               std::hypot(section.waypoints[i].x_m - xy[0], section.waypoints[i].y_m - xy[1]) > 1e-6)
          ++i;
        if (i + 1 >= section.waypoints.size())
          throw InvalidInput(v.where(), "[" + formatNumber(xy[0]) + ", " + formatNumber(xy[1]) + "]",
                             "one of the section's waypoints, after the previous via point and before the goal");
        section.via.push_back(i);
      }
    if (s.has("loads"))
      for (const YamlReader& l : s.sequence("loads")) section.loads.push_back(readLoad(l, sgv));
    try {
      composeLoads(*vehicle, section.loads);  // on the deck, no overlap, valid values
    } catch (const InvalidInput& err) {
      throw InvalidInput(s.where("loads") + ": " + err.what());
    }
    sc.sections.push_back(std::move(section));
  }
  if (sc.sections.empty()) throw InvalidInput(root.where("sections"), "[]", "at least one section");
  if (root.has("obstacles"))
    for (const YamlReader& o : root.sequence("obstacles")) {
      Obstacle obstacle = readObstacle(o);
      for (const std::string& s : obstacle.sections)
        if (!names.count(s)) throw InvalidInput(o.where("sections"), "'" + s + "'", "names of this scenario's sections");
      sc.obstacles.push_back(std::move(obstacle));
    }
  return sc;
}

void requireFreePoses(const Scenario& scenario, const OccupancyMap& map, const VehicleSpec& vehicle) {
  const auto check = [&](const Pose2D& p, const std::string& field) {
    const std::string problem = map.bodyProblem(p, vehicle.body_length_m, vehicle.body_width_m);
    if (!problem.empty())
      throw InvalidInput(scenario.path + ": " + field,
                         "(" + formatNumber(p.x_m) + ", " + formatNumber(p.y_m) + ", " + formatNumber(p.yaw_rad) + ")",
                         "a pose where the SGV '" + vehicle.name + "' stands on free cells of " + map.source() + " (" +
                             problem + ")");
  };
  check(scenario.start, "start");
  for (const Section& s : scenario.sections) check(s.goal, "sections." + s.name + ".goal");
}

std::string scenarioPath(const std::string& world_or_path) {
  if (world_or_path.find('/') != std::string::npos || world_or_path.find(".yaml") != std::string::npos)
    return world_or_path;
  const char* dir = std::getenv("EDWA_WORLDS_DIR");
  return std::string(dir && *dir ? dir : EDWA_SOURCE_DIR "/worlds") + "/" + world_or_path + "/scenario.yaml";
}

}  // namespace edwa
