#pragma once
// The types the stages of graph building hand to each other (voronoi.h -> critical_points.h ->
// regions.h -> refinement.h -> slam_repair.h, put together by topological_map.h). They live
// here, below every stage, so that a stage includes only the stages before it.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg {

struct GraphBuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct VoronoiPoint {
  Cell cell;
  double clearance = 0.0;    // m, distance to the nearest obstacle
  std::vector<Cell> basis;   // the nearest obstacle cells (two or more)
};

struct CriticalPoint {
  Cell cell;
  double clearance = 0.0;
  std::vector<Cell> basis;   // the critical line runs from each basis cell through `cell`
};

// A critical line with a region on either side: an edge of G0 and, for pass 1, a point.
struct Door {
  size_t critical_point;   // index into the critical points
  int region_a, region_b;  // region_a < region_b
};

// Where passes 3 and 4 (and the SLAM repair) may put a vertex, per grid index (non-zero:
// allowed). Empty: any free cell. buildTopologicalGraph allows the cells more than
// min_clearance from every obstacle (walkableCells, regions.h), so no vertex ends up hugging a
// wall.
using PlacementMask = std::vector<uint8_t>;

// Whether a vertex may stand on cell c: a free cell the mask allows.
inline bool placeable(const OccupancyGrid& grid, const PlacementMask& allowed, const Cell& c) {
  if (!grid.isFree(c)) return false;
  return allowed.empty() || allowed[static_cast<size_t>(grid.index(c.x, c.y))] != 0;
}

}  // namespace mrg
