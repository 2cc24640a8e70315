#pragma once
// Topological map generation (the paper's section of that name): occupancy grid -> Voronoi
// diagram -> critical points and lines -> regions -> G0 -> five refinement passes -> G5, then
// the largest connected component. Every stage is kept so tools can draw and count them.
#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph.h"
#include "multi_robot_guidance/occupancy_grid.h"
#include "multi_robot_guidance/parameters.h"

namespace mrg {

struct GraphBuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The paper's values are the defaults; docs/graph_generation.md says why any differ.
struct GraphBuilderParams {
  double min_clearance = 0.3;           // m: no Voronoi point nearer an obstacle than this
  double critical_epsilon = 0.25;       // m: neighbourhood for critical points
  double split_region_size = 15.0;      // m^2: pass 1 splits larger regions
  double vertex_merge_distance = 2.0;   // m: pass 3
  double nudge_epsilon = 0.25;          // m: pass 4 search neighbourhood
  double edge_merge_factor = 1.05;      // pass 5
  int seed = 0;                         // pass 4 tie-breaking among equally good points
  bool unknown_blocks_sight = true;     // visibility through unknown cells

  // Every field, for flags and ROS parameters (see parameters.h). Pointers refer to *this.
  std::vector<ParamField> fields();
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

struct GraphBuildResult {
  std::vector<VoronoiPoint> voronoi;
  std::vector<CriticalPoint> critical_points;
  std::vector<int> region_of_cell;  // per grid index: region id, or -1 (obstacle / line / none)
  int num_regions = 0;
  std::array<Graph, 6> stages;      // G0 .. G5 as the passes left them
  Graph graph;                      // the largest connected component of G5: the result
  // One line per stage: "G3: 49 vertices, 122 edges" and what was dropped and why.
  std::vector<std::string> log;
};

// Progress lines ("voronoi: 1234 points") as each stage finishes; may be empty.
using BuildProgress = std::function<void(const std::string&)>;

// Throws GraphBuildError when the map has no free space, or no free space wide enough for
// min_clearance (the message says so and gives the widest clearance found).
GraphBuildResult buildTopologicalGraph(const OccupancyGrid& grid, const GraphBuilderParams& params,
                                       const BuildProgress& progress = {});

}  // namespace mrg
