#pragma once
// The fleet domain (Khandelwal, Barrett and Stone, AAMAS 2015): robots that stand somewhere on
// the graph, drive at their own speed and have background tasks of their own, guiding a person
// who walks at theirs. The state (the person, every robot), the actions (WAIT, ASSIGN_ROBOT,
// DIRECT_PERSON, LEAD_PERSON, RELEASE_ROBOT), event-driven time, the human model, the reward
// with the utility the robots' tasks lose, and the task generation. ROS-free: a controller node
// asks a FleetPlanner (fleet_planners.h) for the next action of the current state, and a fleet
// simulator node moves its robots with FleetDomain::advanceRobot.
//
// Randomness: the person's moves draw from a generator the caller passes (seeded); the tasks
// come from the state's task_seed, task k of robot r from (task_seed, r, k) alone, so that every
// planner run on an instance sees the same task sequence of every robot.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

// The domain's parameters; the defaults are the authors' experiments (preset "aamas2015").
struct FleetParams {
  double person_speed = 1.0;        // m/s of the person walking on their own or directed
  double robot_speed = 0.5;         // m/s of every robot (a led person walks at the smaller one)
  double directed_variance = 0.05;  // rad^2: Gaussian over the angle to the arrow (directed)
  double heading_variance = 0.1;    // rad^2: Gaussian around the heading (on their own)
  double model_share = 0.99;        // mass of the Gaussian; the rest is uniform over the edges
  double task_time = 5.0;           // s of work at each task location
  double task_hops_mean = 1.0;      // Poisson mean of a new task's hops from the home base
  double task_utility = 1.0;        // utility per second of every task (what a delay loses)
  double utility_weight = 1.0;      // weight of the lost utility in the reward (0: ignored)
  double time_cap = 300.0;          // s: the episode ends at this time (crossing step counted)

  // "aamas2015" (the defaults); throws ParameterError for another name.
  static FleetParams preset(const std::string& name);
  std::vector<ParamField> fields();
};

// The assistance in force for the person's next move.
enum class Assistance : uint8_t { None = 0, Directed = 1, Led = 2 };

// One person; FleetState keeps a list of them (one today; several people come later).
struct PersonState {
  VertexId node = kNoVertex;
  VertexId prev_node = kNoVertex;  // the node they came from (their heading); == node: none
  Assistance assistance = Assistance::None;
  int assisting_robot = -1;        // the robot that directs or leads
  VertexId toward = kNoVertex;     // the adjacent node shown or led to
};

struct RobotState {
  // Position: on the edge from -> to, `progress` metres from `from`; at a node when
  // from == to (progress 0).
  VertexId from = kNoVertex, to = kNoVertex;
  double progress = 0.0;
  VertexId home = kNoVertex;        // home base (new tasks are drawn around it)
  VertexId task_node = kNoVertex;   // background task destination
  double task_time_left = 0.0;      // s of work still to do there
  double task_total = 0.0;          // s of work the task needs in all
  double task_utility = 0.0;        // utility per second of the task
  int task_count = 0;               // tasks drawn so far (the next one is number task_count)
  VertexId help_node = kNoVertex;   // where it is sent to help; kNoVertex: on its own task
  bool atNode() const { return from == to; }
};

// The robot's position in the map frame (on its edge, `progress` m from `from`).
Point2 robotPosition(const Graph& g, const RobotState& r);

enum class FleetActionType : uint8_t { Wait = 0, AssignRobot, DirectPerson, LeadPerson, ReleaseRobot };
struct FleetAction {
  FleetActionType type = FleetActionType::Wait;
  int robot = -1;
  VertexId node = kNoVertex;  // ASSIGN: the destination; DIRECT / LEAD: the adjacent node
  bool operator==(const FleetAction& o) const { return type == o.type && robot == o.robot && node == o.node; }
  bool operator!=(const FleetAction& o) const { return !(*this == o); }
};
std::string toString(const FleetAction& a);

struct FleetState {
  std::vector<PersonState> people;  // one person
  std::vector<RobotState> robots;
  VertexId goal = kNoVertex;
  double time = 0.0;                // s since the start
  uint64_t task_seed = 0;
  FleetAction last_action;          // the action taken last (WAIT at the start)
  std::vector<VertexId> released_from;  // help nodes of the robots released since the last WAIT
  const PersonState& person() const { return people.front(); }
  PersonState& person() { return people.front(); }
};

// What a WAIT did.
struct FleetStep {
  VertexId moved_to = kNoVertex;
  double duration = 0.0;      // s
  double distance = 0.0;      // m walked by the person
  double utility_loss = 0.0;  // utility the tasks lost (task utilities times the delay)
  double reward = 0.0;        // -(duration + utility_weight * utility_loss)
};

class FleetDomain {
 public:
  // home_bases: one per robot (vertices of `graph`). Throws std::invalid_argument for a bad
  // vertex, an empty fleet or a graph with a vertex that has no edges.
  FleetDomain(const Graph& graph, VisibilityTable visibility, const FleetParams& params,
              std::vector<VertexId> home_bases);

  const Graph& graph() const { return graph_; }
  const VisibilityTable& visibility() const { return visibility_; }
  const FleetParams& params() const { return params_; }
  const std::vector<VertexId>& homeBases() const { return home_bases_; }
  int numRobots() const { return static_cast<int>(home_bases_.size()); }

