// bench_fleet: the fleet domain's tree search (docs/fleet.md). On the project's grid map (10
// robots spread over it) and on the paper's map3 with the authors' 10 home bases (read from
// ../shared/reference when present, skipped with a message otherwise): SingleRobot rollouts per
// second on one thread (the target: 500,000), UCT simulations per second per thread (tree
// descent, expansion and rollout), and seconds per decision with a fixed rollout count on 1
// and 2 threads. Robots at 0.5 m/s, utility weight 1, horizon 150 s. Then the mean reward of
// whole UCT episodes on 2 threads against the planning budget (budget factor 0.01, 0.05, 0.1, 0.5
// and 1 times the person's edge time, anytime planning as in real time) on map3 with the authors'
// home bases, else on the project's open-spaces map, and the paired difference of the rewards at
// 0.05 and 0.5 (the claim: within 2 %). A benchmark prints its figures and asserts none.
//
// Usage: bench_fleet [--full] [--budget-instances N]. Without --full (make bench: a few minutes)
// the budget table has budgets 0.01, 0.05, 0.1 and 0.5 on 3 instances; --full adds 1 and runs 30
// (about 2 hours: each decision plans for its budget in wall time).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "../reference_data.h"
#include "bench_util.h"
#include "multi_robot_guidance/experiment/statistics.h"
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

// Mean reward of UCT episodes on 2 threads against the budget factor, on `instances` paired
// instances of the map (seed 0), robots at 0.5 m/s, utility weight 1.
void budgetTable(const Case& c, const std::vector<double>& factors, int instances) {
  const Graph graph = loadGraphYaml(c.graph);
  const OccupancyGrid grid = loadMap(c.map);
  const std::vector<VertexId> homes = c.homes.empty() ? spreadHomeBases(graph, 10) : c.homes;
  const FleetDomain d(graph, VisibilityTable(graph, grid), FleetParams(), homes);
  const auto list = randomFleetInstances(graph, homes, instances, 0);
  std::printf("\nMean reward against the planning budget on %s: UCT on 2 threads planning each decision for "
              "F x the person's current edge time (wall clock, anytime), %d instances (seed 0, the same for every "
              "F), 10 robots at 0.5 m/s, utility weight 1. Per decision: simulations over both trees and wall "
              "seconds (means over the decisions).\n\n",
              c.name.c_str(), instances);
  std::printf("| budget factor F | mean reward | decisions per episode | simulations per decision | s per decision "
              "| capped |\n|---|---|---|---|---|---|\n");
  std::vector<std::vector<double>> rewards;
  for (double f : factors) {
    UctParams uct;
    uct.budget_factor = f;
    uct.threads = 2;
    std::vector<double> reward;
    double decisions = 0.0, simulations = 0.0, seconds = 0.0;
    int capped = 0;
    for (const FleetInstance& inst : list) {
      const std::unique_ptr<FleetPlanner> made = makeFleetPlanner("uct", d, uct, inst);
      UctPlanner& planner = static_cast<UctPlanner&>(*made);
      // runFleetEpisode with the planner's statistics after each of its decisions.
      struct Counting : FleetPlanner {
        UctPlanner* inner;
        double decisions = 0, simulations = 0, seconds = 0;
        std::string name() const override { return inner->name(); }
        FleetAction decide(const FleetState& s) override {
          const FleetAction a = inner->decide(s);
          decisions += 1;
          simulations += static_cast<double>(inner->lastStats().simulations);
          seconds += inner->lastStats().seconds;
          return a;
        }
        void observe(const FleetAction& a, const FleetState& after) override { inner->observe(a, after); }
        void reset() override { inner->reset(); }
      } counting;
      counting.inner = &planner;
      const FleetEpisodeResult r = runFleetEpisode(d, counting, inst);
      reward.push_back(r.reward);
      capped += r.capped ? 1 : 0;
      decisions += counting.decisions;
      simulations += counting.simulations;
      seconds += counting.seconds;
    }
    const SampleStats st = sampleStats(reward);
    std::printf("| %g | %.2f ± %.2f | %.1f | %.0f | %.4f | %d |\n", f, st.mean, st.standard_error,
                decisions / instances, simulations / decisions, seconds / decisions, capped);
    std::fflush(stdout);
    rewards.push_back(reward);
  }
  size_t at005 = factors.size(), at05 = factors.size();
  for (size_t i = 0; i < factors.size(); ++i) {
    if (factors[i] == 0.05) at005 = i;
    if (factors[i] == 0.5) at05 = i;
  }
  if (at005 == factors.size() || at05 == factors.size() || instances < 2) return;
  std::vector<double> diff;
  for (int i = 0; i < instances; ++i) diff.push_back(rewards[at005][i] - rewards[at05][i]);
  const SampleStats dst = sampleStats(diff);
  const double base = std::fabs(sampleStats(rewards[at05]).mean);
  const TTestResult t = pairedTTest(rewards[at005], rewards[at05]);
  std::printf("\nThe claim \"on 2 threads at 0.05 times the edge time a mean reward within 2 %% of that at 0.5 times\": "
              "paired difference (0.05 - 0.5) %.2f ± %.2f (SE), %.1f %% ± %.1f %% of the mean at 0.5 (paired t %.2f, "
              "p %.2g, %d instances): %s.\n",
              dst.mean, dst.standard_error, 100.0 * dst.mean / base, 100.0 * dst.standard_error / base, t.t, t.p,
              instances,
              std::fabs(dst.mean) <= 0.02 * base ? "the mean difference is within 2 %"
                                                 : "the mean difference is not within 2 %");
}

}  // namespace

