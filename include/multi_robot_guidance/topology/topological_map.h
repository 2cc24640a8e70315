#pragma once
// Topological map generation (the paper's section of that name): occupancy grid -> Voronoi
// diagram -> critical points and lines -> regions -> G0 -> five refinement passes -> G5, then
// the largest connected component (and that of every other free part kept, min_part_area).
// Every stage is kept so tools can draw and count them.
//
// The stages are in their own headers, each including only those before it: voronoi.h,
// critical_points.h, regions.h (regions and G0), refinement.h (passes 1-5), slam_repair.h
// (the optional fixes for SLAM-made maps), the types they share in topology_types.h. This header
// has the parameters users set, the options of each stage made from them, and the whole build.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/critical_points.h"
#include "multi_robot_guidance/topology/refinement.h"
#include "multi_robot_guidance/topology/regions.h"
#include "multi_robot_guidance/topology/slam_repair.h"
#include "multi_robot_guidance/topology/topology_types.h"
#include "multi_robot_guidance/topology/voronoi.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

// The paper's values are the defaults; docs/graph_generation.md says why any differ. The
// fields after `unknown_blocks_sight` are choices the paper leaves out and the authors' code made.
struct GraphBuilderParams {
  double min_clearance = 0.3;           // m: no Voronoi point nearer an obstacle than this
  double critical_epsilon = 0.25;       // m: neighbourhood for critical points
  double split_region_size = 15.0;      // m^2: pass 1 splits larger regions
  double vertex_merge_distance = 2.0;   // m: pass 3
  double nudge_epsilon = 0.25;          // m: pass 4 search neighbourhood
  double edge_merge_factor = 1.05;      // pass 5
  int seed = 0;                         // pass 4 tie-breaking among equally good points
  bool unknown_blocks_sight = true;     // visibility through unknown cells

  // Voronoi: two nearest obstacles are basis points on different walls when they span at
  // least this angle at the cell (a square corner spans 90 degrees: not a wall-to-wall edge).
  double voronoi_basis_angle = 1.7453292519943295;  // rad (100 degrees)
  // Critical points: clearance below this share of the neighbourhood's mean clearance (drops
  // the plateaus of corridors of constant width).
  double critical_clearance_ratio = 0.999;
  // Critical points: two basis points on opposite sides, pi +- this.
  double critical_opposite_tolerance = 0.2617993877991494;  // rad (pi / 12)
  // Pass 1 splits a large region only when it has at least this many neighbours.
  int split_min_neighbours = 3;
  // Pass 3 merges close vertices only along edges (else any two close vertices).
  bool merge_along_edges_only = true;
  // The fixes for SLAM-made maps (docs/graph_generation.md, docs/real_maps.md). Their defaults
  // switch them off, so the paper's maps give the authors' graphs unchanged.
  // Pass 3 repeats the merge until no group is left to merge (a merged vertex can land closer
  // than vertex_merge_distance to another one).
  bool merge_repeat = false;
  // Pass 4 rejects a point that is closer than vertex_merge_distance to a vertex it sees and
  // nearer to it than the vertex was before.
  bool nudge_keep_separation = false;
  // After pass 5: an edge that is not a line of sight is dropped when the rest of the graph
  // joins its ends within repair_detour_factor x the length of a free path between them, and
  // otherwise replaced by a chain along that free path whose links are lines of sight.
  bool repair_blocked_edges = false;
  double repair_detour_factor = 1.5;
  // Free parts (PartOptions, regions.h): besides the largest connected set of regions, every set
  // of at least min_part_area m^2 gets vertices (infinity: the largest alone, as the authors);
  // the free part holding exterior_border_share of the map border's cells is the outside of a
  // floor plan and gets none (map/free_parts.h).
  double min_part_area = kInfinity;
  double exterior_border_share = 0.25;
  // Open halls, after pass 5 and the repair: an edge crossing another one is removed when the
  // graph joins its ends within this factor of its length (removeCrossingEdges; 0: off).
  double crossing_edge_factor = 0.0;
  // Worker threads for the distance transform and the Voronoi scan (0: one per core, at most
  // 8); the result does not depend on it.
  int threads = 0;

  // Every field, for flags and ROS parameters (see parameters.h). Pointers refer to *this.
  std::vector<ParamField> fields();
};

// Each stage's options as buildTopologicalGraph sets them from the parameters.
VoronoiOptions voronoiOptions(const GraphBuilderParams& params);
CriticalPointOptions criticalPointOptions(const GraphBuilderParams& params);
RegionOptions regionOptions(const GraphBuilderParams& params);
PartOptions partOptions(const GraphBuilderParams& params);
RefinementOptions refinementOptions(const GraphBuilderParams& params);
SlamRepairOptions slamRepairOptions(const GraphBuilderParams& params);

struct GraphBuildResult {
  std::vector<VoronoiPoint> voronoi;
  std::vector<CriticalPoint> critical_points;
  // Per grid index: region id, or -1 (obstacle, critical line, or within min_clearance of an
  // obstacle). Regions of the parts not kept are numbered too but have no vertex.
  std::vector<int> region_of_cell;
  int num_regions = 0;
  // G0 .. G5 as the passes left them. G0 has a vertex per region of the kept connected sets of
  // regions (the largest, and those of min_part_area), in region id order; G1's critical-point
  // vertices have size 0.
  std::array<Graph, 6> stages;
  // The result: the largest connected component of G5 in each kept part (one component per
  // part: guidance works within a component).
  Graph graph;
  // One line per stage: "G3: 49 vertices, 122 edges" and what was dropped and why.
  std::vector<std::string> log;
};

// Progress lines ("voronoi: 1234 points") as each stage finishes; may be empty.
using BuildProgress = std::function<void(const std::string&)>;

// Throws GraphBuildError when the map has no free space, or no free space wide enough for
// min_clearance (the message says so and gives the widest clearance found), for an empty or
// inconsistent grid and for a parameter outside its bounds in fields() (named).
GraphBuildResult buildTopologicalGraph(const OccupancyGrid& grid, const GraphBuilderParams& params,
                                       const BuildProgress& progress = {});

// The refinement passes (refinement.h) and the SLAM repair (slam_repair.h) can be run on their
// own: removeDegreeTwoVertices, mergeCloseVertices, nudgeVertices, removeRedundantEdges,
// repairBlockedEdges, separateCloseVertices.

}  // namespace mrg
