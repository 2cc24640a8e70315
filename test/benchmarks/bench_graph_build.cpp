// Benchmark of the whole graph builder (buildTopologicalGraph with the shipped defaults) per map:
// median of 5 runs, the time of its stages, and the peak memory of a process that loads the map
// and builds it 5 times (each map runs in its own forked process, so peaks do not mix).
//
// Usage: bench_graph_build [MAP.yaml ...]
// Without arguments: the paper's maps in ../shared/reference/maps/ (when present) and the
// project's maps/{grid,barricades,open_spaces,fig1}.yaml that exist, relative to the working
// directory (make bench runs it from the repository root).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "../reference_data.h"
#include "bench_util.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace {

using mrg_bench::Clock;
using mrg_bench::Measured;
constexpr int kRuns = 5;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Runs in the child: prints one table row.
int benchmarkMap(const std::string& path) {
  try {
    const auto load_start = Clock::now();
    const mrg::OccupancyGrid grid = mrg::loadMap(path);
    const double load = seconds(load_start, Clock::now());
    // Stage ends, in the order buildTopologicalGraph reports them.
    const std::vector<std::string> marks = {"voronoi", "regions", "G3", "G4"};
    mrg::GraphBuildResult result;
    // Google Benchmark: kRuns builds, wall and process CPU time (all threads); the stages are
    // timed inside each run from the builder's progress lines, as counters.
    const Measured m = mrg_bench::measure("graph build " + path, kRuns, [&](benchmark::State& state) {
      std::vector<Clock::time_point> at;
      size_t next = 0;
      const auto start = Clock::now();
      result = mrg::buildTopologicalGraph(grid, mrg::GraphBuilderParams{}, [&](const std::string& line) {
        if (next < marks.size() && line.rfind(marks[next], 0) == 0) {
          at.push_back(Clock::now());
          ++next;
        }
      });
      const auto end = Clock::now();
      if (at.size() != marks.size()) throw std::runtime_error("unexpected progress lines");
      state.counters["voronoi"] = seconds(start, at[0]);
      state.counters["regions"] = seconds(at[0], at[1]);
      state.counters["passes_1_3"] = seconds(at[1], at[2]);
      state.counters["nudge"] = seconds(at[2], at[3]);
      state.counters["rest"] = seconds(at[3], end);
    }, /*process_cpu=*/true);
    std::printf("| %s | %d x %d | %zu / %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n",
                path.c_str(), grid.width, grid.height, result.graph.numVertices(),
                result.graph.numEdges(), m.medianWall(), m.medianCpu(), load, m.medianCounter("voronoi"),
                m.medianCounter("regions"), m.medianCounter("passes_1_3"), m.medianCounter("nudge"),
                m.medianCounter("rest"), mrg_bench::peakMegabytes());
    return 0;
  } catch (const std::exception& e) {
    std::printf("| %s | error: %s | | | | | | | | | | |\n", path.c_str(), e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> maps(argv + 1, argv + argc);
  if (maps.empty()) {
    for (const char* name : {"map1", "map2", "map3", "fig1"}) {
      const std::string p = mrg_test::referenceDir() + "/maps/" + name + ".yaml";
      if (std::filesystem::exists(p)) maps.push_back(p);
    }
    if (maps.empty()) std::printf("(paper maps not found in %s/maps (MRG_REFERENCE_DIR): skipped)\n\n", mrg_test::referenceDir().c_str());
    for (const char* name : {"grid", "barricades", "open_spaces", "fig1"}) {
      const std::string p = std::string("maps/") + name + ".yaml";
      if (std::filesystem::exists(p)) maps.push_back(p);
    }
  }
  if (maps.empty()) {
    std::fprintf(stderr, "bench_graph_build: no maps given or found (run from the repository root)\n");
    return 1;
  }
  std::printf("Graph building with the default parameters, median of %d runs per map (s): wall time, "
              "process CPU time (all threads), then the stages (wall): distance transform + Voronoi, "
              "critical points + regions, G0 + passes 1-3, pass 4 (nudge), pass 5 + largest component. "
              "Map loading is not in the total. Peak RSS: the process that loaded the map and built it "
              "%d times.\n\n",
              kRuns, kRuns);
  std::printf("| map | cells | V / E | total | CPU | load | voronoi | regions | passes 1-3 | nudge | pass 5 | peak MB |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  int failures = 0;
  for (const std::string& path : maps) {
    const pid_t child = fork();
    if (child == 0) {
      const int rc = benchmarkMap(path);
      std::fflush(stdout);
      _exit(rc);
    }
    int status = 0;
    if (child < 0 || waitpid(child, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
