#include "multi_robot_guidance/guidance/human_motion.h"

#include <algorithm>
#include <cmath>

namespace mrg {

namespace {
// The first adjacent node (by id) with the least angle difference to `angle`.
size_t nearestAdjacent(const Graph& graph, VertexId node, double angle) {
  const auto& adj = graph.adjacentNodes(node);
  size_t best = 0;
  double best_diff = kInfinity;
  for (size_t i = 0; i < adj.size(); ++i) {
    const double d = absAngleDiff(angle, nodeAngle(graph, node, adj[i]));
    if (d < best_diff) { best_diff = d; best = i; }  // first of equal differences
  }
  return best;
}
}  // namespace

MotionCase motionCase(const MotionGeometry& g, double visibility_cone) {
  if (g.robot_diff < visibility_cone) return MotionCase::Robot;
  if (g.goal_diff < visibility_cone) return MotionCase::Goal;
  return MotionCase::Gaussian;
}

void motionGeometry(const Graph& graph, const VisibilityTable& visibility, bool goal_attracts,
                    VertexId node, DirectionBin dir, int point_to, VertexId vis_robot,
                    VertexId goal, MotionGeometry& out, const double* only_cone) {
  const auto& adj = graph.adjacentNodes(node);
  out.n = adj.size();
  out.robot_diff = out.goal_diff = kInfinity;
  out.robot_best = out.goal_best = out.pointed = MotionGeometry::kNone;
  out.case2_diffs.clear();
  if (out.n == 0) return;
  const double cur_angle = binCenterAngle(dir);
  const bool assigned = point_to != kPointNone && point_to != kPointUnassigned;
  if (assigned) {
    const auto it = std::lower_bound(adj.begin(), adj.end(), point_to);
    if (it != adj.end() && *it == point_to) out.pointed = static_cast<size_t>(it - adj.begin());
  }
  // Case 1: the tracked robot inside the cone, else (goal_attracts) the visible goal inside it.
  // With only_cone, what that cone does not use is left out (the model's tables need one cone).
  auto used = [only_cone](double diff) { return only_cone == nullptr || diff < *only_cone; };
  if (vis_robot != kNoVertex) {
    const double angle = nodeAngle(graph, node, vis_robot);
    out.robot_diff = absAngleDiff(angle, cur_angle);
    if (used(out.robot_diff)) out.robot_best = nearestAdjacent(graph, node, angle);
  }
  const bool robot_attracts = only_cone != nullptr && out.robot_diff < *only_cone;
  if (!robot_attracts && goal_attracts && goal != kNoVertex && goal != node && graph.contains(goal) &&
      visibility.visible(node, goal)) {
    const double angle = nodeAngle(graph, node, goal);
    out.goal_diff = absAngleDiff(angle, cur_angle);
    if (used(out.goal_diff)) out.goal_best = nearestAdjacent(graph, node, angle);
  }
  if (only_cone != nullptr && motionCase(out, *only_cone) != MotionCase::Gaussian) return;
  // Case 2: a Gaussian around the arrow's direction, or around curDir without an arrow.
  const double exp_dir = assigned ? nodeAngle(graph, node, point_to) : cur_angle;
  out.case2_diffs.resize(out.n);
  for (size_t i = 0; i < out.n; ++i) out.case2_diffs[i] = absAngleDiff(nodeAngle(graph, node, adj[i]), exp_dir);
}

void motionProbabilities(const MotionGeometry& g, const ModelParams& params, std::vector<double>& probs) {
  const size_t n = g.n;
  probs.assign(n, 0.0);
  if (n == 0) return;
  const MotionCase c = motionCase(g, params.visibility_cone);
  if (c != MotionCase::Gaussian) {
    const size_t best = c == MotionCase::Robot ? g.robot_best : g.goal_best;
    const double follow = params.robot_follow_probability;
    for (size_t i = 0; i < n; ++i) probs[i] = (1.0 - follow) / static_cast<double>(n);
    probs[best] += follow / 2;
    // The robot at the current node points elsewhere: the confusing case splits the mass.
    const size_t pointed = g.pointed != MotionGeometry::kNone ? g.pointed : best;
    probs[pointed] += follow / 2;
    return;
  }
  double total = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double d = g.case2_diffs[i];
    probs[i] = std::exp(-d * d / (2.0 * params.gaussian_variance));
    total += probs[i];
  }
  const double share = params.gaussian_share;
  for (size_t i = 0; i < n; ++i) {
    probs[i] = share * probs[i] / total + (1.0 - share) / static_cast<double>(n);
  }
}

void humanMotionProbabilities(const Graph& graph, const VisibilityTable& visibility,
                              const ModelParams& params, VertexId node, DirectionBin dir,
                              int point_to, VertexId vis_robot, VertexId goal,
                              std::vector<double>& probs) {
  MotionGeometry g;
  motionGeometry(graph, visibility, params.goal_attracts, node, dir, point_to, vis_robot, goal, g,
                 &params.visibility_cone);
  motionProbabilities(g, params, probs);
}

}  // namespace mrg
