// Topological map generation: occupancy grid -> Voronoi points -> critical points and lines ->
// regions -> G0 -> passes 1..5 -> the largest connected component. See
// docs/graph_generation.md for the choices made where the paper is silent.
#include "multi_robot_guidance/topology/topological_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <thread>
#include <utility>

#include "multi_robot_guidance/topology/voronoi.h"
#include "multi_robot_guidance/util/numbers.h"
#include "multi_robot_guidance/util/parallel.h"

namespace mrg {

namespace {

// The distance transform and the Voronoi scan split rows over threads; past 8 the split costs
// more than it gains on the maps measured (docs/benchmarks.md).
unsigned threadCount(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return static_cast<unsigned>(workerThreads(0, 8));
}

std::string countsLine(const std::string& name, const Graph& g) {
  return name + ": " + std::to_string(g.numVertices()) + " vertices, " +
         std::to_string(g.numEdges()) + " edges";
}

std::string metres(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

// The 4-connected digital line from a to b, both included: each step moves along x or along y,
// whichever keeps nearer the true segment. 4-connected lines separate 8-connected regions.
template <typename Visit>
void drawLine4(Cell a, Cell b, const Visit& visit) {
  const int dx = std::abs(b.x - a.x), dy = std::abs(b.y - a.y);
  const int sx = b.x >= a.x ? 1 : -1, sy = b.y >= a.y ? 1 : -1;
  int x = a.x, y = a.y, ix = 0, iy = 0;
  visit(x, y);
  while (ix < dx || iy < dy) {
    // Step along x when its next half-step comes first along the segment.
    if (static_cast<long long>(1 + 2 * ix) * dy < static_cast<long long>(1 + 2 * iy) * dx) {
      x += sx;
      ++ix;
    } else {
      y += sy;
      ++iy;
    }
    visit(x, y);
  }
}

// The angle a-p-b in [0, pi].
double angleAt(const Cell& p, const Cell& a, const Cell& b) {
  const double ax = a.x - p.x, ay = a.y - p.y, bx = b.x - p.x, by = b.y - p.y;
  const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
  if (na == 0 || nb == 0) return 0.0;
  return std::acos(std::clamp((ax * bx + ay * by) / (na * nb), -1.0, 1.0));
}

Point2 cellCentre(const OccupancyGrid& grid, double x, double y) {
  return Point2{grid.origin_x + (x + 0.5) * grid.resolution, grid.origin_y + (y + 0.5) * grid.resolution};
}

// Critical points (the paper: no Voronoi point of lower clearance within epsilon; the authors
// added: at least one Voronoi neighbour, clearance below ratio x the neighbours' mean, two basis
// points on opposite sides, and of two within epsilon the one further below its mean).
std::vector<CriticalPoint> findCriticalPoints(const OccupancyGrid& grid,
                                              const std::vector<VoronoiPoint>& voronoi,
                                              const GraphBuilderParams& params) {
  const int w = grid.width, h = grid.height;
  std::vector<int> voronoi_at(static_cast<size_t>(w) * h, -1);
  for (size_t i = 0; i < voronoi.size(); ++i) {
    voronoi_at[static_cast<size_t>(grid.index(voronoi[i].cell.x, voronoi[i].cell.y))] = static_cast<int>(i);
  }
  // At least the 8 neighbouring cells: on a coarse grid (epsilon under a cell) a neighbourhood
  // without any other cell would make no point critical.
  const double radius = std::max(params.critical_epsilon / grid.resolution, 1.5);
  const int reach = static_cast<int>(std::floor(radius + 1e-9));
  const double radius_squared = radius * radius + 1e-6;
  const double min_opposite = kPi - params.critical_opposite_tolerance;

  struct Candidate {
    size_t voronoi;
    double below_mean;  // m: neighbours' mean clearance minus its own
    Cell basis_a, basis_b;
  };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < voronoi.size(); ++i) {
    const VoronoiPoint& p = voronoi[i];
    double sum = 0.0;
    int count = 0;
    bool lower_nearby = false;
    for (int dy = -reach; dy <= reach && !lower_nearby; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if ((dx == 0 && dy == 0) || dx * dx + dy * dy > radius_squared) continue;
        const int x = p.cell.x + dx, y = p.cell.y + dy;
        if (!grid.inBounds(x, y)) continue;
        const int j = voronoi_at[static_cast<size_t>(grid.index(x, y))];
        if (j < 0) continue;
        if (voronoi[static_cast<size_t>(j)].clearance < p.clearance) {
          lower_nearby = true;
          break;
        }
        sum += voronoi[static_cast<size_t>(j)].clearance;
        ++count;
      }
    }
    if (lower_nearby || count == 0) continue;
    const double mean = sum / count;
    if (p.clearance >= params.critical_clearance_ratio * mean) continue;
    // The two basis points spanning the widest angle must lie on opposite sides, so that the
    // critical line runs across the passage through the point.
    double best_angle = -1.0;
    size_t best_a = 0, best_b = 0;
    for (size_t a = 0; a < p.basis.size(); ++a) {
      for (size_t b = a + 1; b < p.basis.size(); ++b) {
        const double angle = angleAt(p.cell, p.basis[a], p.basis[b]);
        if (angle > best_angle) {
          best_angle = angle;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (best_angle < min_opposite) continue;
    candidates.push_back({i, mean - p.clearance, p.basis[best_a], p.basis[best_b]});
  }
  // Of critical points within epsilon of each other keep the one furthest below its mean.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.below_mean > b.below_mean; });
  std::vector<char> accepted_at(static_cast<size_t>(w) * h, 0);
  std::vector<Candidate> accepted;
  for (const Candidate& c : candidates) {
    const Cell cell = voronoi[c.voronoi].cell;
    bool near_accepted = false;
    for (int dy = -reach; dy <= reach && !near_accepted; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if (dx * dx + dy * dy > radius_squared) continue;
        const int x = cell.x + dx, y = cell.y + dy;
        if (grid.inBounds(x, y) && accepted_at[static_cast<size_t>(grid.index(x, y))]) {
          near_accepted = true;
          break;
        }
      }
    }
    if (near_accepted) continue;
    accepted_at[static_cast<size_t>(grid.index(cell.x, cell.y))] = 1;
    accepted.push_back(c);
  }
  // Report them in Voronoi (grid index) order, so the numbering is easy to follow on a picture.
  std::sort(accepted.begin(), accepted.end(),
            [](const Candidate& a, const Candidate& b) { return a.voronoi < b.voronoi; });
  std::vector<CriticalPoint> points;
  for (const Candidate& c : accepted) {
    CriticalPoint cp;
    cp.cell = voronoi[c.voronoi].cell;
    cp.clearance = voronoi[c.voronoi].clearance;
    cp.basis = {c.basis_a, c.basis_b};
    points.push_back(cp);
  }
  return points;
}

// A critical line with two regions on either side: an edge of G0 and, for pass 1, a point.
struct Door {
  size_t critical_point;
  int region_a, region_b;  // region_a < region_b
};

struct Regions {
  std::vector<int> region_of_cell;
  int count = 0;
  std::vector<long long> cells;    // per region
  std::vector<double> sum_x, sum_y;
  std::vector<Door> doors;
};

// Regions: the 8-connected parts of the free space further than min_clearance from obstacles
// once the critical lines (basis point -> critical point -> basis point, 4-connected) are drawn.
Regions findRegions(const OccupancyGrid& grid, const DistanceField& field,
                    const std::vector<CriticalPoint>& critical, double min_clearance) {
  const int w = grid.width, h = grid.height;
  const size_t n = static_cast<size_t>(w) * h;
  const double min_cells = min_clearance / grid.resolution;
  const double min_squared = min_cells * min_cells + 1e-6;
  std::vector<char> on_line(n, 0);
  std::vector<std::vector<size_t>> line_cells(critical.size());
  for (size_t k = 0; k < critical.size(); ++k) {
    const CriticalPoint& cp = critical[k];
    auto mark = [&](int x, int y) {
      if (!grid.inBounds(x, y)) return;
      const size_t i = static_cast<size_t>(grid.index(x, y));
      on_line[i] = 1;
      line_cells[k].push_back(i);
    };
    for (const Cell& basis : cp.basis) drawLine4(basis, cp.cell, mark);
  }

  Regions r;
  r.region_of_cell.assign(n, -1);
  std::vector<size_t> stack;
  for (size_t start = 0; start < n; ++start) {
    if (r.region_of_cell[start] >= 0 || on_line[start] || grid.data[start] != kCellFree ||
        field.squared_distance[start] <= min_squared) {
      continue;
    }
    const int id = r.count++;
    r.cells.push_back(0);
    r.sum_x.push_back(0.0);
    r.sum_y.push_back(0.0);
    r.region_of_cell[start] = id;
    stack.assign(1, start);
    while (!stack.empty()) {
      const size_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % static_cast<size_t>(w)), y = static_cast<int>(i / static_cast<size_t>(w));
      ++r.cells[static_cast<size_t>(id)];
      r.sum_x[static_cast<size_t>(id)] += x;
      r.sum_y[static_cast<size_t>(id)] += y;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = x + dx, qy = y + dy;
          if ((dx == 0 && dy == 0) || !grid.inBounds(qx, qy)) continue;
          const size_t q = static_cast<size_t>(grid.index(qx, qy));
          if (r.region_of_cell[q] >= 0 || on_line[q] || grid.data[q] != kCellFree ||
              field.squared_distance[q] <= min_squared) {
            continue;
          }
          r.region_of_cell[q] = id;
          stack.push_back(q);
        }
      }
    }
  }

