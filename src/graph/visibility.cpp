#include "multi_robot_guidance/graph/visibility.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <limits>

namespace mrg {

void checkGraphWithinMap(const Graph& g, const OccupancyGrid& grid, const std::string& graph_name,
                         const std::string& map_name) {
  const double x0 = grid.origin_x - kGraphMapMargin, x1 = grid.origin_x + grid.widthMetres() + kGraphMapMargin;
  const double y0 = grid.origin_y - kGraphMapMargin, y1 = grid.origin_y + grid.heightMetres() + kGraphMapMargin;
  for (size_t i = 0; i < g.numVertices(); ++i) {
    const Vertex& v = g.vertices()[i];
    // Written so that NaN fails too.
    if (!(v.x >= x0 && v.x <= x1 && v.y >= y0 && v.y <= y1)) {
      char where[160];
      std::snprintf(where, sizeof(where), "(%g, %g) lies more than %g m outside the map's extent x %g..%g, y %g..%g",
                    v.x, v.y, kGraphMapMargin, x0 + kGraphMapMargin, x1 - kGraphMapMargin,
                    y0 + kGraphMapMargin, y1 - kGraphMapMargin);
      throw std::invalid_argument(graph_name + ": vertex " + std::to_string(i) + " at " + where +
                                  " (map " + map_name + ")");
    }
  }
}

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