int main(int argc, char** argv) {
  bool full = false;
  int budget_instances = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--full") == 0) {
      full = true;
    } else if (std::strcmp(argv[i], "--budget-instances") == 0 && i + 1 < argc && std::atoi(argv[i + 1]) > 0) {
      budget_instances = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "Usage: bench_fleet [--full] [--budget-instances N]\n");
      return 2;
    }
  }
  if (budget_instances == 0) budget_instances = full ? 30 : 3;
  namespace fs = std::filesystem;
  std::vector<Case> cases = {{"grid (project)", "maps/grid.yaml", "maps/graphs/grid.yaml", {}}};
  const std::string reference = mrg_test::referenceDir();
  // The budget table's map: map3 with the authors' home bases, else the project's open spaces.
  Case budget_case = {"the project's open-spaces map (map3 is not there)", "maps/open_spaces.yaml",
                      "maps/graphs/open_spaces.yaml", {}};
  if (fs::exists(reference + "/graphs/map3.yaml")) {
    cases.push_back({"map3 (paper)", reference + "/maps/map3.yaml", reference + "/graphs/map3.yaml",
                     {27, 25, 23, 37, 36, 45, 13, 42, 43, 8}});
    budget_case = cases.back();
    budget_case.name = "map3 (paper) with the authors' home bases 27 25 23 37 36 45 13 42 43 8";
  } else {
    std::printf("(%s: map3 skipped; the budget table runs on the project's open-spaces map)\n\n",
                mrg_test::referenceMissing(reference + "/graphs/map3.yaml").c_str());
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
              "a decision gets (edge time x simulations/s) simulations per thread.\n");
  std::vector<double> factors = {0.01, 0.05, 0.1, 0.5};
  if (full) factors.push_back(1.0);
  try {
    budgetTable(budget_case, factors, budget_instances);
  } catch (const std::exception& e) {
    std::printf("\nbudget table: error: %s\n", e.what());
  }
  if (!full) std::printf("\n(bench_fleet --full adds budget factor 1 and runs 30 instances.)\n");
  std::printf("\nPeak resident memory: %.1f MB.\n", peakMegabytes());
  return 0;
}
