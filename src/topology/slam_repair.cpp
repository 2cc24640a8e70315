// The fixes for SLAM-made maps after pass 5 (slam_repair.h; docs/graph_generation.md, "Fixes
// for SLAM-made maps"): blocked edges dropped or rerouted along a free path, then close pairs
// of vertices separated.
#include "multi_robot_guidance/topology/slam_repair.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "multi_robot_guidance/topology/voronoi.h"

namespace mrg {

namespace {

// ---- repairBlockedEdges ---------------------------------------------------------------------

// A cheapest 8-connected path of free cells from a to b (both included), or empty. Allowed
// cells cost their step length times (1 + 0.5 m / clearance), other free cells 20 times that.
std::vector<Cell> freePath(const OccupancyGrid& grid, const DistanceField& field, const PlacementMask& allowed,
                           Cell a, Cell b) {
  const int w = grid.width;
  const size_t n = grid.data.size();
  if (!grid.isFree(a) || !grid.isFree(b)) return {};
  std::vector<double> cost(n, kInfinity);
  std::vector<int> from(n, -1);
  using Item = std::pair<double, int>;  // (cost + heuristic, index)
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const int start = grid.index(a.x, a.y), goal = grid.index(b.x, b.y);
  auto heuristic = [&](int i) {
    const int dx = std::abs(i % w - b.x), dy = std::abs(i / w - b.y);
    return static_cast<double>(std::max(dx, dy)) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
  };
  cost[static_cast<size_t>(start)] = 0.0;
  open.push({heuristic(start), start});
  while (!open.empty()) {
    const auto [f, i] = open.top();
    open.pop();
    if (i == goal) break;
    const double here = cost[static_cast<size_t>(i)];
    if (f - heuristic(i) > here + 1e-9) continue;  // stale entry
    const int x = i % w, y = i / w;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx, ny = y + dy;
        if (!grid.isFree(nx, ny)) continue;
        const size_t j = static_cast<size_t>(grid.index(nx, ny));
        const double clearance = std::max(field.distanceCells(j), 0.5) * grid.resolution;
        double step = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * (1.0 + 0.5 / clearance);
        if (!allowed.empty() && !allowed[j]) step *= 20.0;
        if (here + step < cost[j]) {
          cost[j] = here + step;
          from[j] = i;
          open.push({cost[j] + heuristic(static_cast<int>(j)), static_cast<int>(j)});
        }
      }
    }
  }
  if (!std::isfinite(cost[static_cast<size_t>(goal)])) return {};
  std::vector<Cell> path;
  for (int i = goal; i >= 0; i = from[static_cast<size_t>(i)]) path.push_back(Cell{i % w, i / w});
  std::reverse(path.begin(), path.end());
  return path;
}

double pathLength(const std::vector<Cell>& path, double resolution) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y) * resolution;
  }
  return length;
}

// The edges uv (u < v) of g that are not a line of sight, in order.
std::vector<std::pair<VertexId, VertexId>> blockedEdges(const Graph& g, const OccupancyGrid& grid,
                                                        const VisibilityOptions& visibility) {
  std::vector<std::pair<VertexId, VertexId>> blocked;
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      if (static_cast<size_t>(v) > u && !isVisible(grid, g.position(static_cast<VertexId>(u)), g.position(v), visibility)) {
        blocked.emplace_back(static_cast<VertexId>(u), v);
      }
    }
  }
  return blocked;
}

// The rules of a repair and the free path of the edge being repaired, from u to goal_vertex.
struct PathWalk {
  const OccupancyGrid& grid;
  const VisibilityOptions& visibility;
  const PlacementMask& allowed;
  double min_separation;
  const std::vector<Cell>& path;
  std::vector<Point2> points;  // the path's cell centres
  VertexId goal_vertex;
  Point2 goal;

  bool sees(const Point2& a, const Point2& b) const { return isVisible(grid, a, b, visibility); }
  // Whether p is closer than min_separation to a vertex of `graph` it sees.
  bool crowded(const Graph& graph, const Point2& p) const {
    for (size_t k = 0; k < graph.numVertices(); ++k) {
      const Point2 o = graph.position(static_cast<VertexId>(k));
      if (std::hypot(p.x - o.x, p.y - o.y) < min_separation && sees(p, o)) return true;
    }
    return false;
  }
};

