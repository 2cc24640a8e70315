// Known answers for the graph builder on small synthetic maps drawn here: a straight corridor,
// an L-turn, a plus-shaped junction, three rooms joined by two doors, an open hall and a hall
// with three doors; each refinement pass on hand-made graphs; and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include "multi_robot_guidance/topology/topological_map.h"
#include "multi_robot_guidance/topology/voronoi.h"

namespace mrg {
namespace {

constexpr double kRes = 0.05;

// A w x h map of `fill` cells at 5 cm, origin (0, 0).
OccupancyGrid makeGrid(int w, int h, int8_t fill = kCellOccupied) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = kRes;
  g.data.assign(static_cast<size_t>(w) * h, fill);
  return g;
}

// Sets the cells x0..x1, y0..y1 (inclusive) to `value`.
void fill(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t value = kCellFree) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g.data[static_cast<size_t>(g.index(x, y))] = value;
  }
}

// World position of the centre of cell coordinate c (fractional cells allowed).
double world(double c) { return (c + 0.5) * kRes; }

bool hasEdge(const Graph& g, Point2 a, Point2 b, double tolerance) {
  for (size_t u = 0; u < g.numVertices(); ++u) {
    for (VertexId v : g.adjacentNodes(static_cast<VertexId>(u))) {
      const Point2 p = g.position(static_cast<VertexId>(u)), q = g.position(v);
      if (std::hypot(p.x - a.x, p.y - a.y) < tolerance && std::hypot(q.x - b.x, q.y - b.y) < tolerance) return true;
    }
  }
  return false;
}

VertexId vertexNear(const Graph& g, Point2 p, double tolerance) {
  const VertexId v = nearestVertex(g, p);
  if (v == kNoVertex || std::hypot(g.position(v).x - p.x, g.position(v).y - p.y) > tolerance) return kNoVertex;
  return v;
}

// ---- distance transform ------------------------------------------------------------------

TEST(DistanceField, MatchesBruteForceWithTheOutsideAsWall) {
  std::mt19937 rng(5);
  OccupancyGrid g = makeGrid(37, 23, kCellFree);
  for (auto& v : g.data) {
    const auto r = rng() % 100;
    if (r < 12) v = kCellOccupied;
    else if (r < 15) v = kCellUnknown;  // unknown is an obstacle too
  }
  const DistanceField field = computeDistanceField(g, 1);
  const DistanceField threaded = computeDistanceField(g, 3);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      int best = 1 << 30;
      for (int oy = -1; oy <= g.height; ++oy) {
        for (int ox = -1; ox <= g.width; ++ox) {
          const bool outside = !g.inBounds(ox, oy);
          if (!outside && g.at(ox, oy) == kCellFree) continue;
          best = std::min(best, (ox - x) * (ox - x) + (oy - y) * (oy - y));
        }
      }
      const size_t i = static_cast<size_t>(g.index(x, y));
      ASSERT_EQ(field.squared_distance[i], best) << "cell " << x << "," << y;
      const Cell n = field.nearest[i];
      EXPECT_EQ((n.x - x) * (n.x - x) + (n.y - y) * (n.y - y), best);
      EXPECT_TRUE(!g.inBounds(n) || g.at(n) != kCellFree) << "nearest obstacle is free at " << x << "," << y;
      EXPECT_EQ(threaded.squared_distance[i], best);
    }
  }
}

// ---- Voronoi points and regions on simple shapes ----------------------------------------

// A straight corridor 1.5 m wide and 10 m long, closed at both ends.
OccupancyGrid corridor() {
  OccupancyGrid g = makeGrid(200, 32);
  fill(g, 1, 1, 198, 30);
  return g;
}

