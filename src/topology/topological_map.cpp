// Topological map generation: occupancy grid -> Voronoi points -> critical points and lines ->
// regions -> G0 -> passes 1..5 -> the largest connected component, each stage from its own
// file (topological_map.h lists them). See docs/graph_generation.md for the choices made where
// the paper is silent.
#include "multi_robot_guidance/topology/topological_map.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include "multi_robot_guidance/util/numbers.h"
#include "multi_robot_guidance/util/parallel.h"

namespace mrg {

namespace {

// The distance transform and the Voronoi scan split rows over threads; past 8 the split costs
// more than it gains on the maps measured (docs/benchmarks.md).
unsigned threadCount(int requested) {
  if (requested > 0) return static_cast<unsigned>(requested);
  return static_cast<unsigned>(workerThreads(0, 8));
}

std::string countsLine(const std::string& name, const Graph& g) {
  return name + ": " + std::to_string(g.numVertices()) + " vertices, " +
         std::to_string(g.numEdges()) + " edges";
}

std::string metres(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.3g", value);
  return buffer;
}

void checkInputs(const OccupancyGrid& grid, const GraphBuilderParams& params) {
  if (grid.width <= 0 || grid.height <= 0) {
    throw GraphBuildError("graph builder: the map is empty (" + std::to_string(grid.width) + " x " +
                          std::to_string(grid.height) + " cells)");
  }
  if (grid.data.size() != static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height)) {
    throw GraphBuildError("graph builder: the map has " + std::to_string(grid.data.size()) +
                          " cells of data for " + std::to_string(grid.width) + " x " +
                          std::to_string(grid.height));
  }
  if (!(grid.resolution > 0) || !std::isfinite(grid.resolution)) {
    throw GraphBuildError("graph builder: the map resolution must be positive (got " +
                          std::to_string(grid.resolution) + ")");
  }
  GraphBuilderParams copy = params;
  for (const ParamField& f : copy.fields()) {
    const double value = f.number();
    const bool unbounded_infinity = f.kind == ParamField::Kind::Real && value == kInfinity && f.max >= 1e300;
    if (!(value >= f.min && value <= f.max) && !unbounded_infinity) {
      std::ostringstream msg;
      msg << "graph builder: parameter '" << f.name << "' = " << value << " is outside [" << f.min
          << ", " << f.max << "]";
      throw GraphBuildError(msg.str());
    }
  }
}

// Stage lines go to the result's log and, as they happen, to the caller.
struct BuildLog {
  GraphBuildResult& result;
  const BuildProgress& progress;
  void operator()(const std::string& line) const {
    result.log.push_back(line);
    if (progress) progress(line);
  }
};

// The distance transform, once it is known that some free space is wider than min_clearance:
// else there would be no Voronoi point and no region, and the error says why instead. `widest`
// gets the largest clearance (m).
DistanceField obstacleDistances(const OccupancyGrid& grid, const GraphBuilderParams& params, double& widest) {
  const size_t free_cells = grid.countFree();
  if (free_cells == 0) throw GraphBuildError("graph builder: the map has no free cell");
  DistanceField field = computeDistanceField(grid, threadCount(params.threads));
  widest = widestClearance(grid, field);
  // The same test as findVoronoiPoints/walkableCells: strictly further than min_clearance.
  const double min_cells = params.min_clearance / grid.resolution;
  if (widest / grid.resolution * (widest / grid.resolution) <= min_cells * min_cells + 1e-6) {
    throw GraphBuildError("graph builder: no free space is wider than min_clearance = " +
                          metres(params.min_clearance) + " m from the walls: the widest clearance in the map is " +
                          metres(widest) + " m (" + std::to_string(free_cells) + " free cells)");
  }
  return field;
}

std::string droppedNote(const RegionGraph& g0) {
  if (g0.dropped_parts == 0) return std::string();
  std::string note = " (dropped " + std::to_string(g0.dropped_regions) + " regions, " + metres(g0.dropped_area) +
                     " m^2, in " + std::to_string(g0.dropped_parts) + " parts not connected to the largest";
  if (g0.kept_parts > 1) note += " and under min_part_area";
  if (g0.exterior_parts > 0) {
    note += "; " + std::to_string(g0.exterior_parts) + " of them, " + metres(g0.exterior_area) +
            " m^2, outside the building";
  }
  if (g0.kept_parts > 1) note += "; " + std::to_string(g0.kept_parts) + " parts kept";
  return note + ")";
}

// Passes 1 to 5 (and after pass 5 the SLAM repair when asked), each into result.stages.
void refine(const OccupancyGrid& grid, const GraphBuilderParams& params, const RegionGraph& g0,
            const std::vector<Door>& doors, const PlacementMask& walkable, GraphBuildResult& result,
            const BuildLog& note) {
  const RefinementOptions options = refinementOptions(params);
  std::array<Graph, 6>& stages = result.stages;
  int split_count = 0;
  stages[1] = splitLargeRegions(stages[0], result.critical_points, doors, g0.vertex_of_region, grid, options,
                                &split_count);
  note(countsLine("G1", stages[1]) + " (split " + std::to_string(split_count) + " regions larger than " +
       metres(params.split_region_size) + " m^2)");
  stages[2] = removeDegreeTwoVertices(stages[1], grid, options.visibility);
  note(countsLine("G2", stages[2]));
  int merge_rounds = 1;
  stages[3] = mergeVertices(stages[2], grid, options, walkable, &merge_rounds);
  note(countsLine("G3", stages[3]) +
       (params.merge_repeat ? " (" + std::to_string(merge_rounds) + " merge rounds)" : std::string()));
  stages[4] = nudgeVertices(stages[3], grid, options.nudge_epsilon, options.seed, options.visibility, walkable,
                            options.nudge_min_separation);
  note(countsLine("G4", stages[4]));
  stages[5] = removeRedundantEdges(stages[4], options.edge_merge_factor);
  std::vector<std::string> notes;
  if (params.repair_blocked_edges) {
    std::string repair_log;
    stages[5] = repairSlamGraph(stages[5], grid, walkable, slamRepairOptions(params), &repair_log);
    notes.push_back(repair_log);
  }
  if (params.crossing_edge_factor > 0.0) {
    int removed = 0;
    stages[5] = removeCrossingEdges(stages[5], params.crossing_edge_factor, &removed);
    notes.push_back(std::to_string(removed) + " crossing edges removed");
  }
  std::string line = countsLine("G5", stages[5]);
  for (size_t i = 0; i < notes.size(); ++i) line += (i == 0 ? " (" : "; ") + notes[i];
  note(line + (notes.empty() ? "" : ")"));
}

// The G0 part (connected set of regions kept) of each G5 vertex: that of the region under it,
// -1 when it stands on no region's cell (a critical line, a nudged point).
std::vector<int> partOfVertices(const OccupancyGrid& grid, const GraphBuildResult& result,
                                const std::vector<VertexId>& g0_vertex_of_region) {
  std::vector<int> part_of_g0(result.stages[0].numVertices(), -1);
  const auto g0_parts = result.stages[0].connectedComponents();
  for (size_t c = 0; c < g0_parts.size(); ++c) {
    for (VertexId v : g0_parts[c]) part_of_g0[static_cast<size_t>(v)] = static_cast<int>(c);
  }
  const Graph& g5 = result.stages[5];
  std::vector<int> part(g5.numVertices(), -1);
  for (size_t v = 0; v < g5.numVertices(); ++v) {
    const Cell c = grid.worldToCell(g5.position(static_cast<VertexId>(v)));
    if (!grid.inBounds(c)) continue;
    const int region = result.region_of_cell[static_cast<size_t>(grid.index(c.x, c.y))];
    if (region < 0) continue;
    const VertexId g0_vertex = g0_vertex_of_region[static_cast<size_t>(region)];
    if (g0_vertex != kNoVertex) part[v] = part_of_g0[static_cast<size_t>(g0_vertex)];
  }
  return part;
}

// The result: G5's largest connected component (a part the passes cut off cannot be reached),
// and with several parts kept in G0 (min_part_area), the largest component in each of them.
void keepParts(const OccupancyGrid& grid, const RegionGraph& g0, GraphBuildResult& result,
               const BuildLog& note) {
  result.graph = result.stages[5];
  const auto components = result.graph.connectedComponents();
  if (components.size() <= 1) {
    note(countsLine("graph", result.graph) + " (connected)");
    return;
  }
  std::vector<VertexId> keep = components[0];
  size_t kept = 1;
  if (g0.kept_parts > 1) {
    const std::vector<int> part = partOfVertices(grid, result, g0.vertex_of_region);
    const auto partOf = [&](const std::vector<VertexId>& component) {
      for (VertexId v : component) {
        if (part[static_cast<size_t>(v)] >= 0) return part[static_cast<size_t>(v)];
      }
      return -1;
    };
    std::vector<char> served(g0.kept_parts, 0);
    const int first = partOf(components[0]);
    if (first >= 0) served[static_cast<size_t>(first)] = 1;
    for (size_t c = 1; c < components.size(); ++c) {
      const int p = partOf(components[c]);
      if (p < 0 || static_cast<size_t>(p) >= served.size() || served[static_cast<size_t>(p)]) continue;
      served[static_cast<size_t>(p)] = 1;
      keep.insert(keep.end(), components[c].begin(), components[c].end());
      ++kept;
    }
    std::sort(keep.begin(), keep.end());
  }
  const size_t dropped_vertices = result.graph.numVertices() - keep.size();
  result.graph.keepVertices(keep);
  std::string line = "graph: " + std::to_string(result.graph.numVertices()) + " vertices, " +
                     std::to_string(result.graph.numEdges()) + " edges";
  if (kept > 1) line += " in " + std::to_string(kept) + " parts";
  if (kept < components.size()) {
    line += " (dropped " + std::to_string(dropped_vertices) + " vertices in " + std::to_string(components.size() - kept) +
            (kept > 1 ? " pieces the passes cut off their part)" : " parts not connected to the largest)");
  }
  note(line);
}

}  // namespace

