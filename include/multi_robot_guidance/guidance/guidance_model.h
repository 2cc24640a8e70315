#pragma once
// The multi-robot guidance MDP (the paper's "MDP Formulation" and "Human Motion Model"):
// states <curNode, curDir, visRobotLoc, pointToDir, robotsLeft> in a dense index, the actions
// placeRobot / directHuman / wait, Alg. 1 and the hand-coded human motion model. One model per
// (graph, visibility, parameters, maxRobots); it does not depend on the goal, so its tables are
// built once and shared by every goal's solve.
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/graph/direction.h"
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/util/parameters.h"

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

struct MotionGeometry;  // human_motion.h

struct MotionOutcome {
  VertexId next = kNoVertex;  // an adjacent node of the current one
  double probability = 0.0;
};

// The wait distribution of every combo (below), flat over the wait entries: the probability of
// each entry and, per combo, the expected reward sum_i p_i r_i (r_i = -edge length).
struct WaitDistribution {
  std::vector<float> probability;      // per wait entry
  std::vector<float> expected_reward;  // per combo
};

// The strongly connected components of the transition graph inside one robotsLeft level (wait
// and directHuman edges; placeRobot leaves the level), in dependency order: a component comes
// after every component its transitions lead to (Tarjan's emission order).
struct ComponentOrder {
  std::vector<uint32_t> combos;  // all combos of the level, component by component
  std::vector<uint32_t> begin;   // component k is combos[begin[k] .. begin[k+1])
  std::vector<uint8_t> cyclic;   // component k has a cycle (more than one combo or a self loop)
  size_t cyclicCombos() const;   // combos in cyclic components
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
  // Layout (see docs/guidance_model.md): index = robotsLeft * numCombos() + combo, where the
  // level robotsLeft = m holds only the first numTopCombos() combos (visRobotLoc = pointToDir =
  // NONE).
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
  // placeRobot / directHuman: the deterministic next state. Throws std::invalid_argument when
  // the action's preconditions do not hold in s.
  State applyDeterministic(const State& s, const Action& a) const;
  // Alg. 1 (with line 18 as the authors' code: the direction walked, cur -> next). Throws
  // std::invalid_argument when next is not a vertex or is the current node.
  State moveTo(const State& s, VertexId next) const;
  // The hand-coded human motion model: where the person goes from s on wait (one outcome per
  // adjacent node, by id; empty for a node without edges). `goal` matters only with
  // goal_attracts. A robot at the current node without an arrow (UNASSIGNED; never waited in)
  // is treated like no robot there.
  std::vector<MotionOutcome> humanMotion(const State& s, VertexId goal) const;

  // ---- Compact tables for the solvers (goal independent, built once per model) ----------------
  // A combo is (curNode, curDir, pointToDir, visRobotLoc): a state without robotsLeft. Combos
  // 0 .. numTopCombos()-1 are (node, dir, NONE, NONE) at node * 16 + dir; then per node, per
  // direction, the other (pointToDir, visRobotLoc) pairs.
  size_t numCombos() const { return num_combos_; }
  size_t numTopCombos() const { return 16 * graph_.numVertices(); }
  size_t levelOffset(int robots_left) const { return static_cast<size_t>(robots_left) * num_combos_; }
  size_t levelSize(int robots_left) const {
    return robots_left < max_robots_ ? num_combos_ : numTopCombos();
  }
  // Throws std::out_of_range when the combo does not exist.
  size_t comboIndex(VertexId node, DirectionBin dir, VertexId vis_robot, int point_to) const;
  VertexId comboNode(size_t combo) const { return combo_node_[combo]; }
  bool comboUnassigned(size_t combo) const { return combo_flags_[combo] & kFlagUnassigned; }
  // The combos of node v are [16 v, 16 v + 16) and the range nodeBlockB(v).
  std::pair<size_t, size_t> nodeBlockB(VertexId v) const {
    return {block_b_begin_[static_cast<size_t>(v)], block_b_begin_[static_cast<size_t>(v) + 1]};
  }
  // Wait entries of combo c: [waitBegin()[c], waitBegin()[c+1]) with the next combo (same
  // robotsLeft level) in waitNext(), one per adjacent node by id. UNASSIGNED combos have none.
  const std::vector<uint32_t>& waitBegin() const { return wait_begin_; }
  const std::vector<uint32_t>& waitNext() const { return wait_next_; }
  // The wait probabilities for `goal`: the shared table unless goal_attracts, then a copy with
  // the combos of the nodes that see the goal recomputed.
  std::shared_ptr<const WaitDistribution> waitDistributionFor(VertexId goal) const;
  // Deterministic action targets of combo c: [detBegin()[c], detBegin()[c+1]) into detNext().
  // For an UNASSIGNED combo: directHuman(adjacent by id), next combo in the same level. For the
  // others: the allowed placeRobot(v) in actions() order, next combo in the level below (only
  // used where robotsLeft > 0).
  const std::vector<uint32_t>& detBegin() const { return det_begin_; }
  const std::vector<uint32_t>& detNext() const { return det_next_; }
  // The component order of level robots_left (the levels below maxRobots share one; the top
  // level holds only the (NONE, NONE) combos, which no other combo of a level leads out of).
  const ComponentOrder& componentOrder(int robots_left) const {
    return robots_left < max_robots_ ? full_components_ : top_components_;
  }
  // Bytes held by the model's tables (visibility table excluded).
  size_t memoryBytes() const;

 private:
  static constexpr uint8_t kFlagUnassigned = 1;
  void build();
  void indexVisibleNodes();  // visible_others_ and vis_slot_
  void layOutCombos();       // block_b_begin_ and num_combos_ (the state index layout)
  void buildComponents();
  void buildTopComponents();  // top_components_ from full_components_
  State comboState(size_t combo) const;  // the combo's parts, robotsLeft 0
  // The human model (human_motion.h) for (node, dir, pointTo, visRobot) with an optional
  // attracting goal; `scratch` holds the geometry between calls.
  void motionProbabilities(VertexId node, DirectionBin dir, int point_to, VertexId vis_robot,
                           VertexId goal, MotionGeometry& scratch, std::vector<double>& probs) const;
  // Alg. 1 on combo parts; returns the next combo.
  size_t nextCombo(VertexId node, VertexId vis_robot, VertexId next) const;
  int visSlot(VertexId from, VertexId u) const {  // 1 + index of u in visible_others_[from], 0 if none
    return vis_slot_[static_cast<size_t>(from) * graph_.numVertices() + static_cast<size_t>(u)];
  }
  int adjSlot(VertexId from, VertexId u) const;  // index of u in adjacentNodes(from), -1 if none

  Graph graph_;
  VisibilityTable visibility_;
  ModelParams params_;
  int max_robots_;
  std::vector<std::vector<VertexId>> visible_others_;  // visibleNodes(v) \ {v}, by id
  std::vector<int> vis_slot_;                          // n x n, see visSlot()
  std::vector<size_t> block_b_begin_;                  // n + 1 entries
  size_t num_combos_ = 0;
  std::vector<uint16_t> combo_node_;
  std::vector<uint8_t> combo_flags_;
  std::vector<uint32_t> wait_begin_, wait_next_;
  std::shared_ptr<const WaitDistribution> wait_distribution_;
  std::vector<uint32_t> det_begin_, det_next_;
  ComponentOrder full_components_, top_components_;
};

}  // namespace mrg