// The chain replacing a blocked edge, built on a copy of the graph so that a chain given up
// leaves the graph as it was.
struct Chain {
  Graph graph;
  VertexId anchor;                // the chain's last vertex, where the walk goes on from
  size_t at = 0;                  // the path index the anchor stands for
  std::vector<VertexId> members;  // u first
  bool failed = false;            // no way on along the path
  bool crowding = false;          // a link ends closer than min_separation to a vertex it sees
  int added = 0, reused = 0;      // new and existing vertices in it

  bool contains(VertexId k) const { return std::find(members.begin(), members.end(), k) != members.end(); }
  void extend(VertexId next, size_t next_at) {
    graph.addEdge(anchor, next);
    anchor = next;
    members.push_back(next);
    at = next_at;
  }
};

// The furthest path cell after `at` that a sees, or `at` when it sees none.
size_t furthestSeen(const PathWalk& w, const Point2& a, size_t at) {
  for (size_t j = w.path.size() - 1; j > at; --j) {
    if (w.sees(a, w.points[j])) return j;
  }
  return at;
}

// The existing vertex nearest the bend at path index `far` (within min_separation of it) that a
// sees and that sees the goal or a path cell beyond the bend, so that the walk can go on from
// it; kNoVertex when none does. Reusing it keeps a new bend from crowding it.
VertexId snapVertex(const PathWalk& w, const Chain& c, const Point2& a, size_t far) {
  VertexId snap = kNoVertex;
  double snap_d = w.min_separation;
  for (size_t k = 0; k < c.graph.numVertices(); ++k) {
    const VertexId kv = static_cast<VertexId>(k);
    if (c.contains(kv)) continue;
    const Point2 o = c.graph.position(kv);
    const double d = std::hypot(o.x - w.points[far].x, o.y - w.points[far].y);
    if (d >= snap_d || !w.sees(a, o)) continue;
    bool sees_on = kv == w.goal_vertex || w.sees(o, w.goal);
    for (size_t j = w.path.size() - 1; j > far && !sees_on; --j) sees_on = w.sees(o, w.points[j]);
    if (!sees_on) continue;
    snap_d = d;
    snap = kv;
  }
  return snap;
}

// A new bend: the furthest allowed path cell up to `far` that a sees and that keeps
// min_separation from a and from every vertex it sees, or c.at when there is none. `fallback`
// gets the furthest allowed path cell a sees (c.at when none).
size_t newBend(const PathWalk& w, const Chain& c, const Point2& a, size_t far, size_t& fallback) {
  fallback = c.at;
  for (size_t j = far; j > c.at; --j) {
    if (!placeable(w.grid, w.allowed, w.path[j]) || !w.sees(a, w.points[j])) continue;
    if (fallback == c.at) fallback = j;
    if (std::hypot(w.points[j].x - a.x, w.points[j].y - a.y) >= w.min_separation &&
        !w.crowded(c.graph, w.points[j])) {
      return j;
    }
  }
  return c.at;
}

// When every bend a sees is crowded: the crowding vertex (within min_separation of a path cell
// a sees, furthest cell first) that sees a both ways and sees a path cell further on; `via_at`
// gets the furthest such cell. kNoVertex when there is none.
VertexId viaCrowdingVertex(const PathWalk& w, const Chain& c, const Point2& a, size_t far, size_t& via_at) {
  via_at = c.at;
  for (size_t j = far; j > c.at; --j) {
    for (size_t k = 0; k < c.graph.numVertices(); ++k) {
      const VertexId kv = static_cast<VertexId>(k);
      if (c.contains(kv)) continue;
      const Point2 o = c.graph.position(kv);
      if (std::hypot(o.x - w.points[j].x, o.y - w.points[j].y) >= w.min_separation) continue;
      if (!w.sees(a, o) || !w.sees(o, a)) continue;
      for (size_t i = w.path.size() - 1; i > j; --i) {
        if (w.sees(o, w.points[i])) {
          via_at = i;
          return kv;
        }
      }
    }
  }
  return kNoVertex;
}

