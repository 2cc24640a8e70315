// The fleet planners (fleet/fleet_planners.h) and episodes (fleet/fleet_experiment.h): SingleRobot's
// normalised time and utility loss against their closed forms on the project's grid map, the fast
// rollout against stepping the whole domain, the restricted action set, the heuristic's decision
// points, and the tree search: reproducible with a fixed rollout count, and not worse than
// SingleRobot over paired instances.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "multi_robot_guidance/experiment/statistics.h"
#include "multi_robot_guidance/fleet/fleet_experiment.h"
#include "multi_robot_guidance/fleet/fleet_planners.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"

#include "guidance_test_graphs.h"

using namespace mrg;
using namespace mrg_test;

namespace {

// The project's grid map and its committed graph, 10 robots spread over it.
struct GridFleet {
  Graph graph;
  VisibilityTable visibility;
  std::vector<VertexId> homes;
  GridFleet()
      : graph(loadGraphYaml(std::string(MRG_SOURCE_DIR) + "/maps/graphs/grid.yaml")),
        visibility(graph, loadMap(std::string(MRG_SOURCE_DIR) + "/maps/grid.yaml")),
        homes(spreadHomeBases(graph, 10)) {}
  FleetDomain domain(double robot_speed, double weight) const {
    FleetParams p;
    p.robot_speed = robot_speed;
    p.utility_weight = weight;
    return FleetDomain(graph, visibility, p, homes);
  }
};

const GridFleet& gridFleet() {
  static const GridFleet fleet;
  return fleet;
}

}  // namespace

TEST(FleetSingleRobot, NormalisedTimeIsPersonOverRobotSpeedAndLossHasItsClosedForm) {
  const FleetDomain d = gridFleet().domain(0.5, 1.0);
  SingleRobotPlanner planner(d);
  const auto instances = randomFleetInstances(d.graph(), d.homeBases(), 60, 5);
  std::vector<double> normalised;
  for (const FleetInstance& inst : instances) {
    const FleetEpisodeResult r = runFleetEpisode(d, planner, inst);
    ASSERT_FALSE(r.capped) << inst.id;
    normalised.push_back(r.time / r.shortest_time);
    EXPECT_NEAR(r.time, d.pathDistance(inst.start, inst.goal) / 0.5, 1e-9) << inst.id;
    // The robot waits at its home base and leads from there: its task is delayed by the episode
    // and the longer way back, u (T + (d(goal, task) - d(start, task)) / v).
    const FleetState start = d.startState(inst.start, inst.prev, inst.goal, inst.assigned, inst.task_seed);
    const VertexId task = start.robots[static_cast<size_t>(inst.assigned)].task_node;
    const double closed = r.time + (d.pathDistance(inst.goal, task) - d.pathDistance(inst.start, task)) / 0.5;
    EXPECT_NEAR(r.utility_loss, closed, 1e-9) << inst.id;
    EXPECT_NEAR(r.reward, -(r.time + r.utility_loss), 1e-9);
  }
  const SampleStats stats = sampleStats(normalised);
  EXPECT_NEAR(stats.mean, 2.0, 0.01);
}

TEST(FleetSingleRobot, RolloutEqualsSteppingTheWholeFleet) {
  const GridFleet& fleet = gridFleet();
  int compared = 0, long_ones = 0;
  for (double speed : {0.3, 0.5, 1.0}) {
    const FleetDomain d = fleet.domain(speed, 1.0);
    SingleRobotPlanner planner(d);
    std::mt19937_64 scramble(3);
    for (const FleetInstance& inst : randomFleetInstances(d.graph(), d.homeBases(), 20, 9)) {
      // A state away from the start: a few random moves with two robots sent off elsewhere.
      FleetState s = d.startState(inst.start, inst.prev, inst.goal, -1, inst.task_seed);
      s.robots[static_cast<size_t>(inst.assigned)].help_node = d.graph().adjacentNodes(inst.start)[0];
      s.robots[(static_cast<size_t>(inst.assigned) + 1) % 10].help_node = inst.goal;
      for (int k = 0; k < 3 && !d.isTerminal(s); ++k) d.wait(s, scramble);
      if (d.isTerminal(s)) continue;
      const double end = s.time + 150.0;
      std::mt19937_64 a(inst.person_seed), b(inst.person_seed);
      const double fast = singleRobotRollout(d, s, end, a);
      double full = 0.0;
      while (!d.isTerminal(s) && s.time < end) full += d.apply(s, planner.decide(s), b).reward;
      EXPECT_NEAR(fast, full, 1e-9 * std::max(1.0, std::fabs(full))) << inst.id << " at " << speed << " m/s";
      ++compared;
      long_ones += full < -30.0 ? 1 : 0;
    }
  }
  EXPECT_GE(compared, 40);
  EXPECT_GE(long_ones, 10);  // rollouts that chase the person a while, not only a lead
}

