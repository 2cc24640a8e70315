// The guidance MDP: state space size and index, actions and their preconditions, Alg. 1, the
// human motion model (hand-computed numbers) and the flat tables the solvers read.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "multi_robot_guidance/guidance/guidance_model.h"

#include "guidance_test_graphs.h"

using namespace mrg;
using namespace mrg_test;

namespace {

// A "T": 0 (1,5) - 1 (5,5) - 2 (9,5), and 1 - 3 (5,9). From 1: node 0 lies at angle pi,
// node 2 at 0 and node 3 at pi/2.
Graph teeGraph() {
  Graph g;
  g.addVertex(1, 5);
  g.addVertex(5, 5);
  g.addVertex(9, 5);
  g.addVertex(5, 9);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(1, 3);
  return g;
}

GuidanceModel teeModel(ModelParams params = {}, int max_robots = 2) {
  return GuidanceModel(teeGraph(), freeGrid(), params, max_robots);
}

double probabilityOf(const std::vector<MotionOutcome>& outcomes, VertexId v) {
  for (const auto& o : outcomes) {
    if (o.next == v) return o.probability;
  }
  ADD_FAILURE() << "no outcome to " << v;
  return -1;
}

}  // namespace

TEST(GuidanceModel, StateCountFollowsTheReferenceFormula) {
  // Per node 16 x (1 + m (|adj|+2)(|visible \ v|+1)), every node seeing the 3 others, m = 2:
  // nodes 0, 2, 3: 16 (1 + 2*3*4) = 400; node 1: 16 (1 + 2*5*4) = 656.
  EXPECT_EQ(teeModel().numStates(), 400u * 3 + 656u);
  // Range 5 m (strict): 0 and 2 see only 1 (4 m); 3 sees only 1; 1 sees all three.
  ModelParams ranged;
  ranged.visibility_range = 5.0;
  EXPECT_EQ(teeModel(ranged).numStates(), 208u * 3 + 656u);
  // Range exactly 4 m: the 4 m edges are not strictly nearer, so nobody sees anybody.
  ranged.visibility_range = 4.0;
  EXPECT_EQ(teeModel(ranged).numStates(), 112u * 3 + 176u);
  // No robots: only the (NONE, NONE) level.
  EXPECT_EQ(teeModel({}, 0).numStates(), 16u * 4);
}

TEST(GuidanceModel, IndexRoundTripsOverEveryState) {
  const GuidanceModel model = teeModel();
  std::set<std::tuple<int, int, int, int, int>> seen;
  for (size_t i = 0; i < model.numStates(); ++i) {
    const State s = model.state(i);
    ASSERT_TRUE(model.isValid(s)) << toString(s);
    ASSERT_EQ(model.stateIndex(s), i) << toString(s);
    seen.insert({s.cur_node, s.cur_dir, s.vis_robot, s.point_to, s.robots_left});
    if (s.robots_left == model.maxRobots()) {
      EXPECT_EQ(s.vis_robot, kNoVertex);
      EXPECT_EQ(s.point_to, kPointNone);
    }
  }
  EXPECT_EQ(seen.size(), model.numStates());
  EXPECT_THROW(model.state(model.numStates()), std::out_of_range);
  // Invalid states are rejected.
  EXPECT_FALSE(model.isValid(makeState(0, 0, 0, kPointNone, 1)));         // robot at the current node
  EXPECT_FALSE(model.isValid(makeState(0, 0, kNoVertex, 2, 1)));          // 2 is not adjacent to 0
  EXPECT_FALSE(model.isValid(makeState(0, 16, kNoVertex, kPointNone, 1)));
  EXPECT_FALSE(model.isValid(makeState(0, 0, 3, kPointNone, 2)));         // all robots left, one placed
  EXPECT_FALSE(model.isValid(makeState(0, 0, kNoVertex, kPointNone, 3)));
  EXPECT_FALSE(model.isValid(makeState(7, 0, kNoVertex, kPointNone, 0)));
  EXPECT_THROW(model.stateIndex(makeState(0, 0, kNoVertex, 2, 1)), std::out_of_range);
  const State start = model.startState(1, 5, 2);
  EXPECT_EQ(start, makeState(1, 5, kNoVertex, kPointNone, 2));
  EXPECT_THROW(model.startState(1, 5, 3), std::out_of_range);
  EXPECT_THROW(model.startState(1, -1, 1), std::out_of_range);
}