  // Which regions each line separates: pairs of regions 4-adjacent to one line cell.
  for (size_t k = 0; k < critical.size(); ++k) {
    std::set<std::pair<int, int>> pairs;
    for (size_t i : line_cells[k]) {
      const int x = static_cast<int>(i % static_cast<size_t>(w)), y = static_cast<int>(i / static_cast<size_t>(w));
      int around[4];
      int m = 0;
      const int nx[4] = {x + 1, x - 1, x, x};
      const int ny[4] = {y, y, y + 1, y - 1};
      for (int t = 0; t < 4; ++t) {
        if (!grid.inBounds(nx[t], ny[t])) continue;
        const int region = r.region_of_cell[static_cast<size_t>(grid.index(nx[t], ny[t]))];
        if (region >= 0) around[m++] = region;
      }
      for (int a = 0; a < m; ++a) {
        for (int b = a + 1; b < m; ++b) {
          if (around[a] != around[b]) pairs.insert({std::min(around[a], around[b]), std::max(around[a], around[b])});
        }
      }
    }
    for (const auto& p : pairs) r.doors.push_back({k, p.first, p.second});
  }
  return r;
}

// G0 over the largest connected set of regions: a vertex per region at its centroid (moved to
// the region's cell nearest the centroid when the centroid is outside the region), size in m^2.
// Returns the region -> vertex map (kNoVertex for regions left out).
Graph buildRegionGraph(const OccupancyGrid& grid, const Regions& regions,
                       std::vector<VertexId>& vertex_of_region, std::string& note) {
  const double cell_area = grid.resolution * grid.resolution;
  std::vector<Point2> centre(static_cast<size_t>(regions.count));
  std::vector<char> needs_fix(static_cast<size_t>(regions.count), 0);
  std::vector<double> fix_distance(static_cast<size_t>(regions.count), kInfinity);
  for (int k = 0; k < regions.count; ++k) {
    const size_t u = static_cast<size_t>(k);
    const double mx = regions.sum_x[u] / regions.cells[u], my = regions.sum_y[u] / regions.cells[u];
    centre[u] = cellCentre(grid, mx, my);
    const Cell c = grid.worldToCell(centre[u]);
    needs_fix[u] = !grid.inBounds(c) || regions.region_of_cell[static_cast<size_t>(grid.index(c.x, c.y))] != k;
  }
  std::vector<Point2> fixed = centre;
  if (std::find(needs_fix.begin(), needs_fix.end(), 1) != needs_fix.end()) {
    for (int y = 0; y < grid.height; ++y) {
      for (int x = 0; x < grid.width; ++x) {
        const int k = regions.region_of_cell[static_cast<size_t>(grid.index(x, y))];
        if (k < 0 || !needs_fix[static_cast<size_t>(k)]) continue;
        const Point2 p = grid.cellToWorld(x, y);
        const double d = std::hypot(p.x - centre[static_cast<size_t>(k)].x, p.y - centre[static_cast<size_t>(k)].y);
        if (d < fix_distance[static_cast<size_t>(k)]) {
          fix_distance[static_cast<size_t>(k)] = d;
          fixed[static_cast<size_t>(k)] = p;
        }
      }
    }
  }
  Graph all;
  for (int k = 0; k < regions.count; ++k) {
    all.addVertex(fixed[static_cast<size_t>(k)].x, fixed[static_cast<size_t>(k)].y,
                  static_cast<double>(regions.cells[static_cast<size_t>(k)]) * cell_area);
  }
  for (const Door& d : regions.doors) all.addEdge(d.region_a, d.region_b);
  vertex_of_region.assign(static_cast<size_t>(regions.count), kNoVertex);
  if (regions.count == 0) return all;
  const auto components = all.connectedComponents();
  if (components.size() > 1) {
    size_t dropped = 0;
    double dropped_area = 0.0;
    for (size_t c = 1; c < components.size(); ++c) {
      dropped += components[c].size();
      for (VertexId v : components[c]) dropped_area += all.vertex(v).size;
    }
    note = " (dropped " + std::to_string(dropped) + " regions, " + metres(dropped_area) + " m^2, in " +
           std::to_string(components.size() - 1) + " parts not connected to the largest)";
  }
  vertex_of_region = all.keepVertices(components[0]);
  return all;
}