// One link of the chain, to an existing vertex near the next bend, a new vertex at it, or a
// crowding vertex; false when the walk ends (no way on, or the goal vertex reached).
bool extendChain(const PathWalk& w, Chain& c) {
  const Point2 a = c.graph.position(c.anchor);
  const size_t far = furthestSeen(w, a, c.at);
  if (far == c.at) {
    c.failed = true;
    return false;
  }
  const VertexId snap = snapVertex(w, c, a, far);
  if (snap != kNoVertex) {
    c.extend(snap, far);
    ++c.reused;
    return snap != w.goal_vertex;
  }
  size_t fallback = c.at;
  size_t pick = newBend(w, c, a, far, fallback);
  if (pick == c.at) {
    size_t via_at = c.at;
    const VertexId via = viaCrowdingVertex(w, c, a, far, via_at);
    if (via != kNoVertex) {
      c.extend(via, via_at - 1);  // the walk goes on from the furthest cell it sees
      ++c.reused;
      return via != w.goal_vertex;
    }
    pick = fallback;
    c.crowding = true;
  }
  if (pick == c.at) {
    c.failed = true;
    return false;
  }
  const VertexId b = c.graph.addVertex(w.points[pick].x, w.points[pick].y, 0.0);
  ++c.added;
  c.extend(b, pick);
  return true;
}

// The chain from u along the path until its last vertex sees the goal.
Chain walkPath(const PathWalk& w, const Graph& graph, VertexId u) {
  Chain c;
  c.graph = graph;
  c.anchor = u;
  c.members = {u};
  while (!w.sees(c.graph.position(c.anchor), w.goal)) {
    if (!extendChain(w, c)) break;
  }
  return c;
}

struct RepairCounts {
  int dropped = 0, rerouted = 0, kept = 0, added = 0, reused = 0;
};

// Drops, reroutes or keeps the blocked edge uv of `out`.
void repairEdge(Graph& out, VertexId u, VertexId v, const OccupancyGrid& grid, const DistanceField& field,
                const VisibilityOptions& visibility, const PlacementMask& allowed, double min_separation,
                double detour_factor, RepairCounts& counts) {
  const std::vector<Cell> path =
      freePath(grid, field, allowed, grid.worldToCell(out.position(u)), grid.worldToCell(out.position(v)));
  if (path.size() < 2) {
    ++counts.kept;
    return;
  }
  const double length = pathLength(path, grid.resolution);
  out.removeEdge(u, v);
  if (pathDist(out, u, v) <= detour_factor * length) {
    ++counts.dropped;
    return;
  }
  PathWalk w{grid, visibility, allowed, min_separation, path, std::vector<Point2>(path.size()), v, out.position(v)};
  for (size_t i = 0; i < path.size(); ++i) w.points[i] = grid.cellToWorld(path[i]);
  Chain chain = walkPath(w, out, u);
  const bool bridge = !std::isfinite(pathDist(out, u, v));
  if (chain.failed || (chain.crowding && !bridge)) {
    // A chain that would crowd other vertices: drop the edge when the rest joins its ends,
    // else keep it.
    if (bridge) {
      out.addEdge(u, v);
      ++counts.kept;
    } else {
      ++counts.dropped;
    }
    return;
  }
  if (chain.anchor != v) chain.graph.addEdge(chain.anchor, v);
  out = std::move(chain.graph);
  counts.added += chain.added;
  counts.reused += chain.reused;
  ++counts.rerouted;
}

// ---- separateCloseVertices ------------------------------------------------------------------

// The graph being separated, with the vertices removed so far (ids stay until the end).
struct Separation {
  const OccupancyGrid& grid;
  const VisibilityOptions& visibility;
  const PlacementMask& allowed;
  double min_separation;
  Graph work;
  std::vector<char> removed;
  int contracted = 0, moved = 0;

