// The generic tree search (util/uct.h) on toy problems whose values are known by hand: its
// expected and bounded backups reach them exactly, and refuse a domain that cannot enumerate
// outcomes (or, bounded, give bounds); with shared nodes a problem with a cycle is solved on a
// graph of its two states.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "multi_robot_guidance/util/uct.h"

using namespace mrg;

namespace {

// Two steps; in each, action 0 costs 1 for sure, action 1 costs nothing with probability 0.9 and
// 20 with 0.1 (expected 2). The optimum takes action 0 twice: value -2; Q(root, 1) = -2 + V(1) = -3.
struct TwoStepsDomain {
  struct State {
    int step = 0;
    bool lost = false;  // the last gamble lost (only to tell the outcomes apart)
  };
  using Action = int;
  static constexpr double kLoss = 20.0;
  static constexpr double kLossProbability = 0.1;

  std::vector<Action> actions(const State&) const { return {0, 1}; }
  bool concrete(const State&, const Action& edge, Action* out) const {
    *out = edge;
    return true;
  }
  bool sameEdge(const Action& a, const Action& b) const { return a == b; }
  void beginSimulation(State&, std::mt19937_64&) const {}
  bool stop(const State& s) const { return s.step == 2; }
  double apply(State& s, const Action& a, std::mt19937_64& rng) const {
    ++s.step;
    if (a == 0) {
      s.lost = false;
      return -1.0;
    }
    s.lost = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < kLossProbability;
    return s.lost ? -kLoss : 0.0;
  }
  uint64_t key(const State& s) const { return static_cast<uint64_t>(s.step * 2 + (s.lost ? 1 : 0)); }
  // A pessimistic leaf: worse than any policy from s.
  double rollout(const State& s, std::mt19937_64&) const { return -kLoss * (2 - s.step); }
};

struct TwoStepsWithOutcomes : TwoStepsDomain {
  void outcomes(const State& s, const Action& a, std::vector<UctDraw<State>>* out) const {
    const State safe{s.step + 1, false};
    if (a == 0) {
      out->push_back({1.0, -1.0, safe});
      return;
    }
    out->push_back({1.0 - kLossProbability, 0.0, safe});
    out->push_back({kLossProbability, -kLoss, State{s.step + 1, true}});
  }
  bool exact(const State& s) const { return s.step == 2; }
};

// With optimistic bounds (the bounded backup): no step costs less than nothing.
struct TwoStepsWithBounds : TwoStepsWithOutcomes {
  double optimistic(const State&) const { return 0.0; }
};

// A cycle: at A, `gamble` costs 1 and ends with probability 0.5, else leads to B, from where the
// only way on is back to A (cost 1); `sure` costs 4 and ends. V(A) = -1 + 0.5 (-1 + V(A)), so
// V(A) = -3 (the gamble, forever if need be), V(B) = -4, Q(A, sure) = -4. A tree has a node
// per path (A, B, A, B, ...) and never closes the gap of its deepest; with shared nodes the
// search sees the two states only.
struct CycleDomain {
  enum Place { kA, kB, kDone };
  struct State {
    Place place = kA;
  };
  using Action = int;  // at A: 0 gamble, 1 sure; at B: 0 back
  std::vector<Action> actions(const State& s) const {
    return s.place == kA ? std::vector<Action>{0, 1} : std::vector<Action>{0};
  }
  bool concrete(const State&, const Action& edge, Action* out) const {
    *out = edge;
    return true;
  }
  bool sameEdge(const Action& a, const Action& b) const { return a == b; }
  void beginSimulation(State&, std::mt19937_64&) const {}
  bool stop(const State& s) const { return s.place == kDone; }
  double apply(State& s, const Action& a, std::mt19937_64& rng) const {
    if (s.place == kB) {
      s.place = kA;
      return -1.0;
    }
    if (a == 1) {
      s.place = kDone;
      return -4.0;
    }
    s.place = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.5 ? kDone : kB;
    return -1.0;
  }
  void outcomes(const State& s, const Action& a, std::vector<UctDraw<State>>* out) const {
    if (s.place == kB) {
      out->push_back({1.0, -1.0, State{kA}});
    } else if (a == 1) {
      out->push_back({1.0, -4.0, State{kDone}});
    } else {
      out->push_back({0.5, -1.0, State{kDone}});
      out->push_back({0.5, -1.0, State{kB}});
    }
  }
  bool exact(const State& s) const { return s.place == kDone; }
  uint64_t key(const State& s) const { return static_cast<uint64_t>(s.place); }
  double rollout(const State& s, std::mt19937_64&) const { return s.place == kDone ? 0.0 : -10.0; }  // pessimistic
  double optimistic(const State&) const { return 0.0; }
};

// One choice, both actions end: 0 costs 5, 1 costs 1. The leaf (-1) and the bound (-1) are both
// exact at the start, so the bounds prove the start's value before any edge says which action
// has it.
struct TightLeafDomain {
  struct State {
    bool done = false;
  };
  using Action = int;
  std::vector<Action> actions(const State&) const { return {0, 1}; }
  bool concrete(const State&, const Action& edge, Action* out) const {
    *out = edge;
    return true;
  }
  bool sameEdge(const Action& a, const Action& b) const { return a == b; }
  void beginSimulation(State&, std::mt19937_64&) const {}
  bool stop(const State& s) const { return s.done; }
  double apply(State& s, const Action& a, std::mt19937_64&) const {
    s.done = true;
    return a == 0 ? -5.0 : -1.0;
  }
  void outcomes(const State&, const Action& a, std::vector<UctDraw<State>>* out) const {
    out->push_back({1.0, a == 0 ? -5.0 : -1.0, State{true}});
  }
  bool exact(const State& s) const { return s.done; }
  uint64_t key(const State& s) const { return s.done ? 1 : 0; }
  double rollout(const State& s, std::mt19937_64&) const { return s.done ? 0.0 : -1.0; }
  double optimistic(const State&) const { return -1.0; }
};

// Returns bounded by the loss of two gambles, UCB exploration 1.
UctSearchParams toyParams(UctBackup backup) {
  UctSearchParams params;
  params.reward_bound = 50.0;
  params.exploration = 1.0;
  params.backup = backup;
  return params;
}

// Simulates from the toy's start (seed 1) until the root is solved or 100 simulations, calling
// check(simulations) after each; returns the simulations run.
template <typename Domain, typename Check>
int simulateUntilSolved(const Domain& domain, const UctSearchParams& params, UctTree<Domain>& tree, Check check) {
  tree.rng.seed(1);
  const typename Domain::State root;
  tree.refreshRoot(domain, root);
  int simulations = 0;
  while (!tree.rootSolved() && simulations < 100) {
    tree.simulate(domain, root, params);
    check(++simulations);
  }
  return simulations;
}

}  // namespace

