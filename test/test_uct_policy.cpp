// The tree search (UCT) on the 2014 guidance model: reproducible decisions and episodes, the tree
// kept across decisions, and a mean distance within 5 % of value iteration's on a small map (the
// issue's check of the tree search).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/experiment/uct_policy.h"
#include "multi_robot_guidance/guidance/value_iteration.h"
#include "guidance_test_graphs.h"

using namespace mrg;
using mrg_test::freeGrid;
using mrg_test::gridGraph;

namespace {

// On this map's short distances (a few metres against the 500 m bound) a small exploration
// constant does best (docs/fleet.md, "Tree search on the 2014 model").
constexpr int kRollouts = 2000;
constexpr double kExploration = 0.03;

GuidanceUctParams fixedRollouts(int rollouts, uint64_t seed) {
  GuidanceUctParams p;
  p.rollouts = rollouts;
  p.exploration = kExploration;
  p.seed = seed;
  return p;
}

// Which backup a test runs, and whether its nodes are shared.
struct SearchSetting {
  int backup;
  bool share_nodes;
};

// fixedRollouts with `setting`'s backup and node sharing.
GuidanceUctParams settingParams(const SearchSetting& setting, int rollouts, uint64_t seed) {
  GuidanceUctParams p = fixedRollouts(rollouts, seed);
  p.backup = setting.backup;
  p.share_nodes = setting.share_nodes;
  return p;
}

std::string describe(const SearchSetting& setting) {
  return "backup " + std::to_string(setting.backup) + (setting.share_nodes ? ", shared nodes" : "");
}

// Value iteration's policy for `goal` (the optimum the tree search is checked against).
ValueIterationPolicy solvedVi(const GuidanceModel& model, VertexId goal) {
  return ValueIterationPolicy(model, std::make_shared<ValueIterationSolution>(solveValueIteration(model, goal)));
}

}  // namespace

TEST(UctPolicy, DecisionsDependOnlyOnTheStateAndTheSeed) {
  // For the backups (the expected ones with fewer simulations: they draw only the outcomes they
  // descend, and with many their values no longer depend on which; the expected backup on shared
  // nodes is left out, as its values on this small graph are settled within as few simulations as
  // still leave it a choice to draw).
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  for (const auto& [setting, rollouts] : {std::pair<SearchSetting, int>{{0, false}, 300}, {{2, false}, 30},
                                          {{3, false}, 30}, {{3, true}, 30}}) {
    GuidanceUctParams params = settingParams(setting, rollouts, 5);
    const UctPolicy a(model, 8, params);
    const UctPolicy b(model, 8, params);
    params.seed = 6;
    const UctPolicy other_seed(model, 8, params);
    int differs = 0;
    const auto firstDecision = [](const UctPolicy& policy, const State& s) {
      policy.startEpisode();  // a decision that begins an episode: no tree kept from before
      return policy.act(s);
    };
    for (size_t i = 0; i < model.numStates(); i += 29) {
      const State s = model.state(i);
      if (s.cur_node == 8) continue;
      const Action first = firstDecision(a, s);
      EXPECT_EQ(first, firstDecision(a, s)) << toString(s);
      EXPECT_EQ(first, firstDecision(b, s)) << toString(s);
      differs += first != firstDecision(other_seed, s) ? 1 : 0;
      const auto actions = model.actions(s, 8);
      EXPECT_NE(std::find(actions.begin(), actions.end(), first), actions.end()) << toString(s);
    }
    EXPECT_GT(differs, 0) << describe(setting) << ": the seed is used";
  }
  EXPECT_THROW(UctPolicy(model, 8, fixedRollouts(0, 5)), std::invalid_argument);
  GuidanceUctParams bad_leaf = fixedRollouts(10, 5);
  bad_leaf.leaf = 3;
  EXPECT_THROW(UctPolicy(model, 8, bad_leaf), std::invalid_argument);
  GuidanceUctParams sampled_leaf = fixedRollouts(10, 5);
  sampled_leaf.leaf = 1;  // rollouts: not the exact leaf values the expected backup needs
  EXPECT_THROW(UctPolicy(model, 8, sampled_leaf), std::invalid_argument);
  sampled_leaf.backup = 3;
  EXPECT_THROW(UctPolicy(model, 8, sampled_leaf), std::invalid_argument);
  sampled_leaf.backup = 0;
  EXPECT_NO_THROW(UctPolicy(model, 8, sampled_leaf));
  GuidanceUctParams bad_backup = fixedRollouts(10, 5);
  bad_backup.backup = 4;
  EXPECT_THROW(UctPolicy(model, 8, bad_backup), std::invalid_argument);
}