std::vector<ParamField> GraphBuilderParams::fields() {
  return {
      ParamField::realField("min_clearance", "m",
                            "Voronoi points and regions keep further than this from any obstacle",
                            &min_clearance, 0.0, 100.0),
      ParamField::realField("critical_epsilon", "m",
                            "neighbourhood of a critical point: no Voronoi point in it has lower clearance",
                            &critical_epsilon, 0.0, 100.0),
      ParamField::realField("split_region_size", "m^2",
                            "pass 1 splits a vertex whose region is larger into its critical points",
                            &split_region_size, 0.0, 1e9),
      ParamField::realField("vertex_merge_distance", "m", "pass 3 merges vertices closer than this",
                            &vertex_merge_distance, 0.0, 1000.0),
      ParamField::realField("nudge_epsilon", "m",
                            "pass 4 moves a vertex within this distance to see more vertices",
                            &nudge_epsilon, 0.0, 100.0),
      ParamField::realField("edge_merge_factor", "",
                            "pass 5 drops edge uv when another path is at most this times euclidDist(u, v)",
                            &edge_merge_factor, 1.0, 100.0),
      ParamField::integerField("seed", "pass 4 tie-breaking among equally good points", &seed,
                               -2147483648.0, 2147483647.0),
      ParamField::flagField("unknown_blocks_sight", "unknown cells block line of sight (passes 2 and 4)",
                            &unknown_blocks_sight),
      ParamField::realField("voronoi_basis_angle", "rad",
                            "two nearest obstacles are on different walls when they span at least this angle",
                            &voronoi_basis_angle, 0.0, kPi),
      ParamField::realField("critical_clearance_ratio", "",
                            "a critical point's clearance is below this share of its neighbours' mean",
                            &critical_clearance_ratio, 0.0, 1.0),
      ParamField::realField("critical_opposite_tolerance", "rad",
                            "a critical point's two basis points lie pi +- this apart",
                            &critical_opposite_tolerance, 0.0, kPi),
      ParamField::integerField("split_min_neighbours",
                               "pass 1 splits only regions with at least this many neighbours",
                               &split_min_neighbours, 0.0, 1e6),
      ParamField::flagField("merge_along_edges_only",
                            "pass 3 merges close vertices only when an edge joins them",
                            &merge_along_edges_only),
      ParamField::flagField("merge_repeat",
                            "pass 3 repeats the merge until no close vertices are left to merge (SLAM maps)",
                            &merge_repeat),
      ParamField::flagField("nudge_keep_separation",
                            "pass 4 does not move a vertex nearer than vertex_merge_distance to a vertex it sees (SLAM maps)",
                            &nudge_keep_separation),
      ParamField::flagField("repair_blocked_edges",
                            "after pass 5 drop or reroute (via free-path bends) edges that are not a line of sight (SLAM maps)",
                            &repair_blocked_edges),
      ParamField::realField("repair_detour_factor", "",
                            "a blocked edge is dropped when the graph joins its ends within this times their free path",
                            &repair_detour_factor, 1.0, 1000.0),
      ParamField::realField("min_part_area", "m^2",
                            "besides the largest, every free part at least this large gets vertices (inf: the largest alone)",
                            &min_part_area, 0.0, 1e300),
      ParamField::realField("exterior_border_share", "",
                            "a free part holding this share of the map border's cells is the outside of a plan (above 1: none)",
                            &exterior_border_share, 0.001, 2.0),
      ParamField::realField("crossing_edge_factor", "",
                            "after pass 5 an edge crossing another is dropped when a path at most this times its length joins its ends (0: off)",
                            &crossing_edge_factor, 0.0, 1000.0),
      ParamField::integerField("threads", "worker threads for the distance transform and Voronoi scan (0: one per core)",
                               &threads, 0.0, 256.0),
  };
}

