// The five refinement passes, G0 -> G5 (docs/graph_generation.md, steps 7 to 11).
#include "multi_robot_guidance/topology/refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <utility>

namespace mrg {

Graph splitLargeRegions(const Graph& g0, const std::vector<CriticalPoint>& critical,
                        const std::vector<Door>& doors, const std::vector<VertexId>& vertex_of_region,
                        const OccupancyGrid& grid, const RefinementOptions& options, int* split_count) {
  const size_t n = g0.numVertices();
  std::vector<char> split(n, 0);
  int count = 0;
  for (size_t v = 0; v < n; ++v) {
    const auto degree = g0.adjacentNodes(static_cast<VertexId>(v)).size();
    if (g0.vertex(static_cast<VertexId>(v)).size > options.split_region_size &&
        static_cast<int>(degree) >= options.split_min_neighbours) {
      split[v] = 1;
      ++count;
    }
  }
  Graph g1;
  std::vector<VertexId> kept(n, kNoVertex);
  for (size_t v = 0; v < n; ++v) {
    if (split[v]) continue;
    const Vertex& vx = g0.vertex(static_cast<VertexId>(v));
    kept[v] = g1.addVertex(vx.x, vx.y, vx.size);
  }
  for (size_t v = 0; v < n; ++v) {
    if (split[v]) continue;
    for (VertexId u : g0.adjacentNodes(static_cast<VertexId>(v))) {
      if (!split[static_cast<size_t>(u)]) g1.addEdge(kept[v], kept[static_cast<size_t>(u)]);
    }
  }
  std::vector<std::vector<VertexId>> points_of(n);
  for (const Door& d : doors) {
    const VertexId a = vertex_of_region[static_cast<size_t>(d.region_a)];
    const VertexId b = vertex_of_region[static_cast<size_t>(d.region_b)];
    if (a == kNoVertex || b == kNoVertex) continue;
    const bool split_a = split[static_cast<size_t>(a)], split_b = split[static_cast<size_t>(b)];
    if (!split_a && !split_b) continue;
    const Point2 p = grid.cellToWorld(critical[d.critical_point].cell);
    const VertexId cp = g1.addVertex(p.x, p.y, 0.0);
    if (split_a) points_of[static_cast<size_t>(a)].push_back(cp);
    else g1.addEdge(cp, kept[static_cast<size_t>(a)]);
    if (split_b) points_of[static_cast<size_t>(b)].push_back(cp);
    else g1.addEdge(cp, kept[static_cast<size_t>(b)]);
  }
  for (const auto& points : points_of) {
    for (size_t i = 0; i < points.size(); ++i) {
      for (size_t j = i + 1; j < points.size(); ++j) g1.addEdge(points[i], points[j]);
    }
  }
  if (split_count) *split_count = count;
  return g1;
}

Graph removeDegreeTwoVertices(const Graph& g, const OccupancyGrid& grid,
                              const VisibilityOptions& visibility) {
  Graph work = g;
  const size_t n = g.numVertices();
  std::vector<char> removed(n, 0);
  bool changed = true;
  while (changed) {
    changed = false;
    for (size_t v = 0; v < n; ++v) {
      if (removed[v]) continue;
      const std::vector<VertexId> adjacent = work.adjacentNodes(static_cast<VertexId>(v));
      if (adjacent.size() != 2) continue;
      if (!isVisible(grid, work.position(adjacent[0]), work.position(adjacent[1]), visibility)) continue;
      work.removeEdge(static_cast<VertexId>(v), adjacent[0]);
      work.removeEdge(static_cast<VertexId>(v), adjacent[1]);
      work.addEdge(adjacent[0], adjacent[1]);
      removed[v] = 1;
      changed = true;
    }
  }
  std::vector<VertexId> keep;
  for (size_t v = 0; v < n; ++v) {
    if (!removed[v]) keep.push_back(static_cast<VertexId>(v));
  }
  work.keepVertices(keep);
  return work;
}

namespace {

// Whether moving vertex v from `current` to `p` brings it closer than `separation` to a vertex
// it sees from p, and nearer to that vertex than it was.
bool tooCloseToSeen(const Graph& g, const OccupancyGrid& grid, size_t v, const Point2& current,
                    const Point2& p, double separation, const VisibilityOptions& visibility) {
  for (size_t k = 0; k < g.numVertices(); ++k) {
    if (k == v) continue;
    const Point2 other = g.position(static_cast<VertexId>(k));
    const double d = std::hypot(p.x - other.x, p.y - other.y);
    if (d >= separation) continue;
    if (d >= std::hypot(current.x - other.x, current.y - other.y)) continue;
    if (isVisible(grid, p, other, visibility)) return true;
  }
  return false;
}

}  // namespace

namespace {

// Vertices in groups to merge: group_of per vertex, numbered in order of their smallest member.
struct Groups {
  std::vector<VertexId> group_of;
  std::vector<std::vector<VertexId>> members;
};

// The connected components of the close pairs (of the close edges when along_edges_only).
Groups closeGroups(const Graph& g, double distance, bool along_edges_only) {
  const size_t n = g.numVertices();
  std::vector<size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&parent](size_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  auto unite = [&](size_t a, size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  };
  for (size_t u = 0; u < n; ++u) {
    if (along_edges_only) {
      for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
        if (static_cast<size_t>(v) > u && euclidDist(g, static_cast<VertexId>(u), v) < distance) {
          unite(u, static_cast<size_t>(v));
        }
      }
    } else {
      for (size_t v = u + 1; v < n; ++v) {
        if (euclidDist(g, static_cast<VertexId>(u), static_cast<VertexId>(v)) < distance) unite(u, v);
      }
    }
  }
  Groups groups;
  groups.group_of.assign(n, kNoVertex);
  for (size_t v = 0; v < n; ++v) {
    const size_t root = find(v);
    if (groups.group_of[root] == kNoVertex) {
      groups.group_of[root] = static_cast<VertexId>(groups.members.size());
      groups.members.emplace_back();
    }
    groups.group_of[v] = groups.group_of[root];
    groups.members[static_cast<size_t>(groups.group_of[v])].push_back(static_cast<VertexId>(v));
  }
  return groups;
}

// The merged vertex of a group: at its members' mean, sizes added up.
Vertex mergedVertex(const Graph& g, const OccupancyGrid& grid, const std::vector<VertexId>& group,
                    const PlacementMask& allowed) {
  double x = 0, y = 0, size = 0;
  for (VertexId v : group) {
    x += g.vertex(v).x;
    y += g.vertex(v).y;
    size += g.vertex(v).size;
  }
  x /= static_cast<double>(group.size());
  y /= static_cast<double>(group.size());
  if (group.size() > 1 && !placeable(grid, allowed, grid.worldToCell(x, y))) {
    // The mean fell into an obstacle or next to one (e.g. the inside corner of an L): take the
    // member nearest it.
    VertexId best = group[0];
    double best_d = kInfinity;
    for (VertexId v : group) {
      const double d = std::hypot(g.vertex(v).x - x, g.vertex(v).y - y);
      if (d < best_d) {
        best_d = d;
        best = v;
      }
    }
    x = g.vertex(best).x;
    y = g.vertex(best).y;
  }
  Vertex merged;
  merged.x = x;
  merged.y = y;
  merged.size = size;
  return merged;
}

}  // namespace