TEST(GuidanceModel, ActionsInTheReferenceOrderWithPreconditions) {
  const GuidanceModel model = teeModel();
  const VertexId goal = 2;
  using A = Action;
  const A wait{ActionType::Wait, kNoVertex};
  auto place = [](VertexId v) { return A{ActionType::PlaceRobot, v}; };
  auto direct = [](VertexId v) { return A{ActionType::DirectHuman, v}; };
  // UNASSIGNED: only directHuman, adjacent nodes by id.
  EXPECT_EQ(model.actions(makeState(1, 0, kNoVertex, kPointUnassigned, 1), goal),
            (std::vector<A>{direct(0), direct(2), direct(3)}));
  // Nothing placed: wait, then placeRobot at every visible node by id, the current one included.
  EXPECT_EQ(model.actions(makeState(1, 0, kNoVertex, kPointNone, 2), goal),
            (std::vector<A>{wait, place(0), place(1), place(2), place(3)}));
  // No robots left: wait only.
  EXPECT_EQ(model.actions(makeState(1, 0, kNoVertex, kPointNone, 0), goal), (std::vector<A>{wait}));
  // A robot visible: only the current node (needs pointToDir = NONE).
  EXPECT_EQ(model.actions(makeState(1, 0, 3, kPointNone, 1), goal), (std::vector<A>{wait, place(1)}));
  // A robot here pointing: anywhere else, not here.
  EXPECT_EQ(model.actions(makeState(1, 0, kNoVertex, 2, 1), goal),
            (std::vector<A>{wait, place(0), place(2), place(3)}));
  EXPECT_EQ(model.actions(makeState(1, 0, 3, 2, 1), goal), (std::vector<A>{wait}));
  // The goal is terminal.
  EXPECT_TRUE(model.actions(makeState(2, 0, kNoVertex, kPointNone, 2), goal).empty());
  // Experiment 2: no placement at the current node.
  ModelParams exp2;
  exp2.allow_place_at_current = false;
  const GuidanceModel no_here = teeModel(exp2);
  EXPECT_EQ(no_here.actions(makeState(1, 0, kNoVertex, kPointNone, 2), goal),
            (std::vector<A>{wait, place(0), place(2), place(3)}));
  EXPECT_EQ(no_here.actions(makeState(1, 0, 3, kPointNone, 1), goal), (std::vector<A>{wait}));
}

TEST(GuidanceModel, DeterministicActions) {
  const GuidanceModel model = teeModel();
  const State s = makeState(1, 4, kNoVertex, kPointNone, 2);
  EXPECT_EQ(model.applyDeterministic(s, {ActionType::PlaceRobot, 1}), makeState(1, 4, kNoVertex, kPointUnassigned, 1));
  EXPECT_EQ(model.applyDeterministic(s, {ActionType::PlaceRobot, 3}), makeState(1, 4, 3, kPointNone, 1));
  const State u = makeState(1, 4, 3, kPointUnassigned, 1);
  EXPECT_EQ(model.applyDeterministic(u, {ActionType::DirectHuman, 2}), makeState(1, 4, 3, 2, 1));
  EXPECT_THROW(model.applyDeterministic(u, {ActionType::DirectHuman, 1}), std::invalid_argument);  // not adjacent
  EXPECT_THROW(model.applyDeterministic(s, {ActionType::DirectHuman, 2}), std::invalid_argument);  // no robot here
  EXPECT_THROW(model.applyDeterministic(makeState(1, 4, 3, kPointNone, 1), {ActionType::PlaceRobot, 0}),
               std::invalid_argument);  // a robot is visible already
  EXPECT_THROW(model.applyDeterministic(makeState(1, 4, kNoVertex, 2, 1), {ActionType::PlaceRobot, 1}),
               std::invalid_argument);  // a robot is here already
  EXPECT_THROW(model.applyDeterministic(makeState(1, 4, kNoVertex, kPointNone, 0), {ActionType::PlaceRobot, 3}),
               std::invalid_argument);  // no robots left
  EXPECT_THROW(model.applyDeterministic(s, {ActionType::Wait, kNoVertex}), std::invalid_argument);
}