TEST(FleetHeuristic, RolloutEqualsSteppingTheFleetWithTheHeuristic) {
  const GridFleet& fleet = gridFleet();
  int compared = 0, helped = 0;
  for (double speed : {0.3, 0.5, 1.0}) {
    const FleetDomain d = fleet.domain(speed, 1.0);
    HeuristicPlanner planner(d);
    std::mt19937_64 scramble(4);
    for (const FleetInstance& inst : randomFleetInstances(d.graph(), d.homeBases(), 20, 11)) {
      // A state inside a search: a few random moves, one robot sent to the person's
      // neighbour and one to the goal (the heuristic releases what is of no use).
      FleetState s = d.startState(inst.start, inst.prev, inst.goal, -1, inst.task_seed);
      s.robots[static_cast<size_t>(inst.assigned)].help_node = d.graph().adjacentNodes(inst.start)[0];
      s.robots[(static_cast<size_t>(inst.assigned) + 1) % 10].help_node = inst.goal;
      for (int k = 0; k < 2 && !d.isTerminal(s); ++k) d.wait(s, scramble);
      if (d.isTerminal(s)) continue;
      const double end = s.time + 150.0;
      std::mt19937_64 a(inst.person_seed), b(inst.person_seed);
      const double rollout = heuristicRollout(d, s, end, a);
      double full = 0.0;
      int assigns = 0;
      while (!d.isTerminal(s) && s.time < end) {
        const FleetAction action = planner.decide(s);
        assigns += action.type == FleetActionType::AssignRobot ? 1 : 0;
        full += d.apply(s, action, b).reward;
      }
      EXPECT_NEAR(rollout, full, 1e-9 * std::max(1.0, std::fabs(full))) << inst.id << " at " << speed << " m/s";
      ++compared;
      helped += assigns > 0 ? 1 : 0;
    }
  }
  EXPECT_GE(compared, 40);
  EXPECT_GE(helped, 10);  // rollouts in which the heuristic sends helpers, not only a lead
}

TEST(FleetPlanners, RestrictedActionSet) {
  const Graph g = gridGraph();
  const FleetDomain d(g, VisibilityTable(g, freeGrid(60)), FleetParams{}, {0, 8});
  FleetState s = d.startState(0, 1, 8, 0, 3);
  // Robot 0 stands with the person unused: no WAIT; DIRECT / LEAD toward 1 and 3; robot 1 (4 s
  // away from 4, which the person reaches in 4 s) may be sent only where it arrives in time.
  auto actions = restrictedActions(d, s);
  auto has = [&](const FleetAction& a) { return std::find(actions.begin(), actions.end(), a) != actions.end(); };
  EXPECT_FALSE(has(FleetAction{}));
  EXPECT_TRUE(has(FleetAction{FleetActionType::DirectPerson, 0, 3}));
  EXPECT_TRUE(has(FleetAction{FleetActionType::LeadPerson, 0, 1}));
  EXPECT_TRUE(has(FleetAction{FleetActionType::ReleaseRobot, 0, kNoVertex}));
  EXPECT_TRUE(has(FleetAction{FleetActionType::AssignRobot, 1, 8}));
  EXPECT_FALSE(has(FleetAction{FleetActionType::AssignRobot, 1, 1}));  // 12 s away, the person 2 s
  EXPECT_EQ(assignableRobot(d, s, 1), -1);
  // After DIRECT only the release of that robot; then no ASSIGN back to the node released from.
  d.applyInstant(s, FleetAction{FleetActionType::DirectPerson, 0, 3});
  actions = restrictedActions(d, s);
  ASSERT_EQ(actions.size(), 1u);
  EXPECT_EQ(actions[0], (FleetAction{FleetActionType::ReleaseRobot, 0, kNoVertex}));
  d.applyInstant(s, actions[0]);
  actions = restrictedActions(d, s);
  EXPECT_TRUE(has(FleetAction{}));
  for (const FleetAction& a : actions) EXPECT_FALSE(a.type == FleetActionType::AssignRobot && a.node == 0);
  // After LEAD only WAIT.
  FleetState t = d.startState(0, 1, 8, 0, 3);
  d.applyInstant(t, FleetAction{FleetActionType::LeadPerson, 0, 1});
  EXPECT_EQ(restrictedActions(d, t), (std::vector<FleetAction>{FleetAction{}}));
}

TEST(FleetHeuristic, DecisionPointsAlongTheShortestPath) {
  const Graph g = gridGraph();
  const FleetDomain d(g, VisibilityTable(g, freeGrid(60)), FleetParams{}, {0, 8});
  const HeuristicPlanner h(d);
  // 0 -> 1 toward 8: straight on to 2, left at 2 to 5, straight on to 8: no decision point.
  EXPECT_EQ(h.decisionPoint(0, 1, 8), kNoVertex);
  // 0 -> 1 toward 7: at 1 the person would go straight on to 2, the way is left to 4.
  EXPECT_EQ(h.decisionPoint(0, 1, 7), 1);
  // A step off the shortest path (0 -> 3 when the way to 8 is through 1): that node.
  EXPECT_EQ(h.decisionPoint(0, 3, 8), 3);
  PersonState p;
  p.node = 4;
  p.prev_node = 3;
  EXPECT_EQ(h.likelyNext(p), 5);
}