// Pass 1: a vertex whose region is larger than split_region_size and has at least
// split_min_neighbours neighbours is replaced by a vertex at each critical point on its
// boundary, all joined to each other and each to the region on the other side (a critical point
// between two split regions is one vertex shared by both).
Graph splitLargeRegions(const Graph& g0, const std::vector<CriticalPoint>& critical,
                        const std::vector<Door>& doors, const std::vector<VertexId>& vertex_of_region,
                        const OccupancyGrid& grid, const GraphBuilderParams& params, int& split_count) {
  const size_t n = g0.numVertices();
  std::vector<char> split(n, 0);
  split_count = 0;
  for (size_t v = 0; v < n; ++v) {
    const auto degree = g0.adjacentNodes(static_cast<VertexId>(v)).size();
    if (g0.vertex(static_cast<VertexId>(v)).size > params.split_region_size &&
        static_cast<int>(degree) >= params.split_min_neighbours) {
      split[v] = 1;
      ++split_count;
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
  return g1;
}

void checkInputs(const OccupancyGrid& grid, const GraphBuilderParams& params) {
  if (grid.width <= 0 || grid.height <= 0) {
    throw GraphBuildError("graph builder: the map is empty (" + std::to_string(grid.width) + " x " +
                          std::to_string(grid.height) + " cells)");
  }
  if (grid.data.size() != static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height)) {
    throw GraphBuildError("graph builder: the map has " + std::to_string(grid.data.size()) +
                          " cells of data for " + std::to_string(grid.width) + " x " +
                          std::to_string(grid.height));
  }
  if (!(grid.resolution > 0) || !std::isfinite(grid.resolution)) {
    throw GraphBuildError("graph builder: the map resolution must be positive (got " +
                          std::to_string(grid.resolution) + ")");
  }
  GraphBuilderParams copy = params;
  for (const ParamField& f : copy.fields()) {
    const double value = f.number();
    if (!(value >= f.min && value <= f.max)) {
      std::ostringstream msg;
      msg << "graph builder: parameter '" << f.name << "' = " << value << " is outside [" << f.min
          << ", " << f.max << "]";
      throw GraphBuildError(msg.str());
    }
  }
}

}  // namespace

