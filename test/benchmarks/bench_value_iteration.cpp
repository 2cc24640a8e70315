// bench_value_iteration: model construction and value iteration on the paper's maps (read from
// ../shared/reference when present), else on project maps that have a graph beside them
// (maps/NAME.yaml with maps/NAME_graph.yaml or maps/graphs/NAME.yaml), or on MAP GRAPH pairs
// given as arguments. Prints markdown tables: model build time, per-goal solve time (median
// over several goals) and sweeps with 5 robots, the same goal with plain Jacobi sweeps over all
// levels (the authors' scheme) for comparison, all goals on 2 threads, and peak memory.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "../reference_data.h"
#include "bench_util.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

using namespace mrg;
using namespace mrg_bench;

namespace {

struct Case {
  std::string name, map, graph;
};

std::vector<Case> findCases(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<Case> cases;
  for (int i = 1; i + 1 < argc; i += 2) {
    cases.push_back({fs::path(argv[i]).stem().string(), argv[i], argv[i + 1]});
  }
  if (!cases.empty()) return cases;
  const std::string reference = mrg_test::referenceDir();
  if (fs::is_directory(reference + "/graphs")) {
    for (const std::string name : {"map3", "map1"}) {
      cases.push_back({name + " (paper)", reference + "/maps/" + name + ".yaml", reference + "/graphs/" + name + ".yaml"});
    }
    return cases;
  }
  std::printf("(paper maps not found in %s (MRG_REFERENCE_DIR): using project maps with a graph)\n\n", reference.c_str());
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator("maps", ec)) {
    if (entry.path().extension() != ".yaml" || entry.path().stem().string().find("_graph") != std::string::npos) continue;
    const std::string stem = entry.path().stem().string();
    for (const std::string& graph : {"maps/" + stem + "_graph.yaml", "maps/graphs/" + stem + ".yaml"}) {
      if (fs::exists(graph, ec)) {
        cases.push_back({stem, entry.path().string(), graph});
        break;
      }
    }
  }
  std::sort(cases.begin(), cases.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<Case> cases = findCases(argc, argv);
  if (cases.empty()) {
    std::printf("(no map with a graph found: skipped. Give MAP.yaml GRAPH.yaml pairs as arguments.)\n");
    return 0;
  }
  const int robots = 5;
  const int build_runs = 5;
  const int goal_samples = 7;
  std::printf("Value iteration with %d robots (gamma 1, epsilon 0.05 m, floor -500 m); model build: median of "
              "%d runs; per goal: median over %d goals spread over the graph, one solve each (Gauss-Seidel by "
              "robotsLeft level and strongly connected component, the default; wall and thread CPU time); 'Jacobi all levels': the first of those goals with in_place and "
              "by_level off; all goals: every vertex as goal on 2 threads sharing one model.\n\n",
              robots, build_runs, goal_samples);
  std::printf("| map | V / E | states | model build s | model MB | per goal s wall / CPU (median) | sweeps min/med/max "
              "| sweep equivalents | Jacobi all levels s / sweeps | all goals, 2 threads s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Case& c : cases) {
    try {
      const OccupancyGrid grid = loadMap(c.map);
      const Graph graph = loadGraphYaml(c.graph);
      // Google Benchmark: the model build repeated, each goal's solve once (wall and thread CPU).
      const Measured build = measure("model build " + c.name, build_runs, [&](benchmark::State&) {
        const GuidanceModel m(graph, grid, ModelParams{}, robots);
        benchmark::DoNotOptimize(m.numStates());
      });
      const GuidanceModel model(graph, grid, ModelParams{}, robots);
      const size_t n = graph.numVertices();
      std::vector<double> solve_times, cpu_times, sweeps, equivalents;
      for (int i = 0; i < goal_samples && static_cast<size_t>(i) < n; ++i) {
        const VertexId goal = static_cast<VertexId>(i * n / static_cast<size_t>(goal_samples));
        ValueIterationStats stats;
        const Measured solve = measure("solve " + c.name + " goal " + std::to_string(goal), 1,
                                       [&](benchmark::State&) { stats = solveValueIteration(model, goal).stats; });
        solve_times.push_back(solve.medianWall());
        cpu_times.push_back(solve.medianCpu());
        sweeps.push_back(stats.sweeps);
        equivalents.push_back(stats.backups / static_cast<double>(model.numStates()));
      }
      // Measured once, by the solver's and a plain clock: one comparison solve, and one whole
      // parallel job over every goal (Google Benchmark's repetitions would only multiply their
      // run time; the per-goal figure above is the repeated measurement).
      ValueIterationParams jacobi;
      jacobi.in_place = false;
      jacobi.by_level = false;
      const ValueIterationSolution plain = solveValueIteration(model, 0, jacobi);

      std::vector<VertexId> goals(n);
      for (size_t v = 0; v < n; ++v) goals[v] = static_cast<VertexId>(v);
      std::atomic<size_t> solved{0};
      const auto t_all = Clock::now();
      solveGoalsInParallel(model, goals, ValueIterationParams{}, 2,
                           [&](VertexId, const ValueIterationSolution&) { ++solved; });
      const double all_seconds = secondsSince(t_all);

      std::sort(sweeps.begin(), sweeps.end());
      std::printf("| %s | %zu / %zu | %zu | %.3f | %.1f | %.3f / %.3f | %.0f / %.0f / %.0f | %.1f | %.2f / %d | %.2f (%zu goals) |\n",
                  c.name.c_str(), n, graph.numEdges(), model.numStates(), build.medianWall(),
                  model.memoryBytes() / 1e6, median(solve_times), median(cpu_times), sweeps.front(), median(sweeps), sweeps.back(),
                  median(equivalents), plain.stats.seconds, plain.stats.sweeps, all_seconds, solved.load());
    } catch (const std::exception& e) {
      std::printf("| %s | error: %s | | | | | | | | |\n", c.name.c_str(), e.what());
    }
  }
  std::printf("\nSweeps: per robotsLeft level those of its slowest cyclic component, summed over the levels; "
              "sweep equivalents: state backups / states.\n");
  std::printf("Per-goal memory: %d bytes per state (float value + uint16 action). Peak resident memory of "
              "this benchmark: %.1f MB.\n", 6, peakMegabytes());
  return 0;
}