TEST(GuidanceModel, AlgorithmOneEveryBranch) {
  const GuidanceModel model = teeModel();
  // Line 18 as the authors' code: the direction walked 1 -> 3 is +y = bin 4 (not bin 12).
  // Lines 3-5: no robot visible -> none afterwards; the arrow at the old node is left behind.
  EXPECT_EQ(model.moveTo(makeState(1, 0, kNoVertex, 2, 1), 3), makeState(3, 4, kNoVertex, kPointNone, 1));
  // Lines 7-9: reached the visible robot.
  EXPECT_EQ(model.moveTo(makeState(1, 0, 3, kPointNone, 1), 3), makeState(3, 4, kNoVertex, kPointUnassigned, 1));
  // Lines 13-15: still visible from the new node.
  EXPECT_EQ(model.moveTo(makeState(1, 0, 2, kPointNone, 1), 3), makeState(3, 4, 2, kPointNone, 1));
  EXPECT_EQ(model.moveTo(makeState(1, 4, 3, kPointNone, 0), 0), makeState(0, 8, 3, kPointNone, 0));
  // Lines 10-12: with a 5 m range, robot 2 (4 m from 1) is 5.66 m from 3: lost.
  ModelParams ranged;
  ranged.visibility_range = 5.0;
  const GuidanceModel near = teeModel(ranged);
  EXPECT_EQ(near.moveTo(makeState(1, 0, 2, kPointNone, 1), 3), makeState(3, 4, kNoVertex, kPointNone, 1));
  EXPECT_THROW(model.moveTo(makeState(1, 0, 2, kPointNone, 1), 1), std::invalid_argument);
}

TEST(GuidanceModel, CaseTwoGaussianWeights) {
  const GuidanceModel model = teeModel();
  // Heading +x at node 1, no robot: differences pi (to 0), 0 (to 2), pi/2 (to 3);
  // p = 0.9 w / sum w + 0.1 / 3 with w = exp(-d^2 / 0.2).
  auto m = model.humanMotion(makeState(1, 0, kNoVertex, kPointNone, 1), kNoVertex);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_NEAR(probabilityOf(m, 0), 0.0333333333333333, 1e-9);
  EXPECT_NEAR(probabilityOf(m, 2), 0.933329385605606, 1e-9);
  EXPECT_NEAR(probabilityOf(m, 3), 0.033337281061061, 1e-9);
  // Bin 1 (22.5 deg): differences 157.5, 22.5, 67.5 deg.
  m = model.humanMotion(makeState(1, 1, kNoVertex, kPointNone, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 0), 0.0333333333333334, 1e-9);
  EXPECT_NEAR(probabilityOf(m, 2), 0.931452340324976, 1e-9);
  EXPECT_NEAR(probabilityOf(m, 3), 0.0352143263416909, 1e-9);
  // An arrow towards 3 replaces curDir: expDir = pi/2.
  m = model.humanMotion(makeState(1, 0, kNoVertex, 3, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 0), 0.0333372810437449, 1e-9);
  EXPECT_NEAR(probabilityOf(m, 2), 0.0333372810437449, 1e-9);
  EXPECT_NEAR(probabilityOf(m, 3), 0.93332543791251, 1e-9);
  // A node with one edge goes there surely.
  m = model.humanMotion(makeState(0, 8, kNoVertex, kPointNone, 1), kNoVertex);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].probability, 1.0, 1e-12);
  // The parameters are used: sigma^2 = 1 spreads the mass.
  ModelParams wide;
  wide.gaussian_variance = 1.0;
  m = teeModel(wide).humanMotion(makeState(1, 0, kNoVertex, kPointNone, 1), kNoVertex);
  const double w0 = std::exp(-kPi * kPi / 2), w3 = std::exp(-kPi * kPi / 8), sum = 1 + w0 + w3;
  EXPECT_NEAR(probabilityOf(m, 3), 0.9 * w3 / sum + 0.1 / 3, 1e-9);
}

