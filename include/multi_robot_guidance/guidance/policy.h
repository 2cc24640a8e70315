#pragma once
// One interface for every way of choosing actions (value iteration, the heuristic), so the
// controller node, the evaluator and the tests treat them alike.
#include <string>

#include "multi_robot_guidance/guidance/guidance_model.h"

namespace mrg {

class Policy {
 public:
  virtual ~Policy() = default;
  // The action for state s (s must be valid for the policy's model, and not at the goal).
  virtual Action act(const State& s) const = 0;
  virtual std::string name() const = 0;  // "vi" or "heuristic"
  virtual VertexId goal() const = 0;
};

}  // namespace mrg