TEST(Topology, StraightCorridorVoronoiIsTheCentreLineWithHalfTheWidthAsClearance) {
  const OccupancyGrid g = corridor();
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  std::set<int> columns;
  for (const VoronoiPoint& p : r.voronoi) {
    if (p.cell.x < 40 || p.cell.x > 160) continue;
    columns.insert(p.cell.x);
    // Walls at rows 0 and 31: the centre rows 15 and 16 are 15 cells from their nearest wall.
    EXPECT_TRUE(p.cell.y == 15 || p.cell.y == 16) << "off-centre Voronoi point at y = " << p.cell.y;
    EXPECT_NEAR(p.clearance, 0.75, 1e-9);
    ASSERT_GE(p.basis.size(), 2u);
    std::set<int> wall_rows;
    for (const Cell& b : p.basis) wall_rows.insert(b.y);
    EXPECT_TRUE(wall_rows.count(0) && wall_rows.count(31)) << "basis points not on both walls";
  }
  EXPECT_EQ(columns.size(), 121u) << "the centre line has gaps";
  // Constant width: a plateau, so no critical point, one region and one vertex.
  EXPECT_TRUE(r.critical_points.empty());
  EXPECT_EQ(r.num_regions, 1);
  ASSERT_EQ(r.graph.numVertices(), 1u);
  EXPECT_NEAR(r.graph.vertex(0).x, 5.0, 1e-9);
  EXPECT_NEAR(r.graph.vertex(0).y, 0.8, 1e-9);
  // The region is the corridor less 0.3 m at every wall: 186 x 18 cells.
  EXPECT_NEAR(r.graph.vertex(0).size, 186 * 18 * kRes * kRes, 1e-9);
}

TEST(Topology, UnknownCellsBoundFreeSpaceLikeWalls) {
  OccupancyGrid walls = corridor();
  OccupancyGrid unknown = corridor();
  fill(unknown, 0, 0, 199, 0, kCellUnknown);  // the lower wall is unknown space instead
  const GraphBuildResult a = buildTopologicalGraph(walls, GraphBuilderParams{});
  const GraphBuildResult b = buildTopologicalGraph(unknown, GraphBuilderParams{});
  ASSERT_EQ(a.voronoi.size(), b.voronoi.size());
  for (size_t i = 0; i < a.voronoi.size(); ++i) {
    EXPECT_EQ(a.voronoi[i].cell, b.voronoi[i].cell);
    EXPECT_EQ(a.voronoi[i].clearance, b.voronoi[i].clearance);
  }
}

TEST(Topology, OpenHallHasACentralVoronoiSegmentAndOneVertex) {
  // 9.9 m x 5.9 m of free space; walls at x = 0, 199 and y = 0, 119.
  OccupancyGrid g = makeGrid(200, 120);
  fill(g, 1, 1, 198, 118);
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  int central = 0;
  for (const VoronoiPoint& p : r.voronoi) {
    if (p.cell.x < 70 || p.cell.x > 129) continue;
    EXPECT_TRUE(p.cell.y == 59 || p.cell.y == 60) << "at " << p.cell.x << "," << p.cell.y;
    EXPECT_NEAR(p.clearance, 59 * kRes, 1e-9);
    ++central;
  }
  EXPECT_GE(central, 60);
  EXPECT_TRUE(r.critical_points.empty());
  EXPECT_EQ(r.num_regions, 1);
  ASSERT_EQ(r.graph.numVertices(), 1u);
  EXPECT_EQ(r.graph.numEdges(), 0u);
  EXPECT_NEAR(r.graph.vertex(0).x, 5.0, 1e-9);
  EXPECT_NEAR(r.graph.vertex(0).y, 3.0, 1e-9);
  // The hall less 0.3 m at each wall (cells more than 6 from a wall: 186 x 106).
  EXPECT_NEAR(r.graph.vertex(0).size, 186 * 106 * kRes * kRes, 1e-9);
}

TEST(Topology, TheOutsideOfTheMapBoundsFreeSpaceLikeAWall) {
  // No wall drawn at all: 5 m x 3 m of free cells.
  const OccupancyGrid g = makeGrid(100, 60, kCellFree);
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  for (const VoronoiPoint& p : r.voronoi) {
    if (p.cell.x >= 35 && p.cell.x <= 64) {
      EXPECT_TRUE(p.cell.y == 29 || p.cell.y == 30);
      EXPECT_NEAR(p.clearance, 30 * kRes, 1e-9);  // to the row just outside the map
    }
  }
  ASSERT_EQ(r.graph.numVertices(), 1u);
  EXPECT_NEAR(r.graph.vertex(0).x, 2.5, 1e-9);
  EXPECT_NEAR(r.graph.vertex(0).y, 1.5, 1e-9);
}

