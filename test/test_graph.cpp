#include <gtest/gtest.h>

#include <cmath>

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
