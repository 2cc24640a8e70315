#pragma once
// The third stage of graph building: the critical lines cut the free space into regions, and
// G0 has a vertex per region and an edge per critical line between two regions.
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topology_types.h"
#include "multi_robot_guidance/topology/voronoi.h"
#include "multi_robot_guidance/util/numbers.h"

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

// Which connected sets of regions G0 keeps (the free parts a person can be guided in).
struct PartOptions {
  // Besides the largest set, every set of at least this area (m^2) is kept; infinity keeps the
  // largest alone, as the authors did.
  double min_part_area = kInfinity;
  // A set in the free part holding at least this share of the map's border cells is the outside
  // of a floor plan (free_parts.h) and is not kept (above 1: no part is); when every set is
  // outside, the largest is kept all the same.
  double exterior_border_share = 0.25;
};

struct RegionGraph {
  // G0: a vertex per region of the kept connected sets of regions (PartOptions), in region id
  // order, at the
  // region's centroid (at its cell nearest the centroid when the centroid is outside the region),
  // size = its area in m^2; an edge per door.
  Graph graph;
  std::vector<VertexId> vertex_of_region;  // kNoVertex for the regions left out
  // What was left out: regions of the sets not kept, their area, in how many parts; of them, the
  // exterior parts and their area.
  size_t dropped_regions = 0;
  double dropped_area = 0.0;  // m^2
  size_t dropped_parts = 0;
  size_t exterior_parts = 0;
  double exterior_area = 0.0;  // m^2
  size_t kept_parts = 0;       // connected sets of regions with vertices
};

RegionGraph buildRegionGraph(const OccupancyGrid& grid, const Regions& regions,
                             const PartOptions& options = {});

}  // namespace mrg
