#pragma once
// The tree search (UCT, util/uct.h, the same search as the fleet planner's) on the 2014 guidance
// model, as the authors' check of their online planner: from each state it is asked about it runs
// a fixed number of simulations of the hand-coded human model (the tree over the model's exact
// states, the heuristic policy as the rollout policy, returns the metres walked up to the value
// floor; no placeRobot while a placed robot still guides, as in the authors' restricted set)
// and takes the most simulated action. A decision depends only on the state and the seed
// (the search's generator is seeded from both), so the policy is reproducible and thread-safe.
#include <cstdint>
#include <vector>

#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/guidance/policy.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct GuidanceUctParams {
  int rollouts = 2000;          // simulations per decision
  double reward_bound = 500.0;  // m: a simulation ends once this much is walked (VI's value floor)
  double exploration = 0.3;     // UCB constant on returns scaled to [-1, 0]
  int max_nodes = 200000;       // per decision's tree
  uint64_t seed = 0;            // mixed with the state index into each decision's generator
  std::vector<ParamField> fields();
};

// One root action of a decision's search: how often it was simulated and its mean return
// (minus the metres walked, clamped to the bound).
struct UctRootAction {
  Action action;
  uint32_t visits = 0;
  double mean_return = 0.0;
};

class UctPolicy : public Policy {
 public:
  // Keeps a reference to the model. Throws std::out_of_range for a goal outside the graph and
  // std::invalid_argument for rollouts < 1 or reward_bound <= 0.
  UctPolicy(const GuidanceModel& model, VertexId goal, const GuidanceUctParams& params);
  // The most simulated root action of search(s) (ties: the better mean, then A_s order); the
  // only action without a search where A_s has one.
  Action act(const State& s) const override;
  // The root statistics of the decision's search in s (not the goal), in A_s order.
  std::vector<UctRootAction> search(const State& s) const;
  std::string name() const override { return "uct"; }
  VertexId goal() const override { return goal_; }
  const GuidanceUctParams& params() const { return params_; }

 private:
  const GuidanceModel& model_;
  VertexId goal_;
  GuidanceUctParams params_;
  HeuristicPolicy rollout_policy_;
};

}  // namespace mrg
