// bench_fleet: the fleet domain's tree search (docs/fleet.md). On the project's grid map (10
// robots spread over it) and on the paper's map3 with the authors' 10 home bases (read from
// ../shared/reference when present, skipped with a message otherwise): SingleRobot rollouts per
// second on one thread (the target: 500,000), UCT simulations per second per thread (tree
// descent, expansion and rollout), and seconds per decision with a fixed rollout count on 1
// and 2 threads. Robots at 0.5 m/s, utility weight 1, horizon 150 s.
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "../reference_data.h"
#include "bench_util.h"
#include "multi_robot_guidance/fleet/fleet_experiment.h"
#include "multi_robot_guidance/fleet/fleet_planners.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"

using namespace mrg;
using namespace mrg_bench;

namespace {

struct Case {
  std::string name, map, graph;
  std::vector<VertexId> homes;  // empty: 10 spread over the graph
};

// Start states of 50 instances and the states after each one's first few SingleRobot steps:
// where rollouts begin in a search.
std::vector<FleetState> rolloutStates(const FleetDomain& d) {
  std::vector<FleetState> states;
  SingleRobotPlanner single(d);
  std::mt19937_64 rng(5);
  for (const FleetInstance& inst : randomFleetInstances(d.graph(), d.homeBases(), 50, 1)) {
    FleetState s = d.startState(inst.start, inst.prev, inst.goal, inst.assigned, inst.task_seed);
    states.push_back(s);
    for (int k = 0; k < 3 && !d.isTerminal(s); ++k) {
      d.apply(s, FleetAction{}, rng);  // on their own for a while: the robot has to catch up
      if (!d.isTerminal(s)) states.push_back(s);
    }
  }
  return states;
}

}  // namespace

int main() {
  namespace fs = std::filesystem;
  std::vector<Case> cases = {{"grid (project)", "maps/grid.yaml", "maps/graphs/grid.yaml", {}}};
  const std::string reference = mrg_test::referenceDir();
  if (fs::exists(reference + "/graphs/map3.yaml")) {
    cases.push_back({"map3 (paper)", reference + "/maps/map3.yaml", reference + "/graphs/map3.yaml",
                     {27, 25, 23, 37, 36, 45, 13, 42, 43, 8}});
  } else {
    std::printf("(%s: map3 skipped)\n\n", mrg_test::referenceMissing(reference + "/graphs/map3.yaml").c_str());
  }
  const int decision_rollouts = 2000;
  std::printf("Fleet domain, 10 robots at 0.5 m/s, utility weight 1, horizon 150 s. Rollouts: SingleRobot from the "
              "start states of 50 instances and from the states after their first 3 unguided moves, median of 5 "
              "runs of 200,000, one thread. UCT: simulations per second of thread CPU time in the first decision of "
              "each of 20 instances (restricted action set, tree lookups by abstract state, SingleRobot rollouts); "
              "seconds per decision with %d simulations (mean CPU, median wall over those decisions).\n\n",
              decision_rollouts);
  std::printf("| map | V / E | rollouts/s (1 thread, CPU) | mean rollout steps | UCT simulations/s (1 thread, CPU) | "
              "s per decision, 1 thread (CPU / wall) | s per decision, 2 threads (wall) | mean edge time at 1 m/s (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    try {
      const Graph graph = loadGraphYaml(c.graph);
      const OccupancyGrid grid = loadMap(c.map);
      const std::vector<VertexId> homes = c.homes.empty() ? spreadHomeBases(graph, 10) : c.homes;
      FleetParams params;
      const FleetDomain d(graph, VisibilityTable(graph, grid), params, homes);
      const std::vector<FleetState> states = rolloutStates(d);
      const int rollouts = 200000;
      double sink = 0.0;
      const Measured rollout = measure("rollouts " + c.name, 5, [&](benchmark::State&) {
        std::mt19937_64 rng(7);
        for (int i = 0; i < rollouts; ++i) {
          const FleetState& s = states[static_cast<size_t>(i) % states.size()];
          sink += singleRobotRollout(d, s, s.time + 150.0, rng);
        }
      });
      benchmark::DoNotOptimize(sink);
      // Rollout length: WAIT steps of a SingleRobot episode from each state, by stepping it.
      double steps = 0.0;
      {
        SingleRobotPlanner single(d);
        std::mt19937_64 rng(7);
        for (FleetState s : states) {
          const double end = s.time + 150.0;
          while (!d.isTerminal(s) && s.time < end) {
            const FleetAction a = single.decide(s);
            d.apply(s, a, rng);
            steps += a.type == FleetActionType::Wait ? 1 : 0;
          }
        }
        steps /= static_cast<double>(states.size());
      }
      double decision[2] = {0, 0};
      double decision_cpu = 0.0;  // thread CPU seconds per decision on 1 thread (the machine may be shared)
      const auto decision_instances = randomFleetInstances(graph, homes, 20, 3);
      for (int threads : {1, 2}) {
        UctParams uct;
        uct.rollouts = decision_rollouts;
        uct.threads = threads;
        std::vector<double> seconds;
        const Measured m = measure("uct decisions " + c.name, 1, [&](benchmark::State&) {
          for (const FleetInstance& inst : decision_instances) {
            UctPlanner planner(d, uct, 11);
            const FleetState s = d.startState(inst.start, inst.prev, inst.goal, inst.assigned, inst.task_seed);
            planner.decide(s);
            seconds.push_back(planner.lastStats().seconds);
          }
        });
        decision[threads - 1] = median(seconds);
        if (threads == 1) decision_cpu = m.medianCpu() / static_cast<double>(decision_instances.size());
      }
      const double simulations_per_second = decision_rollouts / decision_cpu;
      double edge_sum = 0.0;
      size_t edges = 0;
      for (VertexId u = 0; u < static_cast<VertexId>(graph.numVertices()); ++u) {
        for (VertexId w : graph.adjacentNodes(u)) {
          edge_sum += euclidDist(graph, u, w);
          ++edges;
        }
      }
      std::printf("| %s | %zu / %zu | %.0f | %.1f | %.0f | %.4f / %.4f | %.4f | %.2f |\n", c.name.c_str(),
                  graph.numVertices(), graph.numEdges(), rollouts / rollout.medianCpu(), steps, simulations_per_second,
                  decision_cpu, decision[0], decision[1], edge_sum / static_cast<double>(edges));
    } catch (const std::exception& e) {
      std::printf("| %s | error: %s | | | | | | |\n", c.name.c_str(), e.what());
    }
  }
  std::printf("\nThe real-time budget of a decision (budget factor 1) is the person's edge time, so at these rates "
              "a decision gets (edge time x simulations/s) simulations per thread. Peak resident memory: %.1f MB.\n",
              peakMegabytes());
  return 0;
}