TEST(FleetPlanners, EveryPlannerFinishesItsEpisodes) {
  const GridFleet& fleet = gridFleet();
  for (double weight : {0.0, 1.0}) {
    const FleetDomain d = fleet.domain(0.5, weight);
    SingleRobotPlanner single(d);
    HeuristicPlanner heuristic(d);
    UctParams params;
    params.rollouts = 50;
    UctPlanner uct(d, params, 1);
    params.heuristic_rollout = true;
    UctPlanner uct_heuristic(d, params, 1);
    for (const FleetInstance& inst : randomFleetInstances(d.graph(), d.homeBases(), 5, 2)) {
      for (FleetPlanner* planner : std::vector<FleetPlanner*>{&single, &heuristic, &uct, &uct_heuristic}) {
        const FleetEpisodeResult r = runFleetEpisode(d, *planner, inst);
        EXPECT_GT(r.steps, 0) << planner->name();
        EXPECT_GE(r.utility_loss, -1e-9) << planner->name();
        EXPECT_NEAR(r.reward, -(r.time + weight * r.utility_loss), 1e-6) << planner->name();
      }
    }
  }
}

TEST(FleetUct, FixedRolloutsAreReproducible) {
  const FleetDomain d = gridFleet().domain(0.5, 1.0);
  const auto instances = randomFleetInstances(d.graph(), d.homeBases(), 3, 4);
  for (int threads : {1, 2}) {
    UctParams params;
    params.rollouts = 100;
    params.threads = threads;
    for (const FleetInstance& inst : instances) {
      UctPlanner a(d, params, 17), b(d, params, 17);
      std::vector<std::pair<FleetAction, FleetStep>> ta, tb;
      const FleetEpisodeResult ra = runFleetEpisode(d, a, inst, 1000, &ta);
      const FleetEpisodeResult rb = runFleetEpisode(d, b, inst, 1000, &tb);
      ASSERT_EQ(ta.size(), tb.size());
      for (size_t i = 0; i < ta.size(); ++i) EXPECT_EQ(ta[i].first, tb[i].first) << i;
      EXPECT_EQ(ra.reward, rb.reward);
      EXPECT_EQ(a.lastStats().simulations, 100u);
    }
  }
}

TEST(FleetUct, NotWorseThanSingleRobotOnPairedInstances) {
  const FleetDomain d = gridFleet().domain(0.5, 1.0);
  SingleRobotPlanner single(d);
  UctParams params;
  params.rollouts = 200;
  UctPlanner uct(d, params, 3);
  std::vector<double> single_reward, uct_reward;
  for (const FleetInstance& inst : randomFleetInstances(d.graph(), d.homeBases(), 30, 8)) {
    single_reward.push_back(runFleetEpisode(d, single, inst).reward);
    uct_reward.push_back(runFleetEpisode(d, uct, inst).reward);
  }
  const double single_mean = sampleStats(single_reward).mean, uct_mean = sampleStats(uct_reward).mean;
  const TTestResult t = pairedTTest(uct_reward, single_reward);
  // Not worse: UCT's mean reward at least SingleRobot's (it can always lead as SingleRobot does).
  EXPECT_GE(uct_mean, single_mean) << "t " << t.t << " p " << t.p;
  std::cout << "UCT " << uct_mean << " SingleRobot " << single_mean << " t " << t.t << " p " << t.p << "\n";
}

TEST(FleetUct, TreeIsKeptAcrossDecisions) {
  const FleetDomain d = gridFleet().domain(0.5, 1.0);
  const FleetInstance inst = randomFleetInstances(d.graph(), d.homeBases(), 1, 4)[0];
  UctParams params;
  params.rollouts = 300;
  UctPlanner uct(d, params, 5);
  FleetState s = d.startState(inst.start, inst.prev, inst.goal, inst.assigned, inst.task_seed);
  std::mt19937_64 rng(inst.person_seed);
  const FleetAction first = uct.decide(s);
  const size_t nodes_first = uct.lastStats().nodes;  // at most one per simulation and the root
  EXPECT_LE(nodes_first, 301u);
  EXPECT_NE(first.type, FleetActionType::Wait);  // a robot stands with the person unused
  d.apply(s, first, rng);
  uct.observe(first, s);
  uct.decide(s);
  // The subtree below the first action was kept: more nodes than 300 simulations add to a new tree.
  EXPECT_GT(uct.lastStats().nodes, 301u);
  // reset() drops it.
  uct.reset();
  uct.decide(s);
  EXPECT_LE(uct.lastStats().nodes, 301u);
}