VoronoiOptions voronoiOptions(const GraphBuilderParams& params) {
  VoronoiOptions options;
  options.min_clearance = params.min_clearance;
  options.min_basis_angle = params.voronoi_basis_angle;
  options.threads = threadCount(params.threads);
  return options;
}

CriticalPointOptions criticalPointOptions(const GraphBuilderParams& params) {
  CriticalPointOptions options;
  options.epsilon = params.critical_epsilon;
  options.clearance_ratio = params.critical_clearance_ratio;
  options.opposite_tolerance = params.critical_opposite_tolerance;
  return options;
}

RegionOptions regionOptions(const GraphBuilderParams& params) {
  RegionOptions options;
  options.min_clearance = params.min_clearance;
  return options;
}

PartOptions partOptions(const GraphBuilderParams& params) {
  PartOptions options;
  options.min_part_area = params.min_part_area;
  options.exterior_border_share = params.exterior_border_share;
  return options;
}

RefinementOptions refinementOptions(const GraphBuilderParams& params) {
  RefinementOptions options;
  options.split_region_size = params.split_region_size;
  options.split_min_neighbours = params.split_min_neighbours;
  options.visibility.unknown_blocks = params.unknown_blocks_sight;
  options.merge_distance = params.vertex_merge_distance;
  options.merge_along_edges_only = params.merge_along_edges_only;
  options.merge_repeat = params.merge_repeat;
  options.nudge_epsilon = params.nudge_epsilon;
  options.seed = params.seed;
  options.nudge_min_separation = params.nudge_keep_separation ? params.vertex_merge_distance : 0.0;
  options.edge_merge_factor = params.edge_merge_factor;
  return options;
}