// Three 4 m square rooms in a row, joined by 1 m doors in 4-cell walls, all at mid height.
OccupancyGrid threeRooms() {
  OccupancyGrid g = makeGrid(252, 84);
  fill(g, 2, 2, 81, 81);
  fill(g, 86, 2, 165, 81);
  fill(g, 170, 2, 249, 81);
  fill(g, 82, 32, 85, 51);    // door A-B
  fill(g, 166, 32, 169, 51);  // door B-C
  return g;
}

TEST(Topology, RoomsWithDoorsHaveACriticalPointInEachDoor) {
  const OccupancyGrid g = threeRooms();
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  ASSERT_EQ(r.critical_points.size(), 2u);
  const int door_x[2] = {82, 166};
  for (int k = 0; k < 2; ++k) {
    const CriticalPoint& cp = r.critical_points[static_cast<size_t>(k)];
    EXPECT_GE(cp.cell.x, door_x[k]);
    EXPECT_LE(cp.cell.x, door_x[k] + 3);
    EXPECT_TRUE(cp.cell.y == 41 || cp.cell.y == 42) << "door centre is between rows 41 and 42";
    EXPECT_NEAR(cp.clearance, 0.5, 1e-9);  // the door is 20 cells wide
    ASSERT_EQ(cp.basis.size(), 2u);
    std::set<int> rows{cp.basis[0].y, cp.basis[1].y};
    EXPECT_EQ(rows, (std::set<int>{31, 52})) << "the critical line runs jamb to jamb";
  }
  EXPECT_EQ(r.num_regions, 3);
  const Graph& g0 = r.stages[0];
  ASSERT_EQ(g0.numVertices(), 3u);
  ASSERT_EQ(g0.numEdges(), 2u);
  const Point2 a{world(41.5), world(41.5)}, b{world(125.5), world(41.5)}, c{world(209.5), world(41.5)};
  // Centroids of the rooms (each has half a door more on one side: within 0.1 m of the centre).
  for (const Point2& p : {a, b, c}) EXPECT_NE(vertexNear(g0, p, 0.1), kNoVertex);
  EXPECT_TRUE(hasEdge(g0, a, b, 0.1));
  EXPECT_TRUE(hasEdge(g0, b, c, 0.1));
  EXPECT_FALSE(hasEdge(g0, a, c, 0.1));
  // Pass 1 leaves rooms with fewer than three neighbours alone; pass 2 removes the middle room,
  // since the outer rooms see each other through both doors.
  EXPECT_EQ(r.stages[1].numVertices(), 3u);
  ASSERT_EQ(r.stages[2].numVertices(), 2u);
  EXPECT_TRUE(hasEdge(r.stages[2], a, c, 0.1));
  EXPECT_EQ(r.graph.numVertices(), 2u);
  // Every region cell is free and more than min_clearance (6 cells) from the walls.
  const DistanceField field = computeDistanceField(g);
  for (size_t i = 0; i < g.data.size(); ++i) {
    if (r.region_of_cell[i] >= 0) {
      ASSERT_EQ(g.data[i], kCellFree);
      ASSERT_GT(field.squared_distance[i], 36);
    }
  }
}

TEST(Topology, CoarseGridStillFindsTheDoors) {
  // The three rooms at 0.2 m: 20-cell rooms, 1-cell walls, 5-cell (1 m) doors; epsilon (0.25 m)
  // is under two cells, the neighbourhood is still the surrounding cells.
  OccupancyGrid g = makeGrid(64, 22);
  g.resolution = 0.2;
  fill(g, 1, 1, 20, 20);
  fill(g, 22, 1, 41, 20);
  fill(g, 43, 1, 62, 20);
  fill(g, 21, 8, 21, 12);
  fill(g, 42, 8, 42, 12);
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  ASSERT_EQ(r.critical_points.size(), 2u);
  EXPECT_EQ(r.critical_points[0].cell, (Cell{21, 10}));
  EXPECT_EQ(r.critical_points[1].cell, (Cell{42, 10}));
  EXPECT_EQ(r.num_regions, 3);
  EXPECT_EQ(r.stages[0].numEdges(), 2u);
}