TEST(UctPolicy, NoPlacementWhileAPlacedRobotGuides) {
  // The restricted action set: with a robot visible ahead or pointing at the current node, the
  // search only waits (unrestricted, it placed more robots in such states).
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  const UctPolicy uct(model, 8, fixedRollouts(200, 1));
  int guided = 0;
  for (size_t i = 0; i < model.numStates(); i += 3) {
    const State s = model.state(i);
    if (s.cur_node == 8 || s.robots_left == 0 || s.point_to == kPointUnassigned) continue;
    if (s.vis_robot == kNoVertex && s.point_to == kPointNone) continue;
    ASSERT_EQ(uct.act(s).type, ActionType::Wait) << toString(s);
    ++guided;
  }
  EXPECT_GT(guided, 100);
}

TEST(UctPolicy, ExactEvaluationOfAPolicyMatchesValueIteration) {
  // The evaluator the next test relies on: for the VI policy it gives minus V.
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  const ValueIterationPolicy vi = solvedVi(model, 8);
  for (int robots : {0, 1, 2}) {
    const State s = model.startState(0, 8, robots);
    EXPECT_NEAR(expectedDistanceUnderPolicy(model, vi, s), vi.expectedDistance(s), 0.2) << robots << " robots";
  }
}

TEST(UctPolicy, NoRobotDistancesAreTheValuesWithoutRobots) {
  // With no robot left a policy has nothing to choose but the arrow at a robot just placed: the
  // exact no-robot distances the search's leaves use are VI's values of that level.
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 1);
  const VertexId goal = 8;
  const ValueIterationPolicy vi = solvedVi(model, goal);
  const std::vector<double> no_robot = noRobotDistances(model, goal, 500.0);
  ASSERT_EQ(no_robot.size(), model.numCombos());
  int far = 0;
  for (size_t c = 0; c < model.numCombos(); ++c) {
    const State s = model.state(c);  // level 0: the state index is the combo
    ASSERT_EQ(s.robots_left, 0);
    if (s.cur_node == goal) {
      EXPECT_EQ(no_robot[c], 0.0);
      continue;
    }
    EXPECT_NEAR(no_robot[c], *vi.expectedRemainingDistance(s), 0.1) << toString(s);
    far += no_robot[c] > 10.0 ? 1 : 0;
  }
  EXPECT_GT(far, 100);
  EXPECT_THROW(noRobotDistances(model, 99, 500.0), std::out_of_range);
}

TEST(UctPolicy, ExpectedDistanceNearValueIteration) {
  // Every start node and direction with 1 and 2 robots: the exact expected distance under the
  // tree search (fixed rollouts and seed; a fresh tree per decision, as expectedDistanceUnderPolicy
  // asks it) against VI's, summed over the starts. Measured with the expected and the bounded
  // backup (the default): 0.00 % above VI with one robot, 0.37 % with two; with mean backups
  // 1.6 % and 3.1 % (5.8 % with rollouts to the goal or the bound, leaf 0).
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  const VertexId goal = 8;
  const ValueIterationPolicy vi = solvedVi(model, goal);
  const HeuristicPolicy heuristic(model, goal);
  for (const auto& [setting, limit] : {std::pair<SearchSetting, double>{{2, true}, 0.02}, {{3, true}, 0.02},
                                       {{3, false}, 0.02}, {{0, false}, 0.05}}) {
    const UctPolicy uct(model, goal, settingParams(setting, kRollouts, 3));
    EXPECT_EQ(uct.sharesNodes(), setting.share_nodes);
    for (int robots : {1, 2}) {
      double vi_sum = 0.0, uct_sum = 0.0, heuristic_sum = 0.0;
      for (VertexId start = 0; start < goal; ++start) {
        for (DirectionBin dir = 0; dir < kNumDirections; dir += 4) {
          const State s = model.startState(start, dir, robots);
          vi_sum += vi.expectedDistance(s);
          uct_sum += expectedDistanceUnderPolicy(model, uct, s);
          heuristic_sum += expectedDistanceUnderPolicy(model, heuristic, s);
        }
      }
      const double gap = uct_sum / vi_sum - 1.0;
      std::printf("%s, %d robots: UCT %.3f m, VI %.3f m, heuristic %.3f m in all; UCT - VI %.2f %%\n",
                  describe(setting).c_str(), robots, uct_sum, vi_sum, heuristic_sum, 100.0 * gap);
      EXPECT_LT(gap, limit) << describe(setting) << ", " << robots << " robots";
      EXPECT_GT(gap, -0.01) << describe(setting) << ", " << robots << " robots: better than optimal";
    }
  }
}

