#include "energy_dwa_local_planner/map/occupancy_map.hpp"

#include <cmath>

#include <opencv2/imgcodecs.hpp>

#include "energy_dwa_local_planner/common/invalid_input.hpp"
#include "energy_dwa_local_planner/common/yaml_reader.hpp"
#include "energy_dwa_local_planner/dynamics/physical_ranges.hpp"

namespace edwa {
namespace {

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace

OccupancyMap::OccupancyMap(int width, int height, double resolution_m, double origin_x_m,
                           double origin_y_m, std::vector<Cell> cells)
    : width_(width), height_(height), resolution_m_(resolution_m), origin_x_m_(origin_x_m),
      origin_y_m_(origin_y_m), cells_(std::move(cells)), source_("<in memory>") {
  requirePositive(resolution_m_, "map.resolution");
  requireInRange(origin_x_m_, -physical_range::kMaxMapCoordinateM, physical_range::kMaxMapCoordinateM, "map.origin.x");
  requireInRange(origin_y_m_, -physical_range::kMaxMapCoordinateM, physical_range::kMaxMapCoordinateM, "map.origin.y");
  if (width_ <= 0 || height_ <= 0 || cells_.size() != static_cast<std::size_t>(width_) * height_)
    throw InvalidInput("map.cells", std::to_string(cells_.size()) + " cells",
                       std::to_string(width_) + " × " + std::to_string(height_) + " cells");
}

OccupancyMap OccupancyMap::load(const std::string& yaml_path) {
  const YamlReader y = YamlReader::fromFile(yaml_path);
  y.allowOnly({"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  OccupancyMap map;
  map.source_ = yaml_path;
  map.resolution_m_ = y.number("resolution");
  requirePositive(map.resolution_m_, y.where("resolution"));
  const std::vector<double> pose = y.numbers("origin", 3);
  if (std::abs(pose[2]) > 1e-9)
    throw InvalidInput(y.where("origin[2]"), formatNumber(pose[2]), "0 (rotated maps are not supported)");
  map.origin_x_m_ = pose[0];
  map.origin_y_m_ = pose[1];
  requireInRange(pose[0], -physical_range::kMaxMapCoordinateM, physical_range::kMaxMapCoordinateM, y.where("origin[0]"));
  requireInRange(pose[1], -physical_range::kMaxMapCoordinateM, physical_range::kMaxMapCoordinateM, y.where("origin[1]"));
  const bool negate = y.number("negate", 0.0) != 0.0;
  const double occupied_thresh = y.number("occupied_thresh", 0.65);
  const double free_thresh = y.number("free_thresh", 0.196);
  requireInRange(occupied_thresh, 0.0, 1.0, y.where("occupied_thresh"));
  requireInRange(free_thresh, 0.0, occupied_thresh, y.where("free_thresh"));
  const std::string mode = y.text("mode", "trinary");
  if (mode != "trinary" && mode != "scale" && mode != "raw")
    throw InvalidInput(y.where("mode"), "'" + mode + "'", "trinary, scale or raw");

  std::string image = y.text("image");
  if (image.empty() || image[0] != '/') image = directoryOf(yaml_path) + "/" + image;
  const cv::Mat pixels = cv::imread(image, cv::IMREAD_GRAYSCALE);
  if (pixels.empty()) throw InvalidInput(y.where("image"), "'" + image + "'", "a readable PGM or PNG image");

  map.width_ = pixels.cols;
  map.height_ = pixels.rows;
  map.cells_.resize(static_cast<std::size_t>(map.width_) * map.height_);
  for (int row = 0; row < pixels.rows; ++row) {
    const int j = pixels.rows - 1 - row;  // image top row is the map's highest y
    for (int i = 0; i < pixels.cols; ++i) {
      const double value = pixels.at<std::uint8_t>(row, i);
      Cell cell;
      if (mode == "raw") {
        cell = value >= 100 ? Cell::kOccupied : Cell::kFree;  // raw: value is the occupancy 0-100
      } else {
        const double p = negate ? value / 255.0 : (255.0 - value) / 255.0;  // map_server's rule
        cell = p > occupied_thresh ? Cell::kOccupied : (p < free_thresh ? Cell::kFree : Cell::kUnknown);
      }
      map.cells_[static_cast<std::size_t>(j) * map.width_ + i] = cell;
    }
  }
  return map;
}

int OccupancyMap::cellX(double x_m) const {
  return static_cast<int>(std::floor((x_m - origin_x_m_) / resolution_m_));
}

int OccupancyMap::cellY(double y_m) const {
  return static_cast<int>(std::floor((y_m - origin_y_m_) / resolution_m_));
}

bool OccupancyMap::occupiedAt(double x_m, double y_m) const {
  const int i = cellX(x_m), j = cellY(y_m);
  return !inside(i, j) || occupied(i, j);
}

std::string OccupancyMap::bodyProblem(const Pose2D& pose, double length_m, double width_m) const {
  const auto point = [](double x, double y) { return "(" + formatNumber(x) + ", " + formatNumber(y) + ")"; };
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const double hl = 0.5 * length_m, hw = 0.5 * width_m;
  const double reach_x = std::abs(c) * hl + std::abs(s) * hw, reach_y = std::abs(s) * hl + std::abs(c) * hw;
  const double x0 = origin_x_m_, x1 = origin_x_m_ + width_ * resolution_m_;
  const double y0 = origin_y_m_, y1 = origin_y_m_ + height_ * resolution_m_;
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.yaw_rad) || pose.x_m - reach_x < x0 ||
      pose.x_m + reach_x > x1 || pose.y_m - reach_y < y0 || pose.y_m + reach_y > y1)
    return "the body reaches outside the map, which spans [" + formatNumber(x0) + ", " + formatNumber(x1) + "] x [" +
           formatNumber(y0) + ", " + formatNumber(y1) + "] m";
  for (int j = std::max(0, cellY(pose.y_m - reach_y)); j <= std::min(height_ - 1, cellY(pose.y_m + reach_y)); ++j)
    for (int i = std::max(0, cellX(pose.x_m - reach_x)); i <= std::min(width_ - 1, cellX(pose.x_m + reach_x)); ++i) {
      if (!occupied(i, j)) continue;
      const double dx = centerX(i) - pose.x_m, dy = centerY(j) - pose.y_m;
      if (std::abs(c * dx + s * dy) <= hl && std::abs(-s * dx + c * dy) <= hw)
        return "the body covers the occupied map cell at " + point(centerX(i), centerY(j)) + " m";
    }
  return "";
}

std::vector<OccupancyMap::CellRect> OccupancyMap::occupiedRectangles() const {
  std::vector<CellRect> done;
  std::vector<CellRect> open;  // runs of the previous row that may still grow upward
  for (int j = 0; j < height_; ++j) {
    std::vector<CellRect> runs;
    for (int i = 0; i < width_;) {
      if (!occupied(i, j)) { ++i; continue; }
      const int start = i;
      while (i < width_ && occupied(i, j)) ++i;
      runs.push_back({start, j, i - 1, j});
    }
    std::vector<CellRect> next;
    std::size_t k = 0;
    for (CellRect run : runs) {
      // A run exactly as wide as one of the previous row's open rectangles extends it.
      while (k < open.size() && open[k].i0 < run.i0) done.push_back(open[k++]);
      if (k < open.size() && open[k].i0 == run.i0 && open[k].i1 == run.i1) {
        run.j0 = open[k++].j0;
      }
      next.push_back(run);
    }
    while (k < open.size()) done.push_back(open[k++]);
    open = std::move(next);
  }
  done.insert(done.end(), open.begin(), open.end());
  return done;
}

}  // namespace edwa