TEST(Topology, LTurnHasCriticalPointsAtBothMouthsOfTheBend) {
  // 1.5 m wide: along x (y 1..30), then up (x 131..160); the bend square is x 131..160, y 1..30.
  OccupancyGrid g = makeGrid(162, 162);
  fill(g, 1, 1, 160, 30);
  fill(g, 131, 1, 160, 160);
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  ASSERT_EQ(r.critical_points.size(), 2u);
  bool horizontal_leg = false, vertical_leg = false;
  for (const CriticalPoint& cp : r.critical_points) {
    EXPECT_NEAR(cp.clearance, 0.75, 1e-9);
    // Each sits where its straight leg ends, within epsilon (5 cells) of the bend.
    if (cp.cell.y <= 30 && cp.cell.x < 131 && cp.cell.x >= 125) horizontal_leg = true;
    if (cp.cell.x >= 131 && cp.cell.y > 30 && cp.cell.y <= 36) vertical_leg = true;
  }
  EXPECT_TRUE(horizontal_leg);
  EXPECT_TRUE(vertical_leg);
  EXPECT_EQ(r.num_regions, 3);
  const Graph& g0 = r.stages[0];
  ASSERT_EQ(g0.numVertices(), 3u);
  ASSERT_EQ(g0.numEdges(), 2u);
  VertexId bend = kNoVertex;
  for (size_t v = 0; v < 3; ++v) {
    if (g0.adjacentNodes(static_cast<VertexId>(v)).size() == 2) bend = static_cast<VertexId>(v);
  }
  ASSERT_NE(bend, kNoVertex);
  EXPECT_NEAR(g0.vertex(bend).x, world(145.5), 0.3);
  EXPECT_NEAR(g0.vertex(bend).y, world(15.5), 0.3);
  // The legs cannot see each other round the corner, so pass 2 keeps the bend.
  EXPECT_EQ(r.stages[2].numVertices(), 3u);
  EXPECT_EQ(r.graph.numVertices(), 3u);
  EXPECT_EQ(r.graph.numEdges(), 2u);
}

TEST(Topology, PlusJunctionIsACentreRegionWithFourArms) {
  OccupancyGrid g = makeGrid(201, 201);
  fill(g, 1, 85, 199, 114);
  fill(g, 85, 1, 114, 199);
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  EXPECT_EQ(r.critical_points.size(), 4u);
  for (const CriticalPoint& cp : r.critical_points) {
    EXPECT_NEAR(cp.clearance, 0.75, 1e-9);
    const bool in_horizontal_arm = cp.cell.y >= 85 && cp.cell.y <= 114 && (cp.cell.x < 85 || cp.cell.x > 114);
    const bool in_vertical_arm = cp.cell.x >= 85 && cp.cell.x <= 114 && (cp.cell.y < 85 || cp.cell.y > 114);
    EXPECT_TRUE(in_horizontal_arm || in_vertical_arm) << "critical point inside the crossing";
  }
  EXPECT_EQ(r.num_regions, 5);
  const Graph& g0 = r.stages[0];
  ASSERT_EQ(g0.numVertices(), 5u);
  ASSERT_EQ(g0.numEdges(), 4u);
  const VertexId centre = vertexNear(g0, {world(99.5), world(99.5)}, 0.05);
  ASSERT_NE(centre, kNoVertex);
  EXPECT_EQ(g0.adjacentNodes(centre).size(), 4u);
  // Nothing to simplify: arms are dead ends, the crossing has four neighbours.
  EXPECT_EQ(r.graph.numVertices(), 5u);
  EXPECT_EQ(r.graph.numEdges(), 4u);
  ASSERT_EQ(r.log.size(), 10u);
  EXPECT_EQ(r.log[3].rfind("G0: 5 vertices, 4 edges", 0), 0u) << r.log[3];
  EXPECT_EQ(r.log[8].rfind("G5: 5 vertices, 4 edges", 0), 0u) << r.log[8];
}