Graph mergeCloseVertices(const Graph& g, const OccupancyGrid& grid, double distance,
                         bool along_edges_only, const PlacementMask& allowed) {
  const Groups groups = closeGroups(g, distance, along_edges_only);
  Graph merged;
  for (const auto& group : groups.members) {
    const Vertex v = mergedVertex(g, grid, group, allowed);
    merged.addVertex(v.x, v.y, v.size);
  }
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      merged.addEdge(groups.group_of[u], groups.group_of[static_cast<size_t>(v)]);
    }
  }
  return merged;
}

Graph mergeVertices(const Graph& g, const OccupancyGrid& grid, const RefinementOptions& options,
                    const PlacementMask& allowed, int* rounds) {
  Graph merged = mergeCloseVertices(g, grid, options.merge_distance, options.merge_along_edges_only, allowed);
  int count = 1;
  // A merged vertex at its group's mean can land closer than merge_distance to another one.
  while (options.merge_repeat) {
    Graph again = mergeCloseVertices(merged, grid, options.merge_distance, options.merge_along_edges_only, allowed);
    if (again.numVertices() == merged.numVertices()) break;
    merged = std::move(again);
    ++count;
  }
  if (rounds) *rounds = count;
  return merged;
}

Graph nudgeVertices(const Graph& g, const OccupancyGrid& grid, double epsilon, int seed,
                    const VisibilityOptions& visibility, const PlacementMask& allowed,
                    double min_separation) {
  Graph out = g;
  const size_t n = g.numVertices();
  std::mt19937 rng(static_cast<uint32_t>(seed));
  const int reach = static_cast<int>(std::floor(epsilon / grid.resolution + 1e-9)) + 1;
  std::vector<Point2> best_points;
  std::vector<VertexId> order;
  for (size_t v = 0; v < n; ++v) {
    const Point2 current = out.position(static_cast<VertexId>(v));
    // The others, those hidden from the current position first: lines to hidden vertices stop
    // early at the first wall, so a point that sees none of them more is given up cheaply.
    std::vector<VertexId> hidden, seen_now;
    for (size_t k = 0; k < n; ++k) {
      if (k == v) continue;
      const Point2 other = out.position(static_cast<VertexId>(k));
      (isVisible(grid, current, other, visibility) ? seen_now : hidden).push_back(static_cast<VertexId>(k));
    }
    const int base = static_cast<int>(seen_now.size());
    order = hidden;
    order.insert(order.end(), seen_now.begin(), seen_now.end());
    // How many others `p` sees, or -1 as soon as it cannot reach `needed`.
    auto seen_from = [&](const Point2& p, int needed) {
      int seen = 0;
      int left = static_cast<int>(order.size());
      for (VertexId k : order) {
        --left;
        if (isVisible(grid, p, out.position(k), visibility)) ++seen;
        if (seen + left < needed) return -1;
      }
      return seen;
    };
    int best = base;
    best_points.clear();
    const Cell centre = grid.worldToCell(current);
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const Cell c{centre.x + dx, centre.y + dy};
        if (!placeable(grid, allowed, c)) continue;
        const Point2 p = grid.cellToWorld(c);
        if (std::hypot(p.x - current.x, p.y - current.y) > epsilon + 1e-9) continue;
        const int seen = seen_from(p, std::max(best, base + 1));
        if (seen <= base) continue;  // also -1: cannot beat the current position or the best
        if (min_separation > 0 && tooCloseToSeen(out, grid, v, current, p, min_separation, visibility)) continue;
        if (seen > best) {
          best = seen;
          best_points.clear();
        }
        if (seen == best) best_points.push_back(p);
      }
    }
    if (!best_points.empty()) {
      const Point2 chosen = best_points[rng() % best_points.size()];
      out.vertex(static_cast<VertexId>(v)).x = chosen.x;
      out.vertex(static_cast<VertexId>(v)).y = chosen.y;
    }
  }
  return out;
}

