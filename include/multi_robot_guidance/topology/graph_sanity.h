#pragma once
// Sanity rules for a topological graph checked against the map it was built from, so that a
// graph built from a noisy SLAM map (or any graph file) can be judged without looking at it:
//
//  1. clearance:      every vertex lies on a free cell at least `min_clearance` from the nearest
//                     non-free cell (the builder's own clearance threshold);
//  2. line of sight:  at least `min_line_of_sight_share` of the edges are a clear line of sight
//                     (isVisible on the grid); the others are listed;
//  3. connected:      the graph is one connected component (with min_part_area finite: one per
//                     free part, no free part holding vertices of two components); the free
//                     space at the clearance the graph does not reach is reported alongside;
//  4. separation:     no two vertices that see each other are closer than `merge_distance`
//                     (pairs with a wall between them are listed, and fail only when
//                     `close_pairs_through_walls_fail`);
//  5. proportion:     the vertex count is in proportion to the building: vertices per 100 m^2 of
//                     the free area the graph serves lies within [min, max]; the default bounds
//                     come from the authors' graphs of their maps (docs/real_maps.md says how);
//  6. covered:        every free part at the clearance of at least `min_part_area` holds a vertex
//                     (with the default, infinity, the largest one), except the outside of a
//                     floor plan (map/free_parts.h: the part holding `exterior_border_share` of
//                     the map border's cells).
//
// Besides the rules, the report measures the graph's shape in open halls: the highest degree,
// the edges that cross another edge, and the largest clique (vertices all joined to each other).
//
// Distances to obstacles are the exact Euclidean distance transform of voronoi.h (cell centre to
// the nearest non-free cell centre, the map border counting as a wall), the same field the graph
// builder thresholds, so a vertex the builder placed on a Voronoi point passes by construction.
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct GraphSanityParams {
  double min_clearance = 0.3;            // m: rule 1 (the builder's default clearance)
  double merge_distance = 2.0;           // m: rule 4 (the builder's pass-3 merge distance)
  double min_line_of_sight_share = 0.9;  // rule 2: share of edges that must be clear
  // Rule 5: vertices per 100 m^2 of served free area. The authors' four graphs lie between 4.24
  // (map3) and 5.87 (map1) (docs/real_maps.md); the bounds are a third of the lowest and three
  // times the highest, wide enough for buildings with larger halls or smaller rooms, narrow
  // enough to catch a graph fragmented by noise or one that lost most of the building.
  double min_vertices_per_100m2 = 1.4;
  double max_vertices_per_100m2 = 17.6;
  bool close_pairs_through_walls_fail = false;  // rule 4 also for pairs that do not see each other
  bool unknown_blocks_sight = true;             // rule 2 and 4: unknown cells block sight
  // Free components (at the clearance) without a vertex smaller than this are counted but not
  // listed one by one in the report (SLAM speckle leaves many).
  double list_dropped_min_area = 1.0;    // m^2
  // Rule 6 (and rule 3's reading), as the builder's fields of the same names.
  double min_part_area = kInfinity;      // m^2
  double exterior_border_share = 0.25;

  std::vector<ParamField> fields();
};

struct VertexClearanceIssue {
  VertexId vertex = kNoVertex;
  Point2 position;
  double clearance = 0.0;  // m; 0 for a non-free cell or one outside the map
  std::string problem;     // "outside the map", "on an occupied cell", "below the clearance" ...
};

struct BlockedEdge {
  VertexId a = kNoVertex, b = kNoVertex;
  double length = 0.0;      // m
  int blocked_cells = 0;    // cells of the line that block sight
  int line_cells = 0;       // cells of the line in all
  Point2 first_blocked;     // world centre of the first blocking cell walking from a to b
};

struct ClosePair {
  VertexId a = kNoVertex, b = kNoVertex;
  double distance = 0.0;  // m
  bool visible = false;   // the two see each other
  bool adjacent = false;  // joined by an edge
};

// A connected part (8-neighbourhood) of the free cells at or above the clearance.
struct FreeComponent {
  double area = 0.0;   // m^2
  Point2 centroid;     // world
  int vertices = 0;    // graph vertices on its cells
  bool exterior = false;  // in the outside of a floor plan (not walked; not listed as dropped)
  std::vector<int> graph_components;  // indices into component_sizes of its vertices, sorted
};

struct SanityRule {
  std::string name;     // "clearance", "line_of_sight", "connected", "separation", "proportion",
                        // "covered"
  bool passed = true;
  std::string summary;  // one line with the numbers
};

struct GraphSanityReport {
  size_t num_vertices = 0;
  size_t num_edges = 0;

  // Rule 1.
  std::vector<VertexClearanceIssue> clearance_issues;
  double min_vertex_clearance = 0.0;  // m, over all vertices
  VertexId min_clearance_vertex = kNoVertex;
  // Rule 2.
  std::vector<BlockedEdge> blocked_edges;
  double line_of_sight_share = 1.0;  // clear edges / edges (1 for a graph without edges)
  // Rule 3.
  std::vector<size_t> component_sizes;          // vertex counts, largest first
  std::vector<FreeComponent> free_components;   // largest first
  double served_area = 0.0;    // m^2: free components (at the clearance) holding a vertex
  double dropped_area = 0.0;   // m^2: free components (at the clearance) holding none
  int dropped_components = 0;
  double exterior_area = 0.0;  // m^2: free components (at the clearance) outside the building
  double free_area = 0.0;      // m^2: all free cells of the map
  // Rule 4.
  std::vector<ClosePair> close_pairs;  // all pairs closer than merge_distance, nearest first
  double min_vertex_distance = kInfinity;  // m, over all pairs
  // Rule 5.
  double vertices_per_100m2 = 0.0;  // per served area
  // Rule 6: free parts (at the clearance, not exterior) of min_part_area without a vertex.
  std::vector<FreeComponent> uncovered_parts;
  // Shape (no rule): highest degree and its vertex, edges crossing at least one other edge
  // (sharing no end), the largest set of vertices all joined to each other.
  size_t max_degree = 0;
  VertexId max_degree_vertex = kNoVertex;
  size_t crossing_edges = 0;
  size_t largest_clique = 0;

  // Notes that are not rules: what the graph reader changed in the file (GraphLoadReport:
  // edges listed at one end only, self-loops, duplicates), set by the caller that read it.
  // Printed by text(); they do not make the graph fail.
  std::vector<std::string> notes;

  std::vector<SanityRule> rules;  // the six rules in the order above
  bool passed() const;
  const SanityRule* rule(const std::string& name) const;  // nullptr for an unknown name
  // A human-readable report: one line per rule, then the details of the failures.
  std::string text(const GraphSanityParams& params) const;
};

// Clearance in metres of every cell (y * width + x): the distance from the cell centre to the
// nearest non-free cell centre (the map border counts as a wall); 0 on non-free cells.
std::vector<float> clearanceMap(const OccupancyGrid& grid);

// Runs the six rules and measures the shape. Throws std::invalid_argument for an empty graph or an empty map.
GraphSanityReport checkGraphSanity(const OccupancyGrid& grid, const Graph& graph,
                                   const GraphSanityParams& params = {});

}  // namespace mrg
