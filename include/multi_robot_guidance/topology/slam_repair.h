#pragma once
// The last, optional stage of graph building (GraphBuilderParams::repair_blocked_edges): after
// pass 5, the fixes for SLAM-made maps, where the passes leave edges that are not a line of
// sight and vertices that crowd each other (docs/graph_generation.md, docs/real_maps.md).
#include <string>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topology_types.h"

namespace mrg {

// slamRepairOptions(GraphBuilderParams) in topological_map.h gives the builder's values.
struct SlamRepairOptions {
  VisibilityOptions visibility;
  double min_separation = 2.0;  // m: no two vertices that see each other closer than this
  double detour_factor = 1.5;   // a blocked edge is dropped when the graph joins its ends within
                                // this times the length of a free path between them
};

// For each edge uv, in order, that is not a line of sight: a shortest free path from u to v is
// found over the allowed cells (other free cells cost 20 times more; cost grows near walls, so
// the path keeps to the middle of passages). The edge is dropped when pathDist(u, v) without it
// is at most detour_factor x that path's length; else it is replaced by a chain u - b1 - .. - v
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
// cell nearest their midpoint (within 1.5 min_separation) that sees all their neighbours and
// no other vertex closer than min_separation, else one of them moves (within 1.5
// min_separation) to a point that sees its neighbours and has no visible vertex within
// min_separation; repeated until no such pair can be removed.
Graph separateCloseVertices(const Graph& g, const OccupancyGrid& grid, const VisibilityOptions& visibility,
                            const PlacementMask& allowed, double min_separation, std::string* log = nullptr);

// Both, as buildTopologicalGraph runs them; `log` (may be null) gets "repair counts; separation
// counts".
Graph repairSlamGraph(const Graph& g5, const OccupancyGrid& grid, const PlacementMask& allowed,
                      const SlamRepairOptions& options, std::string* log = nullptr);

}  // namespace mrg
