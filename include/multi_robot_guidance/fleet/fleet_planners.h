#pragma once
// Planners of the fleet domain behind one interface: a controller (the batch evaluator, a ROS
// node) asks for the next action of the current state until it gets WAIT, applies each, and
// tells the planner what state it led to (the tree search keeps its tree across decisions).
//   SingleRobotPlanner: the robot that can reach the person first leads them along the shortest
//     path (the baseline, and the tree search's rollout policy).
//   HeuristicPlanner: sends the robot losing least utility among those arriving in time to the
//     next likely decision point, directs, releases (in the spirit of the 2014 heuristic).
//   UctPlanner: online Monte-Carlo tree search (UCT) over the restricted action set of the
//     authors' planner, SingleRobot (or heuristic) rollouts, an anytime budget or a fixed rollout count.
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "multi_robot_guidance/fleet/fleet_domain.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/util/uct.h"

namespace mrg {

class FleetPlanner {
 public:
  virtual ~FleetPlanner() = default;
  virtual std::string name() const = 0;
  // The next action in `s` (not terminal); applicable in s.
  virtual FleetAction decide(const FleetState& s) = 0;
  // `a` (the last decision) was applied and led to `after`.
  virtual void observe(const FleetAction& a, const FleetState& after) { (void)a; (void)after; }
  // A new episode starts.
  virtual void reset() {}
};

// ---- helpers shared by the planners -----------------------------------------------------------

// The robot SingleRobot uses: the one being led with, else among the robots with a help node the
// one arriving first at the person's node, else among all robots (ties to the lower index).
int singleRobotLeader(const FleetDomain& d, const FleetState& s);
// The robot an ASSIGN to v sends: among robots without a help node that arrive at v no later
// than the person could (robot time <= pathDistance(person, v) / person speed), the one whose
// detour loses least utility (ties to the lower index); -1 when none arrives in time.
int assignableRobot(const FleetDomain& d, const FleetState& s, VertexId v);
// The robot the tree search's ASSIGN to v sends: assignableRobot, or, for the person's own node
// while no robot is sent anywhere, the robot arriving there first (SingleRobot's choice, so that
// a person no robot can reach in time is still caught up with); -1 when neither.
int treeAssignRobot(const FleetDomain& d, const FleetState& s, VertexId v);
// The restricted action set of the authors' planner (see docs/fleet.md): after DIRECT only the
// RELEASE of that robot; after LEAD only WAIT; DIRECT / LEAD by a robot standing with the
// person (sent there); ASSIGN (robot from treeAssignRobot) to nodes visible from the person that
// no robot is sent to and none was released from since the last WAIT; RELEASE of any robot
// with a help node; WAIT unless an unused robot stands with the person. Empty when terminal.
std::vector<FleetAction> restrictedActions(const FleetDomain& d, const FleetState& s);

// The reward of following SingleRobot from `s` until the goal, the episode's time cap or
// `end_time` (s), simulating only the person and the leader (the other robots are released,
// so they lose nothing): the same sum, for the same draws of `rng`, as stepping the whole
// domain with SingleRobotPlanner.
double singleRobotRollout(const FleetDomain& d, const FleetState& s, double end_time, std::mt19937_64& rng);

// The reward of following HeuristicPlanner from `s` (the whole fleet stepped) until the goal,
// the episode's time cap or `end_time` (s): the tree search's rollout with heuristic_rollout.
double heuristicRollout(const FleetDomain& d, const FleetState& s, double end_time, std::mt19937_64& rng);

class SingleRobotPlanner : public FleetPlanner {
 public:
  explicit SingleRobotPlanner(const FleetDomain& domain) : domain_(domain) {}
  std::string name() const override { return "single_robot"; }
  FleetAction decide(const FleetState& s) override;

 private:
  const FleetDomain& domain_;
};

class HeuristicPlanner : public FleetPlanner {
 public:
  explicit HeuristicPlanner(const FleetDomain& domain) : domain_(domain) {}
  std::string name() const override { return "heuristic"; }
  FleetAction decide(const FleetState& s) override;
  // The person's most likely next node (the mode of the human model; ties to the lower id).
  VertexId likelyNext(const PersonState& p) const;
  // Walking the shortest path to the goal from `cur` after stepping to `next`: the first node
  // where the person on their own would most likely leave that path (kNoVertex when they would
  // follow it to the goal, or when `next` is already off it: then `next`).
  VertexId decisionPoint(VertexId cur, VertexId next, VertexId goal) const;

 private:
  const FleetDomain& domain_;
};

struct UctParams {
  double horizon = 150.0;        // s: simulations look this far ahead of the decision
  double reward_bound = 500.0;   // returns are clamped to [-bound, 0] and scaled by it in UCB
  double exploration = 0.1;      // UCB constant (on returns scaled to [-1, 0]; docs/fleet.md)
  double budget_factor = 1.0;    // planning time per decision = this x the person's current edge time
  int rollouts = 0;              // > 0: exactly this many simulations per decision instead (reproducible)
  int threads = 1;               // trees searched in parallel (root parallelism), merged at the root
  int max_nodes = 200000;        // per tree; beyond it simulations add no nodes (bounds the memory)
  bool heuristic_rollout = false;  // rollouts follow HeuristicPlanner (whole fleet), not SingleRobot
  std::vector<ParamField> fields();
  UctSearchParams searchParams() const { return {reward_bound, exploration, max_nodes}; }
};

struct UctStats {
  uint64_t simulations = 0;  // of the last decision, over every thread
  double seconds = 0.0;      // wall time of the last decision
  size_t nodes = 0;          // nodes of the first tree after it
};

class UctPlanner : public FleetPlanner {
 public:
  // `seed` seeds every thread's generator (the simulated person's moves and tasks).
  UctPlanner(const FleetDomain& domain, const UctParams& params, uint64_t seed);
  ~UctPlanner() override;
  std::string name() const override { return "uct"; }
  FleetAction decide(const FleetState& s) override;
  void observe(const FleetAction& a, const FleetState& after) override;
  void reset() override;
  const UctStats& lastStats() const { return stats_; }
  // The planning time of a decision in `s` in budget mode: budget_factor x (length of the
  // edge the person last walked, or of their shortest edge at the start) / person speed.
  double budgetSeconds(const FleetState& s) const;

  struct SearchDomain;  // the domain as the tree search sees it (fleet_planners.cpp)
  struct Tree;          // one thread's search tree (fleet_planners.cpp)

 private:
  const FleetDomain& domain_;
  UctParams params_;
  uint64_t seed_;
  uint64_t decisions_ = 0;
  std::vector<std::unique_ptr<Tree>> trees_;
  UctStats stats_;
};

}  // namespace mrg
