// bench_pipeline: the whole job on each project map, as `make demo` runs it, in one table:
// graph build (median of 3), the guidance model, value iteration per goal (median over every
// goal) and for all goals on 2 threads, and Experiment 1 (1000 seeded instances x robots 1..5 x
// VI and heuristic, every VI solve included) with its episode rate; then the three evaluation
// maps' Experiment 1 in total (target: under 60 s on 2 cores). Peak memory is the process's
// high-water mark after each map (it only grows). Maps: maps/{grid,barricades,open_spaces,fig1}
// or the map YAML files given as arguments.
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "bench_util.h"
#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/topological_map.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

using namespace mrg;
using namespace mrg_bench;

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<std::string> maps;
  for (int i = 1; i < argc; ++i) maps.push_back(argv[i]);
  if (maps.empty()) {
    for (const char* name : {"grid", "barricades", "open_spaces", "fig1"}) {
      const std::string path = std::string("maps/") + name + ".yaml";
      if (fs::exists(path)) maps.push_back(path);
    }
  }
  if (maps.empty()) {
    std::fprintf(stderr, "bench_pipeline: no maps (run from the repository root or name MAP.yaml files)\n");
    return 1;
  }
  constexpr int kInstances = 1000;
  constexpr int kMaxRobots = 5;
  constexpr int kThreads = 2;
  std::printf("Whole pipeline per map with the shipped defaults: graph build (median of 3 runs), "
              "model with %d robots, value iteration per goal (median over all goals, one thread) "
              "and all goals on %d threads, Experiment 1 (%d instances x robots 1..%d x 2 policies, "
              "seed 0, VI solves included) on %d threads.\n\n",
              kMaxRobots, kThreads, kInstances, kMaxRobots, kThreads);
  std::printf("| map | cells | graph build s | V / E | states | VI per goal s | all goals s | "
              "Exp. 1 s | episodes/s | peak MB |\n|---|---|---|---|---|---|---|---|---|---|\n");
  double experiment_total = 0.0;
  for (const std::string& path : maps) {
    const OccupancyGrid grid = loadMap(path);
    // Google Benchmark: the graph build repeated, each goal's solve once (thread CPU).
    Graph graph;
    const Measured build = measure("graph build " + path, 3, [&](benchmark::State&) {
      graph = buildTopologicalGraph(grid, GraphBuilderParams{}).graph;
    });
    const GuidanceModel model(graph, grid, ModelParams{}, kMaxRobots);
    std::vector<VertexId> goals;
    for (VertexId v = 0; v < static_cast<VertexId>(graph.numVertices()); ++v) goals.push_back(v);
    std::vector<double> per_goal;
    for (VertexId goal : goals) {
      per_goal.push_back(measure("solve " + path + " goal " + std::to_string(goal), 1, [&](benchmark::State&) {
                           benchmark::DoNotOptimize(solveValueIteration(model, goal).stats.sweeps);
                         }).medianCpu());
    }
    // Measured once by the clock: the whole parallel job over every goal and the whole
    // Experiment 1 (each takes as long as all the per-goal solves; repeating them would only
    // multiply the program's run time).
    const auto t_all = Clock::now();
    solveGoalsInParallel(model, goals, ValueIterationParams{}, kThreads,
                         [](VertexId, const ValueIterationSolution&) {});
    const double all_goals = secondsSince(t_all);
    Experiment1Options options;
    options.last_robot_count = kMaxRobots;
    options.threads = kThreads;
    const auto instances = randomInstances(graph, kInstances, 0);
    const auto t_exp = Clock::now();
    const Experiment1Result result = runExperiment1(model, instances, options);
    const double experiment = secondsSince(t_exp);
    const std::string name = fs::path(path).stem().string();
    if (name != "fig1") experiment_total += experiment;
    const double episodes = 2.0 * kMaxRobots * static_cast<double>(result.runs.size());
    std::printf("| %s | %d x %d | %.3f | %zu / %zu | %zu | %.4f | %.2f | %.2f | %.0f | %.0f |\n",
                name.c_str(), grid.width, grid.height, build.medianWall(), graph.numVertices(),
                graph.numEdges(), model.numStates(), median(per_goal), all_goals, experiment,
                episodes / experiment, peakMegabytes());
    std::fflush(stdout);
  }
  std::printf("\nExperiment 1 on the evaluation maps (all but fig1) in total: %.1f s (target < 60 s).\n",
              experiment_total);
  return 0;
}