TEST(GuidanceModel, CaseOneVisibleRobotInsideTheCone) {
  const GuidanceModel model = teeModel();
  const double rest = 0.01 / 3;
  // Heading +y at 1, robot at 3 straight ahead: 99% towards it.
  auto m = model.humanMotion(makeState(1, 4, 3, kPointNone, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 3), 0.99 + rest, 1e-12);
  EXPECT_NEAR(probabilityOf(m, 0), rest, 1e-12);
  EXPECT_NEAR(probabilityOf(m, 2), rest, 1e-12);
  // Bin 2 (45 deg): the robot at 90 deg is 45 deg off, inside the pi/3 cone.
  m = model.humanMotion(makeState(1, 2, 3, kPointNone, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 3), 0.99 + rest, 1e-12);
  // Bin 1 (22.5 deg): 67.5 deg off, outside: Case 2 around curDir (as without the robot).
  m = model.humanMotion(makeState(1, 1, 3, kPointNone, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 2), 0.931452340324976, 1e-9);
  // The robot here points the same way: still 99%.
  m = model.humanMotion(makeState(1, 4, 3, 3, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 3), 0.99 + rest, 1e-12);
  // The robot here points elsewhere (to 2): the confusing case splits 99% evenly.
  m = model.humanMotion(makeState(1, 4, 3, 2, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 3), 0.495 + rest, 1e-12);
  EXPECT_NEAR(probabilityOf(m, 2), 0.495 + rest, 1e-12);
  EXPECT_NEAR(probabilityOf(m, 0), rest, 1e-12);
  // A robot behind (at 0, heading +x) is outside the cone: Case 2.
  m = model.humanMotion(makeState(1, 0, 0, kPointNone, 1), kNoVertex);
  EXPECT_NEAR(probabilityOf(m, 2), 0.933329385605606, 1e-9);
  // The robot not on an edge: v is the adjacent node of least angle difference. From 0 the
  // only edge goes to 1 (angle 0); a robot at 3 is at 45 deg, inside the cone of bin 1.
  m = model.humanMotion(makeState(0, 1, 3, kPointNone, 1), kNoVertex);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].probability, 1.0, 1e-12);
}

