// Value iteration: a three-node corridor against its closed form, the floor, the speed options
// (Gauss-Seidel, by level) reaching the same fixed point, the greedy policy, determinism and the
// parallel goal solver.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "multi_robot_guidance/guidance/value_iteration.h"

#include "guidance_test_graphs.h"

using namespace mrg;
using namespace mrg_test;

namespace {

// 0 (1,5) - 1 (3,5) - 2 (5,5): edges of L = 2 m along +x.
Graph corridor() {
  Graph g;
  g.addVertex(1, 5);
  g.addVertex(3, 5);
  g.addVertex(5, 5);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  return g;
}

// Every combination of the speed options (by_component only matters in place and by level).
struct Variant {
  bool in_place, by_level, by_component;
  std::string name() const {
    return std::string(in_place ? "in place" : "Jacobi") + (by_level ? ", by level" : ", all levels") +
           (in_place && by_level ? (by_component ? ", by component" : ", whole levels") : "");
  }
  void apply(ValueIterationParams& p) const {
    p.in_place = in_place;
    p.by_level = by_level;
    p.by_component = by_component;
  }
};
const std::vector<Variant> kVariants{{true, true, true}, {true, true, false}, {true, false, true},
                                     {false, true, true}, {false, false, true}};

// A 3 x 3 grid graph (2 m spacing) with a wall hiding some nodes from others.
GuidanceModel gridModel(int max_robots) {
  const Graph g = gridGraph();
  OccupancyGrid grid = freeGrid(60);
  // A wall between columns 0 and 1 from y = 0 to y = 2.6 (hides 0, 3 from 1, 2, 4, 5 partly).
  for (int y = 0; y < 26; ++y) grid.data[static_cast<size_t>(grid.index(20, y))] = kCellOccupied;
  return GuidanceModel(g, grid, ModelParams{}, max_robots);
}

}  // namespace

TEST(ValueIteration, CorridorMatchesTheClosedForm) {
  const GuidanceModel model(corridor(), freeGrid(), ModelParams{}, 1);
  const double L = 2.0;
  const double w = std::exp(-kPi * kPi / 0.2);  // Gaussian weight of turning back
  const double p_on = 0.9 / (1 + w) + 0.05;     // heading +x at node 1: on to the goal
  const double p_back = 0.9 * w / (1 + w) + 0.05;  // heading -x at node 1: on to the goal
  // No robots: V(1,+x) = p(-L) + (1-p)(-L + V(0)), V(0) = -L + V(1,+x) (node 0 has one edge).
  const double v1 = -L * (2 - p_on) / p_on;
  const double v0 = -L + v1;
  const double v1_back = -L + (1 - p_back) * v0;
  // One robot at 1 heading +x: place it at the goal; the person then goes there with
  // 0.99 + 0.01/2, and on a step back still sees it (Case 1 again from node 1).
  const double p_robot = 0.995;
  const double v1_robot = -L * (2 - p_robot) / p_robot;
  // One robot at 1 heading -x: the goal robot is outside the cone; best is a robot here
  // pointing to the goal (Case 2 around the arrow, as heading +x without robots).
  const double v1_back_robot = v1;

  for (const Variant& variant : kVariants) {
    {
      ValueIterationParams params;
      params.epsilon = 1e-5;
      variant.apply(params);
      const ValueIterationSolution sol = solveValueIteration(model, 2, params);
      auto V = [&](const State& s) { return static_cast<double>(sol.values[model.stateIndex(s)]); };
      SCOPED_TRACE(variant.name());
      EXPECT_NEAR(V(makeState(1, 0, kNoVertex, kPointNone, 0)), v1, 1e-4);
      EXPECT_NEAR(V(makeState(0, 5, kNoVertex, kPointNone, 0)), v0, 1e-4);
      EXPECT_NEAR(V(makeState(1, 8, kNoVertex, kPointNone, 0)), v1_back, 1e-4);
      EXPECT_NEAR(V(makeState(1, 0, kNoVertex, kPointNone, 1)), v1_robot, 1e-4);
      EXPECT_NEAR(V(makeState(1, 8, kNoVertex, kPointNone, 1)), v1_back_robot, 1e-4);
      EXPECT_EQ(V(makeState(2, 3, kNoVertex, kPointNone, 1)), 0.0);  // the goal
      // The greedy actions: placeRobot(2) (index 3: wait, place 0, 1, 2) and placeRobot(1).
      const auto policy = ValueIterationPolicy(model, std::make_shared<ValueIterationSolution>(sol));
      EXPECT_EQ(policy.act(makeState(1, 0, kNoVertex, kPointNone, 1)), (Action{ActionType::PlaceRobot, 2}));
      EXPECT_EQ(policy.act(makeState(1, 8, kNoVertex, kPointNone, 1)), (Action{ActionType::PlaceRobot, 1}));
      EXPECT_EQ(policy.act(makeState(1, 8, kNoVertex, kPointUnassigned, 0)), (Action{ActionType::DirectHuman, 2}));
      EXPECT_EQ(policy.act(makeState(1, 0, kNoVertex, kPointNone, 0)), (Action{ActionType::Wait, kNoVertex}));
      EXPECT_NEAR(policy.expectedDistance(makeState(1, 0, kNoVertex, kPointNone, 1)), -v1_robot, 1e-4);
      EXPECT_EQ(policy.name(), "vi");
      EXPECT_EQ(policy.goal(), 2);
      EXPECT_TRUE(sol.stats.converged);
      EXPECT_LE(sol.stats.final_residual, params.epsilon);
      EXPECT_GE(sol.stats.sweeps, 1);
    }
  }
}