// An 8 m square hall with 1 m doors in its left, right and top walls, each to a dead-end
// corridor 1.5 m wide and 5 m long.
OccupancyGrid hallWithThreeDoors() {
  OccupancyGrid g = makeGrid(380, 280);
  fill(g, 110, 10, 269, 169);   // hall: x 110..269, y 10..169
  fill(g, 106, 80, 109, 99);    // left door (4-cell wall)
  fill(g, 6, 75, 105, 104);     // left corridor
  fill(g, 270, 80, 273, 99);    // right door
  fill(g, 274, 75, 373, 104);   // right corridor
  fill(g, 180, 170, 199, 173);  // top door
  fill(g, 175, 174, 204, 273);  // top corridor
  return g;
}

TEST(Topology, PassOneSplitsALargeRegionWithThreeNeighboursIntoItsCriticalPoints) {
  const OccupancyGrid g = hallWithThreeDoors();
  const GraphBuildResult r = buildTopologicalGraph(g, GraphBuilderParams{});
  ASSERT_EQ(r.critical_points.size(), 3u);
  const Graph& g0 = r.stages[0];
  ASSERT_EQ(g0.numVertices(), 4u);
  const VertexId hall = vertexNear(g0, {world(189.5), world(89.5)}, 0.2);
  ASSERT_NE(hall, kNoVertex);
  EXPECT_EQ(g0.adjacentNodes(hall).size(), 3u);
  EXPECT_GT(g0.vertex(hall).size, 15.0);
  // G1: the hall becomes its three door points, joined to each other and to their corridors.
  const Graph& g1 = r.stages[1];
  ASSERT_EQ(g1.numVertices(), 6u);
  ASSERT_EQ(g1.numEdges(), 6u);
  const Point2 left_door{world(107.5), world(89.5)}, right_door{world(271.5), world(89.5)},
      top_door{world(189.5), world(171.5)};
  const Point2 doors[3] = {left_door, right_door, top_door};
  for (const Point2& d : doors) {
    const VertexId v = vertexNear(g1, d, 0.2);
    ASSERT_NE(v, kNoVertex) << "no vertex at the door " << d.x << "," << d.y;
    EXPECT_EQ(g1.adjacentNodes(v).size(), 3u);
  }
  EXPECT_TRUE(hasEdge(g1, left_door, right_door, 0.2));
  EXPECT_TRUE(hasEdge(g1, left_door, top_door, 0.2));
  EXPECT_TRUE(hasEdge(g1, right_door, top_door, 0.2));
  EXPECT_EQ(vertexNear(g1, {world(189.5), world(89.5)}, 1.0), kNoVertex) << "the hall vertex is gone";

  // Not split when the hall is not large enough, or needs more neighbours.
  GraphBuilderParams bigger;
  bigger.split_region_size = g0.vertex(hall).size + 1.0;
  EXPECT_EQ(buildTopologicalGraph(g, bigger).stages[1].numVertices(), 4u);
  GraphBuilderParams more_neighbours;
  more_neighbours.split_min_neighbours = 4;
  EXPECT_EQ(buildTopologicalGraph(g, more_neighbours).stages[1].numVertices(), 4u);
}

TEST(Topology, SameInputSameGraph) {
  const OccupancyGrid g = hallWithThreeDoors();
  GraphBuilderParams one_thread;
  one_thread.threads = 1;
  GraphBuilderParams two_threads;
  two_threads.threads = 2;
  EXPECT_EQ(buildTopologicalGraph(g, one_thread).graph.hash(), buildTopologicalGraph(g, two_threads).graph.hash());
}

// ---- the passes on hand-made graphs ------------------------------------------------------

