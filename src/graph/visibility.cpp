#include "multi_robot_guidance/graph/visibility.h"

#include <cmath>
#include <limits>

namespace mrg {

bool isVisible(const OccupancyGrid& grid, const Point2& a, const Point2& b,
               const VisibilityOptions& options) {
  if (options.max_range < kInfinity && std::hypot(b.x - a.x, b.y - a.y) >= options.max_range) {
    return false;
  }
  return walkLineCells(grid, a, b, [&](int x, int y) {
    return !blocksSight(grid, x, y, options.unknown_blocks);
  });
}

VisibilityTable::VisibilityTable(const Graph& g, const OccupancyGrid& grid,
                                 const VisibilityOptions& options)
    : n_(g.numVertices()), bits_(n_ * n_, 0), lists_(n_) {
  for (size_t u = 0; u < n_; ++u) {
    bits_[u * n_ + u] = 1;
    for (size_t v = u + 1; v < n_; ++v) {
      const bool vis = isVisible(grid, g.position(static_cast<VertexId>(u)),
                                 g.position(static_cast<VertexId>(v)), options);
      bits_[u * n_ + v] = bits_[v * n_ + u] = vis ? 1 : 0;
    }
  }
  for (size_t u = 0; u < n_; ++u) {
    for (size_t v = 0; v < n_; ++v) {
      if (bits_[u * n_ + v]) lists_[u].push_back(static_cast<VertexId>(v));
    }
  }
}

VertexId locateVertex(const Graph& g, const OccupancyGrid& grid, const Point2& p,
                      const VisibilityOptions& options) {
  VertexId best = kNoVertex;
  double best_d = kInfinity;
  for (size_t i = 0; i < g.numVertices(); ++i) {
    const Point2 q = g.position(static_cast<VertexId>(i));
    const double d = std::hypot(q.x - p.x, q.y - p.y);
    if (d < best_d && isVisible(grid, p, q, options)) { best_d = d; best = static_cast<VertexId>(i); }
  }
  return best == kNoVertex ? nearestVertex(g, p) : best;
}

}  // namespace mrg
