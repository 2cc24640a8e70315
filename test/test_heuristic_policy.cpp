// The heuristic baseline: the likely path (Alg. 2 with the authors' strict < pi/4 and the
// visibility stop) on small grid graphs, and the placement / direction / wait rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "multi_robot_guidance/guidance/heuristic_policy.h"

#include "guidance_test_graphs.h"

using namespace mrg;
using namespace mrg_test;

namespace {

GuidanceModel gridModel(ModelParams params = {}, int max_robots = 2) {
  return GuidanceModel(gridGraph(), freeGrid(60), params, max_robots);
}

}  // namespace

TEST(LikelyPath, StraightOnWhileTheTurnIsUnderPiOverFour) {
  const GuidanceModel model = gridModel();
  // Heading +x from 0: 0, 1, 2; at 2 the choices turn by pi/2 (to 5) or pi (to 1).
  EXPECT_EQ(likelyPath(model, 0, binCenterAngle(0)), (std::vector<VertexId>{0, 1, 2}));
  // Heading +y from 1: 1, 4, 7.
  EXPECT_EQ(likelyPath(model, 1, binCenterAngle(4)), (std::vector<VertexId>{1, 4, 7}));
  // Bin 1 (22.5 deg) from 0: to 1 (22.5 deg off), then straight along +x.
  EXPECT_EQ(likelyPath(model, 0, binCenterAngle(1)), (std::vector<VertexId>{0, 1, 2}));
  // Bin 2 (45 deg): both edges are exactly pi/4 off, which is not < pi/4: the path is {0}.
  EXPECT_EQ(likelyPath(model, 0, binCenterAngle(2)), (std::vector<VertexId>{0}));
  // Heading -x at 0: nothing ahead.
  EXPECT_EQ(likelyPath(model, 0, binCenterAngle(8)), (std::vector<VertexId>{0}));
  // From the bin's centre, not from an exact angle: bin 0 covers 10 deg too.
  EXPECT_EQ(likelyPath(model, 3, 10.0 * kPi / 180.0), (std::vector<VertexId>{3, 4, 5}));
  EXPECT_THROW(likelyPath(model, 9, 0.0), std::out_of_range);
}

TEST(LikelyPath, StopsBeforeTheFirstNodeTheStartCannotSee) {
  // 3 m range: from 0, node 1 (2 m) is visible, node 2 (4 m) is not.
  ModelParams params;
  params.visibility_range = 3.0;
  const GuidanceModel model = gridModel(params);
  EXPECT_EQ(likelyPath(model, 0, 0.0), (std::vector<VertexId>{0, 1}));
  // A wall between 1 and 2 (x = 4 m, from y = 0 to 1.6 m) hides 2 from 0 but the edge stays.
  OccupancyGrid grid = freeGrid(60);
  for (int y = 0; y < 16; ++y) grid.data[static_cast<size_t>(grid.index(40, y))] = kCellOccupied;
  const GuidanceModel walled(gridGraph(), grid, ModelParams{}, 2);
  EXPECT_EQ(likelyPath(walled, 0, 0.0), (std::vector<VertexId>{0, 1}));
}

TEST(LikelyPath, EndsOnAClosedLoop) {
  // A regular 12-gon: every turn is 30 deg, so Alg. 2 would go round forever.
  Graph g;
  for (int i = 0; i < 12; ++i) {
    const double a = i * kPi / 6;
    g.addVertex(5 + 4 * std::cos(a), 5 + 4 * std::sin(a));
  }
  for (int i = 0; i < 12; ++i) g.addEdge(i, (i + 1) % 12);
  const GuidanceModel model(g, freeGrid(100), ModelParams{}, 1);
  // From node 0 heading along the edge to 1 (angle 105 deg, bin 5 at 112.5 deg is 7.5 deg off).
  const std::vector<VertexId> path = likelyPath(model, 0, binCenterAngle(5));
  EXPECT_EQ(path.size(), 12u);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(path[static_cast<size_t>(i)], i);
}

TEST(HeuristicPolicy, PlacesAtTheLikelyPathNodeNearestTheGoal) {
  const GuidanceModel model = gridModel();
  const HeuristicPolicy policy(model, 8);
  EXPECT_EQ(policy.name(), "heuristic");
  EXPECT_EQ(policy.goal(), 8);
  // Heading +x from 0: P = {0, 1, 2} at path distances 8, 6, 4 m from 8: place at 2.
  EXPECT_EQ(policy.act(makeState(0, 0, kNoVertex, kPointNone, 2)), (Action{ActionType::PlaceRobot, 2}));
  // Heading -x from 0: P = {0}: place here (Experiment 1 allows it) ...
  EXPECT_EQ(policy.act(makeState(0, 8, kNoVertex, kPointNone, 2)), (Action{ActionType::PlaceRobot, 0}));
  // ... and point along the shortest path from the robot at the current node.
  EXPECT_EQ(policy.act(makeState(2, 0, kNoVertex, kPointUnassigned, 1)), (Action{ActionType::DirectHuman, 5}));
  const VertexId next0 = shortestPath(model.graph(), 0, 8)[1];
  EXPECT_EQ(policy.act(makeState(0, 8, kNoVertex, kPointUnassigned, 1)), (Action{ActionType::DirectHuman, next0}));
  // Heading +x from 6: P = {6, 7, 8} includes the goal: place there.
  EXPECT_EQ(policy.act(makeState(6, 0, kNoVertex, kPointNone, 1)), (Action{ActionType::PlaceRobot, 8}));
  // Wait: a robot visible, a robot here pointing, no robots left, at the goal.
  const Action wait{ActionType::Wait, kNoVertex};
  EXPECT_EQ(policy.act(makeState(0, 0, 2, kPointNone, 1)), wait);
  EXPECT_EQ(policy.act(makeState(0, 0, kNoVertex, 1, 1)), wait);
  EXPECT_EQ(policy.act(makeState(0, 0, kNoVertex, kPointNone, 0)), wait);
  EXPECT_EQ(policy.act(makeState(8, 0, kNoVertex, kPointNone, 2)), wait);
  EXPECT_THROW(HeuristicPolicy(model, 12), std::out_of_range);
}

TEST(HeuristicPolicy, CurrentNodeOnlyWherePlacingThereIsAllowed) {
  ModelParams exp2;
  exp2.allow_place_at_current = false;
  const GuidanceModel model = gridModel(exp2);
  const HeuristicPolicy policy(model, 8);
  // P = {0} and the current node is not allowed: nothing to place, wait.
  EXPECT_EQ(policy.act(makeState(0, 8, kNoVertex, kPointNone, 2)), (Action{ActionType::Wait, kNoVertex}));
  EXPECT_EQ(policy.act(makeState(0, 0, kNoVertex, kPointNone, 2)), (Action{ActionType::PlaceRobot, 2}));
  // Every action the heuristic takes is allowed by the model.
  for (size_t i = 0; i < model.numStates(); ++i) {
    const State s = model.state(i);
    if (s.cur_node == 8) continue;
    const Action a = policy.act(s);
    const auto allowed = model.actions(s, 8);
    EXPECT_NE(std::find(allowed.begin(), allowed.end(), a), allowed.end()) << toString(s) << " " << toString(a);
  }
}
