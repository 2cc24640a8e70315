#pragma once
// The paper's heuristic baseline: walk the likely path (Alg. 2) and place a robot at its node
// nearest the goal, directing along the shortest path; wait otherwise.
#include <vector>

#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/policy.h"

namespace mrg {

// Alg. 2 from (node, direction in rad): strict < pi/4 per step, and (as the authors' code)
// stopping at the first node not visible from the start node. Starts with `node`.
std::vector<VertexId> likelyPath(const GuidanceModel& model, VertexId node, double direction);

class HeuristicPolicy : public Policy {
 public:
  HeuristicPolicy(const GuidanceModel& model, VertexId goal);
  Action act(const State& s) const override;
  std::string name() const override { return "heuristic"; }
  VertexId goal() const override { return goal_; }

 private:
  const GuidanceModel& model_;
  VertexId goal_;
  std::vector<double> dist_to_goal_;     // pathDist(v, goal)
  std::vector<VertexId> next_on_path_;   // next node of a shortest path from v to the goal
};

}  // namespace mrg
