#pragma once
// The hand-coded human motion model (the paper's "Human Motion Model", with the authors' choices
// and Experiment 2's goal_attracts; docs/guidance_model.md#human-motion-model-humanmotion) in one
// home: where a person at `node` facing `dir` goes next, given the robot they track and the arrow
// of a robot at their node. GuidanceModel builds its wait tables from it; the model fit
// (human_model_fit.h) evaluates it on observed decisions.
//
// It comes in two steps so that a caller evaluating many parameter values (the fit) computes the
// geometry once: motionGeometry() holds everything that depends only on the graph, the visibility
// table and the state (angles, which adjacent node is nearest the robot or the goal), and
// motionProbabilities() turns it into probabilities for one set of numeric parameters
// (visibility_cone, robot_follow_probability, gaussian_variance, gaussian_share).
#include <cstddef>
#include <vector>

#include "multi_robot_guidance/graph/direction.h"
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/guidance/guidance_model.h"

namespace mrg {

struct MotionGeometry {
  static constexpr size_t kNone = static_cast<size_t>(-1);
  size_t n = 0;  // |adjacentNodes(node)|; the outcomes are the adjacent nodes by id
  // absAngleDiff(nodeAngle(node, vis_robot), binCentre(dir)); infinity without a tracked robot.
  // The robot attracts (Case 1) when this is < visibility_cone.
  double robot_diff = kInfinity;
  // The same for the goal where it may attract (goal_attracts, not the current node, visible
  // from it), else infinity. It attracts when the robot does not and this is < visibility_cone.
  double goal_diff = kInfinity;
  size_t robot_best = kNone;  // the first adjacent node nearest the robot's direction
  size_t goal_best = kNone;   // the first adjacent node nearest the goal's direction
  size_t pointed = kNone;     // the adjacent node the robot at `node` points to (kNone: no arrow)
  // Case 2: absAngleDiff(nodeAngle(node, adjacent i), expected direction), the expected direction
  // being the arrow's, else the bin centre.
  std::vector<double> case2_diffs;
};

// Which case applies with this cone: 1 (robot), 2 (goal acting as the robot; Case 1 too) or 0
// (Case 2, the Gaussian).
enum class MotionCase { Gaussian = 0, Robot = 1, Goal = 2 };
MotionCase motionCase(const MotionGeometry& g, double visibility_cone);

// The geometry of state (node, dir, point_to, vis_robot) with `goal` (used only when
// goal_attracts; kNoVertex for none). point_to is kPointNone, kPointUnassigned (treated as no
// arrow) or an adjacent node; vis_robot kNoVertex or another node. Reuses out.case2_diffs.
// With `only_cone`, only what motionProbabilities needs with that visibility_cone is computed
// (the goal's part not when the robot attracts, the nearest node only for what attracts, the
// Case-2 differences only in Case 2): the geometry is then good for that cone alone.
void motionGeometry(const Graph& graph, const VisibilityTable& visibility, bool goal_attracts,
                    VertexId node, DirectionBin dir, int point_to, VertexId vis_robot,
                    VertexId goal, MotionGeometry& out, const double* only_cone = nullptr);

// The distribution over the adjacent nodes (by id) under `params` (its visibility_cone,
// robot_follow_probability, gaussian_variance and gaussian_share; the geometry already holds
// what the other fields decide). Empty for a node without edges.
void motionProbabilities(const MotionGeometry& g, const ModelParams& params, std::vector<double>& probs);

// Both steps: the motion distribution of the hand-coded model at (node, dir, point_to,
// vis_robot) with `goal`, over adjacentNodes(node) by id.
void humanMotionProbabilities(const Graph& graph, const VisibilityTable& visibility,
                              const ModelParams& params, VertexId node, DirectionBin dir,
                              int point_to, VertexId vis_robot, VertexId goal,
                              std::vector<double>& probs);

}  // namespace mrg
