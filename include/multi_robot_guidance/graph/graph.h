#pragma once
// The topological graph G = (V, E) and the graph functions of the paper: nodeAngle,
// euclidDist, pathDist (Dijkstra), adjacentNodes, and the vertex nearest a point. Vertex ids
// are dense: 0 .. numVertices()-1. Line of sight on the map (isVisible, visibleNodes) is in
// visibility.h.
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
  // adjacentNodes of every vertex, by id (a Boost graph through boost/graph/vector_as_graph.hpp).
  const std::vector<std::vector<VertexId>>& adjacencyLists() const { return adjacency_; }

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

// Whether segments a-b and c-d (vertex positions) cross at a point inside both: false when they
// share an end, touch or overlap collinearly. Crossing edges are what makes an open hall's
// graph unreadable (graph_sanity.h counts them; the builder's crossing pass removes them).
bool edgesCross(const Graph& g, VertexId a, VertexId b, VertexId c, VertexId d);

// Dijkstra (Boost.Graph) over Euclidean edge lengths from `source`; kInfinity where unreachable.
std::vector<double> shortestPathDistances(const Graph& g, VertexId source);
double pathDist(const Graph& g, VertexId u, VertexId v);
// "" when `goal` can be reached from `start`; else why not, for the refusals of guidance (which
// works within one connected part of a graph: a building's wings the map does not join):
// "start node S and goal node G are in different parts of the graph (connected components of
// A and B vertices, of C): guidance works within one part".
std::string unreachableReason(const Graph& g, VertexId start, VertexId goal);
// Vertices of a shortest path u .. v (inclusive); empty when unreachable. Ties between equal
// paths go to the lower predecessor id, so the result is deterministic.
std::vector<VertexId> shortestPath(const Graph& g, VertexId u, VertexId v);

// The vertex nearest to `p` by Euclidean distance (kNoVertex for an empty graph).
VertexId nearestVertex(const Graph& g, const Point2& p);
}  // namespace mrg