  // Path distance and the first node after u on a shortest path u -> v (v itself when u == v;
  // ties to the lower id, as shortestPath).
  double pathDistance(VertexId u, VertexId v) const { return dist_[index(u, v)]; }
  VertexId nextHop(VertexId u, VertexId v) const { return next_hop_[index(u, v)]; }
  // shortestPath(graph(), u, v) (graph.h: u to v, the same vertices, ties alike) from the tables,
  // without a Dijkstra search; empty when v is unreachable.
  std::vector<VertexId> shortestPath(VertexId u, VertexId v) const;
  // The robot's path distance (m) to v from where it stands on its edge.
  double robotDistance(const RobotState& r, VertexId v) const;
  double robotTime(const RobotState& r, VertexId v) const { return robotDistance(r, v) / params_.robot_speed; }
  // Where the robot is heading: its help node, else its task node.
  static VertexId destination(const RobotState& r) { return r.help_node != kNoVertex ? r.help_node : r.task_node; }
  // The utility the robot's task loses (u times the extra delay) if it makes the detour to v
  // and then returns to its task: u (d(r, v) + d(v, task) - d(r, task)) / robot speed.
  double detourLoss(const RobotState& r, VertexId v) const;
  // The robot is standing at the person's node.
  bool atPersonNode(const RobotState& r, const PersonState& p) const { return r.atNode() && r.from == p.node; }

  // The start of an episode: every robot at its home base with its first task, the person at
  // `start` having come from `prev` (an adjacent node, or start for no heading), robot
  // `assigned` (or -1) sent to them.
  FleetState startState(VertexId start, VertexId prev, VertexId goal, int assigned, uint64_t task_seed) const;
  bool isTerminal(const FleetState& s) const;

  // Whether the action's preconditions hold (WAIT always; ASSIGN to a node visible from the
  // person; DIRECT / LEAD by a robot at the person's node toward an adjacent node; RELEASE of a
  // robot that has a help node); `why` gets the reason when not.
  bool isApplicable(const FleetState& s, const FleetAction& a, std::string* why = nullptr) const;
  // Applies an action that takes no time (every one but WAIT); throws std::invalid_argument
  // when it does not apply. DIRECT / LEAD also make the robot's help node the person's node.
  void applyInstant(FleetState& s, const FleetAction& a) const;
  // WAIT: the person's next node drawn from the human model, time advanced by that edge's time
  // (at the led speed when led), every robot moved as long; the led robot walks with the person.
  FleetStep wait(FleetState& s, std::mt19937_64& rng) const;
  // One action: applyInstant or wait; returns the step (zero reward for an instant action).
  FleetStep apply(FleetState& s, const FleetAction& a, std::mt19937_64& rng) const;

  // The two halves of wait(), for planners that simulate only part of the fleet (the rollouts):
  // the person's move (drawn unless led; the person is not changed), and one robot's part of
  // the step, returning the utility its task lost (u (dt + (d_after - d_before) / robot speed)
  // while it has a help node); `led` says that it walks with the person to step.moved_to.
  FleetStep personMove(const PersonState& p, std::mt19937_64& rng) const;
  double stepRobot(RobotState& r, int robot_index, const FleetStep& step, bool led, uint64_t task_seed) const;
  // The person's half of the bookkeeping after a step: moved, no assistance.
  static void finishPersonMove(PersonState& p, VertexId moved_to);

  // The human model: where the person goes on WAIT (one outcome per adjacent node, by id).
  std::vector<MotionOutcome> humanMotion(const PersonState& p) const;
  // Draws the next node from one uniform number in [0, 1).
  VertexId sampleNext(const PersonState& p, double uniform) const;

  // Moves robot `r` for `dt` seconds toward its destination along a shortest path; at its task
  // it works on it, and a finished task is replaced by the robot's next one (from task_seed).
  // The fleet simulator's step.
  void advanceRobot(RobotState& r, int robot_index, double dt, uint64_t task_seed) const;
  // Task number `k` of robot `robot_index` (its destination a Poisson(task_hops_mean) number of
  // hops from its home base, drawn again while no vertex lies that far; uniform among them).
  void assignTask(RobotState& r, int robot_index, int k, uint64_t task_seed) const;

 private:
  size_t index(VertexId u, VertexId v) const { return static_cast<size_t>(u) * n_ + static_cast<size_t>(v); }
  // Where the distribution of p's move (not led) begins in probs_ / cumulative_.
  size_t tableOffset(const PersonState& p) const;

  Graph graph_;
  VisibilityTable visibility_;
  FleetParams params_;
  std::vector<VertexId> home_bases_;
  size_t n_ = 0;
  std::vector<double> dist_;
  std::vector<double> edge_length_;  // n x n, Euclidean length where there is an edge
  std::vector<VertexId> next_hop_;
  // Per node v with degree k, per slot i of adj(v): the k probabilities of the move from v
  // when the person came from adj(v)[i] (heading) and when directed toward adj(v)[i]; then the
  // k uniform ones (no heading). table_begin_[v] is where v's (2k + 1) k entries begin.
  std::vector<size_t> table_begin_;
  std::vector<double> cumulative_;  // cumulative probabilities, same layout
  std::vector<double> probs_;
  // Per home base (robot): the vertices by hop count from it.
  std::vector<std::vector<std::vector<VertexId>>> hop_rings_;
};

// `count` home bases spread over the graph: farthest-point sampling by path distance, starting
// from vertex 0 (deterministic). Throws std::invalid_argument when count exceeds the vertices.
std::vector<VertexId> spreadHomeBases(const Graph& graph, int count);

}  // namespace mrg
