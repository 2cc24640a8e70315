// Graph sanity rules: known answers on a small synthetic building, then the graphs the builder
// makes of the project's noisy maps and of the real SLAM maps (skipped when those are absent).
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>


#include "multi_robot_guidance/topology/graph_pipeline.h"
#include "multi_robot_guidance/topology/graph_presets.h"
#include "multi_robot_guidance/topology/graph_sanity.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/topology/topological_map.h"
#include "reference_data.h"

using namespace mrg;

namespace {

// 13 m x 5 m at 0.1 m: a one-cell wall all round; room A (x 1..49) and room B (x 51..98) joined
// by a 1 m door in the wall x = 50 (y 20..29); room C (x 101..128) closed off by the solid wall
// x = 100.
OccupancyGrid building() {
  OccupancyGrid grid;
  grid.width = 130;
  grid.height = 50;
  grid.resolution = 0.1;
  grid.data.assign(static_cast<size_t>(grid.width) * grid.height, kCellFree);
  auto wall = [&](int x, int y) { grid.data[static_cast<size_t>(grid.index(x, y))] = kCellOccupied; };
  for (int x = 0; x < grid.width; ++x) {
    wall(x, 0);
    wall(x, grid.height - 1);
  }
  for (int y = 0; y < grid.height; ++y) {
    wall(0, y);
    wall(grid.width - 1, y);
    wall(100, y);
    if (y < 20 || y > 29) wall(50, y);
  }
  return grid;
}

// Rooms A and B with a vertex each and one in the door.
Graph cleanGraph() {
  Graph g;
  g.addVertex(2.5, 2.5);   // 0: room A
  g.addVertex(5.05, 2.5);  // 1: the door
  g.addVertex(7.55, 2.5);  // 2: room B
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  return g;
}

// Brute force, independent of the distance transform: squared distance in cells from each free
// cell to the nearest non-free cell.
std::vector<long long> bruteSquaredClearance(const OccupancyGrid& grid) {
  std::vector<Cell> obstacles;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (!grid.isFree(x, y)) obstacles.push_back(Cell{x, y});
    }
  }
  std::vector<long long> d(grid.data.size(), 0);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (!grid.isFree(x, y)) continue;
      long long best = LLONG_MAX;
      for (const Cell& o : obstacles) {
        best = std::min(best, static_cast<long long>(o.x - x) * (o.x - x) + static_cast<long long>(o.y - y) * (o.y - y));
      }
      d[static_cast<size_t>(grid.index(x, y))] = best;
    }
  }
  return d;
}

// Area (m^2) of the 8-connected cells with clearance >= `cells` reached from `start`.
double bruteServedArea(const OccupancyGrid& grid, const std::vector<long long>& sq, int cells, Cell start) {
  std::vector<char> seen(grid.data.size(), 0);
  std::vector<Cell> stack{start};
  seen[static_cast<size_t>(grid.index(start.x, start.y))] = 1;
  size_t count = 0;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    ++count;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x + dx, y = c.y + dy;
        if (!grid.inBounds(x, y)) continue;
        const size_t i = static_cast<size_t>(grid.index(x, y));
        if (seen[i] || !grid.isFree(x, y) || sq[i] < static_cast<long long>(cells) * cells) continue;
        seen[i] = 1;
        stack.push_back(Cell{x, y});
      }
    }
  }
  return static_cast<double>(count) * grid.resolution * grid.resolution;
}

}  // namespace

TEST(GraphSanity, ClearanceMapKnownCells) {
  const OccupancyGrid grid = building();
  const std::vector<float> c = clearanceMap(grid);
  auto at = [&](int x, int y) { return c[static_cast<size_t>(grid.index(x, y))]; };
  EXPECT_NEAR(at(25, 25), 2.4, 1e-6);  // nearest wall: the top one at y = 49
  EXPECT_NEAR(at(1, 1), 0.1, 1e-6);
  EXPECT_NEAR(at(50, 24), 0.5, 1e-6);  // door: the wall end at (50, 19)
  EXPECT_NEAR(at(50, 25), 0.5, 1e-6);  // door: the wall end at (50, 30)
  EXPECT_EQ(at(50, 10), 0.0f);         // a wall cell
  // Agrees with brute force everywhere.
  const std::vector<long long> sq = bruteSquaredClearance(grid);
  for (size_t i = 0; i < c.size(); ++i) {
    ASSERT_NEAR(c[i], std::sqrt(static_cast<double>(sq[i])) * 0.1, 1e-5) << "cell " << i;
  }
}