  bool sees(const Point2& a, const Point2& b) const { return isVisible(grid, a, b, visibility); }
  // Whether p sees every vertex of `vertices` but `except` both ways (so an edge to it would
  // be a line of sight).
  bool seesAll(const Point2& p, const std::vector<VertexId>& vertices, VertexId except = kNoVertex) const {
    for (VertexId k : vertices) {
      if (k != except && (!sees(p, work.position(k)) || !sees(work.position(k), p))) return false;
    }
    return true;
  }
  // `gone` is removed and its edges and size given to `stay`.
  void mergeInto(VertexId stay, VertexId gone) {
    for (VertexId k : std::vector<VertexId>(work.adjacentNodes(gone))) {
      work.removeEdge(gone, k);
      if (k != stay) work.addEdge(stay, k);
    }
    work.vertex(stay).size += work.vertex(gone).size;
    removed[static_cast<size_t>(gone)] = 1;
    ++contracted;
  }
};

using VertexPair = std::pair<VertexId, VertexId>;

// The pairs closer than min_separation that see each other, closest first.
std::vector<std::pair<double, VertexPair>> closeVisiblePairs(const Separation& s) {
  const size_t n = s.work.numVertices();
  std::vector<std::pair<double, VertexPair>> pairs;
  for (size_t a = 0; a < n; ++a) {
    if (s.removed[a]) continue;
    for (size_t b = a + 1; b < n; ++b) {
      if (s.removed[b]) continue;
      const double d = euclidDist(s.work, static_cast<VertexId>(a), static_cast<VertexId>(b));
      if (d >= s.min_separation) continue;
      if (!s.sees(s.work.position(static_cast<VertexId>(a)), s.work.position(static_cast<VertexId>(b)))) continue;
      pairs.push_back({d, {static_cast<VertexId>(a), static_cast<VertexId>(b)}});
    }
  }
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// One end takes the other's edges when it sees all the other's neighbours (a first).
bool contractPair(Separation& s, VertexId a, VertexId b) {
  for (int direction = 0; direction < 2; ++direction) {
    const VertexId stay = direction == 0 ? a : b;
    const VertexId gone = direction == 0 ? b : a;
    if (!s.seesAll(s.work.position(stay), s.work.adjacentNodes(gone), stay)) continue;
    s.mergeInto(stay, gone);
    return true;
  }
  return false;
}

// The allowed cells within 1.5 min_separation of `centre`, nearest first.
std::vector<std::pair<double, Cell>> placesNear(const Separation& s, const Point2& centre) {
  const Cell at = s.grid.worldToCell(centre);
  const double radius = 1.5 * s.min_separation;
  const int reach = static_cast<int>(std::ceil(radius / s.grid.resolution));
  std::vector<std::pair<double, Cell>> places;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const Cell c{at.x + dx, at.y + dy};
      if (!placeable(s.grid, s.allowed, c)) continue;
      const Point2 p = s.grid.cellToWorld(c);
      const double dm = std::hypot(p.x - centre.x, p.y - centre.y);
      if (dm <= radius) places.push_back({dm, c});
    }
  }
  std::sort(places.begin(), places.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  return places;
}

// Both become one vertex at the allowed cell nearest their midpoint that sees all their
// neighbours and is not nearer than before to a vertex it sees within min_separation (each
// step removes a vertex, so the repetition ends).
bool mergeAtMidpoint(Separation& s, VertexId a, VertexId b) {
  std::vector<VertexId> neighbours;
  for (VertexId k : s.work.adjacentNodes(a)) if (k != b) neighbours.push_back(k);
  for (VertexId k : s.work.adjacentNodes(b)) {
    if (k != a && std::find(neighbours.begin(), neighbours.end(), k) == neighbours.end()) neighbours.push_back(k);
  }
  const Point2 pa = s.work.position(a), pb = s.work.position(b);
  const Point2 mid{(pa.x + pb.x) / 2, (pa.y + pb.y) / 2};
  for (const auto& [dm, c] : placesNear(s, mid)) {
    const Point2 p = s.grid.cellToWorld(c);
    bool ok = s.seesAll(p, neighbours);
    for (size_t k = 0; k < s.work.numVertices() && ok; ++k) {
      const VertexId kv = static_cast<VertexId>(k);
      if (s.removed[k] || kv == a || kv == b) continue;
      const Point2 o = s.work.position(kv);
      const double dp = std::hypot(p.x - o.x, p.y - o.y);
      const double before = std::min(std::hypot(pa.x - o.x, pa.y - o.y), std::hypot(pb.x - o.x, pb.y - o.y));
      if (dp < s.min_separation && dp < before && s.sees(p, o)) ok = false;
    }
    if (!ok) continue;
    s.mergeInto(a, b);
    s.work.vertex(a).x = p.x;
    s.work.vertex(a).y = p.y;
    return true;
  }
  return false;
}