TEST(Passes, PassTwoRemovesTheMiddleOfAStraightChain) {
  const OccupancyGrid open = makeGrid(200, 100, kCellFree);
  Graph chain;
  for (int i = 0; i < 5; ++i) chain.addVertex(1.0 + 2.0 * i, 2.0);
  for (int i = 0; i < 4; ++i) chain.addEdge(i, i + 1);
  chain.addVertex(5.0, 4.0);  // a spur on the middle vertex keeps it (three neighbours)
  chain.addEdge(2, 5);
  const Graph g2 = removeDegreeTwoVertices(chain, open, VisibilityOptions{});
  ASSERT_EQ(g2.numVertices(), 4u);  // 1 and 3 go; 0, 2, 4 and the spur stay
  EXPECT_TRUE(hasEdge(g2, {1.0, 2.0}, {5.0, 2.0}, 1e-9));
  EXPECT_TRUE(hasEdge(g2, {5.0, 2.0}, {9.0, 2.0}, 1e-9));
  EXPECT_TRUE(hasEdge(g2, {5.0, 2.0}, {5.0, 4.0}, 1e-9));
  EXPECT_EQ(g2.numEdges(), 3u);

  Graph bare;  // without the spur the whole chain shrinks to its two ends
  for (int i = 0; i < 5; ++i) bare.addVertex(1.0 + 2.0 * i, 2.0);
  for (int i = 0; i < 4; ++i) bare.addEdge(i, i + 1);
  const Graph ends = removeDegreeTwoVertices(bare, open, VisibilityOptions{});
  ASSERT_EQ(ends.numVertices(), 2u);
  EXPECT_TRUE(hasEdge(ends, {1.0, 2.0}, {9.0, 2.0}, 1e-9));
}

TEST(Passes, PassTwoKeepsAVertexWhoseNeighboursCannotSeeEachOther) {
  OccupancyGrid g = makeGrid(100, 100, kCellFree);
  fill(g, 49, 0, 50, 60, kCellOccupied);  // a wall from the bottom up to y = 3.05 m at x = 2.5 m
  Graph corner;
  corner.addVertex(1.0, 1.0);
  corner.addVertex(2.5, 4.0);  // above the wall's end
  corner.addVertex(4.0, 1.0);
  corner.addEdge(0, 1);
  corner.addEdge(1, 2);
  EXPECT_EQ(removeDegreeTwoVertices(corner, g, VisibilityOptions{}).numVertices(), 3u);
}

TEST(Passes, PassThreeMergesCloseVerticesAlongEdges) {
  const OccupancyGrid open = makeGrid(200, 200, kCellFree);
  Graph g;
  g.addVertex(1.0, 1.0, 2.0);
  g.addVertex(2.5, 1.0, 3.0);  // 1.5 m from vertex 0, joined to it
  g.addVertex(6.0, 1.0);       // 3.5 m further: stays
  g.addVertex(1.0, 2.5);       // 1.5 m from vertex 0 but joined only to vertex 2
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(2, 3);
  const Graph merged = mergeCloseVertices(g, open, 2.0, true);
  ASSERT_EQ(merged.numVertices(), 3u);
  EXPECT_NEAR(merged.vertex(0).x, 1.75, 1e-12);
  EXPECT_NEAR(merged.vertex(0).y, 1.0, 1e-12);
  EXPECT_NEAR(merged.vertex(0).size, 5.0, 1e-12);
  EXPECT_TRUE(hasEdge(merged, {1.75, 1.0}, {6.0, 1.0}, 1e-9));
  EXPECT_TRUE(hasEdge(merged, {6.0, 1.0}, {1.0, 2.5}, 1e-9));
  EXPECT_EQ(merged.numEdges(), 2u);
  // Merging any close pair also takes vertex 3 into the first group.
  const Graph any = mergeCloseVertices(g, open, 2.0, false);
  ASSERT_EQ(any.numVertices(), 2u);
  EXPECT_NEAR(any.vertex(0).x, 1.5, 1e-12);
  EXPECT_NEAR(any.vertex(0).y, 1.5, 1e-12);
  // Exactly at the distance is not closer than it.
  EXPECT_EQ(mergeCloseVertices(g, open, 1.5, true).numVertices(), 4u);
}

