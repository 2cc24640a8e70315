#pragma once
// Line of sight on the occupancy grid between world points and between graph vertices (the
// paper's isVisible and visibleNodes), and locating a person at a vertex they can see.
#include <cstdint>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg {

struct VisibilityOptions {
  double max_range = kInfinity;  // visible only when euclidean distance < max_range (strict)
  bool unknown_blocks = true;    // unknown (-1) cells block sight (the authors' choice)
};

// Calls visit(x, y) for each cell of the Bresenham line from a's cell to b's cell, endpoints
// included, in order; stops early when visit returns false. Returns true when it reached b's
// cell. Cells may lie outside the grid (visit decides what that means).
template <class Visit>
bool walkLineCells(const OccupancyGrid& grid, const Point2& a, const Point2& b, Visit&& visit) {
  const Cell c0 = grid.worldToCell(a);
  const Cell c1 = grid.worldToCell(b);
  int x = c0.x, y = c0.y;
  const int dx = c1.x > c0.x ? c1.x - c0.x : c0.x - c1.x;
  const int dy = -(c1.y > c0.y ? c1.y - c0.y : c0.y - c1.y);
  const int sx = c0.x < c1.x ? 1 : -1, sy = c0.y < c1.y ? 1 : -1;
  int err = dx + dy;
  while (true) {
    if (!visit(x, y)) return false;
    if (x == c1.x && y == c1.y) return true;
    const int e2 = 2 * err;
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
