// OccupancyMap: a map_server-style map (YAML + PGM/PNG image) loaded with OpenCV.
// Row 0 of `occupied()` is the *bottom* row of the image (y grows up, REP-103), so cell (i, j)
// covers x ∈ [origin_x + i·res, origin_x + (i+1)·res), y likewise with j.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "energy_dwa_local_planner/common/pose2d.hpp"

namespace edwa {

class OccupancyMap {
 public:
  enum class Cell : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

  // Reads a map_server YAML (image, resolution, origin, negate, occupied_thresh, free_thresh,
  // optional mode: trinary|scale|raw as map_server). Throws InvalidInput naming file and field.
  static OccupancyMap load(const std::string& yaml_path);
  // A map built in code: `cells` is width × height, row-major from the bottom row.
  OccupancyMap(int width, int height, double resolution_m, double origin_x_m, double origin_y_m,
               std::vector<Cell> cells);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_m_; }
  double originX() const { return origin_x_m_; }
  double originY() const { return origin_y_m_; }
  Cell at(int i, int j) const { return cells_[static_cast<std::size_t>(j) * width_ + i]; }
  bool occupied(int i, int j) const { return at(i, j) == Cell::kOccupied; }
  bool inside(int i, int j) const { return i >= 0 && j >= 0 && i < width_ && j < height_; }
  // Cell of a world point (may be outside the map: check inside()).
  int cellX(double x_m) const;
  int cellY(double y_m) const;
  double centerX(int i) const { return origin_x_m_ + (i + 0.5) * resolution_m_; }
  double centerY(int j) const { return origin_y_m_ + (j + 0.5) * resolution_m_; }
  // Occupied at a world point; outside the map counts as occupied.
  bool occupiedAt(double x_m, double y_m) const;
  // Why a body of `length_m` × `width_m` centred on `pose` (x along its yaw) cannot stand there:
  // part of it is outside the map, or it covers an occupied cell (named); "" when it can. The one
  // check of start poses (SgvSimulator::reset) and goals (planner_node).
  std::string bodyProblem(const Pose2D& pose, double length_m, double width_m) const;
  const std::vector<Cell>& cells() const { return cells_; }
  const std::string& source() const { return source_; }

  // Axis-aligned rectangles (in cells) covering the occupied cells exactly, merged greedily
  // along rows then across rows: few static collision boxes instead of one per cell.
  struct CellRect {
    int i0, j0, i1, j1;  // inclusive bounds
  };
  std::vector<CellRect> occupiedRectangles() const;

 private:
  OccupancyMap() = default;
  int width_ = 0;
  int height_ = 0;
  double resolution_m_ = 0.05;
  double origin_x_m_ = 0.0;
  double origin_y_m_ = 0.0;
  std::vector<Cell> cells_;
  std::string source_;
};

}  // namespace edwa