// `mover` moves to the allowed cell nearest it from which it sees all its neighbours and no
// vertex closer than min_separation.
bool moveApart(Separation& s, VertexId mover) {
  for (const auto& [dm, c] : placesNear(s, s.work.position(mover))) {
    const Point2 p = s.grid.cellToWorld(c);
    bool ok = s.seesAll(p, s.work.adjacentNodes(mover));
    for (size_t k = 0; k < s.work.numVertices() && ok; ++k) {
      const VertexId kv = static_cast<VertexId>(k);
      if (s.removed[k] || kv == mover) continue;
      const Point2 o = s.work.position(kv);
      if (std::hypot(p.x - o.x, p.y - o.y) < s.min_separation && s.sees(p, o)) ok = false;
    }
    if (!ok) continue;
    s.work.vertex(mover).x = p.x;
    s.work.vertex(mover).y = p.y;
    ++s.moved;
    return true;
  }
  return false;
}

}  // namespace

Graph repairBlockedEdges(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                         const PlacementMask& allowed, double min_separation, double detour_factor,
                         std::string* log) {
  Graph out = g;
  const DistanceField field = computeDistanceField(grid, 1);
  const auto blocked = blockedEdges(g, grid, visibility);
  RepairCounts counts;
  for (const auto& [u, v] : blocked) {
    repairEdge(out, u, v, grid, field, visibility, allowed, min_separation, detour_factor, counts);
  }
  if (log) {
    *log = std::to_string(blocked.size()) + " edges not a line of sight: " + std::to_string(counts.dropped) +
           " dropped, " + std::to_string(counts.rerouted) + " rerouted via " + std::to_string(counts.added) +
           " new and " + std::to_string(counts.reused) + " existing vertices, " + std::to_string(counts.kept) +
           " kept";
  }
  return out;
}

Graph separateCloseVertices(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                            const PlacementMask& allowed, double min_separation, std::string* log) {
  Separation s{grid, visibility, allowed, min_separation, g, std::vector<char>(g.numVertices(), 0)};
  int left = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    const auto pairs = closeVisiblePairs(s);
    for (const auto& [d, ab] : pairs) {
      const auto [a, b] = ab;
      if (contractPair(s, a, b) || mergeAtMidpoint(s, a, b) || moveApart(s, b) || moveApart(s, a)) {
        changed = true;
        break;
      }
    }
    if (!changed) left = static_cast<int>(pairs.size());
  }
  std::vector<VertexId> keep;
  for (size_t v = 0; v < g.numVertices(); ++v) {
    if (!s.removed[v]) keep.push_back(static_cast<VertexId>(v));
  }
  s.work.keepVertices(keep);
  if (log) {
    *log = std::to_string(s.contracted) + " close pairs made one, " + std::to_string(s.moved) + " moved apart, " +
           std::to_string(left) + " left";
  }
  return s.work;
}

Graph repairSlamGraph(const Graph& g5, const OccupancyGrid& grid, const PlacementMask& allowed,
                      const SlamRepairOptions& options, std::string* log) {
  std::string repair_log, separate_log;
  const Graph repaired = repairBlockedEdges(g5, grid, options.visibility, allowed, options.min_separation,
                                            options.detour_factor, &repair_log);
  Graph separated = separateCloseVertices(repaired, grid, options.visibility, allowed, options.min_separation,
                                          &separate_log);
  if (log) *log = repair_log + "; " + separate_log;
  return separated;
}

}  // namespace mrg
