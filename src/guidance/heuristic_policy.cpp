#include "multi_robot_guidance/guidance/heuristic_policy.h"

#include <algorithm>
#include <stdexcept>

namespace mrg {

std::vector<VertexId> likelyPath(const GuidanceModel& model, VertexId node, double direction) {
  const Graph& graph = model.graph();
  if (!graph.contains(node)) {
    throw std::out_of_range("likelyPath: node " + std::to_string(node) + " is not in the graph");
  }
  std::vector<VertexId> path;
  const VertexId start = node;
  VertexId cur = node;
  double cur_dir = direction;
  while (true) {
    path.push_back(cur);  // Alg. 2 line 5
    VertexId next = kNoVertex;
    double next_dir = 0.0, best_diff = kInfinity;
    for (VertexId a : graph.adjacentNodes(cur)) {  // lines 8-12; ties keep the lower id
      const double dir = nodeAngle(graph, cur, a);
      const double diff = absAngleDiff(cur_dir, dir);
      if (diff < best_diff) { best_diff = diff; next = a; next_dir = dir; }
    }
    // Line 13 with the authors' strict test: continue only while the turn is < pi/4.
    if (next == kNoVertex || !(best_diff < kPi / 4)) break;
    // As the authors' code: the path ends before the first node the start cannot see (a robot
    // can only be placed where it is visible).
    if (!model.visibility().visible(start, next)) break;
    // A closed loop of straight edges would never end; stop when it comes round again.
    if (std::find(path.begin(), path.end(), next) != path.end()) break;
    cur_dir = next_dir;  // lines 16-17
    cur = next;
  }
  return path;
}

HeuristicPolicy::HeuristicPolicy(const GuidanceModel& model, VertexId goal) : model_(model), goal_(goal) {
  const Graph& graph = model.graph();
  if (!graph.contains(goal)) {
    throw std::out_of_range("HeuristicPolicy: goal " + std::to_string(goal) + " is not in the graph");
  }
  dist_to_goal_ = shortestPathDistances(graph, goal);
  next_on_path_.assign(graph.numVertices(), kNoVertex);
  for (size_t v = 0; v < graph.numVertices(); ++v) {
    if (static_cast<VertexId>(v) == goal) continue;
    const std::vector<VertexId> path = shortestPath(graph, static_cast<VertexId>(v), goal);
    if (path.size() >= 2) next_on_path_[v] = path[1];
  }
}

Action HeuristicPolicy::act(const State& s) const {
  if (!model_.isValid(s)) throw std::out_of_range("HeuristicPolicy::act: invalid state " + toString(s));
  const Action wait{ActionType::Wait, kNoVertex};
  if (s.cur_node == goal_) return wait;
  if (s.point_to == kPointUnassigned) {
    // The robot at the current node points along the shortest path to the goal.
    VertexId next = next_on_path_[static_cast<size_t>(s.cur_node)];
    const auto& adj = model_.graph().adjacentNodes(s.cur_node);
    if (next == kNoVertex) {  // the goal cannot be reached from here: any arrow will do
      if (adj.empty()) throw std::logic_error("HeuristicPolicy: node " + std::to_string(s.cur_node) + " has no edges");
      next = adj.front();
    }
    return Action{ActionType::DirectHuman, next};
  }
  // A robot is still doing its job (visible ahead, or pointing at the current node), or none
  // is left to place.
  if (s.vis_robot != kNoVertex || s.point_to != kPointNone || s.robots_left == 0) return wait;

  const std::vector<VertexId> path = likelyPath(model_, s.cur_node, binCenterAngle(s.cur_dir));
  VertexId best = kNoVertex;
  double best_dist = kInfinity;
  for (VertexId p : path) {
    if (p == s.cur_node && !model_.params().allow_place_at_current) continue;
    const double d = dist_to_goal_[static_cast<size_t>(p)];
    if (d < best_dist) { best_dist = d; best = p; }  // ties: the first along the path
  }
  if (best == kNoVertex) return wait;
  return Action{ActionType::PlaceRobot, best};
}

}  // namespace mrg