TEST(Passes, PassThreeKeepsAMergedVertexOutOfWalls) {
  OccupancyGrid g = makeGrid(100, 100, kCellFree);
  fill(g, 0, 0, 39, 39, kCellOccupied);  // the inner corner of an L: the mean of the two would be in it
  Graph l;
  l.addVertex(1.0, 2.3);  // cell (20, 46)
  l.addVertex(2.3, 1.0);  // cell (46, 20); their mean (1.65, 1.65) is inside the block
  l.addEdge(0, 1);
  const Graph merged = mergeCloseVertices(l, g, 2.5, true);
  ASSERT_EQ(merged.numVertices(), 1u);
  EXPECT_TRUE(g.isFree(g.worldToCell(merged.position(0))));
  // Next to the wall but not in it: free, yet forbidden by the placement mask.
  fill(g, 0, 0, 39, 39, kCellFree);
  fill(g, 0, 0, 31, 31, kCellOccupied);
  PlacementMask away(g.data.size(), 1);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) away[static_cast<size_t>(g.index(x, y))] = 0;
  }
  EXPECT_TRUE(g.isFree(33, 33));
  const Graph free_mean = mergeCloseVertices(l, g, 2.5, true);
  EXPECT_NEAR(free_mean.vertex(0).x, 1.65, 1e-12);  // the mean itself is a free cell
  const Graph kept_away = mergeCloseVertices(l, g, 2.5, true, away);
  EXPECT_FALSE(g.worldToCell(kept_away.position(0)).x < 40 && g.worldToCell(kept_away.position(0)).y < 40);
}

// A block hides vertex 2 from vertex 0; 0.2 m up, vertex 0 sees it over the block.
struct NudgeScene {
  OccupancyGrid grid = makeGrid(100, 100, kCellFree);
  Graph graph;
  NudgeScene() {
    fill(grid, 25, 15, 30, 22, kCellOccupied);  // x 1.25..1.55 m, y 0.75..1.15 m
    graph.addVertex(1.025, 1.025);  // cell (20, 20)
    graph.addVertex(1.025, 3.025);  // cell (20, 60): sees both others
    graph.addVertex(3.025, 1.025);  // cell (60, 20)
    graph.addEdge(0, 1);
    graph.addEdge(0, 2);
  }
};

TEST(Passes, PassFourNudgesAVertexToSeeMoreAndIsDeterministicPerSeed) {
  const NudgeScene s;
  ASSERT_FALSE(isVisible(s.grid, s.graph.position(0), s.graph.position(2)));
  const Graph a = nudgeVertices(s.graph, s.grid, 0.25, 7, VisibilityOptions{});
  const Graph b = nudgeVertices(s.graph, s.grid, 0.25, 7, VisibilityOptions{});
  EXPECT_TRUE(isVisible(s.grid, a.position(0), a.position(2)));
  EXPECT_LE(std::hypot(a.vertex(0).x - 1.025, a.vertex(0).y - 1.025), 0.25 + 1e-9);
  EXPECT_EQ(a.vertex(0).x, b.vertex(0).x);
  EXPECT_EQ(a.vertex(0).y, b.vertex(0).y);
  // Vertices that already see everything stay where they are.
  EXPECT_EQ(a.vertex(1).x, 1.025);
  EXPECT_EQ(a.vertex(1).y, 3.025);
  EXPECT_EQ(a.vertex(2).x, 3.025);
  EXPECT_EQ(a.vertex(2).y, 1.025);
  EXPECT_EQ(a.numEdges(), 2u);
  // Several points tie; the seed picks among them, every choice sees vertex 2.
  std::set<std::pair<double, double>> chosen;
  for (int seed = 0; seed < 10; ++seed) {
    const Graph c = nudgeVertices(s.graph, s.grid, 0.25, seed, VisibilityOptions{});
    EXPECT_TRUE(isVisible(s.grid, c.position(0), c.position(2)));
    chosen.insert({c.vertex(0).x, c.vertex(0).y});
  }
  EXPECT_GT(chosen.size(), 1u);
  // Only where the placement mask allows: with the rows above y = 1.1 m forbidden it cannot get
  // over the block and stays.
  PlacementMask low(s.grid.data.size(), 1);
  for (int y = 22; y < s.grid.height; ++y) {
    for (int x = 0; x < s.grid.width; ++x) low[static_cast<size_t>(s.grid.index(x, y))] = 0;
  }
  const Graph masked = nudgeVertices(s.graph, s.grid, 0.25, 7, VisibilityOptions{}, low);
  EXPECT_EQ(masked.vertex(0).x, 1.025);
  EXPECT_EQ(masked.vertex(0).y, 1.025);
  // Too small a neighbourhood to get over the block: it stays.
  const Graph stuck = nudgeVertices(s.graph, s.grid, 0.05, 7, VisibilityOptions{});
  EXPECT_EQ(stuck.vertex(0).x, 1.025);
  EXPECT_EQ(stuck.vertex(0).y, 1.025);
}

