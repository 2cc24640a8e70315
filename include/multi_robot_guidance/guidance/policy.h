#pragma once
// One interface for every way of choosing actions (value iteration, the heuristic), so the
// controller node, the evaluator and the tests treat them alike.
#include <optional>
#include <string>

#include "multi_robot_guidance/guidance/guidance_model.h"

namespace mrg {

class Policy {
 public:
  virtual ~Policy() = default;
  // The action for state s (s must be valid for the policy's model, and not at the goal).
  virtual Action act(const State& s) const = 0;
  virtual std::string name() const = 0;  // "vi", "heuristic" or "uct"
  // A new episode begins: a policy that keeps something between its decisions (the tree
  // search's tree, experiment/uct_policy.h) forgets it, so each episode depends only on its start
  // and seed. The others keep nothing (the default does nothing).
  virtual void startEpisode() const {}
  virtual VertexId goal() const = 0;
  // The expected distance still to walk from s under this policy, where the policy knows it
  // (value iteration: minus V(s)); nullopt where it does not (the heuristic) or for a state it
  // has no value for.
  virtual std::optional<double> expectedRemainingDistance(const State& s) const {
    (void)s;
    return std::nullopt;
  }
};

}  // namespace mrg
