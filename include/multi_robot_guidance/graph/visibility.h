#pragma once
// Line of sight on the occupancy grid between world points and between graph vertices (the
// paper's isVisible and visibleNodes), and locating a person at a vertex they can see.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg {

// How far (m) outside the map's extent a graph vertex may lie. A graph built from the map has
// its vertices on free cells, inside it; a hand-made graph, or one whose map was later cropped,
// may lie a little outside. 10 m is more than any such cropping and still catches a vertex in
// the wrong frame or units (or 1e8 m), whose lines of sight would walk far beyond the map.
constexpr double kGraphMapMargin = 10.0;

// Throws std::invalid_argument, naming both files and the first such vertex, when a vertex of
// `g` lies more than kGraphMapMargin outside the extent of `grid` (or is not finite).
void checkGraphWithinMap(const Graph& g, const OccupancyGrid& grid, const std::string& graph_name,
                         const std::string& map_name);

struct VisibilityOptions {
  double max_range = kInfinity;  // visible only when euclidean distance < max_range (strict)
  bool unknown_blocks = true;    // unknown (-1) cells block sight (the authors' choice)
};

// Cells a line walk may visit: those at most this many cells plus the map's larger side
// outside the grid (walkLineCells). Wider than the region vertices are allowed in
// (kGraphMapMargin), so every line between vertices of an accepted graph is walked whole.
inline int64_t walkBoxMargin(const OccupancyGrid& grid) {
  return static_cast<int64_t>(std::ceil(2.0 * kGraphMapMargin / grid.resolution)) +
         std::max(grid.width, grid.height) + 1;
}

// Calls visit(x, y) for each cell of the Bresenham line from a's cell to b's cell, endpoints
// included, in order; stops early when visit returns false. Returns true when it reached b's
// cell. Cells may lie outside the grid (visit decides what that means), but only within
// walkBoxMargin of it: the walk ends (returning false) before the first cell farther off, and
// a non-finite point has no cell (no visit, false). So it takes at most a few times the map's
// size in steps for any input; the arithmetic is 64-bit, with cell coordinates clamped to
// +-2^52 first, so nothing overflows.
template <class Visit>
bool walkLineCells(const OccupancyGrid& grid, const Point2& a, const Point2& b, Visit&& visit) {
  static constexpr double kCellLimit = 4503599627370496.0;  // 2^52
  auto cellOf = [&grid](double w, double origin, int64_t& out) {
    const double c = std::floor((w - origin) / grid.resolution);
    if (!std::isfinite(c)) return false;
    out = static_cast<int64_t>(std::max(-kCellLimit, std::min(kCellLimit, c)));
    return true;
  };
  int64_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (!cellOf(a.x, grid.origin_x, x0) || !cellOf(a.y, grid.origin_y, y0) ||
      !cellOf(b.x, grid.origin_x, x1) || !cellOf(b.y, grid.origin_y, y1)) {
    return false;
  }
  const int64_t margin = walkBoxMargin(grid);
  auto inBox = [&](int64_t x, int64_t y) {
    return x >= -margin && x < grid.width + margin && y >= -margin && y < grid.height + margin;
  };
  // A Bresenham line stays inside its endpoints' bounding box: with both ends in the box (every
  // line of an accepted graph) no cell needs the check, and the walk runs in int as it always
  // did (the box is a few map sizes wide); only a line with a far-off end checks every cell.
  if (inBox(x0, y0) && inBox(x1, y1)) {
    int x = static_cast<int>(x0), y = static_cast<int>(y0);
    const int ex = static_cast<int>(x1), ey = static_cast<int>(y1);
    const int dx = ex > x ? ex - x : x - ex;
    const int dy = -(ey > y ? ey - y : y - ey);
    const int sx = x < ex ? 1 : -1, sy = y < ey ? 1 : -1;
    int err = dx + dy;
    while (true) {
      if (!visit(x, y)) return false;
      if (x == ex && y == ey) return true;
      const int e2 = 2 * err;
      if (e2 >= dy) { err += dy; x += sx; }
      if (e2 <= dx) { err += dx; y += sy; }
    }
  }
  int64_t x = x0, y = y0;
  const int64_t dx = x1 > x0 ? x1 - x0 : x0 - x1;
  const int64_t dy = -(y1 > y0 ? y1 - y0 : y0 - y1);
  const int64_t sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int64_t err = dx + dy;
  while (true) {
    if (!inBox(x, y)) return false;
    if (!visit(static_cast<int>(x), static_cast<int>(y))) return false;
    if (x == x1 && y == y1) return true;
    const int64_t e2 = 2 * err;
    if (e2 >= dy) { err += dy; x += sx; }
    if (e2 <= dx) { err += dx; y += sy; }
  }
}

// Whether cell (x, y) blocks sight: outside the map, occupied, or unknown when unknown_blocks.
// Inline: it is the inner step of every line-of-sight walk (the nudge pass calls it millions of
// times), and a call per cell made the graph build's speed depend on where the linker put it.
inline bool blocksSight(const OccupancyGrid& grid, int x, int y, bool unknown_blocks) {
  if (!grid.inBounds(x, y)) return true;
  const int8_t value = grid.at(x, y);
  return value != kCellFree && (value != kCellUnknown || unknown_blocks);
}

// Line of sight on the grid: the Bresenham line between the two points' cells, endpoints
// included; blocked by any occupied cell (and by unknown cells when unknown_blocks), and by
// leaving the map.
bool isVisible(const OccupancyGrid& grid, const Point2& a, const Point2& b,
               const VisibilityOptions& options = {});

// isVisible for every pair of vertices, computed once per (graph, grid, options).
class VisibilityTable {
 public:
  VisibilityTable() = default;
  VisibilityTable(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& options = {});
  bool visible(VertexId u, VertexId v) const {
    return bits_[static_cast<size_t>(u) * n_ + static_cast<size_t>(v)] != 0;
  }
  // visibleNodes(v), sorted by id; contains v itself.
  const std::vector<VertexId>& visibleNodes(VertexId v) const {
    return lists_.at(static_cast<size_t>(v));
  }
  size_t size() const { return n_; }

 private:
  size_t n_ = 0;
  std::vector<uint8_t> bits_;
  std::vector<std::vector<VertexId>> lists_;
};

// The vertex a person standing at `p` is at: the nearest vertex that `p` can see, or the
// nearest vertex at all when none is visible (kNoVertex for an empty graph).
VertexId locateVertex(const Graph& g, const OccupancyGrid& grid, const Point2& p,
                      const VisibilityOptions& options = {});

}  // namespace mrg
