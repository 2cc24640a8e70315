#pragma once
// The multi-robot guidance MDP (the paper's "MDP Formulation" and "Human Motion Model"):
// states <curNode, curDir, visRobotLoc, pointToDir, robotsLeft> in a dense index, the actions
// placeRobot / directHuman / wait, Alg. 1 and the hand-coded human motion model. One model per
// (graph, visibility, parameters, maxRobots); it does not depend on the goal, so its tables are
// built once and shared by every goal's solve.
#include <cstdint>
#include <string>
#include <vector>

#include "multi_robot_guidance/direction.h"
#include "multi_robot_guidance/graph.h"
#include "multi_robot_guidance/occupancy_grid.h"
#include "multi_robot_guidance/parameters.h"

namespace mrg {

// Human model and MDP options; the paper's Experiment-1 values are the defaults.
struct ModelParams {
  double visibility_cone = kPi / 3;       // rad: Case 1 needs the robot within +-this of curDir
  double robot_follow_probability = 0.99; // Case 1 mass on the robot's direction(s)
  double gaussian_variance = 0.1;         // Case 2 sigma^2 (rad^2)
  double gaussian_share = 0.9;            // Case 2 mass given by the Gaussian weights
  double visibility_range = kInfinity;    // m: visible only when nearer than this (Exp. 2: 30)
  bool allow_place_at_current = true;     // Exp. 2: false (placeRobot(curNode) disabled)
  bool goal_attracts = false;             // Exp. 2: a visible goal acts like a visible robot
  bool unknown_blocks_sight = true;       // unknown map cells block visibility

  // "exp1" (the defaults) or "exp2" (30 m range, no placement at the current node, the goal
  // attracts); throws ParameterError for another name.
  static ModelParams preset(const std::string& name);
  std::vector<ParamField> fields();
  // Hash of every field, for policy files.
  uint64_t hash() const;
  VisibilityOptions visibilityOptions() const;
};

constexpr int kPointNone = -2;        // pointToDir = NONE: no robot at the current node
constexpr int kPointUnassigned = -1;  // pointToDir = UNASSIGNED: a robot with no arrow yet

struct State {
  VertexId cur_node = kNoVertex;
  DirectionBin cur_dir = 0;
  VertexId vis_robot = kNoVertex;  // visRobotLoc; kNoVertex = NONE
  int point_to = kPointNone;       // kPointNone, kPointUnassigned or an adjacent vertex id
  int robots_left = 0;
  bool operator==(const State& o) const {
    return cur_node == o.cur_node && cur_dir == o.cur_dir && vis_robot == o.vis_robot &&
           point_to == o.point_to && robots_left == o.robots_left;
  }
  bool operator!=(const State& o) const { return !(*this == o); }
};
std::string toString(const State& s);

enum class ActionType : uint8_t { Wait = 0, PlaceRobot = 1, DirectHuman = 2 };
struct Action {
  ActionType type = ActionType::Wait;
  VertexId target = kNoVertex;  // the node for PlaceRobot / DirectHuman
  bool operator==(const Action& o) const { return type == o.type && target == o.target; }
  bool operator!=(const Action& o) const { return !(*this == o); }
};
std::string toString(const Action& a);

struct MotionOutcome {
  VertexId next = kNoVertex;  // an adjacent node of the current one
  double probability = 0.0;
};

class GuidanceModel {
 public:
  // Computes visibility on `grid` with params.visibilityOptions().
  GuidanceModel(const Graph& graph, const OccupancyGrid& grid, const ModelParams& params,
                int max_robots);
  GuidanceModel(const Graph& graph, VisibilityTable visibility, const ModelParams& params,
                int max_robots);

  const Graph& graph() const { return graph_; }
  const VisibilityTable& visibility() const { return visibility_; }
  const ModelParams& params() const { return params_; }
  int maxRobots() const { return max_robots_; }

  // Dense state index: per node v, 16 directions x (1 + m (|adj(v)|+2) (|visible(v) \ v|+1)).
  size_t numStates() const;
  bool isValid(const State& s) const;
  size_t stateIndex(const State& s) const;  // throws std::out_of_range for an invalid state
  State state(size_t index) const;

  // The episode's first state: (start, dir, NONE, NONE, robots); robots <= maxRobots.
  State startState(VertexId start, DirectionBin dir, int robots) const;

  // A_s in a fixed order: with pointToDir = UNASSIGNED only directHuman(adjacent, by id);
  // otherwise wait first, then placeRobot(v) for the allowed v in visibleNodes(cur) by id.
  // The goal is terminal: no actions there.
  std::vector<Action> actions(const State& s, VertexId goal) const;
  // placeRobot / directHuman: the deterministic next state.
  State applyDeterministic(const State& s, const Action& a) const;
  // Alg. 1 (with line 18 as the authors' code: the direction walked, cur -> next).
  State moveTo(const State& s, VertexId next) const;
  // The hand-coded human motion model: where the person goes from s on wait.
  std::vector<MotionOutcome> humanMotion(const State& s, VertexId goal) const;

 private:
  Graph graph_;
  VisibilityTable visibility_;
  ModelParams params_;
  int max_robots_;
  // Implementation tables (offsets per node, motion tables) live in the .cpp's layout; see
  // guidance_model.cpp.
  std::vector<size_t> node_offset_;
  std::vector<std::vector<VertexId>> visible_others_;  // visibleNodes(v) \ {v}, by id
};

}  // namespace mrg