TEST(Passes, PassFiveDropsAnEdgeThatANearlyStraightDetourReplaces) {
  Graph g;
  g.addVertex(0.0, 0.0);
  g.addVertex(1.0, 0.1);  // 0 -> 1 -> 2 is 2.01 m against 2 m direct
  g.addVertex(2.0, 0.0);
  g.addVertex(2.0, 2.0);  // 2 -> 3 -> 0 would be 2 + 2.83 against 2.83: no
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(0, 2);
  g.addEdge(2, 3);
  g.addEdge(0, 3);
  const Graph g5 = removeRedundantEdges(g, 1.05);
  EXPECT_FALSE(g5.hasEdge(0, 2));
  EXPECT_TRUE(g5.hasEdge(0, 1));
  EXPECT_TRUE(g5.hasEdge(1, 2));
  EXPECT_TRUE(g5.hasEdge(2, 3));
  EXPECT_TRUE(g5.hasEdge(0, 3));
  EXPECT_EQ(g5.numEdges(), 4u);
  // With a factor below the detour's ratio (2.01 / 2 = 1.005) the edge stays.
  EXPECT_TRUE(removeRedundantEdges(g, 1.004).hasEdge(0, 2));
}

// ---- errors and parameters ---------------------------------------------------------------

std::string buildError(const OccupancyGrid& g, const GraphBuilderParams& p = {}) {
  try {
    buildTopologicalGraph(g, p);
  } catch (const GraphBuildError& e) {
    return e.what();
  }
  return "";
}

TEST(Topology, ErrorsSayWhatIsWrong) {
  EXPECT_NE(buildError(makeGrid(50, 50)).find("no free cell"), std::string::npos);
  EXPECT_NE(buildError(makeGrid(50, 50, kCellUnknown)).find("no free cell"), std::string::npos);
  // A corridor 10 cells (0.5 m) wide: its widest clearance is 5 cells, 0.25 m.
  OccupancyGrid narrow = makeGrid(100, 12);
  fill(narrow, 1, 1, 98, 10);
  const std::string message = buildError(narrow);
  EXPECT_NE(message.find("min_clearance"), std::string::npos) << message;
  EXPECT_NE(message.find("0.25 m"), std::string::npos) << message;
  GraphBuilderParams relaxed;
  relaxed.min_clearance = 0.2;
  EXPECT_EQ(buildError(narrow, relaxed), "");
  GraphBuilderParams bad;
  bad.critical_epsilon = -1.0;
  EXPECT_NE(buildError(corridor(), bad).find("critical_epsilon"), std::string::npos);
  OccupancyGrid empty;
  EXPECT_NE(buildError(empty).find("empty"), std::string::npos);
}

TEST(Topology, FieldsCoverEveryParameter) {
  GraphBuilderParams p;
  const auto fields = p.fields();
  std::set<std::string> names;
  for (const ParamField& f : fields) {
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate " << f.name;
    EXPECT_FALSE(f.description.empty()) << f.name;
  }
  for (const char* name : {"min_clearance", "critical_epsilon", "split_region_size", "vertex_merge_distance",
                           "nudge_epsilon", "edge_merge_factor", "seed", "unknown_blocks_sight",
                           "voronoi_basis_angle", "critical_clearance_ratio", "critical_opposite_tolerance",
                           "split_min_neighbours", "merge_along_edges_only", "threads"}) {
    EXPECT_TRUE(names.count(name)) << name;
  }
  const auto rest = applyFlags(fields, {"--split-region-size", "20", "--no-merge-along-edges-only", "--seed=3",
                                        "--critical-epsilon", "0.45", "--other"});
  EXPECT_EQ(rest, std::vector<std::string>{"--other"});
  EXPECT_EQ(p.split_region_size, 20.0);
  EXPECT_FALSE(p.merge_along_edges_only);
  EXPECT_EQ(p.seed, 3);
  EXPECT_EQ(p.critical_epsilon, 0.45);
  EXPECT_THROW(applyFlags(fields, {"--edge-merge-factor", "0.5"}), ParameterError);
}

}  // namespace
}  // namespace mrg
