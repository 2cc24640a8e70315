// The builder's fixes for SLAM-made maps on small synthetic maps: repairBlockedEdges (drop a
// blocked edge the rest of the graph covers, else reroute it through lines of sight) and
// separateCloseVertices (remove close visible pairs without blocking an edge).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace mrg {
namespace {

constexpr double kRes = 0.05;

OccupancyGrid makeGrid(int w, int h) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = kRes;
  g.data.assign(static_cast<size_t>(w) * h, kCellOccupied);
  return g;
}

void fill(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t value = kCellFree) {
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) g.data[static_cast<size_t>(g.index(x, y))] = value;
}

double world(int c) { return (c + 0.5) * kRes; }

// An L of two 2 m wide corridors: along x at the bottom, up along y on the right.
OccupancyGrid lCorridor() {
  OccupancyGrid g = makeGrid(200, 200);
  fill(g, 20, 20, 179, 59);
  fill(g, 140, 20, 179, 179);
  return g;
}

bool allEdgesVisible(const Graph& g, const OccupancyGrid& grid) {
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      if (!isVisible(grid, g.position(static_cast<VertexId>(u)), g.position(v))) return false;
    }
  }
  return true;
}

TEST(RepairBlockedEdges, BridgeAroundACornerGetsABendVertex) {
  const OccupancyGrid grid = lCorridor();
  Graph g;
  const VertexId u = g.addVertex(world(40), world(40));
  const VertexId v = g.addVertex(world(160), world(160));
  g.addEdge(u, v);
  ASSERT_FALSE(isVisible(grid, g.position(u), g.position(v)));
  std::string log;
  const Graph r = repairBlockedEdges(g, grid, VisibilityOptions{}, {}, 2.0, 1.5, &log);
  EXPECT_GT(r.numVertices(), 2u) << log;
  EXPECT_FALSE(r.hasEdge(u, v));
  EXPECT_TRUE(allEdgesVisible(r, grid)) << log;
  EXPECT_TRUE(std::isfinite(pathDist(r, u, v)));
  EXPECT_EQ(r.connectedComponents().size(), 1u);
  for (size_t k = 2; k < r.numVertices(); ++k) {
    EXPECT_TRUE(grid.isFree(grid.worldToCell(r.position(static_cast<VertexId>(k)))));
  }
  // Along the corridors it is 6 m + 6 m; the chain cuts the corner.
  EXPECT_LT(pathDist(r, u, v), 12.0);
  EXPECT_GT(pathDist(r, u, v), euclidDist(g, u, v));
}

TEST(RepairBlockedEdges, CoveredEdgeIsDroppedAndClearEdgesStay) {
  const OccupancyGrid grid = lCorridor();
  Graph g;
  const VertexId u = g.addVertex(world(40), world(40));
  const VertexId v = g.addVertex(world(160), world(160));
  const VertexId corner = g.addVertex(world(160), world(40));
  g.addEdge(u, v);
  g.addEdge(u, corner);
  g.addEdge(corner, v);
  const Graph r = repairBlockedEdges(g, grid, VisibilityOptions{}, {}, 2.0, 1.5);
  EXPECT_EQ(r.numVertices(), 3u);
  EXPECT_FALSE(r.hasEdge(u, v));
  EXPECT_TRUE(r.hasEdge(u, corner));
  EXPECT_TRUE(r.hasEdge(corner, v));
  // With a detour factor of 1 the 12 m graph path is longer than the free path: rerouted.
  const Graph strict = repairBlockedEdges(g, grid, VisibilityOptions{}, {}, 0.5, 1.0);
  EXPECT_TRUE(allEdgesVisible(strict, grid));
}

TEST(RepairBlockedEdges, EdgeWithoutAFreePathIsKept) {
  OccupancyGrid grid = makeGrid(100, 40);
  fill(grid, 5, 5, 40, 34);
  fill(grid, 60, 5, 94, 34);
  Graph g;
  const VertexId a = g.addVertex(world(20), world(20));
  const VertexId b = g.addVertex(world(80), world(20));
  g.addEdge(a, b);
  const Graph r = repairBlockedEdges(g, grid, VisibilityOptions{}, {}, 2.0, 1.5);
  EXPECT_EQ(r.numVertices(), 2u);
  EXPECT_TRUE(r.hasEdge(a, b));
}

TEST(SeparateCloseVertices, ContractsAVisiblePairAndKeepsPairsBehindAWall) {
  OccupancyGrid grid = makeGrid(200, 100);
  fill(grid, 5, 5, 194, 94);
  fill(grid, 100, 5, 101, 94, kCellOccupied);  // a wall splitting the room in two
  Graph g;
  const VertexId a = g.addVertex(world(30), world(50));
  const VertexId b = g.addVertex(world(45), world(50));   // 0.75 m from a
  const VertexId c = g.addVertex(world(80), world(50));
  const VertexId left = g.addVertex(world(95), world(10));   // 2.1 m from c
  const VertexId right = g.addVertex(world(110), world(10));  // 0.75 m from `left`, wall between
  g.addEdge(a, c);
  g.addEdge(b, c);
  g.addEdge(c, left);
  g.addEdge(left, right);  // blocked, not this function's business
  std::string log;
  const Graph r = separateCloseVertices(g, grid, VisibilityOptions{}, {}, 2.0, &log);
  EXPECT_EQ(r.numVertices(), 4u) << log;
  for (size_t i = 0; i < r.numVertices(); ++i) {
    for (size_t j = i + 1; j < r.numVertices(); ++j) {
      const VertexId p = static_cast<VertexId>(i), q = static_cast<VertexId>(j);
      if (isVisible(grid, r.position(p), r.position(q))) {
        EXPECT_GE(euclidDist(r, p, q), 2.0) << log;
      }
    }
  }
  EXPECT_EQ(r.connectedComponents().size(), 1u);
  EXPECT_EQ(r.numEdges(), 3u);
}

TEST(GraphBuilderParams, SlamFixesAreOffByDefault) {
  const GraphBuilderParams p;
  EXPECT_FALSE(p.merge_repeat);
  EXPECT_FALSE(p.nudge_keep_separation);
  EXPECT_FALSE(p.repair_blocked_edges);
}

}  // namespace
}  // namespace mrg