TEST(UctTree, ExpectedBackupFindsTheExactValuesAndSolvesTheTree) {
  const TwoStepsWithOutcomes domain;
  UctTree<TwoStepsWithOutcomes> tree;
  const TwoStepsWithOutcomes::State root;
  const int simulations = simulateUntilSolved(domain, toyParams(UctBackup::kExpected), tree, [](int) {});
  ASSERT_TRUE(tree.rootSolved()) << "after " << simulations << " simulations";
  // Root, both edges, their three distinct children (safe, lost), each child's two edges.
  EXPECT_LE(simulations, 12);
  ASSERT_EQ(tree.rootEdges().size(), 2u);
  EXPECT_NEAR(tree.rootEdges()[0].value, -2.0, 1e-12);
  EXPECT_NEAR(tree.rootEdges()[1].value, -3.0, 1e-12);
  TwoStepsWithOutcomes::Action best = -1;
  ASSERT_TRUE(bestValueRootAction(domain, tree, root, &best));
  EXPECT_EQ(best, 0);
}

TEST(UctTree, MeanBackupPrefersTheSaferAction) {
  // The same problem with sampled returns (UCT): the most simulated root action is the optimum.
  // (Exploration must outweigh the pessimistic leaf: at 0.1 the first return of action 0, -21,
  // keeps it from being tried again.)
  const TwoStepsDomain domain;
  UctTree<TwoStepsDomain> tree;
  tree.rng.seed(2);
  const UctSearchParams params = toyParams(UctBackup::kMean);
  const TwoStepsDomain::State root;
  tree.refreshRoot(domain, root);
  for (int i = 0; i < 4000; ++i) tree.simulate(domain, root, params);
  TwoStepsDomain::Action best = -1;
  ASSERT_TRUE(mostVisitedRootAction(domain, {&tree}, root, &best));
  EXPECT_EQ(best, 0);
  const auto& edges = tree.rootEdges();
  EXPECT_NEAR(edges[0].total / edges[0].visits, -2.0, 0.5);
}

// One simulation of `backup` on a fresh tree of `domain` (which lacks what that backup needs).
template <typename Domain>
void simulateOnce(const Domain& domain, UctBackup backup) {
  UctTree<Domain> tree;
  UctSearchParams params;
  params.backup = backup;
  const typename Domain::State root;
  tree.refreshRoot(domain, root);
  tree.simulate(domain, root, params);
}

TEST(UctTree, ExpectedAndBoundedBackupsRefuseADomainWithoutWhatTheyNeed) {
  EXPECT_THROW(simulateOnce(TwoStepsDomain{}, UctBackup::kExpected), std::invalid_argument);  // no outcomes
  EXPECT_THROW(simulateOnce(TwoStepsDomain{}, UctBackup::kBounded), std::invalid_argument);
  EXPECT_THROW(simulateOnce(TwoStepsWithOutcomes{}, UctBackup::kBounded), std::invalid_argument);  // no bounds
  EXPECT_NO_THROW(simulateOnce(TwoStepsWithBounds{}, UctBackup::kBounded));
}

