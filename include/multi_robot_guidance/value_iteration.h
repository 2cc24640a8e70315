#pragma once
// Value iteration as in the paper: gamma 1, stop when max |V_new - V_old| <= epsilon, values
// kept within [value_floor, 0], goal states terminal with V = 0, ties go to the first action
// of A_s (wait). One solve per goal with maxRobots serves every k <= maxRobots.
#include <cstdint>
#include <memory>
#include <vector>

#include "multi_robot_guidance/guidance_model.h"
#include "multi_robot_guidance/policy.h"

namespace mrg {

struct ValueIterationParams {
  double gamma = 1.0;
  double epsilon = 0.05;       // m
  double value_floor = -500.0; // m (the paper's delta)
  int max_sweeps = 100000;
  std::vector<ParamField> fields();
};

struct ValueIterationStats {
  int sweeps = 0;
  double final_residual = 0.0;  // max |V_new - V_old| of the last sweep
  double seconds = 0.0;
};

// Values (float32) and the greedy action as an index into model.actions(s, goal).
struct ValueIterationSolution {
  VertexId goal = kNoVertex;
  int max_robots = 0;
  std::vector<float> values;
  std::vector<uint16_t> action_index;
  ValueIterationStats stats;
};

ValueIterationSolution solveValueIteration(const GuidanceModel& model, VertexId goal,
                                           const ValueIterationParams& params = {});

// The greedy policy of a solution; keeps a reference to the model.
class ValueIterationPolicy : public Policy {
 public:
  ValueIterationPolicy(const GuidanceModel& model, std::shared_ptr<const ValueIterationSolution> solution);
  Action act(const State& s) const override;
  std::string name() const override { return "vi"; }
  VertexId goal() const override { return solution_->goal; }
  // Minus V(s): the expected distance still to walk under the policy.
  double expectedDistance(const State& s) const;
  const ValueIterationSolution& solution() const { return *solution_; }

 private:
  const GuidanceModel& model_;
  std::shared_ptr<const ValueIterationSolution> solution_;
};

}  // namespace mrg
