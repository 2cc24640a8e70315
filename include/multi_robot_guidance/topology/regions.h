#pragma once
// The third stage of graph building: the critical lines cut the free space into regions, and
// G0 has a vertex per region and an edge per critical line between two regions.
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topology_types.h"
#include "multi_robot_guidance/topology/voronoi.h"

namespace mrg {

// regionOptions(GraphBuilderParams) in topological_map.h gives the builder's values.
struct RegionOptions {
  double min_clearance = 0.3;  // m: regions are the free space further than this from obstacles
};

// The free cells further than min_clearance from every obstacle (the authors' inflated free
// space; the same test as findVoronoiPoints): where regions are, and where the later passes
// may put a vertex.
PlacementMask walkableCells(const OccupancyGrid& grid, const DistanceField& field, const RegionOptions& options);

struct Regions {
  std::vector<int> region_of_cell;  // per grid index: region id, or -1
  int count = 0;
  std::vector<long long> cells;     // per region
  std::vector<double> sum_x, sum_y; // per region: sums of its cells' x and y (cells)
  std::vector<Door> doors;          // per critical line, each pair of regions it separates
};

// Regions: the 8-connected parts of the walkable cells once the critical lines (basis point ->
// critical point -> basis point, 4-connected, so that they separate 8-connected parts) are drawn.
// A door is a pair of regions 4-adjacent to a cell of the same line.
Regions findRegions(const OccupancyGrid& grid, const PlacementMask& walkable,
                    const std::vector<CriticalPoint>& critical);

struct RegionGraph {
  // G0: a vertex per region of the largest connected set of regions, in region id order, at the
  // region's centroid (at its cell nearest the centroid when the centroid is outside the region),
  // size = its area in m^2; an edge per door.
  Graph graph;
  std::vector<VertexId> vertex_of_region;  // kNoVertex for the regions left out
  // What was left out: regions not connected to the largest set, their area, in how many parts.
  size_t dropped_regions = 0;
  double dropped_area = 0.0;  // m^2
  size_t dropped_parts = 0;
};

RegionGraph buildRegionGraph(const OccupancyGrid& grid, const Regions& regions);

}  // namespace mrg
