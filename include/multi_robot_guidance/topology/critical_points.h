#pragma once
// The second stage of graph building: the critical points of the Voronoi diagram, the narrow
// places (doors, corridor ends) whose critical lines cut free space into regions.
#include <vector>

#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topology_types.h"

namespace mrg {

// criticalPointOptions(GraphBuilderParams) in topological_map.h gives the builder's values.
struct CriticalPointOptions {
  double epsilon = 0.25;  // m: the neighbourhood (at least the 8 neighbouring cells)
  // Clearance below this share of the neighbourhood's mean clearance (drops the plateaus of
  // corridors of constant width).
  double clearance_ratio = 0.999;
  // Two basis points on opposite sides, pi +- this.
  double opposite_tolerance = 0.2617993877991494;  // rad (pi / 12)
};

// The paper: no Voronoi point of lower clearance within epsilon. The authors added: at least one
// Voronoi neighbour, clearance below clearance_ratio x the neighbours' mean, two basis points on
// opposite sides, and of two critical points within epsilon the one further below its mean.
// In Voronoi (grid index) order; each point's basis is the pair spanning the widest angle.
std::vector<CriticalPoint> findCriticalPoints(const OccupancyGrid& grid,
                                              const std::vector<VoronoiPoint>& voronoi,
                                              const CriticalPointOptions& options);

}  // namespace mrg