TEST(ValueIteration, FloorAndTerminalStates) {
  // The corridor plus a pair of nodes 3 - 4 with no path to the goal: their values sit at the floor.
  Graph g = corridor();
  g.addVertex(1, 8);
  g.addVertex(3, 8);
  g.addEdge(3, 4);
  const GuidanceModel model(g, freeGrid(), ModelParams{}, 2);
  ValueIterationParams params;
  params.value_floor = -100.0;
  const ValueIterationSolution sol = solveValueIteration(model, 2, params);
  ASSERT_EQ(sol.values.size(), model.numStates());
  for (size_t i = 0; i < model.numStates(); ++i) {
    const State s = model.state(i);
    ASSERT_GE(sol.values[i], -100.0f);
    ASSERT_LE(sol.values[i], 0.0f);
    if (s.cur_node == 2) {
      ASSERT_EQ(sol.values[i], 0.0f) << toString(s);
    } else if (s.cur_node >= 3) {
      ASSERT_EQ(sol.values[i], -100.0f) << toString(s);
    }
  }
  EXPECT_EQ(sol.stats.level_sweeps.size(), 3u);
  EXPECT_THROW(solveValueIteration(model, 9, params), std::out_of_range);
  params.max_sweeps = 1;
  EXPECT_FALSE(solveValueIteration(model, 2, params).stats.converged);
}

TEST(ValueIteration, SpeedOptionsReachTheSameFixedPoint) {
  const GuidanceModel model = gridModel(2);
  for (VertexId goal : {0, 4, 8}) {
    ValueIterationParams tight;
    tight.epsilon = 1e-5;
    tight.in_place = false;
    tight.by_level = false;
    const ValueIterationSolution reference = solveValueIteration(model, goal, tight);
    for (const Variant& variant : kVariants) {
      {
        SCOPED_TRACE("goal " + std::to_string(goal) + ": " + variant.name());
        ValueIterationParams params = tight;
        variant.apply(params);
        // Run to a tight epsilon, every variant lands on the same values.
        const ValueIterationSolution sol = solveValueIteration(model, goal, params);
        double worst = 0.0;
        for (size_t i = 0; i < sol.values.size(); ++i) {
          worst = std::max(worst, std::fabs(static_cast<double>(sol.values[i]) - reference.values[i]));
        }
        EXPECT_LT(worst, 0.01);
        // With the paper's epsilon, starting from V = 0 every variant stays above the fixed
        // point (the Bellman operator is monotone and T(0) <= 0) and approaches it from there.
        params.epsilon = 0.05;
        const ValueIterationSolution coarse = solveValueIteration(model, goal, params);
        double below = 0.0;
        for (size_t i = 0; i < coarse.values.size(); ++i) {
          below = std::max(below, static_cast<double>(reference.values[i]) - coarse.values[i]);
        }
        EXPECT_LT(below, 0.01);
      }
    }
  }
}

