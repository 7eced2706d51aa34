#include "energy_dwa_local_planner/mission/load_worth.hpp"

#include <sys/stat.h>

#include <cmath>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/text_file.hpp"
#include "energy_dwa_local_planner/map/occupancy_map.hpp"

namespace edwa {

const char* toString(Side s) {
  switch (s) {
    case Side::kNone: return "none";
    case Side::kLeft: return "left";
    case Side::kRight: return "right";
  }
  return "?";
}

namespace {

void makeDirectories(const std::string& dir) {
  std::string part;
  std::stringstream ss(dir);
  if (!dir.empty() && dir[0] == '/') part = "/";
  for (std::string piece; std::getline(ss, piece, '/');) {
    if (piece.empty()) continue;
    part += piece + "/";
    ::mkdir(part.c_str(), 0755);
  }
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InvalidInput("map_dir", "'" + dir + "'", "a directory that can be created");
}

}  // namespace

Scenario mirrorScenario(const Scenario& in, const std::string& map_dir) {
  const OccupancyMap map = OccupancyMap::load(in.map_path);
  const double yc = map.originY() + 0.5 * map.height() * map.resolution();
  // The image, rows top to bottom: cell row j of the mirror is row height-1-j of the original, and
  // image row r shows cell row height-1-r, so image row r of the mirror shows original cell row r.
  cv::Mat image(map.height(), map.width(), CV_8UC1);
  for (int r = 0; r < map.height(); ++r)
    for (int i = 0; i < map.width(); ++i) {
      const OccupancyMap::Cell c = map.at(i, r);
      image.at<unsigned char>(r, i) = c == OccupancyMap::Cell::kOccupied ? 0 : c == OccupancyMap::Cell::kFree ? 254 : 180;
    }
  makeDirectories(map_dir);
  const std::string png = map_dir + "/map.png", yaml = map_dir + "/map.yaml";
  if (!cv::imwrite(png, image)) throw InvalidInput("map_dir", "'" + map_dir + "'", "a writable directory");
  std::ostringstream y;
  y.precision(17);
  y << "# " << in.name << "'s map (" << in.map_path << ") mirrored about y = " << yc << " m by load_worth\n"
    << "image: map.png\nresolution: " << map.resolution() << "\norigin: [" << map.originX() << ", " << map.originY()
    << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  writeTextFile(yaml, y.str(), "mirrored map");

  const auto flipY = [yc](double y_m) { return 2.0 * yc - y_m; };
  Scenario out = in;
  out.name = in.name + "_mirrored";
  out.description = in.description + " (mirrored)";
  out.map_path = yaml;
  out.start = {in.start.x_m, flipY(in.start.y_m), wrapAngle(-in.start.yaw_rad)};
  for (Section& s : out.sections) {
    s.goal = {s.goal.x_m, flipY(s.goal.y_m), wrapAngle(-s.goal.yaw_rad)};
    for (PlanarWaypoint& w : s.waypoints) w.y_m = flipY(w.y_m);
    for (BoxLoad& b : s.loads) b.y_m = -b.y_m;
  }
  for (Obstacle& o : out.obstacles) {
    o.y_m = flipY(o.y_m);
    o.yaw_rad = wrapAngle(-o.yaw_rad);
  }
  return out;
}

Scenario blockSide(const Scenario& in, std::size_t index, Side closed, double map_y0_m, double map_y1_m) {
  if (index >= in.obstacles.size())
    throw InvalidInput("blockSide.index", std::to_string(index), "below the scenario's " + std::to_string(in.obstacles.size()) + " obstacles");
  if (closed == Side::kNone) throw InvalidInput("blockSide.closed", "none", "left or right");
  const Obstacle& o = in.obstacles[index];
  double half_x = o.radius_m, half_y = o.radius_m;
  if (o.shape == Obstacle::Shape::kBox) {
    const double c = std::abs(std::cos(o.yaw_rad)), s = std::abs(std::sin(o.yaw_rad));
    half_x = 0.5 * (c * o.length_m + s * o.width_m);
    half_y = 0.5 * (s * o.length_m + c * o.width_m);
  }
  const double from = closed == Side::kLeft ? o.y_m + half_y : map_y0_m;
  const double to = closed == Side::kLeft ? map_y1_m : o.y_m - half_y;
  if (!(to > from))
    throw InvalidInput("blockSide", "obstacle " + std::to_string(index) + " at y " + formatNumber(o.y_m),
                       "inside the map's y range [" + formatNumber(map_y0_m) + ", " + formatNumber(map_y1_m) + "]");
  Obstacle b;
  b.shape = Obstacle::Shape::kBox;
  b.x_m = o.x_m;
  b.y_m = 0.5 * (from + to);
  b.length_m = 2.0 * half_x;
  b.width_m = to - from;
  b.height_m = o.height_m;
  b.sections = o.sections;
  Scenario out = in;
  out.name = in.name + (closed == Side::kLeft ? "_pass_right" : "_pass_left");
  out.obstacles.push_back(b);
  return out;
}

Scenario withLoads(const Scenario& in, const std::vector<BoxLoad>& loads, const std::string& name_suffix) {
  Scenario out = in;
  out.name = in.name + name_suffix;
  for (Section& s : out.sections) s.loads = loads;
  return out;
}

std::vector<BoxLoad> stackedContainers(const SgvConfig& sgv, int count, double x_m, double y_m) {
  std::vector<BoxLoad> out;
  for (int k = 0; k < count; ++k) {
    BoxLoad b = sgv.load("table5_container", x_m, y_m, 0.0);
    b.z_m = (k + 0.5) * b.height_m;
    out.push_back(b);
  }
  return out;
}

std::vector<BoxLoad> flatContainers(const SgvConfig& sgv, int count, int columns, double x_m, double y_m) {
  if (columns < 1) throw InvalidInput("flatContainers.columns", std::to_string(columns), ">= 1");
  const int rows = (count + columns - 1) / columns;
  std::vector<BoxLoad> out;
  for (int k = 0; k < count; ++k) {
    const int c = k % columns, r = k / columns;
    BoxLoad b = sgv.load("table5_container", 0.0, 0.0, 0.0);
    b.x_m = x_m + (c - 0.5 * (columns - 1)) * b.length_m;
    b.y_m = y_m + (r - 0.5 * (rows - 1)) * b.width_m;
    b.z_m = 0.5 * b.height_m;
    out.push_back(b);
  }
  return out;
}

std::vector<BoxLoad> massBox(double mass_kg, double x_m, double y_m, double length_m, double width_m, double height_m) {
  requireFinite(mass_kg, "massBox.mass_kg");
  if (mass_kg < 0) throw InvalidInput("massBox.mass_kg", formatNumber(mass_kg), ">= 0");
  if (mass_kg == 0) return {};
  BoxLoad b;
  b.mass_kg = mass_kg;
  b.length_m = length_m;
  b.width_m = width_m;
  b.height_m = height_m;
  b.x_m = x_m;
  b.y_m = y_m;
  b.z_m = 0.5 * height_m;
  return {b};
}

Side passSide(const std::vector<double>& xs, const std::vector<double>& ys, double ox, double oy, double reach_m) {
  if (xs.size() != ys.size()) throw InvalidInput("passSide", std::to_string(xs.size()) + " x values", std::to_string(ys.size()) + " (as many as y values)");
  double best = std::numeric_limits<double>::infinity();
  Side side = Side::kNone;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double d = std::abs(xs[i] - ox);
    if (d < best && d <= reach_m) {
      best = d;
      side = ys[i] > oy ? Side::kLeft : Side::kRight;
    }
  }
  return side;
}

}  // namespace edwa
