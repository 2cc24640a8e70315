#pragma once
// Value iteration as in the paper: gamma 1, stop when max |V_new - V_old| <= epsilon, values
// kept within [value_floor, 0], goal states terminal with V = 0, ties go to the first action
// of A_s (wait). One solve per goal with maxRobots serves every k <= maxRobots.
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/policy.h"

namespace mrg {

struct ValueIterationParams {
  double gamma = 1.0;
  double epsilon = 0.05;       // m
  double value_floor = -500.0; // m (the paper's delta)
  int max_sweeps = 100000;       // per robotsLeft level (per solve when by_level is false)
  // Speed options; each gives the same fixed point (within epsilon, see docs/guidance_model.md).
  bool in_place = true;   // Gauss-Seidel: a backup reads the values updated earlier in the sweep
  bool by_level = true;   // solve robotsLeft = 0, 1, ..., m in turn, each to convergence
  // With in_place and by_level: inside a level, solve the model's strongly connected
  // components in dependency order, a cyclic one to convergence, the others (most states) with
  // one exact backup each.
  bool by_component = true;
  std::vector<ParamField> fields();
};

struct ValueIterationStats {
  // Sweeps of all levels together; by_level: the sum over levels; by_component: per level the
  // sweeps of its slowest component.
  int sweeps = 0;
  double final_residual = 0.0;  // max |V_new - V_old| of the last sweep (of each level, component)
  double seconds = 0.0;
  std::vector<int> level_sweeps;  // by_level: the sweeps of robotsLeft = 0 .. m (see sweeps)
  double backups = 0.0;           // state backups done, all sweeps (sweep equivalents: / states)
  bool converged = true;          // false when max_sweeps stopped a level first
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

// Solves every goal in `goals` with `threads` worker threads (0: all cores) sharing `model`, and
// calls `on_solved(goal, solution)` from the worker thread that solved it (so it must be
// thread-safe); solutions are not kept. Exceptions of a worker are rethrown here.
void solveGoalsInParallel(const GuidanceModel& model, const std::vector<VertexId>& goals,
                          const ValueIterationParams& params, int threads,
                          const std::function<void(VertexId, const ValueIterationSolution&)>& on_solved);

struct ExpectedDistanceQuery {
  VertexId start = kNoVertex;
  DirectionBin start_dir = 0;
  VertexId goal = kNoVertex;
};
// A query whose goal cannot be reached from its start (`query`: its index).
struct UnreachableGoalError : std::invalid_argument {
  UnreachableGoalError(size_t query, const std::string& what) : std::invalid_argument(what), query(query) {}
  size_t query;
};
// For each query and k = 1 .. model.maxRobots(): minus V of (start, dir, NONE, NONE, k) in the one
// solve of its goal (the paper's expected distance; 0 when start = goal). Each distinct goal is
// solved once, goals spread over `threads` threads. Throws std::out_of_range for a bad query and
// UnreachableGoalError, before any solve, for a goal the start is not connected to (there V
// stays at the value floor, which is not a distance).
std::vector<std::vector<double>> expectedDistances(const GuidanceModel& model,
                                                   const std::vector<ExpectedDistanceQuery>& queries,
                                                   const ValueIterationParams& params, int threads);

// The greedy policy of a solution; keeps a reference to the model.
class ValueIterationPolicy : public Policy {
 public:
  ValueIterationPolicy(const GuidanceModel& model, std::shared_ptr<const ValueIterationSolution> solution);
  Action act(const State& s) const override;
  std::string name() const override { return "vi"; }
  VertexId goal() const override { return solution_->goal; }
  // Minus V(s): the expected distance still to walk under the policy.
  double expectedDistance(const State& s) const;
  std::optional<double> expectedRemainingDistance(const State& s) const override;
  const ValueIterationSolution& solution() const { return *solution_; }

 private:
  const GuidanceModel& model_;
  std::shared_ptr<const ValueIterationSolution> solution_;
};

}  // namespace mrg