TEST(ValueIteration, DeterministicAndParallelAgree) {
  const GuidanceModel model = gridModel(3);
  const ValueIterationSolution a = solveValueIteration(model, 5);
  const ValueIterationSolution b = solveValueIteration(model, 5);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.action_index, b.action_index);

  std::vector<VertexId> goals{0, 1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<std::vector<float>> parallel(goals.size());
  std::vector<std::vector<uint16_t>> parallel_actions(goals.size());
  solveGoalsInParallel(model, goals, {}, 2, [&](VertexId goal, const ValueIterationSolution& sol) {
    parallel[static_cast<size_t>(goal)] = sol.values;  // one writer per goal
    parallel_actions[static_cast<size_t>(goal)] = sol.action_index;
  });
  for (VertexId goal : goals) {
    const ValueIterationSolution seq = solveValueIteration(model, goal);
    EXPECT_EQ(parallel[static_cast<size_t>(goal)], seq.values) << goal;
    EXPECT_EQ(parallel_actions[static_cast<size_t>(goal)], seq.action_index) << goal;
  }

  // expectedDistances: minus V of the start state for k = 1..m, 0 at the goal.
  std::vector<ExpectedDistanceQuery> queries{{0, 0, 8}, {6, 12, 8}, {8, 3, 8}, {2, 4, 0}};
  const auto expected = expectedDistances(model, queries, {}, 2);
  ASSERT_EQ(expected.size(), queries.size());
  for (size_t i = 0; i < queries.size(); ++i) {
    ASSERT_EQ(expected[i].size(), 3u);
    const ValueIterationSolution sol = solveValueIteration(model, queries[i].goal);
    for (int k = 1; k <= 3; ++k) {
      const float v = sol.values[model.stateIndex(model.startState(queries[i].start, queries[i].start_dir, k))];
      EXPECT_EQ(expected[i][static_cast<size_t>(k - 1)], -static_cast<double>(v) + 0.0);
    }
  }
  EXPECT_EQ(expected[2], (std::vector<double>{0.0, 0.0, 0.0}));
  // More robots never hurt, and the distance is at least the shortest path.
  const double shortest = pathDist(model.graph(), 0, 8);
  EXPECT_GE(expected[0][0] + 0.1, expected[0][1]);
  EXPECT_GE(expected[0][1] + 0.1, expected[0][2]);
  EXPECT_GE(expected[0][2] + 0.1, shortest);
  EXPECT_THROW(expectedDistances(model, {{0, 0, 42}}, {}, 1), std::out_of_range);
  EXPECT_THROW(expectedDistances(model, {{0, 16, 8}}, {}, 1), std::out_of_range);
}

TEST(ValueIteration, ParamsFields) {
  ValueIterationParams params;
  EXPECT_EQ(params.gamma, 1.0);
  EXPECT_EQ(params.epsilon, 0.05);
  EXPECT_EQ(params.value_floor, -500.0);
  applyFlags(params.fields(), {"--epsilon", "0.01", "--no-in-place"});
  EXPECT_EQ(params.epsilon, 0.01);
  EXPECT_FALSE(params.in_place);
  EXPECT_THROW(applyFlags(params.fields(), {"--value-floor", "5"}), ParameterError);
}