Graph removeRedundantEdges(const Graph& g, double factor) {
  Graph out = g;
  std::vector<std::pair<VertexId, VertexId>> edges;
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      if (static_cast<size_t>(v) > u) edges.emplace_back(static_cast<VertexId>(u), v);
    }
  }
  for (const auto& [u, v] : edges) {
    out.removeEdge(u, v);
    if (pathDist(out, u, v) > factor * euclidDist(out, u, v)) out.addEdge(u, v);
  }
  return out;
}

Graph removeCrossingEdges(const Graph& g, double factor, int* removed) {
  Graph out = g;
  std::vector<std::pair<VertexId, VertexId>> edges;
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      if (static_cast<size_t>(v) > u) edges.emplace_back(static_cast<VertexId>(u), v);
    }
  }
  // Longest first (ties in id order): a long diagonal across a hall goes before the short edges
  // around it.
  std::stable_sort(edges.begin(), edges.end(), [&](const auto& a, const auto& b) {
    return euclidDist(g, a.first, a.second) > euclidDist(g, b.first, b.second);
  });
  int count = 0;
  for (const auto& [u, v] : edges) {
    bool crosses = false;
    for (size_t a = 0; a < out.numVertices() && !crosses; ++a) {
      for (VertexId b : out.adjacentNodes(static_cast<VertexId>(a))) {
        if (static_cast<size_t>(b) > a && edgesCross(out, u, v, static_cast<VertexId>(a), b)) {
          crosses = true;
          break;
        }
      }
    }
    if (!crosses) continue;
    out.removeEdge(u, v);
    if (pathDist(out, u, v) > factor * euclidDist(out, u, v)) {
      out.addEdge(u, v);
    } else {
      ++count;
    }
  }
  if (removed) *removed = count;
  return out;
}

}  // namespace mrg
