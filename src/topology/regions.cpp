// Critical lines, regions and G0 (docs/graph_generation.md, steps 5 and 6).
#include "multi_robot_guidance/topology/regions.h"

#include "multi_robot_guidance/map/free_parts.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>
#include <utility>

namespace mrg {

namespace {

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

struct CriticalLines {
  std::vector<char> on_line;                 // per grid index
  std::vector<std::vector<size_t>> cells_of; // per critical point: its line's cells
};

CriticalLines drawCriticalLines(const OccupancyGrid& grid, const std::vector<CriticalPoint>& critical) {
  CriticalLines lines;
  lines.on_line.assign(static_cast<size_t>(grid.width) * grid.height, 0);
  lines.cells_of.resize(critical.size());
  for (size_t k = 0; k < critical.size(); ++k) {
    const CriticalPoint& cp = critical[k];
    auto mark = [&](int x, int y) {
      if (!grid.inBounds(x, y)) return;
      const size_t i = static_cast<size_t>(grid.index(x, y));
      lines.on_line[i] = 1;
      lines.cells_of[k].push_back(i);
    };
    for (const Cell& basis : cp.basis) drawLine4(basis, cp.cell, mark);
  }
  return lines;
}

// Numbers the 8-connected parts of the walkable cells off the lines, in grid index order of
// their first cell, with their cell counts and coordinate sums.
void labelRegions(const OccupancyGrid& grid, const PlacementMask& walkable, const std::vector<char>& on_line,
                  Regions& r) {
  const int w = grid.width;
  const size_t n = static_cast<size_t>(w) * grid.height;
  auto open = [&](size_t i) { return r.region_of_cell[i] < 0 && !on_line[i] && walkable[i]; };
  r.region_of_cell.assign(n, -1);
  std::vector<size_t> stack;
  for (size_t start = 0; start < n; ++start) {
    if (!open(start)) continue;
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
          if (!open(q)) continue;
          r.region_of_cell[q] = id;
          stack.push_back(q);
        }
      }
    }
  }
}

// The pairs of regions 4-adjacent to one cell of the line, in ascending order.
std::set<std::pair<int, int>> regionsAcross(const OccupancyGrid& grid, const std::vector<int>& region_of_cell,
                                            const std::vector<size_t>& line) {
  const int w = grid.width;
  std::set<std::pair<int, int>> pairs;
  for (size_t i : line) {
    const int x = static_cast<int>(i % static_cast<size_t>(w)), y = static_cast<int>(i / static_cast<size_t>(w));
    int around[4];
    int m = 0;
    const int nx[4] = {x + 1, x - 1, x, x};
    const int ny[4] = {y, y, y + 1, y - 1};
    for (int t = 0; t < 4; ++t) {
      if (!grid.inBounds(nx[t], ny[t])) continue;
      const int region = region_of_cell[static_cast<size_t>(grid.index(nx[t], ny[t]))];
      if (region >= 0) around[m++] = region;
    }
    for (int a = 0; a < m; ++a) {
      for (int b = a + 1; b < m; ++b) {
        if (around[a] != around[b]) pairs.insert({std::min(around[a], around[b]), std::max(around[a], around[b])});
      }
    }
  }
  return pairs;
}

// Each region's centroid as a point, or the region's cell nearest it when the centroid's cell
// is not in the region (a ring or an L): G0's vertex must stand in its own region.
std::vector<Point2> regionCentres(const OccupancyGrid& grid, const Regions& regions) {
  std::vector<Point2> centre(static_cast<size_t>(regions.count));
  std::vector<char> needs_fix(static_cast<size_t>(regions.count), 0);
  std::vector<double> fix_distance(static_cast<size_t>(regions.count), kInfinity);
  for (int k = 0; k < regions.count; ++k) {
    const size_t u = static_cast<size_t>(k);
    const double mx = regions.sum_x[u] / regions.cells[u], my = regions.sum_y[u] / regions.cells[u];
    centre[u] = Point2{grid.origin_x + (mx + 0.5) * grid.resolution, grid.origin_y + (my + 0.5) * grid.resolution};
    const Cell c = grid.worldToCell(centre[u]);
    needs_fix[u] = !grid.inBounds(c) || regions.region_of_cell[static_cast<size_t>(grid.index(c.x, c.y))] != k;
  }
  std::vector<Point2> fixed = centre;
  if (std::find(needs_fix.begin(), needs_fix.end(), 1) == needs_fix.end()) return fixed;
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
  return fixed;
}

}  // namespace