std::vector<ParamField> GraphBuilderParams::fields() {
  return {
      ParamField::realField("min_clearance", "m",
                            "Voronoi points and regions keep further than this from any obstacle",
                            &min_clearance, 0.0, 100.0),
      ParamField::realField("critical_epsilon", "m",
                            "neighbourhood of a critical point: no Voronoi point in it has lower clearance",
                            &critical_epsilon, 0.0, 100.0),
      ParamField::realField("split_region_size", "m^2",
                            "pass 1 splits a vertex whose region is larger into its critical points",
                            &split_region_size, 0.0, 1e9),
      ParamField::realField("vertex_merge_distance", "m", "pass 3 merges vertices closer than this",
                            &vertex_merge_distance, 0.0, 1000.0),
      ParamField::realField("nudge_epsilon", "m",
                            "pass 4 moves a vertex within this distance to see more vertices",
                            &nudge_epsilon, 0.0, 100.0),
      ParamField::realField("edge_merge_factor", "",
                            "pass 5 drops edge uv when another path is at most this times euclidDist(u, v)",
                            &edge_merge_factor, 1.0, 100.0),
      ParamField::integerField("seed", "pass 4 tie-breaking among equally good points", &seed,
                               -2147483648.0, 2147483647.0),
      ParamField::flagField("unknown_blocks_sight", "unknown cells block line of sight (passes 2 and 4)",
                            &unknown_blocks_sight),
      ParamField::realField("voronoi_basis_angle", "rad",
                            "two nearest obstacles are on different walls when they span at least this angle",
                            &voronoi_basis_angle, 0.0, kPi),
      ParamField::realField("critical_clearance_ratio", "",
                            "a critical point's clearance is below this share of its neighbours' mean",
                            &critical_clearance_ratio, 0.0, 1.0),
      ParamField::realField("critical_opposite_tolerance", "rad",
                            "a critical point's two basis points lie pi +- this apart",
                            &critical_opposite_tolerance, 0.0, kPi),
      ParamField::integerField("split_min_neighbours",
                               "pass 1 splits only regions with at least this many neighbours",
                               &split_min_neighbours, 0.0, 1e6),
      ParamField::flagField("merge_along_edges_only",
                            "pass 3 merges close vertices only when an edge joins them",
                            &merge_along_edges_only),
      ParamField::flagField("merge_repeat",
                            "pass 3 repeats the merge until no close vertices are left to merge (SLAM maps)",
                            &merge_repeat),
      ParamField::flagField("nudge_keep_separation",
                            "pass 4 does not move a vertex nearer than vertex_merge_distance to a vertex it sees (SLAM maps)",
                            &nudge_keep_separation),
      ParamField::flagField("repair_blocked_edges",
                            "after pass 5 drop or reroute (via free-path bends) edges that are not a line of sight (SLAM maps)",
                            &repair_blocked_edges),
      ParamField::realField("repair_detour_factor", "",
                            "a blocked edge is dropped when the graph joins its ends within this times their free path",
                            &repair_detour_factor, 1.0, 1000.0),
      ParamField::integerField("threads", "worker threads for the distance transform and Voronoi scan (0: one per core)",
                               &threads, 0.0, 256.0),
  };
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
bool placeable(const OccupancyGrid& grid, const PlacementMask& allowed, const Cell& c) {
  if (!grid.isFree(c)) return false;
  return allowed.empty() || allowed[static_cast<size_t>(grid.index(c.x, c.y))] != 0;
}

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

Graph mergeCloseVertices(const Graph& g, const OccupancyGrid& grid, double distance,
                         bool along_edges_only, const PlacementMask& allowed) {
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
  // Groups numbered in order of their smallest member.
  std::vector<VertexId> group_of(n, kNoVertex);
  std::vector<std::vector<VertexId>> members;
  for (size_t v = 0; v < n; ++v) {
    const size_t root = find(v);
    if (group_of[root] == kNoVertex) {
      group_of[root] = static_cast<VertexId>(members.size());
      members.emplace_back();
    }
    group_of[v] = group_of[root];
    members[static_cast<size_t>(group_of[v])].push_back(static_cast<VertexId>(v));
  }
  Graph merged;
  for (const auto& group : members) {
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
    merged.addVertex(x, y, size);
  }
  for (size_t u = 0; u < n; ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      merged.addEdge(group_of[u], group_of[static_cast<size_t>(v)]);
    }
  }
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

GraphBuildResult buildTopologicalGraph(const OccupancyGrid& grid, const GraphBuilderParams& params,
                                       const BuildProgress& progress) {
  checkInputs(grid, params);
  GraphBuildResult result;
  auto note = [&](const std::string& line) {
    result.log.push_back(line);
    if (progress) progress(line);
  };

  const size_t free_cells = grid.countFree();
  if (free_cells == 0) throw GraphBuildError("graph builder: the map has no free cell");
  const DistanceField field = computeDistanceField(grid, threadCount(params.threads));
  const double widest = widestClearance(grid, field);
  // The same test as findVoronoiPoints/findRegions: strictly further than min_clearance.
  const double min_cells = params.min_clearance / grid.resolution;
  if (widest / grid.resolution * (widest / grid.resolution) <= min_cells * min_cells + 1e-6) {
    throw GraphBuildError("graph builder: no free space is wider than min_clearance = " +
                          metres(params.min_clearance) + " m from the walls: the widest clearance in the map is " +
                          metres(widest) + " m (" + std::to_string(free_cells) + " free cells)");
  }

  VoronoiOptions voronoi_options;
  voronoi_options.min_clearance = params.min_clearance;
  voronoi_options.min_basis_angle = params.voronoi_basis_angle;
  voronoi_options.threads = threadCount(params.threads);
  result.voronoi = findVoronoiPoints(grid, field, voronoi_options);
  note("voronoi: " + std::to_string(result.voronoi.size()) + " points (widest clearance " + metres(widest) + " m)");

  result.critical_points = findCriticalPoints(grid, result.voronoi, params);
  Regions regions = findRegions(grid, field, result.critical_points, params.min_clearance);
  result.num_regions = regions.count;
  note("critical points: " + std::to_string(result.critical_points.size()) + " (" +
       std::to_string(regions.doors.size()) + " critical lines between two regions)");
  note("regions: " + std::to_string(regions.count));

  std::vector<VertexId> vertex_of_region;
  std::string dropped;
  Graph& g0 = result.stages[0];
  g0 = buildRegionGraph(grid, regions, vertex_of_region, dropped);
  result.region_of_cell = std::move(regions.region_of_cell);
  if (g0.numVertices() == 0) {
    throw GraphBuildError("graph builder: the critical lines left no region of free space wider than min_clearance = " +
                          metres(params.min_clearance) + " m");
  }
  note(countsLine("G0", g0) + dropped);

  int split_count = 0;
  result.stages[1] = splitLargeRegions(g0, result.critical_points, regions.doors, vertex_of_region, grid,
                                       params, split_count);
  note(countsLine("G1", result.stages[1]) + " (split " + std::to_string(split_count) +
       " regions larger than " + metres(params.split_region_size) + " m^2)");

  VisibilityOptions visibility;
  visibility.unknown_blocks = params.unknown_blocks_sight;
  result.stages[2] = removeDegreeTwoVertices(result.stages[1], grid, visibility);
  note(countsLine("G2", result.stages[2]));
  // Passes 3 and 4 place vertices only where Voronoi points and regions may be.
  PlacementMask walkable(grid.data.size(), 0);
  const double min_squared = min_cells * min_cells + 1e-6;
  for (size_t i = 0; i < walkable.size(); ++i) {
    walkable[i] = grid.data[i] == kCellFree && field.squared_distance[i] > min_squared ? 1 : 0;
  }
  result.stages[3] = mergeCloseVertices(result.stages[2], grid, params.vertex_merge_distance,
                                        params.merge_along_edges_only, walkable);
  int merge_rounds = 1;
  while (params.merge_repeat) {
    Graph again = mergeCloseVertices(result.stages[3], grid, params.vertex_merge_distance,
                                     params.merge_along_edges_only, walkable);
    if (again.numVertices() == result.stages[3].numVertices()) break;
    result.stages[3] = std::move(again);
    ++merge_rounds;
  }
  note(countsLine("G3", result.stages[3]) +
       (params.merge_repeat ? " (" + std::to_string(merge_rounds) + " merge rounds)" : std::string()));
  result.stages[4] = nudgeVertices(result.stages[3], grid, params.nudge_epsilon, params.seed, visibility,
                                   walkable, params.nudge_keep_separation ? params.vertex_merge_distance : 0.0);
  note(countsLine("G4", result.stages[4]));
  result.stages[5] = removeRedundantEdges(result.stages[4], params.edge_merge_factor);
  if (params.repair_blocked_edges) {
    std::string repair_log;
    result.stages[5] = repairBlockedEdges(result.stages[5], grid, visibility, walkable,
                                          params.vertex_merge_distance, params.repair_detour_factor,
                                          &repair_log);
    std::string separate_log;
    result.stages[5] = separateCloseVertices(result.stages[5], grid, visibility, walkable, params.vertex_merge_distance,
                                             &separate_log);
    note(countsLine("G5", result.stages[5]) + " (" + repair_log + "; " + separate_log + ")");
  } else {
    note(countsLine("G5", result.stages[5]));
  }

  result.graph = result.stages[5];
  const auto components = result.graph.connectedComponents();
  if (components.size() > 1) {
    size_t dropped_vertices = 0;
    for (size_t c = 1; c < components.size(); ++c) dropped_vertices += components[c].size();
    result.graph.keepVertices(components[0]);
    note("graph: " + std::to_string(result.graph.numVertices()) + " vertices, " +
         std::to_string(result.graph.numEdges()) + " edges (dropped " + std::to_string(dropped_vertices) +
         " vertices in " + std::to_string(components.size() - 1) + " parts not connected to the largest)");
  } else {
    note(countsLine("graph", result.graph) + " (connected)");
  }
  return result;
}

}  // namespace mrg