TEST(GraphSanity, CleanGraphPassesEveryRule) {
  const OccupancyGrid grid = building();
  const GraphSanityReport r = checkGraphSanity(grid, cleanGraph());
  EXPECT_TRUE(r.passed()) << r.text({});
  ASSERT_EQ(r.rules.size(), 6u);
  for (const char* name : {"clearance", "line_of_sight", "connected", "separation", "proportion"}) {
    ASSERT_NE(r.rule(name), nullptr) << name;
    EXPECT_TRUE(r.rule(name)->passed) << name;
  }
  EXPECT_EQ(r.num_vertices, 3u);
  EXPECT_EQ(r.num_edges, 2u);
  EXPECT_DOUBLE_EQ(r.line_of_sight_share, 1.0);
  EXPECT_TRUE(r.blocked_edges.empty());
  EXPECT_EQ(r.component_sizes, (std::vector<size_t>{3}));
  EXPECT_NEAR(r.min_vertex_distance, 2.5, 1e-9);
  // The door vertex (x = 50, y = 25) is nearest a wall: the wall end at (50, 30), 5 cells.
  EXPECT_EQ(r.min_clearance_vertex, 1);
  EXPECT_NEAR(r.min_vertex_clearance, 0.5, 1e-6);

  // Served area: rooms A and B with the door at >= 3 cells from walls, by brute force; room C is
  // the one part without a vertex: 24 x 44 cells (x 103..126, y 3..46) = 10.56 m^2.
  const std::vector<long long> sq = bruteSquaredClearance(grid);
  const double served = bruteServedArea(grid, sq, 3, grid.worldToCell(2.5, 2.5));
  EXPECT_GT(served, 2 * 19.0);
  EXPECT_NEAR(r.served_area, served, 1e-6);
  EXPECT_EQ(r.dropped_components, 1);
  EXPECT_NEAR(r.dropped_area, 10.56, 1e-6);
  EXPECT_NEAR(r.free_area, static_cast<double>(grid.countFree()) * 0.01, 1e-6);
  EXPECT_NEAR(r.vertices_per_100m2, 300.0 / served, 1e-9);
  ASSERT_EQ(r.free_components.size(), 2u);
  EXPECT_EQ(r.free_components[0].vertices, 3);
  EXPECT_EQ(r.free_components[1].vertices, 0);
  EXPECT_NEAR(r.free_components[1].centroid.x, 11.5, 1e-6);  // cells 103..126: centre 114.5 + 0.5
  EXPECT_NEAR(r.free_components[1].centroid.y, 2.5, 1e-6);
  EXPECT_NE(r.text({}).find("10.6 m^2 around (11.50, 2.50) has no vertex"), std::string::npos) << r.text({});
}

TEST(GraphSanity, VertexInAWallFails) {
  const OccupancyGrid grid = building();
  Graph g = cleanGraph();
  g.vertex(2).x = 5.05;  // cell (50, 10): the wall between A and B
  g.vertex(2).y = 1.05;
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_FALSE(r.passed());
  EXPECT_FALSE(r.rule("clearance")->passed);
  ASSERT_EQ(r.clearance_issues.size(), 1u);
  EXPECT_EQ(r.clearance_issues[0].vertex, 2);
  EXPECT_EQ(r.clearance_issues[0].problem, "on an occupied cell");
  EXPECT_EQ(r.min_vertex_clearance, 0.0);
  EXPECT_NE(r.text({}).find("FAIL clearance"), std::string::npos);
}

TEST(GraphSanity, VertexNearAWallOrOffTheMapFails) {
  const OccupancyGrid grid = building();
  Graph g = cleanGraph();
  g.vertex(0).x = 0.25;  // cell x = 2: 0.2 m from the outer wall
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_FALSE(r.rule("clearance")->passed);
  ASSERT_EQ(r.clearance_issues.size(), 1u);
  EXPECT_EQ(r.clearance_issues[0].problem, "below the clearance");
  EXPECT_NEAR(r.clearance_issues[0].clearance, 0.2, 1e-6);
  // The same vertex passes a lower threshold: 0.2 m is exactly enough.
  GraphSanityParams low;
  low.min_clearance = 0.2;
  EXPECT_TRUE(checkGraphSanity(grid, g, low).rule("clearance")->passed);

  g.vertex(0).x = -1.0;
  const GraphSanityReport off = checkGraphSanity(grid, g);
  ASSERT_EQ(off.clearance_issues.size(), 1u);
  EXPECT_EQ(off.clearance_issues[0].problem, "outside the map");
}

