#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "multi_robot_guidance/graph/direction.h"
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/graph/graph_io.h"

using namespace mrg;

namespace {
// A 20 x 10 grid at 0.1 m, all free, with a wall at x = 10 from y = 0 to y = 7.
OccupancyGrid wallGrid() {
  OccupancyGrid grid;
  grid.width = 20;
  grid.height = 10;
  grid.resolution = 0.1;
  grid.data.assign(200, kCellFree);
  for (int y = 0; y < 8; ++y) grid.data[static_cast<size_t>(grid.index(10, y))] = kCellOccupied;
  return grid;
}
}  // namespace

TEST(Direction, BinsFollowAuthorsConvention) {
  EXPECT_EQ(discretizeAngle(0.0), 0);
  EXPECT_EQ(discretizeAngle(kPi / 2), 4);
  EXPECT_EQ(discretizeAngle(-kPi / 2), 12);
  EXPECT_EQ(discretizeAngle(kPi / 16 - 1e-9), 0);
  EXPECT_EQ(discretizeAngle(kPi / 16 + 1e-9), 1);
  EXPECT_EQ(discretizeAngle(-kPi / 16 + 1e-9), 0);
  EXPECT_EQ(discretizeAngle(-kPi / 16 - 1e-9), 15);
  EXPECT_NEAR(binCenterAngle(4), kPi / 2, 1e-12);
  EXPECT_NEAR(absAngleDiff(0.1, 2 * kPi - 0.1), 0.2, 1e-12);
  EXPECT_NEAR(absAngleDiff(kPi, -kPi), 0.0, 1e-12);
}

TEST(Graph, ShortestPathsAndAngles) {
  Graph g;
  g.addVertex(0, 0);
  g.addVertex(3, 0);
  g.addVertex(3, 4);
  g.addVertex(10, 10);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  EXPECT_EQ(g.numEdges(), 2u);
  EXPECT_DOUBLE_EQ(euclidDist(g, 0, 2), 5.0);
  EXPECT_DOUBLE_EQ(pathDist(g, 0, 2), 7.0);
  EXPECT_EQ(pathDist(g, 0, 3), kInfinity);
  EXPECT_NEAR(nodeAngle(g, 1, 2), kPi / 2, 1e-12);
  EXPECT_EQ(shortestPath(g, 0, 2), (std::vector<VertexId>{0, 1, 2}));
  EXPECT_TRUE(shortestPath(g, 0, 3).empty());
  g.addEdge(0, 2);
  EXPECT_DOUBLE_EQ(pathDist(g, 0, 2), 5.0);
  auto comps = g.connectedComponents();
  ASSERT_EQ(comps.size(), 2u);
  EXPECT_EQ(comps[0], (std::vector<VertexId>{0, 1, 2}));
}

TEST(Visibility, WallBlocksAndGapLetsThrough) {
  OccupancyGrid grid = wallGrid();
  const Point2 left{0.25, 0.25}, right{1.75, 0.25};
  const Point2 left_top{0.25, 0.95}, right_top{1.75, 0.95};
  EXPECT_FALSE(isVisible(grid, left, right));
  EXPECT_TRUE(isVisible(grid, left_top, right_top));
  VisibilityOptions limited;
  limited.max_range = 1.5;  // the pair is exactly 1.5 m apart: strict < means not visible
  EXPECT_FALSE(isVisible(grid, left_top, right_top, limited));
  limited.max_range = 1.51;
  EXPECT_TRUE(isVisible(grid, left_top, right_top, limited));
  grid.data[static_cast<size_t>(grid.index(10, 9))] = kCellUnknown;
  EXPECT_FALSE(isVisible(grid, left_top, right_top));
  VisibilityOptions see_through_unknown;
  see_through_unknown.unknown_blocks = false;
  EXPECT_TRUE(isVisible(grid, left_top, right_top, see_through_unknown));
  EXPECT_FALSE(isVisible(grid, left, Point2{5.0, 0.25}));  // leaves the map
}

TEST(Visibility, TableAndLocate) {
  OccupancyGrid grid = wallGrid();
  Graph g;
  g.addVertex(0.25, 0.25);
  g.addVertex(1.75, 0.25);
  g.addVertex(0.25, 0.95);
  VisibilityTable table(g, grid);
  EXPECT_FALSE(table.visible(0, 1));
  EXPECT_TRUE(table.visible(0, 2));
  EXPECT_EQ(table.visibleNodes(0), (std::vector<VertexId>{0, 2}));
  // Nearest by distance is vertex 0 behind... a point just right of the wall sees vertex 1.
  EXPECT_EQ(locateVertex(g, grid, Point2{1.15, 0.25}), 1);
  EXPECT_EQ(nearestVertex(g, Point2{0.3, 0.3}), 0);
}