TEST(UctTree, BoundedBackupProvesTheOptimumAndStopsLookingAtTheWorseAction) {
  const TwoStepsWithBounds domain;
  UctTree<TwoStepsWithBounds> tree;
  const UctSearchParams params = toyParams(UctBackup::kBounded);
  const TwoStepsWithBounds::State root;
  const int simulations = simulateUntilSolved(domain, params, tree, [&](int done) {
    for (const auto& edge : tree.rootEdges()) {
      if (edge.visits == 0) continue;
      EXPECT_GE(edge.upper, edge.value) << "after " << done;
      // Never below the true Q (-2, -3): the bounds are admissible all along.
      EXPECT_GE(edge.upper, edge.action == 0 ? -2.0 : -3.0) << "after " << done;
    }
  });
  ASSERT_TRUE(tree.rootSolved()) << "after " << simulations << " simulations";
  EXPECT_LE(simulations, 12);
  ASSERT_EQ(tree.rootEdges().size(), 2u);
  EXPECT_NEAR(tree.rootEdges()[0].value, -2.0, 1e-12);
  EXPECT_NEAR(tree.rootEdges()[0].upper, -2.0, 1e-9);
  // The gamble is proved no better than -2 (its bound), whether or not its value reached -3.
  EXPECT_LE(tree.rootEdges()[1].upper, -2.0 + 1e-9);
  TwoStepsWithBounds::Action best = -1;
  ASSERT_TRUE(bestValueRootAction(domain, tree, root, &best, -params.reward_bound));
  EXPECT_EQ(best, 0);
}

TEST(UctTree, SharedNodesSolveACycleOnTheGraphOfItsStates) {
  const CycleDomain domain;
  const UctSearchParams params = toyParams(UctBackup::kBounded);
  UctTree<CycleDomain> shared;
  shared.shareNodes(true);
  const int simulations = simulateUntilSolved(domain, params, shared, [&](int done) {
    for (const auto& edge : shared.rootEdges()) {
      if (edge.visits == 0) continue;
      // Values of policies and admissible bounds all along, around the true Q (-3, -4).
      const double q = edge.action == 0 ? -3.0 : -4.0;
      EXPECT_LE(edge.value, q + 1e-9) << "after " << done;
      EXPECT_GE(edge.upper, q - 1e-9) << "after " << done;
    }
  });
  ASSERT_TRUE(shared.rootSolved()) << "after " << simulations << " simulations";
  EXPECT_EQ(shared.size(), 2u);  // A and B, however often the walk came round
  ASSERT_EQ(shared.rootEdges().size(), 2u);
  EXPECT_NEAR(shared.rootEdges()[0].value, -3.0, 1e-6);
  EXPECT_NEAR(shared.rootEdges()[1].value, -4.0, 1e-12);
  CycleDomain::Action best = -1;
  ASSERT_TRUE(bestValueRootAction(domain, shared, CycleDomain::State{}, &best, -params.reward_bound));
  EXPECT_EQ(best, 0);

  // The same search in a tree: a node per lap, the gamble's gap never closed in 100 simulations.
  UctTree<CycleDomain> tree;
  simulateUntilSolved(domain, params, tree, [](int) {});
  EXPECT_FALSE(tree.rootSolved());
  EXPECT_GT(tree.size(), 10u);
}

TEST(UctTree, SharedNodesAreSetOnAnEmptyTreeAndOnlyForValueBackups) {
  const CycleDomain domain;
  UctTree<CycleDomain> tree;
  tree.shareNodes(true);
  UctSearchParams params;
  params.backup = UctBackup::kMean;  // a mean is the returns of the paths through a node
  const CycleDomain::State root;
  tree.refreshRoot(domain, root);
  EXPECT_THROW(tree.simulate(domain, root, params), std::invalid_argument);
  EXPECT_THROW(tree.shareNodes(false), std::logic_error);  // the tree has its root
  tree.clear();
  EXPECT_NO_THROW(tree.shareNodes(false));
}

TEST(UctTree, ANodeProvedByItsLeafIsSolvedOnlyOnceAnEdgeHasItsValue) {
  // With shared nodes the root is valued as any node (leaf -1, bound -1): after the first
  // simulation tries action 0 (-5) the root's value and bound meet, but the value is the leaf's,
  // not an edge's; solved then, the search would leave only action 0 to take.
  const TightLeafDomain domain;
  const UctSearchParams params = toyParams(UctBackup::kBounded);
  UctTree<TightLeafDomain> tree;
  tree.shareNodes(true);
  const int simulations = simulateUntilSolved(domain, params, tree, [](int) {});
  ASSERT_TRUE(tree.rootSolved());
  EXPECT_EQ(simulations, 2);
  TightLeafDomain::Action best = -1;
  ASSERT_TRUE(bestValueRootAction(domain, tree, TightLeafDomain::State{}, &best, -params.reward_bound));
  EXPECT_EQ(best, 1);
}