SlamRepairOptions slamRepairOptions(const GraphBuilderParams& params) {
  SlamRepairOptions options;
  options.visibility.unknown_blocks = params.unknown_blocks_sight;
  options.min_separation = params.vertex_merge_distance;
  options.detour_factor = params.repair_detour_factor;
  return options;
}

GraphBuildResult buildTopologicalGraph(const OccupancyGrid& grid, const GraphBuilderParams& params,
                                       const BuildProgress& progress) {
  checkInputs(grid, params);
  GraphBuildResult result;
  const BuildLog note{result, progress};

  double widest = 0.0;
  const DistanceField field = obstacleDistances(grid, params, widest);
  result.voronoi = findVoronoiPoints(grid, field, voronoiOptions(params));
  note("voronoi: " + std::to_string(result.voronoi.size()) + " points (widest clearance " + metres(widest) + " m)");

  result.critical_points = findCriticalPoints(grid, result.voronoi, criticalPointOptions(params));
  const PlacementMask walkable = walkableCells(grid, field, regionOptions(params));
  Regions regions = findRegions(grid, walkable, result.critical_points);
  result.num_regions = regions.count;
  note("critical points: " + std::to_string(result.critical_points.size()) + " (" +
       std::to_string(regions.doors.size()) + " critical lines between two regions)");
  note("regions: " + std::to_string(regions.count));

  RegionGraph g0 = buildRegionGraph(grid, regions, partOptions(params));
  result.region_of_cell = std::move(regions.region_of_cell);
  result.stages[0] = std::move(g0.graph);
  if (result.stages[0].numVertices() == 0) {
    throw GraphBuildError("graph builder: the critical lines left no region of free space wider than min_clearance = " +
                          metres(params.min_clearance) + " m");
  }
  note(countsLine("G0", result.stages[0]) + droppedNote(g0));

  refine(grid, params, g0, regions.doors, walkable, result, note);
  keepParts(grid, g0, result, note);
  return result;
}

}  // namespace mrg