TEST(GuidanceModel, GoalAttractsLikeARobot) {
  ModelParams params;
  params.goal_attracts = true;
  const GuidanceModel model = teeModel(params);
  const double rest = 0.01 / 3;
  const VertexId goal = 3;
  // Heading +y with the goal straight ahead and visible: Case 1 towards the goal.
  auto m = model.humanMotion(makeState(1, 4, kNoVertex, kPointNone, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 3), 0.99 + rest, 1e-12);
  // Without goal_attracts: Case 2 (heading +y, differences pi/2, pi/2, 0).
  m = teeModel().humanMotion(makeState(1, 4, kNoVertex, kPointNone, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 3), 0.93332543791251, 1e-9);
  // The goal outside the cone does not attract.
  m = model.humanMotion(makeState(1, 0, kNoVertex, kPointNone, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 2), 0.933329385605606, 1e-9);
  // An arrow elsewhere: the confusing case, as with a robot.
  m = model.humanMotion(makeState(1, 4, kNoVertex, 2, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 3), 0.495 + rest, 1e-12);
  EXPECT_NEAR(probabilityOf(m, 2), 0.495 + rest, 1e-12);
  // A tracked robot inside the cone wins over the goal: bin 2 (45 deg) sees robot 2 (0 deg)
  // and goal 3 (90 deg) both 45 deg off.
  m = model.humanMotion(makeState(1, 2, 2, kPointNone, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 2), 0.99 + rest, 1e-12);
  // A robot outside the cone leaves the goal to attract.
  m = model.humanMotion(makeState(1, 4, 0, kPointNone, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 3), 0.99 + rest, 1e-12);
  // The goal out of range does not attract (3.9 m range: goal 3 is 4 m from node 1).
  params.visibility_range = 3.9;
  m = teeModel(params).humanMotion(makeState(1, 4, kNoVertex, kPointNone, 1), goal);
  EXPECT_NEAR(probabilityOf(m, 3), 0.93332543791251, 1e-9);
}

TEST(GuidanceModel, FlatTablesAgreeWithTheModelFunctions) {
  ModelParams attract;
  attract.goal_attracts = true;
  for (const ModelParams& params : {ModelParams{}, attract}) {
    const GuidanceModel model = teeModel(params);
    const VertexId goal = 3;
    const auto dist = model.waitDistributionFor(goal);
    const int m = model.maxRobots();
    for (int r = 0; r <= m; ++r) {
      for (size_t c = 0; c < model.levelSize(r); ++c) {
        const State s = model.state(model.levelOffset(r) + c);
        ASSERT_EQ(model.comboNode(c), s.cur_node);
        ASSERT_EQ(model.comboIndex(s.cur_node, s.cur_dir, s.vis_robot, s.point_to), c);
        const uint32_t wb = model.waitBegin()[c], we = model.waitBegin()[c + 1];
        const uint32_t db = model.detBegin()[c], de = model.detBegin()[c + 1];
        std::vector<Action> acts = model.actions(s, kNoVertex);
        if (s.point_to == kPointUnassigned) {
          ASSERT_TRUE(model.comboUnassigned(c));
          ASSERT_EQ(we, wb);
          ASSERT_EQ(de - db, acts.size());
          for (size_t i = 0; i < acts.size(); ++i) {
            EXPECT_EQ(model.state(model.levelOffset(r) + model.detNext()[db + i]), model.applyDeterministic(s, acts[i]));
          }
          continue;
        }
        // Wait entries: Alg. 1 successors with the human model's probabilities.
        const auto motion = model.humanMotion(s, goal);
        ASSERT_EQ(we - wb, motion.size());
        double expected_reward = 0.0;
        for (size_t i = 0; i < motion.size(); ++i) {
          EXPECT_EQ(model.state(model.levelOffset(r) + model.waitNext()[wb + i]), model.moveTo(s, motion[i].next));
          EXPECT_NEAR(dist->probability[wb + i], motion[i].probability, 1e-7);
          expected_reward -= motion[i].probability * euclidDist(model.graph(), s.cur_node, motion[i].next);
        }
        EXPECT_NEAR(dist->expected_reward[c], expected_reward, 1e-5);
        // placeRobot entries, in actions() order, into the level below.
        if (r > 0) {
          ASSERT_EQ(de - db + 1, acts.size());
          for (size_t i = 1; i < acts.size(); ++i) {
            EXPECT_EQ(model.state(model.levelOffset(r - 1) + model.detNext()[db + i - 1]),
                      model.applyDeterministic(s, acts[i]));
          }
        }
      }
    }
    EXPECT_GT(model.memoryBytes(), 0u);
  }
}