TEST(GraphSanity, EdgeThroughAWallIsListed) {
  const OccupancyGrid grid = building();
  Graph g;
  g.addVertex(2.55, 1.05);  // room A, cell (25, 10)
  g.addVertex(7.55, 1.05);  // room B, cell (75, 10): the line crosses the wall at (50, 10)
  g.addEdge(0, 1);
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_FALSE(r.rule("line_of_sight")->passed);
  EXPECT_DOUBLE_EQ(r.line_of_sight_share, 0.0);
  ASSERT_EQ(r.blocked_edges.size(), 1u);
  const BlockedEdge& e = r.blocked_edges[0];
  EXPECT_EQ(e.a, 0);
  EXPECT_EQ(e.b, 1);
  EXPECT_NEAR(e.length, 5.0, 1e-9);
  EXPECT_EQ(e.blocked_cells, 1);
  EXPECT_EQ(e.line_cells, 51);
  EXPECT_NEAR(e.first_blocked.x, 5.05, 1e-9);
  EXPECT_NEAR(e.first_blocked.y, 1.05, 1e-9);
  EXPECT_NE(r.text({}).find("edge 0-1 (5.00 m) blocked at (5.05, 1.05), 1/51 cells"), std::string::npos)
      << r.text({});

  // One blocked edge among ten clear ones: 10/11 = 90.9% is enough; still listed.
  for (int i = 0; i < 10; ++i) {
    const VertexId a = g.addVertex(0.5 + 0.4 * i, 3.0);
    const VertexId b = g.addVertex(0.5 + 0.4 * i, 4.0);
    g.addEdge(a, b);
  }
  const GraphSanityReport most = checkGraphSanity(grid, g);
  EXPECT_TRUE(most.rule("line_of_sight")->passed);
  EXPECT_NEAR(most.line_of_sight_share, 10.0 / 11.0, 1e-12);
  EXPECT_EQ(most.blocked_edges.size(), 1u);
  GraphSanityParams strict;
  strict.min_line_of_sight_share = 0.95;
  EXPECT_FALSE(checkGraphSanity(grid, g, strict).rule("line_of_sight")->passed);
}

TEST(GraphSanity, CloseVerticesAreFlagged) {
  const OccupancyGrid grid = building();
  Graph g = cleanGraph();
  const VertexId near = g.addVertex(2.5, 4.0);  // 1.5 m from vertex 0, in sight
  g.addEdge(0, near);
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_FALSE(r.rule("separation")->passed);
  ASSERT_EQ(r.close_pairs.size(), 1u);
  EXPECT_EQ(r.close_pairs[0].a, 0);
  EXPECT_EQ(r.close_pairs[0].b, near);
  EXPECT_NEAR(r.close_pairs[0].distance, 1.5, 1e-9);
  EXPECT_TRUE(r.close_pairs[0].visible);
  EXPECT_TRUE(r.close_pairs[0].adjacent);
  EXPECT_NEAR(r.min_vertex_distance, 1.5, 1e-9);
  GraphSanityParams looser;
  looser.merge_distance = 1.5;  // "closer than": 1.5 m apart is not closer than 1.5 m
  EXPECT_TRUE(checkGraphSanity(grid, g, looser).rule("separation")->passed);
}

TEST(GraphSanity, CloseVerticesBehindAWallAreAllowedUnlessAsked) {
  const OccupancyGrid grid = building();
  Graph g;
  g.addVertex(9.55, 2.5);   // room B, 0.5 m from the solid wall x = 100
  g.addVertex(10.55, 2.5);  // room C, beyond it: 1 m apart
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_TRUE(r.rule("separation")->passed) << r.text({});
  ASSERT_EQ(r.close_pairs.size(), 1u);
  EXPECT_FALSE(r.close_pairs[0].visible);
  GraphSanityParams strict;
  strict.close_pairs_through_walls_fail = true;
  EXPECT_FALSE(checkGraphSanity(grid, g, strict).rule("separation")->passed);
}

TEST(GraphSanity, DisconnectedGraphFailsAndNothingIsDropped) {
  const OccupancyGrid grid = building();
  Graph g = cleanGraph();
  g.addVertex(11.5, 2.5);  // room C, no edge
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_FALSE(r.rule("connected")->passed);
  EXPECT_EQ(r.component_sizes, (std::vector<size_t>{3, 1}));
  EXPECT_EQ(r.dropped_components, 0);
  EXPECT_DOUBLE_EQ(r.dropped_area, 0.0);
  EXPECT_NE(r.text({}).find("component sizes 3 1"), std::string::npos);
}

TEST(GraphSanity, VertexCountInProportion) {
  const OccupancyGrid grid = building();
  const GraphSanityReport base = checkGraphSanity(grid, cleanGraph());
  // 3 vertices for about 41 m^2: 7.3 per 100 m^2.
  GraphSanityParams few;
  few.min_vertices_per_100m2 = 100.0 * 4 / base.served_area;  // asks for a fourth vertex
  EXPECT_FALSE(checkGraphSanity(grid, cleanGraph(), few).rule("proportion")->passed);
  // A vertex every 0.5 m along room A: far too many.
  Graph dense = cleanGraph();
  VertexId previous = 0;
  for (int i = 0; i < 12; ++i) {
    const VertexId v = dense.addVertex(0.5 + 0.3 * i, 1.0);
    dense.addEdge(previous, v);
    previous = v;
  }
  const GraphSanityReport r = checkGraphSanity(grid, dense);
  EXPECT_FALSE(r.rule("proportion")->passed);
  EXPECT_NEAR(r.vertices_per_100m2, 1500.0 / base.served_area, 1e-9);
}