TEST(UctPolicy, UnlimitedRobotDistancesBoundEveryLevelOfValueIteration) {
  // The bounded backup's optimistic bounds: with robots to place at every step the person walks
  // no more than VI's optimum with any number of robots, no more than with none, and no less than
  // the shortest path.
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  const VertexId goal = 8;
  const ValueIterationPolicy vi = solvedVi(model, goal);
  const std::vector<double> unlimited = unlimitedRobotDistances(model, goal, 500.0);
  const std::vector<double> no_robot = noRobotDistances(model, goal, 500.0);
  const std::vector<double> to_goal = shortestPathDistances(model.graph(), goal);
  ASSERT_EQ(unlimited.size(), model.numCombos());
  int tighter_than_no_robot = 0;
  for (size_t i = 0; i < model.numStates(); ++i) {
    const State s = model.state(i);
    const size_t combo = i - model.levelOffset(s.robots_left);
    EXPECT_LE(unlimited[combo], *vi.expectedRemainingDistance(s) + 0.1) << toString(s);
    EXPECT_GE(unlimited[combo], to_goal[static_cast<size_t>(s.cur_node)] - 1e-9) << toString(s);
    if (s.robots_left == 0) {
      EXPECT_LE(unlimited[combo], no_robot[combo] + 1e-9) << toString(s);
      tighter_than_no_robot += unlimited[combo] < no_robot[combo] - 1.0 ? 1 : 0;
    }
  }
  EXPECT_GT(tighter_than_no_robot, 100);
  EXPECT_THROW(unlimitedRobotDistances(model, 99, 500.0), std::out_of_range);
}

TEST(UctPolicy, ExpectedBackupValuesAreAchievableAndReachValueIteration) {
  // The expected backup's root values are those of policies the tree spells out: never better
  // than VI's Q of the same action (beyond VI's epsilon), and with one robot on this small map,
  // once the search has solved the tree, VI's values. The bounded backup's upper bounds are
  // never worse than VI's Q.
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 1);
  const VertexId goal = 8;
  const ValueIterationPolicy vi = solvedVi(model, goal);
  const auto remaining = [&](const State& s) { return *vi.expectedRemainingDistance(s); };
  const auto q = [&](const State& s, const Action& a) {
    if (a.type != ActionType::Wait) return remaining(model.applyDeterministic(s, a));
    double value = 0.0;
    for (const MotionOutcome& m : model.humanMotion(s, goal)) {
      value += m.probability * (euclidDist(model.graph(), s.cur_node, m.next) + remaining(model.moveTo(s, m.next)));
    }
    return value;
  };
  for (int backup : {2, 3}) {
    GuidanceUctParams params = fixedRollouts(20000, 9);
    params.backup = backup;
    const UctPolicy uct(model, goal, params);
    int compared = 0;
    for (VertexId start = 0; start < goal; ++start) {
      const State s = model.startState(start, 2, 1);
      double best = kInfinity;
      for (const UctRootAction& root : uct.search(s)) {
        if (root.visits == 0) continue;
        const double q_vi = q(s, root.action);
        EXPECT_GE(-root.mean_return, q_vi - 0.1) << "backup " << backup << " " << toString(s) << " " << toString(root.action);
        if (backup == 3) {
          EXPECT_LE(-root.upper_bound, q_vi + 0.1) << toString(s) << " " << toString(root.action);
          EXPECT_GE(root.upper_bound, root.mean_return) << toString(s) << " " << toString(root.action);
        }
        best = std::min(best, -root.mean_return);
        ++compared;
      }
      EXPECT_NEAR(best, remaining(s), 0.1) << "backup " << backup << " " << toString(s);
    }
    EXPECT_GT(compared, 8 * 4) << "backup " << backup;
  }
}

