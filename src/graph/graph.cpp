#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/util/hash.h"

// vector_as_graph.hpp first: the algorithms find its out_edges / num_vertices only when declared
// before them.
#include <boost/graph/vector_as_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths_no_color_map.hpp>
#include <boost/property_map/function_property_map.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>

namespace mrg {

VertexId Graph::addVertex(double x, double y, double size) {
  vertices_.push_back(Vertex{x, y, size});
  adjacency_.emplace_back();
  return static_cast<VertexId>(vertices_.size() - 1);
}

void Graph::addEdge(VertexId a, VertexId b) {
  if (!contains(a) || !contains(b)) throw std::out_of_range("Graph::addEdge: unknown vertex");
  if (a == b || hasEdge(a, b)) return;
  auto insert_sorted = [](std::vector<VertexId>& list, VertexId v) {
    list.insert(std::upper_bound(list.begin(), list.end(), v), v);
  };
  insert_sorted(adjacency_[static_cast<size_t>(a)], b);
  insert_sorted(adjacency_[static_cast<size_t>(b)], a);
}

void Graph::removeEdge(VertexId a, VertexId b) {
  if (!contains(a) || !contains(b)) return;
  auto erase = [](std::vector<VertexId>& list, VertexId v) {
    auto it = std::lower_bound(list.begin(), list.end(), v);
    if (it != list.end() && *it == v) list.erase(it);
  };
  erase(adjacency_[static_cast<size_t>(a)], b);
  erase(adjacency_[static_cast<size_t>(b)], a);
}

bool Graph::hasEdge(VertexId a, VertexId b) const {
  if (!contains(a) || !contains(b)) return false;
  const auto& list = adjacency_[static_cast<size_t>(a)];
  return std::binary_search(list.begin(), list.end(), b);
}

size_t Graph::numEdges() const {
  size_t twice = 0;
  for (const auto& list : adjacency_) twice += list.size();
  return twice / 2;
}

std::vector<VertexId> Graph::keepVertices(const std::vector<VertexId>& keep) {
  std::vector<VertexId> old_to_new(vertices_.size(), kNoVertex);
  for (size_t i = 0; i < keep.size(); ++i) old_to_new.at(static_cast<size_t>(keep[i])) = static_cast<VertexId>(i);
  Graph result;
  for (VertexId old_id : keep) {
    const Vertex& v = vertices_[static_cast<size_t>(old_id)];
    result.addVertex(v.x, v.y, v.size);
  }
  for (VertexId old_id : keep) {
    for (VertexId nb : adjacency_[static_cast<size_t>(old_id)]) {
      VertexId a = old_to_new[static_cast<size_t>(old_id)];
      VertexId b = old_to_new[static_cast<size_t>(nb)];
      if (b != kNoVertex) result.addEdge(a, b);
    }
  }
  *this = std::move(result);
  return old_to_new;
}

std::vector<std::vector<VertexId>> Graph::connectedComponents() const {
  std::vector<int> component(vertices_.size(), -1);
  std::vector<std::vector<VertexId>> components;
  for (size_t start = 0; start < vertices_.size(); ++start) {
    if (component[start] >= 0) continue;
    const int c = static_cast<int>(components.size());
    components.emplace_back();
    std::vector<VertexId> stack{static_cast<VertexId>(start)};
    component[start] = c;
    while (!stack.empty()) {
      VertexId v = stack.back();
      stack.pop_back();
      components[static_cast<size_t>(c)].push_back(v);
      for (VertexId nb : adjacency_[static_cast<size_t>(v)]) {
        if (component[static_cast<size_t>(nb)] < 0) {
          component[static_cast<size_t>(nb)] = c;
          stack.push_back(nb);
        }
      }
    }
    std::sort(components.back().begin(), components.back().end());
  }
  std::stable_sort(components.begin(), components.end(),
                   [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return components;
}

uint64_t Graph::hash() const {
  uint64_t h = kFnvRecordSeed;
  auto mix = [&h](int64_t value) { h = fnv1a64Int(value, h); };
  mix(static_cast<int64_t>(vertices_.size()));
  for (size_t i = 0; i < vertices_.size(); ++i) {
    mix(std::llround(vertices_[i].x * 1e6));
    mix(std::llround(vertices_[i].y * 1e6));
    mix(static_cast<int64_t>(adjacency_[i].size()));
    for (VertexId nb : adjacency_[i]) mix(nb);
  }
  return h;
}

double euclidDist(const Graph& g, VertexId u, VertexId v) {
  const Vertex& a = g.vertex(u);
  const Vertex& b = g.vertex(v);
  return std::hypot(b.x - a.x, b.y - a.y);
}

double nodeAngle(const Graph& g, VertexId u, VertexId v) {
  const Vertex& a = g.vertex(u);
  const Vertex& b = g.vertex(v);
  return std::atan2(b.y - a.y, b.x - a.x);
}

bool edgesCross(const Graph& g, VertexId a, VertexId b, VertexId c, VertexId d) {
  if (a == c || a == d || b == c || b == d) return false;
  const Vertex &pa = g.vertex(a), &pb = g.vertex(b), &pc = g.vertex(c), &pd = g.vertex(d);
  const auto orient = [](const Vertex& p, const Vertex& q, const Vertex& r) {
    return (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
  };
  const double d1 = orient(pc, pd, pa), d2 = orient(pc, pd, pb), d3 = orient(pa, pb, pc), d4 = orient(pa, pb, pd);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

std::string unreachableReason(const Graph& g, VertexId start, VertexId goal) {
  const auto components = g.connectedComponents();
  size_t start_size = 0, goal_size = 0;
  bool together = false;
  for (const auto& c : components) {
    const bool has_start = std::binary_search(c.begin(), c.end(), start);
    const bool has_goal = std::binary_search(c.begin(), c.end(), goal);
    together |= has_start && has_goal;
    if (has_start) start_size = c.size();
    if (has_goal) goal_size = c.size();
  }
  if (together) return "";
  return "start node " + std::to_string(start) + " and goal node " + std::to_string(goal) +
         " are in different parts of the graph (connected components of " + std::to_string(start_size) +
         " and " + std::to_string(goal_size) + " vertices, of " + std::to_string(components.size()) +
         "): guidance works within one part";
}

std::vector<double> shortestPathDistances(const Graph& g, VertexId source) {
  // Boost.Graph's Dijkstra on the adjacency lists (a std::vector of id lists is a Boost graph:
  // vector_as_graph.hpp) with Euclidean edge lengths. Alone it is ~10% slower than the former
  // hand-written queue (map1, from every source: 156 vs 142 us thread CPU; Boost evaluates each
  // length twice), which no benchmark table shows (bench_graph_build CPU, bench_pipeline and
  // bench_value_iteration unchanged within noise).
  using Lists = std::vector<std::vector<VertexId>>;
  using Edge = boost::graph_traits<Lists>::edge_descriptor;
  std::vector<double> dist(g.numVertices(), kInfinity);
  if (!g.contains(source)) return dist;
  dist[static_cast<size_t>(source)] = 0.0;
  boost::dijkstra_shortest_paths_no_color_map_no_init(
      g.adjacencyLists(), source, boost::dummy_property_map(),
      boost::make_iterator_property_map(dist.begin(), boost::identity_property_map()),
      boost::make_function_property_map<Edge>([&g](const Edge& e) { return euclidDist(g, e.first, e.second); }),
      boost::identity_property_map(), std::less<double>(), std::plus<double>(), kInfinity, 0.0,
      boost::dijkstra_visitor<>());
  return dist;
}

double pathDist(const Graph& g, VertexId u, VertexId v) {
  return shortestPathDistances(g, u).at(static_cast<size_t>(v));
}

std::vector<VertexId> shortestPath(const Graph& g, VertexId u, VertexId v) {
  const std::vector<double> dist = shortestPathDistances(g, u);
  if (!g.contains(v) || dist[static_cast<size_t>(v)] == kInfinity) return {};
  // Back from v: the predecessor is the lowest-id neighbour w on a shortest path, i.e. with
  // dist[w] + |w cur| == dist[cur] (the same sum Dijkstra compared), so ties go to the lower id.
  // A vertex already on the path is never taken again: with a zero-length edge (two vertices
  // at one position), or a length absorbed in a huge distance, two neighbours can be each
  // other's predecessor, and the walk would go round them for ever. On a graph of positive,
  // representable lengths dist strictly falls along the walk, so the rule changes nothing there.
  std::vector<VertexId> path{v};
  std::vector<char> on_path(g.numVertices(), 0);
  on_path[static_cast<size_t>(v)] = 1;
  for (VertexId cur = v; cur != u;) {
    const double d = dist[static_cast<size_t>(cur)];
    const auto& adj = g.adjacentNodes(cur);
    const auto pred = std::find_if(adj.begin(), adj.end(), [&](VertexId w) {
      return !on_path[static_cast<size_t>(w)] && dist[static_cast<size_t>(w)] + euclidDist(g, w, cur) == d;
    });
    if (pred == adj.end()) {
      throw std::logic_error("shortestPath " + std::to_string(u) + " -> " + std::to_string(v) +
                             ": vertex " + std::to_string(cur) +
                             " has no predecessor on a shortest path that is not already on it "
                             "(edge lengths of 0, or lost in rounding at huge coordinates)");
    }
    cur = *pred;
    on_path[static_cast<size_t>(cur)] = 1;
    path.push_back(cur);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

VertexId nearestVertex(const Graph& g, const Point2& p) {
  VertexId best = kNoVertex;
  double best_d = kInfinity;
  for (size_t i = 0; i < g.numVertices(); ++i) {
    const double d = std::hypot(g.vertices()[i].x - p.x, g.vertices()[i].y - p.y);
    if (d < best_d) { best_d = d; best = static_cast<VertexId>(i); }
  }
  return best;
}

}  // namespace mrg
