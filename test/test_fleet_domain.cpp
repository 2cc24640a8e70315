// The fleet domain (fleet/fleet_domain.h) on the 3 x 3 grid graph: the human model against hand
// computations, robot motion along shortest paths, event-driven time, the utility-loss
// accounting of a WAIT and the task generation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "multi_robot_guidance/fleet/fleet_domain.h"

#include "guidance_test_graphs.h"

using namespace mrg;
using namespace mrg_test;

namespace {

// Robots with home bases 0 and 8 on the 3 x 3 grid (2 m edges), everything visible.
FleetDomain gridDomain(FleetParams params = {}) {
  const Graph g = gridGraph();
  return FleetDomain(g, VisibilityTable(g, freeGrid(60)), params, {0, 8});
}

PersonState person(VertexId node, VertexId prev, Assistance assistance = Assistance::None, VertexId toward = kNoVertex) {
  PersonState p;
  p.node = node;
  p.prev_node = prev;
  p.assistance = assistance;
  p.toward = toward;
  p.assisting_robot = assistance == Assistance::None ? -1 : 0;
  return p;
}

std::map<VertexId, double> asMap(const std::vector<MotionOutcome>& outcomes) {
  std::map<VertexId, double> m;
  for (const auto& o : outcomes) m[o.next] = o.probability;
  return m;
}

// 0.99 * w_i / sum w + 0.01 / 4 for the centre node 4 (edges to 1, 3, 5, 7), with w_i =
// exp(-d_i^2 / (2 var)) for the angles d (rad) to each of them, by id.
std::vector<double> handMixture(const std::vector<double>& d, double variance) {
  std::vector<double> w;
  double sum = 0.0;
  for (double x : d) {
    w.push_back(std::exp(-x * x / (2 * variance)));
    sum += w.back();
  }
  for (double& x : w) x = 0.99 * x / sum + 0.01 / 4;
  return w;
}

}  // namespace

