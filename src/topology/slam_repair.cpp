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

}  // namespace

Graph repairBlockedEdges(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                         const PlacementMask& allowed, double min_separation, double detour_factor,
                         std::string* log) {
  Graph out = g;
  const DistanceField field = computeDistanceField(grid, 1);
  std::vector<std::pair<VertexId, VertexId>> blocked;
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      if (static_cast<size_t>(v) > u && !isVisible(grid, g.position(static_cast<VertexId>(u)), g.position(v), visibility)) {
        blocked.emplace_back(static_cast<VertexId>(u), v);
      }
    }
  }
  int dropped = 0, rerouted = 0, kept = 0, added = 0, reused = 0;
  auto allowedCell = [&](const Cell& c) {
    return grid.isFree(c) && (allowed.empty() || allowed[static_cast<size_t>(grid.index(c.x, c.y))] != 0);
  };
  // Whether point p is closer than min_separation to a vertex (other than `except`) it sees.
  auto crowded = [&](const Graph& graph, const Point2& p) {
    for (size_t k = 0; k < graph.numVertices(); ++k) {
      const Point2 o = graph.position(static_cast<VertexId>(k));
      if (std::hypot(p.x - o.x, p.y - o.y) < min_separation && isVisible(grid, p, o, visibility)) return true;
    }
    return false;
  };
  for (const auto& [u, v] : blocked) {
    const std::vector<Cell> path =
        freePath(grid, field, allowed, grid.worldToCell(out.position(u)), grid.worldToCell(out.position(v)));
    if (path.size() < 2) {
      ++kept;
      continue;
    }
    double length = 0.0;
    for (size_t i = 1; i < path.size(); ++i) {
      length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y) * grid.resolution;
    }
    out.removeEdge(u, v);
    if (pathDist(out, u, v) <= detour_factor * length) {
      ++dropped;
      continue;
    }
    // Walk along the path on a copy: from the current vertex to the furthest path cell it sees.
    std::vector<Point2> points(path.size());
    for (size_t i = 0; i < path.size(); ++i) points[i] = grid.cellToWorld(path[i]);
    const Point2 goal = out.position(v);
    Graph trial = out;
    VertexId anchor = u;
    size_t at = 0;
    bool failed = false, crowding = false;
    int trial_added = 0, trial_reused = 0;
    std::vector<VertexId> chain{u};
    while (!isVisible(grid, trial.position(anchor), goal, visibility)) {
      const Point2 a = trial.position(anchor);
      size_t far = at;
      for (size_t j = path.size() - 1; j > at; --j) {
        if (isVisible(grid, a, points[j], visibility)) {
          far = j;
          break;
        }
      }
      if (far == at) {
        failed = true;
        break;
      }
      // An existing vertex near the bend that sees the anchor and lets the walk go on.
      VertexId snap = kNoVertex;
      double snap_d = min_separation;
      for (size_t k = 0; k < trial.numVertices(); ++k) {
        const VertexId kv = static_cast<VertexId>(k);
        if (std::find(chain.begin(), chain.end(), kv) != chain.end()) continue;
        const Point2 o = trial.position(kv);
        const double d = std::hypot(o.x - points[far].x, o.y - points[far].y);
        if (d >= snap_d || !isVisible(grid, a, o, visibility)) continue;
        bool sees_on = kv == v || isVisible(grid, o, goal, visibility);
        for (size_t j = path.size() - 1; j > far && !sees_on; --j) sees_on = isVisible(grid, o, points[j], visibility);
        if (!sees_on) continue;
        snap_d = d;
        snap = kv;
      }
      if (snap != kNoVertex) {
        trial.addEdge(anchor, snap);
        ++trial_reused;
        anchor = snap;
        chain.push_back(snap);
        at = far;
        if (snap == v) break;
        continue;
      }
      // A new vertex: the furthest seen allowed cell that keeps its distance, else the
      // furthest seen allowed cell.
      size_t pick = at, fallback = at;
      for (size_t j = far; j > at; --j) {
        if (!allowedCell(path[j]) || !isVisible(grid, a, points[j], visibility)) continue;
        if (fallback == at) fallback = j;
        if (std::hypot(points[j].x - a.x, points[j].y - a.y) >= min_separation &&
            !crowded(trial, points[j])) {
          pick = j;
          break;
        }
      }
      if (pick == at) {
        // Every bend the anchor sees is crowded: go through a crowding vertex instead when it
        // sees the anchor and a path cell further on.
        VertexId via = kNoVertex;
        size_t via_at = at;
        for (size_t j = far; j > at && via == kNoVertex; --j) {
          for (size_t k = 0; k < trial.numVertices() && via == kNoVertex; ++k) {
            const VertexId kv = static_cast<VertexId>(k);
            if (std::find(chain.begin(), chain.end(), kv) != chain.end()) continue;
            const Point2 o = trial.position(kv);
            if (std::hypot(o.x - points[j].x, o.y - points[j].y) >= min_separation) continue;
            if (!isVisible(grid, a, o, visibility) || !isVisible(grid, o, a, visibility)) continue;
            for (size_t i = path.size() - 1; i > j; --i) {
              if (isVisible(grid, o, points[i], visibility)) {
                via = kv;
                via_at = i;
                break;
              }
            }
          }
        }
        if (via != kNoVertex) {
          trial.addEdge(anchor, via);
          ++trial_reused;
          anchor = via;
          chain.push_back(via);
          at = via_at - 1;  // the walk goes on from the furthest cell it sees
          if (via == v) break;
          continue;
        }
        pick = fallback;
        crowding = true;
      }
      if (pick == at) {
        failed = true;
        break;
      }
      const VertexId b = trial.addVertex(points[pick].x, points[pick].y, 0.0);
      ++trial_added;
      trial.addEdge(anchor, b);
      anchor = b;
      chain.push_back(b);
      at = pick;
    }
    const bool bridge = !std::isfinite(pathDist(out, u, v));
    if (failed || (crowding && !bridge)) {
      // A chain that would crowd other vertices: drop the edge when the rest joins its ends,
      // else keep it.
      if (bridge) {
        out.addEdge(u, v);
        ++kept;
      } else {
        ++dropped;
      }
      continue;
    }
    if (anchor != v) trial.addEdge(anchor, v);
    out = std::move(trial);
    added += trial_added;
    reused += trial_reused;
    ++rerouted;
  }
  if (log) {
    *log = std::to_string(blocked.size()) + " edges not a line of sight: " + std::to_string(dropped) +
           " dropped, " + std::to_string(rerouted) + " rerouted via " + std::to_string(added) + " new and " +
           std::to_string(reused) + " existing vertices, " + std::to_string(kept) + " kept";
  }
  return out;
}