TEST(GraphIo, RoundTripAndErrors) {
  Graph g;
  g.addVertex(1.5, -2.25, 12.5);
  g.addVertex(0.1, 0.2);
  g.addEdge(0, 1);
  const Graph back = parseGraphYaml(graphToYaml(g), "mem");
  ASSERT_EQ(back.numVertices(), 2u);
  EXPECT_EQ(back.vertex(0).x, 1.5);
  EXPECT_EQ(back.vertex(1).y, 0.2);
  EXPECT_EQ(back.vertex(0).size, 12.5);
  EXPECT_TRUE(back.hasEdge(1, 0));
  EXPECT_EQ(back.hash(), g.hash());
  EXPECT_THROW(parseGraphYaml("- id: 1\n  x: 0\n  y: 0\n", "bad.yaml"), GraphFormatError);
  EXPECT_THROW(parseGraphYaml("- id: 0\n  x: 0\n  y: 0\n  edges: [3]\n", "bad.yaml"), GraphFormatError);
  EXPECT_THROW(parseGraphYaml("- id: 0\n  y: 0\n", "bad.yaml"), GraphFormatError);
  EXPECT_THROW(parseGraphYaml("foo: 1", "bad.yaml"), GraphFormatError);
  try {
    loadGraphYaml("/nonexistent/graph.yaml");
    FAIL();
  } catch (const GraphFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/graph.yaml"), std::string::npos);
  }
}

// Hostile input: a NaN, infinite or far-off point once overflowed the Bresenham walk's int
// arithmetic (UB; check_graph looped forever). The walk is bounded for any input and keeps the
// exact cells of normal lines.
TEST(Visibility, WalkIsBoundedForNonFiniteAndFarOffPoints) {
  const OccupancyGrid grid = wallGrid();
  const double nan = std::nan(""), inf = kInfinity;
  for (const Point2& far : {Point2{nan, 0.5}, Point2{0.5, nan}, Point2{inf, 0.5}, Point2{-inf, -inf},
                            Point2{1e8, 0.5}, Point2{-1e8, 1e8}, Point2{1e300, -1e300}}) {
    for (const auto& [a, b] : {std::pair<Point2, Point2>{Point2{0.5, 0.5}, far}, {far, Point2{0.5, 0.5}}, {far, far}}) {
      long visits = 0;
      const bool reached = walkLineCells(grid, a, b, [&](int, int) { ++visits; return true; });
      EXPECT_FALSE(reached && !(std::isfinite(far.x) && std::isfinite(far.y) && std::abs(far.x) < 1e3));
      EXPECT_LT(visits, 10000) << far.x << ", " << far.y;
      EXPECT_FALSE(isVisible(grid, a, b));
    }
  }
  // Normal lines, some partly off the map, walk the cells of the textbook (int) Bresenham line.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-3.0, 5.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Point2 a{coord(rng), coord(rng)}, b{coord(rng), coord(rng)};
    std::vector<std::pair<int, int>> cells, expected;
    EXPECT_TRUE(walkLineCells(grid, a, b, [&](int x, int y) {
      cells.emplace_back(x, y);
      return true;
    }));
    const Cell c0 = grid.worldToCell(a), c1 = grid.worldToCell(b);
    int x = c0.x, y = c0.y, err = std::abs(c1.x - c0.x) - std::abs(c1.y - c0.y);
    while (true) {
      expected.emplace_back(x, y);
      if (x == c1.x && y == c1.y) break;
      const int e2 = 2 * err;
      if (e2 >= -std::abs(c1.y - c0.y)) { err -= std::abs(c1.y - c0.y); x += c0.x < c1.x ? 1 : -1; }
      if (e2 <= std::abs(c1.x - c0.x)) { err += std::abs(c1.x - c0.x); y += c0.y < c1.y ? 1 : -1; }
    }
    EXPECT_EQ(cells, expected);
  }
}

// Non-finite coordinates are refused by the reader, naming the file and the vertex.
TEST(GraphIo, NonFiniteCoordinatesAreRefused) {
  for (const char* value : {".nan", ".inf", "-.inf"}) {
    for (const char* key : {"x", "y"}) {
      const std::string text = std::string("- id: 0\n  x: 1\n  y: 1\n  edges: [1]\n- id: 1\n  x: ") +
                               (std::string(key) == "x" ? value : "2") + "\n  y: " +
                               (std::string(key) == "y" ? value : "2") + "\n  edges: [0]\n";
      try {
        parseGraphYaml(text, "bad.yaml");
        ADD_FAILURE() << value << " accepted";
      } catch (const GraphFormatError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("bad.yaml: vertex 1: '" + std::string(key) + "'"), std::string::npos) << what;
        EXPECT_NE(what.find("finite"), std::string::npos) << what;
      }
    }
  }
}

