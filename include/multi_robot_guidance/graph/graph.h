#pragma once
// The topological graph G = (V, E) and the graph functions of the paper: nodeAngle,
// euclidDist, pathDist (Dijkstra), adjacentNodes, visibleNodes (isVisible on the grid), and
// mapping a world point to a vertex. Vertex ids are dense: 0 .. numVertices()-1.
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg {

using VertexId = int;
constexpr VertexId kNoVertex = -1;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Vertex {
  double x = 0.0;     // world metres
  double y = 0.0;
  double size = 0.0;  // area of the underlying region in m^2; 0 where unknown (loaded graphs)
};

class Graph {
 public:
  VertexId addVertex(double x, double y, double size = 0.0);
  // Undirected; self loops and duplicates are ignored. Throws std::out_of_range on bad ids.
  void addEdge(VertexId a, VertexId b);
  void removeEdge(VertexId a, VertexId b);
  bool hasEdge(VertexId a, VertexId b) const;

  size_t numVertices() const { return vertices_.size(); }
  size_t numEdges() const;
  bool contains(VertexId v) const { return v >= 0 && static_cast<size_t>(v) < vertices_.size(); }
  const Vertex& vertex(VertexId v) const { return vertices_.at(static_cast<size_t>(v)); }
  Vertex& vertex(VertexId v) { return vertices_.at(static_cast<size_t>(v)); }
  Point2 position(VertexId v) const { return Point2{vertex(v).x, vertex(v).y}; }
  // adjacentNodes(v), sorted by id.
  const std::vector<VertexId>& adjacentNodes(VertexId v) const {
    return adjacency_.at(static_cast<size_t>(v));
  }
  const std::vector<Vertex>& vertices() const { return vertices_; }

  // Keeps only the vertices in `keep` (in the order given), renumbering them 0..k-1 and
  // dropping edges to removed vertices. Returns old id -> new id (kNoVertex when removed).
  std::vector<VertexId> keepVertices(const std::vector<VertexId>& keep);

  // Connected components, largest first; each sorted by id.
  std::vector<std::vector<VertexId>> connectedComponents() const;

  // A 64-bit FNV-1a hash of vertex positions (to 1e-6 m) and edges, used by policy files to
  // recognise the graph they were solved for.
  uint64_t hash() const;

 private:
  std::vector<Vertex> vertices_;
  std::vector<std::vector<VertexId>> adjacency_;
};

double euclidDist(const Graph& g, VertexId u, VertexId v);
// Angle of the direction u -> v: atan2(v.y - u.y, v.x - u.x) (the paper writes arctan).
double nodeAngle(const Graph& g, VertexId u, VertexId v);

// Dijkstra over Euclidean edge lengths from `source`; kInfinity where unreachable.
std::vector<double> shortestPathDistances(const Graph& g, VertexId source);
double pathDist(const Graph& g, VertexId u, VertexId v);
// Vertices of a shortest path u .. v (inclusive); empty when unreachable. Ties between equal
// paths go to the lower predecessor id, so the result is deterministic.
std::vector<VertexId> shortestPath(const Graph& g, VertexId u, VertexId v);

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
bool blocksSight(const OccupancyGrid& grid, int x, int y, bool unknown_blocks);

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

// The vertex nearest to `p` by Euclidean distance (kNoVertex for an empty graph).
VertexId nearestVertex(const Graph& g, const Point2& p);
// The vertex a person standing at `p` is at: the nearest vertex that `p` can see, or the
// nearest vertex at all when none is visible (kNoVertex for an empty graph).
VertexId locateVertex(const Graph& g, const OccupancyGrid& grid, const Point2& p,
                      const VisibilityOptions& options = {});

}  // namespace mrg