PlacementMask walkableCells(const OccupancyGrid& grid, const DistanceField& field, const RegionOptions& options) {
  const double min_cells = options.min_clearance / grid.resolution;
  const double min_squared = min_cells * min_cells + 1e-6;
  PlacementMask walkable(grid.data.size(), 0);
  for (size_t i = 0; i < walkable.size(); ++i) {
    walkable[i] = grid.data[i] == kCellFree && field.squared_distance[i] > min_squared ? 1 : 0;
  }
  return walkable;
}

Regions findRegions(const OccupancyGrid& grid, const PlacementMask& walkable,
                    const std::vector<CriticalPoint>& critical) {
  const CriticalLines lines = drawCriticalLines(grid, critical);
  Regions r;
  labelRegions(grid, walkable, lines.on_line, r);
  for (size_t k = 0; k < critical.size(); ++k) {
    for (const auto& p : regionsAcross(grid, r.region_of_cell, lines.cells_of[k])) {
      r.doors.push_back({k, p.first, p.second});
    }
  }
  return r;
}

RegionGraph buildRegionGraph(const OccupancyGrid& grid, const Regions& regions, const PartOptions& options) {
  const double cell_area = grid.resolution * grid.resolution;
  const std::vector<Point2> centre = regionCentres(grid, regions);
  RegionGraph g0;
  Graph& all = g0.graph;
  for (int k = 0; k < regions.count; ++k) {
    all.addVertex(centre[static_cast<size_t>(k)].x, centre[static_cast<size_t>(k)].y,
                  static_cast<double>(regions.cells[static_cast<size_t>(k)]) * cell_area);
  }
  for (const Door& d : regions.doors) all.addEdge(d.region_a, d.region_b);
  g0.vertex_of_region.assign(static_cast<size_t>(regions.count), kNoVertex);
  if (regions.count == 0) return g0;
  // As the authors did, regions no door joins to the largest set (closed box interiors, SLAM
  // pockets) get no vertex, unless their set is at least min_part_area (a wing the map does not
  // join to the rest); the exterior of a floor plan never does.
  const auto components = all.connectedComponents();
  std::vector<char> exterior(components.size(), 0);
  if (options.exterior_border_share <= 1.0) {
    const FreeParts parts = findFreeParts(grid, options.exterior_border_share);
    std::vector<int> part_of_region(static_cast<size_t>(regions.count), -1);
    for (size_t i = 0; i < regions.region_of_cell.size(); ++i) {
      const int k = regions.region_of_cell[i];
      if (k >= 0 && part_of_region[static_cast<size_t>(k)] < 0) part_of_region[static_cast<size_t>(k)] = parts.label[i];
    }
    for (size_t c = 0; c < components.size(); ++c) {
      const int part = part_of_region[static_cast<size_t>(components[c].front())];
      exterior[c] = part >= 0 && parts.parts[static_cast<size_t>(part)].exterior ? 1 : 0;
    }
  }
  const auto area = [&](size_t c) {
    double sum = 0.0;
    for (VertexId v : components[c]) sum += all.vertex(v).size;
    return sum;
  };
  // The largest set that is not exterior (the largest of all when every set is).
  size_t largest = 0;
  while (largest < components.size() && exterior[largest]) ++largest;
  if (largest == components.size()) {
    largest = 0;
    exterior[0] = 0;
  }
  std::vector<VertexId> keep;
  for (size_t c = 0; c < components.size(); ++c) {
    const bool kept = c == largest || (!exterior[c] && area(c) >= options.min_part_area);
    if (kept) {
      keep.insert(keep.end(), components[c].begin(), components[c].end());
      ++g0.kept_parts;
      continue;
    }
    g0.dropped_regions += components[c].size();
    g0.dropped_area += area(c);
    ++g0.dropped_parts;
    if (exterior[c]) {
      ++g0.exterior_parts;
      g0.exterior_area += area(c);
    }
  }
  // One set keeps the order connectedComponents gives it (the authors' graphs are reproduced
  // vertex by vertex); several keep region id order.
  if (g0.kept_parts > 1) std::sort(keep.begin(), keep.end());
  g0.vertex_of_region = all.keepVertices(keep);
  return g0;
}

}  // namespace mrg