TEST(ModelParams, PresetsFieldsAndHash) {
  const ModelParams exp1 = ModelParams::preset("exp1");
  EXPECT_NEAR(exp1.visibility_cone, kPi / 3, 1e-15);
  EXPECT_EQ(exp1.robot_follow_probability, 0.99);
  EXPECT_EQ(exp1.gaussian_variance, 0.1);
  EXPECT_EQ(exp1.gaussian_share, 0.9);
  EXPECT_TRUE(std::isinf(exp1.visibility_range));
  EXPECT_TRUE(exp1.allow_place_at_current);
  EXPECT_FALSE(exp1.goal_attracts);
  const ModelParams exp2 = ModelParams::preset("exp2");
  EXPECT_EQ(exp2.visibility_range, 30.0);
  EXPECT_FALSE(exp2.allow_place_at_current);
  EXPECT_TRUE(exp2.goal_attracts);
  EXPECT_THROW(ModelParams::preset("exp3"), ParameterError);
  EXPECT_EQ(exp2.visibilityOptions().max_range, 30.0);

  // Changing any one field changes the hash.
  ModelParams base;
  const uint64_t h = base.hash();
  EXPECT_EQ(ModelParams{}.hash(), h);
  const size_t n = base.fields().size();
  EXPECT_EQ(n, 8u);
  for (size_t i = 0; i < n; ++i) {
    ModelParams changed;
    ParamField f = changed.fields()[i];
    if (f.kind == ParamField::Kind::Flag) f.set(*f.flag ? "false" : "true");
    else f.setNumber(f.number() == 0.5 ? 0.25 : (std::isinf(f.number()) ? 12.0 : f.number() * 0.5));
    EXPECT_NE(changed.hash(), h) << f.name;
  }
  // Flags parse through applyFlags.
  ModelParams parsed;
  auto rest = applyFlags(parsed.fields(), {"--visibility-range", "30", "--no-allow-place-at-current", "--x"});
  EXPECT_EQ(parsed.visibility_range, 30.0);
  EXPECT_FALSE(parsed.allow_place_at_current);
  EXPECT_EQ(rest, (std::vector<std::string>{"--x"}));
}

TEST(GuidanceModel, ComponentOrderPutsSuccessorsFirst) {
  ModelParams ranged;
  ranged.visibility_range = 5.0;
  for (const GuidanceModel& model : {teeModel(), teeModel(ranged)}) {
    for (int r : {0, model.maxRobots()}) {
      const ComponentOrder& order = model.componentOrder(r);
      ASSERT_EQ(order.combos.size(), model.levelSize(r));
      ASSERT_EQ(order.begin.size(), order.cyclic.size() + 1);
      std::vector<int> component(model.levelSize(r), -1);
      for (size_t k = 0; k + 1 < order.begin.size(); ++k) {
        for (uint32_t i = order.begin[k]; i < order.begin[k + 1]; ++i) {
          ASSERT_EQ(component[order.combos[i]], -1) << "combo listed twice";
          component[order.combos[i]] = static_cast<int>(k);
        }
      }
      for (size_t c = 0; c < model.levelSize(r); ++c) {
        ASSERT_GE(component[c], 0);
        const bool unassigned = model.comboUnassigned(c);
        const auto& begin = unassigned ? model.detBegin() : model.waitBegin();
        const auto& next = unassigned ? model.detNext() : model.waitNext();
        for (uint32_t i = begin[c]; i < begin[c + 1]; ++i) {
          ASSERT_LT(next[i], model.levelSize(r));
          // Successors are in the same component (then it is cyclic) or an earlier one.
          ASSERT_LE(component[next[i]], component[c]);
          if (component[next[i]] == component[c]) {
            ASSERT_TRUE(order.cyclic[static_cast<size_t>(component[c])]);
          }
        }
      }
    }
    // Only states reached by walking an edge recur: (node, direction of an incoming edge).
    EXPECT_GT(model.componentOrder(0).cyclicCombos(), 0u);
    EXPECT_LT(model.componentOrder(0).cyclicCombos(), model.numCombos() / 4);
  }
}
