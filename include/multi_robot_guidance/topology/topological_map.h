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

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct GraphBuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
  // Worker threads for the distance transform and the Voronoi scan (0: one per core, at most
  // 8); the result does not depend on it.
  int threads = 0;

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
  // Per grid index: region id, or -1 (obstacle, critical line, or within min_clearance of an
  // obstacle). Regions not connected to the largest part are numbered too but have no vertex.
  std::vector<int> region_of_cell;
  int num_regions = 0;
  // G0 .. G5 as the passes left them. G0 has a vertex per region of the largest connected set
  // of regions, in region id order; G1's critical-point vertices have size 0.
  std::array<Graph, 6> stages;
  Graph graph;                      // the largest connected component of G5: the result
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

// The refinement passes on their own (buildTopologicalGraph runs them in this order after
// pass 1, which needs the regions). Each returns a new graph; vertex order is kept where
// vertices survive.

// Pass 2: removes every vertex with exactly two neighbours that see each other (isVisible),
// joining the two; repeated until no vertex qualifies, so straight chains shrink to their ends.
Graph removeDegreeTwoVertices(const Graph& g, const OccupancyGrid& grid,
                              const VisibilityOptions& visibility);
// Where passes 3 and 4 may put a vertex, per grid index (non-zero: allowed). Empty: any free
// cell. buildTopologicalGraph allows the cells more than min_clearance from every obstacle, so
// no vertex ends up hugging a wall.
using PlacementMask = std::vector<uint8_t>;

// Pass 3: merges vertices closer than `distance` (strictly) into one at their mean position
// (or at the member nearest that mean when the mean is not an allowed cell); groups are the
// connected components of the edges shorter than `distance` (along_edges_only) or of all close
// pairs. Sizes add up; edges between groups are kept.
Graph mergeCloseVertices(const Graph& g, const OccupancyGrid& grid, double distance,
                         bool along_edges_only, const PlacementMask& allowed = {});
// Pass 4: moves each vertex in id order to the allowed free cell centre within `epsilon` (m) of
// it that sees the most vertices; it stays unless a point sees strictly more. Ties among the best
// points are broken by a generator seeded with `seed`, so the result is deterministic per seed.
// With min_separation > 0 a point is rejected when it is closer than min_separation to a vertex
// it sees and nearer to it than the current position.
Graph nudgeVertices(const Graph& g, const OccupancyGrid& grid, double epsilon, int seed,
                    const VisibilityOptions& visibility, const PlacementMask& allowed = {},
                    double min_separation = 0.0);
// The blocked-edge repair (after pass 5, GraphBuilderParams::repair_blocked_edges). For each
// edge uv, in order, that is not a line of sight: a shortest free path from u to v is found
// over the allowed cells (other free cells cost 20 times more; cost grows near walls, so the
// path keeps to the middle of passages). The edge is dropped when pathDist(u, v) without it is
// at most detour_factor x that path's length; else it is replaced by a chain u - b1 - .. - v
// along the path, each b the furthest allowed path cell the previous vertex sees, moved back
// along the path where needed so it is at least min_separation from every vertex it sees, or
// replaced by an existing vertex within min_separation of it (or, when every bend would be
// crowded, of any path cell the previous vertex sees) that sees the previous one and further
// along. A chain that still crowds a vertex is used only for a bridge; otherwise the edge is
// dropped. Edges whose ends no free path joins are kept. `log` (may be null) gets one line of
// counts.
Graph repairBlockedEdges(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                         const PlacementMask& allowed, double min_separation, double detour_factor,
                         std::string* log = nullptr);
// After the repair: of two vertices closer than min_separation that see each other (closest
// pair first), one is removed and its edges given to the other when the other sees all its
// neighbours (so no edge loses its line of sight), else both become one vertex at the allowed
// cell nearest their midpoint (within min_separation) that sees all their neighbours and no
// other vertex closer than min_separation; repeated until no such pair can be removed.
Graph separateCloseVertices(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                            const PlacementMask& allowed, double min_separation, std::string* log = nullptr);
// Pass 5: for each edge uv in order (u < v ascending), removes it when
// pathDist(u, v) without it <= factor * euclidDist(u, v).
Graph removeRedundantEdges(const Graph& g, double factor);

}  // namespace mrg
