#pragma once
// The occupancy grid every layer reads: cells, their states, and world <-> cell conversions.
//
// Conventions (written down once, as map_server and nav_msgs/OccupancyGrid use them):
//  - data is row-major starting at the lower-left cell: index = y * width + x, cell (0, 0) is
//    at `origin` (world metres), x grows along world +x, y along world +y. An image's row 0 is
//    the top of the map, so loaders flip rows.
//  - values: 0 free, 100 occupied, -1 unknown, 1..99 intermediate (scale mode). Only 0 is free:
//    the graph builder and visibility treat every other value as not walkable.
#include <cstdint>
#include <string>
#include <vector>

namespace mrg {

struct Cell {
  int x = 0;
  int y = 0;
  bool operator==(const Cell& o) const { return x == o.x && y == o.y; }
  bool operator!=(const Cell& o) const { return !(*this == o); }
};

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

constexpr int8_t kCellFree = 0;
constexpr int8_t kCellOccupied = 100;
constexpr int8_t kCellUnknown = -1;

struct OccupancyGrid {
  int width = 0;
  int height = 0;
  double resolution = 0.0;  // metres per cell
  double origin_x = 0.0;    // world position of the lower-left corner of cell (0, 0)
  double origin_y = 0.0;
  double origin_yaw = 0.0;  // kept for round trips; like map_server, conversions ignore it
  std::vector<int8_t> data;

  bool inBounds(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
  bool inBounds(const Cell& c) const { return inBounds(c.x, c.y); }
  int index(int x, int y) const { return y * width + x; }
  int8_t at(int x, int y) const { return data[static_cast<size_t>(index(x, y))]; }
  int8_t at(const Cell& c) const { return at(c.x, c.y); }
  bool isFree(int x, int y) const { return inBounds(x, y) && at(x, y) == kCellFree; }
  bool isFree(const Cell& c) const { return isFree(c.x, c.y); }

  // World point -> the cell containing it (may be out of bounds; check with inBounds).
  Cell worldToCell(double wx, double wy) const;
  Cell worldToCell(const Point2& p) const { return worldToCell(p.x, p.y); }
  // Cell -> world position of its centre.
  Point2 cellToWorld(int x, int y) const;
  Point2 cellToWorld(const Cell& c) const { return cellToWorld(c.x, c.y); }

  double widthMetres() const { return width * resolution; }
  double heightMetres() const { return height * resolution; }
  // How far (metres) a world point lies outside the map's rectangle: 0 inside or on its edge,
  // infinity for a non-finite point.
  double distanceOutside(const Point2& p) const;
  size_t countFree() const;
};

}  // namespace mrg