TEST(GraphSanity, EmptyInputsThrow) {
  EXPECT_THROW(checkGraphSanity(building(), Graph()), std::invalid_argument);
  EXPECT_THROW(checkGraphSanity(OccupancyGrid(), cleanGraph()), std::invalid_argument);
}

// ---- Built graphs of SLAM-made maps ----------------------------------------------------------

namespace {

const std::string kSourceDir = MRG_SOURCE_DIR;

// Builds the graph of a SLAM-made map with the slam preset (graph_presets.h), as
// `build_graph --preset slam` and scripts/real_map_pipeline.sh do, and checks that every rule
// passes: the preset is what a user gives a map the project has never seen.
void checkBuiltGraph(const std::string& map_path, const std::string& stem) {
  GraphPipelineParams params;
  GraphSanityParams sanity;
  std::vector<ParamField> fields = params.fields();
  for (const ParamField& f : sanity.fields()) fields.push_back(f);
  applyGraphPreset(graphPreset("slam"), fields);
  params.builder.threads = 2;
  const GraphPipelineResult built = buildGraphFromMap(loadMap(map_path), params);
  const GraphSanityReport report = checkGraphSanity(built.grid, built.build.graph, sanity);
  const std::string text = report.text(sanity);
  for (const char* name : {"clearance", "line_of_sight", "connected", "separation", "proportion", "covered"}) {
    const SanityRule* rule = report.rule(name);
    ASSERT_NE(rule, nullptr);
    EXPECT_TRUE(rule->passed) << stem << ": " << rule->summary << "\n" << text;
  }
  // What the issue asks of a new map: every vertex free, >= 95 % lines of sight.
  EXPECT_TRUE(report.clearance_issues.empty()) << text;
  EXPECT_GE(report.line_of_sight_share, 0.95) << text;
  const std::string summary = text.substr(0, text.find("\n  "));
  std::printf("%s: %s%s", stem.c_str(), summary.c_str(), summary.back() == '\n' ? "" : "\n");
}

}  // namespace

TEST(GraphSanityMaps, NoisyProjectMaps) {
  std::vector<std::string> maps;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(kSourceDir + "/maps", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("noisy_", 0) == 0 && e.path().extension() == ".yaml") maps.push_back(e.path().string());
  }
  if (maps.empty()) GTEST_SKIP() << "no maps/noisy_*.yaml in this checkout";
  std::sort(maps.begin(), maps.end());
  for (const std::string& m : maps) {
    SCOPED_TRACE(m);
    checkBuiltGraph(m, std::filesystem::path(m).stem().string());
  }
}

TEST(GraphSanityMaps, IntelResearchLab) {
  const std::string map = mrg_test::referenceDir() + "/real/intel.yaml";
  if (!std::filesystem::exists(map)) GTEST_SKIP() << mrg_test::referenceMissing(map);
  checkBuiltGraph(map, "intel");
}

TEST(GraphSanityMaps, WillowGarage) {
  const std::string map = mrg_test::referenceDir() + "/real/willow.yaml";
  if (!std::filesystem::exists(map)) GTEST_SKIP() << mrg_test::referenceMissing(map);
  checkBuiltGraph(map, "willow");
}

TEST(GraphSanityMaps, CleanProjectMapsPassEveryRule) {
  for (const char* name : {"fig1", "grid", "barricades", "open_spaces"}) {
    SCOPED_TRACE(name);
    const OccupancyGrid grid = loadMap(kSourceDir + "/maps/" + name + ".yaml");
    GraphBuilderParams builder;
    builder.threads = 2;
    const GraphSanityReport report = checkGraphSanity(grid, buildTopologicalGraph(grid, builder).graph);
    EXPECT_TRUE(report.passed()) << report.text({});
  }
}

// The reader's warnings are notes of the report: printed, and no rule fails for them.
TEST(GraphSanity, ReaderNotesArePrintedAndDoNotFail) {
  GraphSanityReport r = checkGraphSanity(building(), cleanGraph());
  r.notes = {"g.yaml: vertex 0 lists an edge to itself (dropped)"};
  EXPECT_TRUE(r.passed());
  EXPECT_NE(r.text({}).find("  note: g.yaml: vertex 0 lists an edge to itself (dropped)\n"), std::string::npos)
      << r.text({});
}