TEST(UctPolicy, TheNextDecisionContinuesTheSubtreeOfTheStateReached) {
  // With keep_tree the decision in the state the episode reached starts from that state's node
  // of the last decision's tree: its simulations plus this decision's. Without, a fresh tree.
  // (The mean backup runs every simulation asked for; the expected and bounded backups stop
  // once the root is solved, which this small graph allows.)
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  const VertexId goal = 8;
  const int rollouts = 500;
  GuidanceUctParams kept_params = fixedRollouts(rollouts, 2);
  kept_params.backup = 0;
  const UctPolicy kept(model, goal, kept_params);
  GuidanceUctParams fresh_params = kept_params;
  fresh_params.keep_tree = false;
  const UctPolicy fresh(model, goal, fresh_params);
  std::mt19937_64 rng(7);
  State s = model.startState(0, 0, 2);
  kept.startEpisode();
  int continued = 0;
  for (int decision = 0; decision < 12 && s.cur_node != goal; ++decision) {
    const uint32_t held = kept.keptVisits(s);
    const size_t choices = uctSearchActions(model, s, goal).size();
    const Action a = kept.act(s);
    EXPECT_EQ(kept.rootVisits(), held + (choices > 1 ? rollouts : 0)) << toString(s);
    if (choices > 1) {
      fresh.act(s);
      EXPECT_EQ(fresh.rootVisits(), static_cast<uint32_t>(rollouts)) << toString(s);
    }
    continued += held > 0 ? 1 : 0;
    if (a.type == ActionType::Wait) {
      double walked = 0.0;
      walkOneStep(model, s, goal, rng, &walked);
    } else {
      s = model.applyDeterministic(s, a);
    }
  }
  EXPECT_GE(continued, 3);
  kept.startEpisode();
  EXPECT_EQ(kept.keptVisits(s), 0u);
}

TEST(UctPolicy, AnEpisodeDependsOnlyOnItsStartAndSeeds) {
  // The kept tree must not carry over between episodes: an episode run on a policy that has
  // just decided in the state before is the same as on a new policy object (few simulations per
  // decision, so that a carried-over subtree would change decisions), for several starts.
  const GuidanceModel model(gridGraph(), freeGrid(), ModelParams{}, 2);
  const VertexId goal = 8;
  const int rollouts = 20;
  int differs_without_reset = 0;
  for (VertexId node = 0; node < goal; ++node) {
    const UctPolicy used(model, goal, fixedRollouts(rollouts, 4));
    const State before = model.startState(node, 4, 2);
    const Action first = used.act(before);
    State start = before;
    std::mt19937_64 walk(3);
    double walked = 0.0;
    if (first.type == ActionType::Wait) {
      walkOneStep(model, start, goal, walk, &walked);
    } else {
      start = model.applyDeterministic(before, first);
    }
    if (start.cur_node == goal) continue;
    const uint32_t held = used.keptVisits(start);
    std::vector<EpisodeEvent> trace_used, trace_new;
    std::mt19937_64 rng_used(11), rng_new(11);
    const EpisodeOutcome a = simulateEpisode(model, used, start, rng_used, {}, &trace_used);
    const UctPolicy fresh(model, goal, fixedRollouts(rollouts, 4));
    const EpisodeOutcome b = simulateEpisode(model, fresh, start, rng_new, {}, &trace_new);
    EXPECT_EQ(a.distance, b.distance) << "start node " << node;
    EXPECT_EQ(used.rootVisits(), fresh.rootVisits()) << "start node " << node;
    ASSERT_EQ(trace_used.size(), trace_new.size()) << "start node " << node;
    for (size_t i = 0; i < trace_used.size(); ++i) EXPECT_EQ(trace_used[i].action, trace_new[i].action) << i;
    // Without the reset the first decision would have started from `held` simulations more.
    differs_without_reset += held > 0 ? 1 : 0;
  }
  EXPECT_GT(differs_without_reset, 3);
}