TEST(FleetHumanModel, MatchesHandComputationsAndSumsToOne) {
  const FleetDomain d = gridDomain();
  // On their own, having come from 3 (heading +x): 5 straight on, 1 and 7 at pi/2, 3 behind.
  const auto own = asMap(d.humanMotion(person(4, 3)));
  const auto own_hand = handMixture({kPi / 2, kPi, 0.0, kPi / 2}, 0.1);
  // Directed toward 7 (arrow +y): 7 at 0, 3 and 5 at pi/2, 1 at pi.
  const auto directed = asMap(d.humanMotion(person(4, 3, Assistance::Directed, 7)));
  const auto directed_hand = handMixture({kPi, kPi / 2, kPi / 2, 0.0}, 0.05);
  const std::vector<VertexId> adj = {1, 3, 5, 7};
  for (size_t i = 0; i < adj.size(); ++i) {
    EXPECT_NEAR(own.at(adj[i]), own_hand[i], 1e-12) << adj[i];
    EXPECT_NEAR(directed.at(adj[i]), directed_hand[i], 1e-12) << adj[i];
  }
  EXPECT_NEAR(own.at(5), 0.99 / (1 + 2 * std::exp(-kPi * kPi / 0.8) + std::exp(-kPi * kPi / 0.2)) + 0.0025, 1e-12);
  // Led: where led; no heading (the start, prev == node): uniform.
  const auto led = asMap(d.humanMotion(person(4, 3, Assistance::Led, 1)));
  const auto none = asMap(d.humanMotion(person(4, 4)));
  for (VertexId v : adj) {
    EXPECT_EQ(led.at(v), v == 1 ? 1.0 : 0.0);
    EXPECT_DOUBLE_EQ(none.at(v), 0.25);
  }
  // Every distribution of every node sums to 1, and sampling follows it.
  for (VertexId v = 0; v < 9; ++v) {
    for (VertexId w : d.graph().adjacentNodes(v)) {
      for (const PersonState& p : {person(v, w), person(v, w, Assistance::Directed, w), person(v, v)}) {
        double sum = 0.0;
        std::map<VertexId, int> hits;
        const int draws = 20000;
        for (int k = 0; k < draws; ++k) ++hits[d.sampleNext(p, (k + 0.5) / draws)];
        for (const auto& o : d.humanMotion(p)) {
          sum += o.probability;
          EXPECT_NEAR(hits[o.next] / double(draws), o.probability, 1e-4);
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
      }
    }
  }
}

TEST(FleetDomain, ShortestPathTablesAndDetours) {
  const FleetDomain d = gridDomain();
  EXPECT_DOUBLE_EQ(d.pathDistance(0, 8), 8.0);
  EXPECT_EQ(d.nextHop(0, 8), 1);  // 1 and 3 tie: the lower id
  EXPECT_EQ(d.nextHop(0, 6), 3);
  EXPECT_EQ(d.nextHop(4, 4), 4);
  RobotState r;
  r.from = 0;
  r.to = 1;
  r.progress = 0.5;
  r.task_node = 0;
  r.task_utility = 1.0;
  EXPECT_DOUBLE_EQ(d.robotDistance(r, 2), 3.5);
  EXPECT_DOUBLE_EQ(d.robotDistance(r, 6), 4.5);  // back through 0
  // Detour to 2 and back to the task at 0: (3.5 + 4 - 0.5) / 0.5 m/s.
  EXPECT_DOUBLE_EQ(d.detourLoss(r, 2), 14.0);
}

TEST(FleetDomain, TabledShortestPathIsTheGraphsShortestPath) {
  // Every pair of the 3 x 3 grid, where most pairs have several shortest paths (the ties).
  const FleetDomain d = gridDomain();
  for (VertexId u = 0; u < 9; ++u) {
    for (VertexId v = 0; v < 9; ++v) EXPECT_EQ(d.shortestPath(u, v), shortestPath(d.graph(), u, v)) << u << " -> " << v;
  }
}

TEST(FleetDomain, RobotsDriveAlongShortestPathsAndWorkOnTheirTasks) {
  FleetParams params;
  params.task_hops_mean = 0.0;  // every task at the home base
  const FleetDomain d = gridDomain(params);
  RobotState r;
  r.from = r.to = r.home = 0;
  d.assignTask(r, 0, 0, 7);
  EXPECT_EQ(r.task_node, 0);
  EXPECT_EQ(r.task_count, 1);
  r.help_node = 2;
  d.advanceRobot(r, 0, 1.0, 7);  // 0.5 m toward 2, on the edge 0 -> 1
  EXPECT_EQ(r.from, 0);
  EXPECT_EQ(r.to, 1);
  EXPECT_DOUBLE_EQ(r.progress, 0.5);
  d.advanceRobot(r, 0, 5.0, 7);  // 2.5 m more: past 1, 1 m along 1 -> 2
  EXPECT_EQ(r.from, 1);
  EXPECT_EQ(r.to, 2);
  EXPECT_DOUBLE_EQ(r.progress, 1.0);
  d.advanceRobot(r, 0, 100.0, 7);  // arrives and waits there
  EXPECT_TRUE(r.atNode());
  EXPECT_EQ(r.from, 2);
  // Released: back to the task at 0 (4 m, 8 s), then 5 s of work; a new task after that.
  r.help_node = kNoVertex;
  d.advanceRobot(r, 0, 3.0, 7);  // turns to 1, 1.5 m along
  EXPECT_EQ(r.to, 1);
  EXPECT_DOUBLE_EQ(r.progress, 1.5);
  d.advanceRobot(r, 0, 7.0, 7);  // 0.5 m to 1, 2 m to 0 (5 s), then 2 s of work
  EXPECT_TRUE(r.atNode());
  EXPECT_EQ(r.from, 0);
  EXPECT_DOUBLE_EQ(r.task_time_left, 3.0);
  EXPECT_EQ(r.task_count, 1);
  d.advanceRobot(r, 0, 4.0, 7);  // finishes (3 s) and works 1 s on the next task, also at 0
  EXPECT_EQ(r.task_count, 2);
  EXPECT_DOUBLE_EQ(r.task_time_left, 4.0);
}

TEST(FleetDomain, WaitAdvancesTimeByTheEdgeAndChargesTheDetour) {
  FleetParams params;
  params.task_hops_mean = 0.0;
  const FleetDomain d = gridDomain(params);
  std::mt19937_64 rng(1);
  // The person at 0 (robot 0's home) with robot 0 sent to them; robot 1 at 8 works on its task.
  FleetState s = d.startState(0, 0, 8, 0, 3);
  EXPECT_EQ(s.robots[0].help_node, 0);
  EXPECT_EQ(s.robots[1].help_node, kNoVertex);
  // Led to 1: at the robot's 0.5 m/s, 4 s; the robot walks along and is 2 m from its task.
  d.applyInstant(s, FleetAction{FleetActionType::LeadPerson, 0, 1});
  FleetStep step = d.wait(s, rng);
  EXPECT_EQ(step.moved_to, 1);
  EXPECT_DOUBLE_EQ(step.duration, 4.0);
  EXPECT_DOUBLE_EQ(s.time, 4.0);
  EXPECT_EQ(s.person().node, 1);
  EXPECT_EQ(s.person().prev_node, 0);
  EXPECT_EQ(s.robots[0].from, 1);
  EXPECT_EQ(s.robots[0].help_node, 1);
  EXPECT_DOUBLE_EQ(step.utility_loss, 4.0 + 2.0 / 0.5);  // u (dt + (2 - 0) / v)
  EXPECT_DOUBLE_EQ(step.reward, -(4.0 + 8.0));
  EXPECT_DOUBLE_EQ(s.robots[1].task_time_left, 1.0);  // robot 1 worked 4 of its 5 s, lost nothing
  // Robot 1 sent to 5 (2 m away), the person walks on their own (2 m, 2 s at 1 m/s): robot 1
  // drives 1 m, 1 m further from its task; robot 0 waits at 1: 2 s lost.
  d.applyInstant(s, FleetAction{FleetActionType::AssignRobot, 1, 5});
  step = d.wait(s, rng);
  EXPECT_DOUBLE_EQ(step.duration, 2.0);
  EXPECT_DOUBLE_EQ(s.robots[1].progress, 1.0);
  EXPECT_DOUBLE_EQ(step.utility_loss, (2.0 + 1.0 / 0.5) + 2.0);
  // With utility weight 0 the same step costs only its time.
  FleetParams no_weight = params;
  no_weight.utility_weight = 0.0;
  const FleetDomain d0 = gridDomain(no_weight);
  FleetState s0 = d0.startState(0, 0, 8, 0, 3);
  d0.applyInstant(s0, FleetAction{FleetActionType::LeadPerson, 0, 1});
  step = d0.wait(s0, rng);
  EXPECT_DOUBLE_EQ(step.utility_loss, 8.0);
  EXPECT_DOUBLE_EQ(step.reward, -4.0);
}

TEST(FleetDomain, PreconditionsOfTheActions) {
  const FleetDomain d = gridDomain();
  FleetState s = d.startState(0, 1, 8, 0, 3);
  std::string why;
  EXPECT_TRUE(d.isApplicable(s, FleetAction{FleetActionType::DirectPerson, 0, 3}));
  EXPECT_FALSE(d.isApplicable(s, FleetAction{FleetActionType::DirectPerson, 0, 4}, &why));  // not adjacent
  EXPECT_NE(why.find("not adjacent"), std::string::npos);
  EXPECT_FALSE(d.isApplicable(s, FleetAction{FleetActionType::LeadPerson, 1, 1}, &why));  // robot 1 is at 8
  EXPECT_FALSE(d.isApplicable(s, FleetAction{FleetActionType::ReleaseRobot, 1, kNoVertex}));
  EXPECT_TRUE(d.isApplicable(s, FleetAction{FleetActionType::ReleaseRobot, 0, kNoVertex}));
  EXPECT_FALSE(d.isApplicable(s, FleetAction{FleetActionType::AssignRobot, 2, 4}));  // no robot 2
  EXPECT_THROW(d.applyInstant(s, FleetAction{FleetActionType::DirectPerson, 0, 4}), std::invalid_argument);
  // A released director's arrow stays in force; the robot remembers where it was released.
  d.applyInstant(s, FleetAction{FleetActionType::DirectPerson, 0, 3});
  d.applyInstant(s, FleetAction{FleetActionType::ReleaseRobot, 0, kNoVertex});
  EXPECT_EQ(s.person().assistance, Assistance::Directed);
  EXPECT_EQ(s.released_from, (std::vector<VertexId>{0}));
}

TEST(FleetDomain, TasksArePoissonHopsFromTheHomeBase) {
  const FleetDomain d = gridDomain();
  // From home 0 the vertices lie 0..4 hops away: {0}, {1, 3}, {2, 4, 6}, {5, 7}, {8}.
  const std::vector<int> ring_of = {0, 1, 2, 1, 2, 3, 2, 3, 4};
  const std::vector<double> ring_size = {1, 2, 3, 2, 1};
  std::vector<double> poisson = {1, 1, 0.5, 1.0 / 6, 1.0 / 24};  // e^-1 / k! up to the common factor
  double sum = 0.0;
  for (double p : poisson) sum += p;
  std::vector<int> hits(9, 0);
  const int draws = 40000;
  RobotState r;
  for (int k = 0; k < draws; ++k) {
    d.assignTask(r, 0, k, 11);
    ++hits[static_cast<size_t>(r.task_node)];
  }
  for (int v = 0; v < 9; ++v) {
    const double expected = poisson[static_cast<size_t>(ring_of[v])] / sum / ring_size[static_cast<size_t>(ring_of[v])];
    EXPECT_NEAR(hits[static_cast<size_t>(v)] / double(draws), expected, 0.01) << v;
  }
  // Task k of a robot depends on (seed, robot, k) alone.
  RobotState a, b;
  d.assignTask(a, 1, 5, 99);
  d.assignTask(b, 1, 5, 99);
  EXPECT_EQ(a.task_node, b.task_node);
  EXPECT_DOUBLE_EQ(a.task_time_left, 5.0);
  EXPECT_EQ(a.task_count, 6);
}

TEST(FleetDomain, SpreadHomeBasesAndBadInput) {
  const Graph g = gridGraph();
  EXPECT_EQ(spreadHomeBases(g, 3), (std::vector<VertexId>{0, 8, 2}));
  EXPECT_THROW(spreadHomeBases(g, 10), std::invalid_argument);
  EXPECT_THROW(FleetDomain(g, VisibilityTable(g, freeGrid(60)), FleetParams{}, {9}), std::invalid_argument);
  EXPECT_THROW(FleetParams::preset("aamas2017"), ParameterError);
  FleetParams p = FleetParams::preset("aamas2015");
  EXPECT_DOUBLE_EQ(p.robot_speed, 0.5);
  EXPECT_THROW(applyFlags(p.fields(), {"--robot-speed", "-1"}), ParameterError);
}

TEST(FleetDomain, RobotPositionLiesOnItsEdge) {
  const Graph g = gridGraph();  // vertex 0 at the origin, 1 two metres along +x
  RobotState r;
  r.from = r.to = 1;
  EXPECT_DOUBLE_EQ(robotPosition(g, r).x, g.position(1).x);
  r.from = 0;
  r.to = 1;
  r.progress = 0.5;
  const Point2 a = g.position(0), b = g.position(1);
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  EXPECT_NEAR(robotPosition(g, r).x, a.x + 0.5 / len * (b.x - a.x), 1e-12);
  EXPECT_NEAR(robotPosition(g, r).y, a.y + 0.5 / len * (b.y - a.y), 1e-12);
  r.progress = 10.0 * len;  // never beyond the edge's end
  EXPECT_NEAR(robotPosition(g, r).x, b.x, 1e-12);
  EXPECT_NEAR(robotPosition(g, r).y, b.y, 1e-12);
}