// A vertex more than kGraphMapMargin outside the map's extent is refused where the graph meets
// its map, naming both and the vertex; one a little outside is accepted.
TEST(Visibility, GraphFarOutsideTheMapIsRefused) {
  const OccupancyGrid grid = wallGrid();  // 2 m x 1 m at the origin
  Graph g;
  g.addVertex(0.5, 0.5);
  g.addVertex(-kGraphMapMargin + 0.5, 1.0 + kGraphMapMargin - 0.5);
  EXPECT_NO_THROW(checkGraphWithinMap(g, grid, "g.yaml", "m.yaml"));
  g.addVertex(1e8, 0.5);
  try {
    checkGraphWithinMap(g, grid, "g.yaml", "m.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("g.yaml: vertex 2"), std::string::npos) << what;
    EXPECT_NE(what.find("m.yaml"), std::string::npos) << what;
  }
  g.vertex(2).x = std::nan("");
  EXPECT_THROW(checkGraphWithinMap(g, grid, "g.yaml", "m.yaml"), std::invalid_argument);
}

// Two vertices at one position: each is the other's predecessor on a shortest path, and the
// walk back once went round them (std::logic_error after n steps, or for ever). It now takes
// no vertex twice and finds the path; absorbed lengths at huge coordinates end too.
TEST(Graph, ShortestPathNeverLoopsOnZeroLengthEdges) {
  Graph g;
  g.addVertex(0, 0);
  g.addVertex(0, 0);
  g.addVertex(1, 0);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(0, 2);
  for (VertexId u = 0; u < 3; ++u) {
    for (VertexId v = 0; v < 3; ++v) {
      const std::vector<VertexId> path = shortestPath(g, u, v);
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(path.front(), u);
      EXPECT_EQ(path.back(), v);
      EXPECT_EQ(std::set<VertexId>(path.begin(), path.end()).size(), path.size());
      double length = 0;
      for (size_t k = 1; k < path.size(); ++k) length += euclidDist(g, path[k - 1], path[k]);
      EXPECT_EQ(length, pathDist(g, u, v));
    }
  }
  Graph huge;  // lengths of 1 m lost in 1e17 m distances
  for (int k = 0; k < 6; ++k) huge.addVertex(k == 0 ? 0.0 : 1e17 + k, 0.0);
  for (int k = 0; k + 1 < 6; ++k) huge.addEdge(k, k + 1);
  huge.addEdge(0, 5);
  for (VertexId v = 1; v < 6; ++v) {
    try {
      const std::vector<VertexId> path = shortestPath(huge, 0, v);
      EXPECT_LE(path.size(), 6u);
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find("vertex"), std::string::npos) << e.what();
    }
  }
}

// An edge of length 0 is refused by the reader, naming both vertices.
TEST(GraphIo, ZeroLengthEdgeIsRefused) {
  try {
    parseGraphYaml("- id: 0\n  x: 0\n  y: 0\n  edges: [2]\n- id: 1\n  x: 1\n  y: 1\n  edges: [2]\n"
                   "- {id: 2, x: 1, y: 1, edges: [0, 1]}\n", "same.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const GraphFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("same.yaml: vertices 1 and 2"), std::string::npos) << e.what();
  }
  // Two vertices at one position without an edge between them are allowed.
  EXPECT_NO_THROW(parseGraphYaml("- {id: 0, x: 1, y: 1, edges: [2]}\n- {id: 1, x: 1, y: 1, edges: [2]}\n"
                                 "- {id: 2, x: 2, y: 1, edges: [0, 1]}\n", "ok.yaml"));
}

// What the reader normalises (an edge listed at one end only, a self-loop, an edge listed
// twice) it reports, each warning naming the file and the vertex; the graph is as before.
TEST(GraphIo, NormalisationsAreReported) {
  const std::string text =
      "- {id: 0, x: 0, y: 0, edges: [1, 1, 0]}\n"
      "- {id: 1, x: 1, y: 0, edges: [0]}\n"
      "- {id: 2, x: 2, y: 0, edges: [1]}\n";
  GraphLoadReport report;
  const Graph g = parseGraphYaml(text, "odd.yaml", &report);
  EXPECT_EQ(g.numEdges(), 2u);
  EXPECT_TRUE(g.hasEdge(0, 1));
  EXPECT_TRUE(g.hasEdge(1, 2));
  const std::vector<std::string> expected{
      "odd.yaml: vertex 0 lists the edge to 1 2 times (kept once)",
      "odd.yaml: vertex 0 lists an edge to itself (dropped)",
      "odd.yaml: vertex 2 lists an edge to 1 that vertex 1 does not list (kept: edges are undirected)"};
  EXPECT_EQ(report.warnings, expected);
  EXPECT_EQ(parseGraphYaml(text, "odd.yaml").hash(), g.hash());  // no report: same graph
  GraphLoadReport clean;
  parseGraphYaml(graphToYaml(g), "clean.yaml", &clean);
  EXPECT_TRUE(clean.warnings.empty());
}

TEST(GraphIo, AFifoIsRefusedWithoutOpeningIt) {
  // Opening a FIFO blocks until a writer comes: the reader must say what it is instead.
  const std::string fifo = ::testing::TempDir() + "mrg_graph_fifo_" + std::to_string(::getpid());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    loadGraphYaml(fifo);
    ADD_FAILURE() << "a FIFO was read as a graph";
  } catch (const GraphFormatError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fifo), std::string::npos) << what;
    EXPECT_NE(what.find("FIFO"), std::string::npos) << what;
  }
  ::unlink(fifo.c_str());
}
