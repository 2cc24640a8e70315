#pragma once
// The fourth stage of graph building: the paper's five refinement passes, G0 -> G5. Each pass
// returns a new graph; vertex order is kept where vertices survive.
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topology_types.h"

namespace mrg {

// refinementOptions(GraphBuilderParams) in topological_map.h gives the builder's values.
struct RefinementOptions {
  double split_region_size = 15.0;  // m^2: pass 1 splits larger regions ...
  int split_min_neighbours = 3;     // ... that have at least this many neighbours
  VisibilityOptions visibility;     // passes 2 and 4
  double merge_distance = 2.0;      // m: pass 3
  bool merge_along_edges_only = true;
  bool merge_repeat = false;        // pass 3 until a round merges nothing
  double nudge_epsilon = 0.25;      // m: pass 4
  int seed = 0;                     // pass 4 tie-breaking
  double nudge_min_separation = 0.0;  // m: pass 4 (0: no separation kept)
  double edge_merge_factor = 1.05;  // pass 5
};

// Pass 1: a vertex whose region is larger than split_region_size and has at least
// split_min_neighbours neighbours is replaced by a vertex at each critical point on its
// boundary, all joined to each other and each to the region on the other side (a critical point
// between two split regions is one vertex shared by both). `split_count` (may be null) gets the
// number of regions split.
Graph splitLargeRegions(const Graph& g0, const std::vector<CriticalPoint>& critical,
                        const std::vector<Door>& doors, const std::vector<VertexId>& vertex_of_region,
                        const OccupancyGrid& grid, const RefinementOptions& options, int* split_count = nullptr);

// Pass 2: removes every vertex with exactly two neighbours that see each other (isVisible),
// joining the two; repeated until no vertex qualifies, so straight chains shrink to their ends.
Graph removeDegreeTwoVertices(const Graph& g, const OccupancyGrid& grid,
                              const VisibilityOptions& visibility);

// Pass 3: merges vertices closer than `distance` (strictly) into one at their mean position
// (or at the member nearest that mean when the mean is not an allowed cell); groups are the
// connected components of the edges shorter than `distance` (along_edges_only) or of all close
// pairs. Sizes add up; edges between groups are kept.
Graph mergeCloseVertices(const Graph& g, const OccupancyGrid& grid, double distance,
                         bool along_edges_only, const PlacementMask& allowed = {});
// Pass 3 as buildTopologicalGraph runs it: mergeCloseVertices with the options, repeated while
// merge_repeat and a round merges something. `rounds` (may be null) gets the rounds run.
Graph mergeVertices(const Graph& g, const OccupancyGrid& grid, const RefinementOptions& options,
                    const PlacementMask& allowed, int* rounds = nullptr);

// Pass 4: moves each vertex in id order to the allowed free cell centre within `epsilon` (m) of
// it that sees the most vertices; it stays unless a point sees strictly more. Ties among the best
// points are broken by a generator seeded with `seed`, so the result is deterministic per seed.
// With min_separation > 0 a point is rejected when it is closer than min_separation to a vertex
// it sees and nearer to it than the current position.
Graph nudgeVertices(const Graph& g, const OccupancyGrid& grid, double epsilon, int seed,
                    const VisibilityOptions& visibility, const PlacementMask& allowed = {},
                    double min_separation = 0.0);

// Pass 5: for each edge uv in order (u < v ascending), removes it when
// pathDist(u, v) without it <= factor * euclidDist(u, v).
Graph removeRedundantEdges(const Graph& g, double factor);

// Open halls (after pass 5, off in the paper's algorithm): longest first, an edge that crosses
// another edge is removed when the rest of the graph still joins its ends within
// factor * euclidDist(u, v); `removed` gets the count.
Graph removeCrossingEdges(const Graph& g, double factor, int* removed = nullptr);

}  // namespace mrg