Graph separateCloseVertices(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                            const PlacementMask& allowed, double min_separation, std::string* log) {
  Graph work = g;
  const size_t n = g.numVertices();
  std::vector<char> removed(n, 0);
  int contracted = 0, moved = 0, left = 0;
  bool changed = true;
  while (changed) {
    changed = false;
    // The closest pair first.
    std::vector<std::pair<double, std::pair<VertexId, VertexId>>> pairs;
    for (size_t a = 0; a < n; ++a) {
      if (removed[a]) continue;
      for (size_t b = a + 1; b < n; ++b) {
        if (removed[b]) continue;
        const double d = euclidDist(work, static_cast<VertexId>(a), static_cast<VertexId>(b));
        if (d >= min_separation) continue;
        if (!isVisible(grid, work.position(static_cast<VertexId>(a)), work.position(static_cast<VertexId>(b)), visibility)) continue;
        pairs.push_back({d, {static_cast<VertexId>(a), static_cast<VertexId>(b)}});
      }
    }
    std::sort(pairs.begin(), pairs.end());
    for (const auto& [d, ab] : pairs) {
      // Contract `gone` into `stay` when `stay` sees every neighbour of `gone`.
      for (int direction = 0; direction < 2 && !changed; ++direction) {
        const VertexId stay = direction == 0 ? ab.first : ab.second;
        const VertexId gone = direction == 0 ? ab.second : ab.first;
        bool sees_all = true;
        for (VertexId k : work.adjacentNodes(gone)) {
          if (k != stay && (!isVisible(grid, work.position(stay), work.position(k), visibility) ||
                            !isVisible(grid, work.position(k), work.position(stay), visibility))) {
            sees_all = false;
            break;
          }
        }
        if (!sees_all) continue;
        const std::vector<VertexId> neighbours = work.adjacentNodes(gone);
        for (VertexId k : neighbours) {
          work.removeEdge(gone, k);
          if (k != stay) work.addEdge(stay, k);
        }
        work.vertex(stay).size += work.vertex(gone).size;
        removed[static_cast<size_t>(gone)] = 1;
        ++contracted;
        changed = true;
      }
      if (changed) break;
      // Else both become one vertex at the allowed cell nearest their midpoint (within
      // min_separation of it) that sees all their neighbours and is not crowded by another.
      const VertexId a = ab.first, b = ab.second;
      std::vector<VertexId> neighbours;
      for (VertexId k : work.adjacentNodes(a)) if (k != b) neighbours.push_back(k);
      for (VertexId k : work.adjacentNodes(b)) {
        if (k != a && std::find(neighbours.begin(), neighbours.end(), k) == neighbours.end()) neighbours.push_back(k);
      }
      const Point2 pa = work.position(a), pb = work.position(b);
      const Point2 mid{(pa.x + pb.x) / 2, (pa.y + pb.y) / 2};
      const Cell centre = grid.worldToCell(mid);
      const double radius = 1.5 * min_separation;
      const int reach = static_cast<int>(std::ceil(radius / grid.resolution));
      std::vector<std::pair<double, Cell>> cells;
      for (int dy = -reach; dy <= reach; ++dy) {
        for (int dx = -reach; dx <= reach; ++dx) {
          const Cell c{centre.x + dx, centre.y + dy};
          if (!placeable(grid, allowed, c)) continue;
          const Point2 p = grid.cellToWorld(c);
          const double dm = std::hypot(p.x - mid.x, p.y - mid.y);
          if (dm <= radius) cells.push_back({dm, c});
        }
      }
      std::sort(cells.begin(), cells.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [dm, c] : cells) {
        const Point2 p = grid.cellToWorld(c);
        bool ok = true;
        for (VertexId k : neighbours) {
          if (!isVisible(grid, p, work.position(k), visibility) || !isVisible(grid, work.position(k), p, visibility)) {
            ok = false;
            break;
          }
        }
        for (size_t k = 0; k < n && ok; ++k) {
          const VertexId kv = static_cast<VertexId>(k);
          if (removed[k] || kv == a || kv == b) continue;
          const Point2 o = work.position(kv);
          // Not nearer than before to a vertex it sees (each step removes a vertex, so the
          // repetition ends).
          const double dp = std::hypot(p.x - o.x, p.y - o.y);
          const double before = std::min(std::hypot(pa.x - o.x, pa.y - o.y), std::hypot(pb.x - o.x, pb.y - o.y));
          if (dp < min_separation && dp < before && isVisible(grid, p, o, visibility)) ok = false;
        }
        if (!ok) continue;
        for (VertexId k : std::vector<VertexId>(work.adjacentNodes(b))) {
          work.removeEdge(b, k);
          if (k != a) work.addEdge(a, k);
        }
        work.vertex(a).x = p.x;
        work.vertex(a).y = p.y;
        work.vertex(a).size += work.vertex(b).size;
        removed[static_cast<size_t>(b)] = 1;
        ++contracted;
        changed = true;
        break;
      }
      // Else one of them moves away (the nearest allowed cell within 1.5 min_separation of it from
      // which it sees all its neighbours and no vertex closer than min_separation).
      for (const VertexId mover : {b, a}) {
        if (changed) break;
        const Point2 from = work.position(mover);
        const Cell at = grid.worldToCell(from);
        const double radius = 1.5 * min_separation;
        const int far = static_cast<int>(std::ceil(radius / grid.resolution));
        std::vector<std::pair<double, Cell>> around;
        for (int dy = -far; dy <= far; ++dy) {
          for (int dx = -far; dx <= far; ++dx) {
            const Cell c{at.x + dx, at.y + dy};
            if (!placeable(grid, allowed, c)) continue;
            const Point2 p = grid.cellToWorld(c);
            const double dm = std::hypot(p.x - from.x, p.y - from.y);
            if (dm <= radius) around.push_back({dm, c});
          }
        }
        std::sort(around.begin(), around.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        for (const auto& [dm, c] : around) {
          const Point2 p = grid.cellToWorld(c);
          bool ok = true;
          for (VertexId k : work.adjacentNodes(mover)) {
            if (!isVisible(grid, p, work.position(k), visibility) || !isVisible(grid, work.position(k), p, visibility)) {
              ok = false;
              break;
            }
          }
          for (size_t k = 0; k < n && ok; ++k) {
            const VertexId kv = static_cast<VertexId>(k);
            if (removed[k] || kv == mover) continue;
            const Point2 o = work.position(kv);
            if (std::hypot(p.x - o.x, p.y - o.y) < min_separation && isVisible(grid, p, o, visibility)) ok = false;
          }
          if (!ok) continue;
          work.vertex(mover).x = p.x;
          work.vertex(mover).y = p.y;
          ++moved;
          changed = true;
          break;
        }
      }
      if (changed) break;
    }
    if (!changed) left = static_cast<int>(pairs.size());
  }
  std::vector<VertexId> keep;
  for (size_t v = 0; v < n; ++v) {
    if (!removed[v]) keep.push_back(static_cast<VertexId>(v));
  }
  work.keepVertices(keep);
  if (log) {
    *log = std::to_string(contracted) + " close pairs made one, " + std::to_string(moved) + " moved apart, " +
           std::to_string(left) + " left";
  }
  return work;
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
