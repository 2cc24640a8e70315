#pragma once
// The tree search (UCT, util/uct.h, the same search as the fleet planner's) on the 2014 guidance
// model, as the authors' check of their online planner: from each state it is asked about it runs
// a fixed number of simulations of the hand-coded human model (the tree over the model's exact
// states, returns the metres walked up to the value floor; no placeRobot while a placed robot
// still guides, as in the authors' restricted set). With `backup` 2 the values are backed up as
// expectations over the person's moves with the model's probabilities (util/uct.h,
// UctBackup::kExpected) and the action of the best value is taken; 3 (the default) adds upper
// bounds, the distances with a robot to place at every step (unlimitedRobotDistances), which
// steer the search to where the best policy may be and prove where it is not
// (UctBackup::kBounded); with 0 (UCT's means) and 1 (MaxUCT) the most simulated action.
// With backup 2 and 3 the search's nodes are the model's states (`share_nodes`): a state the
// person reaches along many walks is one node, valued once for all of them, and the person's
// loops are cycles of that graph (searched as RTDP searches a state space).
//
// A simulation's leaf is valued (`leaf`) by 0: a rollout of the heuristic policy to the goal or
// the bound; 1: the same rollout until no robot is left, then the exact expected distance still
// to walk; 2 (the default): no rollout, the exact expected distance when at most one robot more
// is placed, now, at the best node the search may place it (or none). The exact distances come
// from noRobotDistances, computed once per goal: the person's walk under the robots already in
// view, a Markov chain over the model's states without robots left (there a policy has only
// wait and, at a robot just placed, the arrow: these are VI's values of level 0; every level
// with robots left is the search's). The tree is kept and re-rooted across the decisions of an episode
// (`keep_tree`): the next decision starts from the subtree of the state the episode reached.
// Each decision's generator is seeded from the seed and the state, and Policy::startEpisode
// empties the tree, so an episode depends only on its start, its seed and the policy's seed.
// A policy object keeps one tree: one thread at a time.
#include <memory>
#include <cstdint>
#include <vector>

#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/guidance/policy.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct GuidanceUctParams {
  int rollouts = 2000;          // simulations per decision
  double reward_bound = 500.0;  // m: UCB scale; leaf 0, 1: a simulation ends once this much is
                                // walked; leaf 2: the exact leaf values' cap (VI's value floor)
  double exploration = 3.0;     // UCB constant on returns scaled to [-1, 0]
  int max_nodes = 200000;       // per tree
  bool keep_tree = true;        // re-root the tree across an episode's decisions
  int backup = 3;               // UctBackup (util/uct.h): 0 means, 1 MaxUCT, 2 expectations with
                                // the model's probabilities (needs leaf 2), 3 the same guided by
                                // upper bounds (unlimitedRobotDistances; needs leaf 2)
  bool share_nodes = true;      // backup 2, 3: one node per state, shared by the paths that
                                // reach it (util/uct.h, UctTree::shareNodes); backup 0, 1 keep
                                // a node per path whatever it says (a mean is one path's)
  int leaf = 2;                 // leaf value: 0 heuristic rollout, 1 the same until no robot
                                // is left then exact, 2 exact: one robot now at the best node or none
  uint64_t seed = 0;            // mixed with the state index into each decision's generator
  std::vector<ParamField> fields();
};

// One root action of a decision's search: how often it was simulated and its mean return
// (minus the metres walked, clamped to the bound).
struct UctRootAction {
  Action action;
  uint32_t visits = 0;
  double mean_return = 0.0;  // backup 0 the mean return, 1-3 the backed-up value
  double upper_bound = 0.0;  // backup 3: the upper bound of the value (others: mean_return)
};

// A_s without placeRobot while a placed robot still guides the person (visible ahead, or
// pointing at the current node): the actions the search chooses among (the restriction of the
// authors' planner).
std::vector<Action> uctSearchActions(const GuidanceModel& model, const State& s, VertexId goal);

// The expected metres still to walk from every state of robotsLeft level 0 (index: the model's
// combo) when no robot is placed any more, each at most `floor` (swept until no value changes
// by more than epsilon); at a robot with no arrow yet (UNASSIGNED), the best arrow. Throws
// std::out_of_range for a goal outside the graph.
std::vector<double> noRobotDistances(const GuidanceModel& model, VertexId goal, double floor,
                                     double epsilon = 0.01);
// The same when a robot can be placed at every step, as if they never ran out (a placement leads
// to its combo in the same level): no policy with any number of robots makes the person walk less
// (the optimistic bounds of backup 3).
std::vector<double> unlimitedRobotDistances(const GuidanceModel& model, VertexId goal, double floor,
                                            double epsilon = 0.01);

class UctPolicy : public Policy {
 public:
  // Keeps a reference to the model (with leaf > 0, computes noRobotDistances once). Throws
  // std::out_of_range for a goal outside the graph and std::invalid_argument for rollouts < 1,
  // reward_bound <= 0 or a leaf other than 0, 1, 2.
  UctPolicy(const GuidanceModel& model, VertexId goal, const GuidanceUctParams& params);
  UctPolicy(const UctPolicy&) = delete;  // its search domain points at its own tables
  UctPolicy& operator=(const UctPolicy&) = delete;
  ~UctPolicy() override;
  // The most simulated root action after `rollouts` simulations from s (ties: the better mean,
  // then A_s order); the only action without a search where A_s has one. With keep_tree the
  // search continues the subtree of s kept from the previous decision, when s is an outcome of
  // it (otherwise, and without keep_tree, a fresh tree).
  Action act(const State& s) const override;
  void startEpisode() const override;
  // The root statistics of a search in s (not the goal) with a fresh tree, in A_s order; the
  // kept tree is left as it is.
  std::vector<UctRootAction> search(const State& s) const;
  // The simulations the kept tree holds for s: those of the node that the next act(s) starts
  // from (0 when it would start a fresh tree).
  uint32_t keptVisits(const State& s) const;
  // The simulations at the kept tree's root (the state of the last act; 0 before any).
  uint32_t rootVisits() const;
  // The search's nodes are states (share_nodes with backup 2 or 3).
  bool sharesNodes() const { return params_.share_nodes && params_.backup >= 2; }
  std::string name() const override { return "uct"; }
  VertexId goal() const override { return goal_; }
  const GuidanceUctParams& params() const { return params_; }

 private:
  struct Memory;
  const GuidanceModel& model_;
  VertexId goal_;
  GuidanceUctParams params_;
  HeuristicPolicy rollout_policy_;
  std::vector<double> no_robot_;  // noRobotDistances, with leaf > 0
  std::vector<double> unlimited_;  // unlimitedRobotDistances, with backup 3
  // The search domain (pointing at the tables above: the policy is neither copied nor moved), the
  // kept tree and the last decision.
  std::unique_ptr<Memory> memory_;
};

}  // namespace mrg
