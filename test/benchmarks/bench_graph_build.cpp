// Benchmark of the whole graph builder (buildTopologicalGraph with the shipped defaults) per map:
// median of 5 runs, the time of its stages, and the peak memory of a process that loads the map
// and builds it 5 times (each map runs in its own forked process, so peaks do not mix).
//
// Usage: bench_graph_build [MAP.yaml ...]
// Without arguments: the paper's maps in ../shared/reference/maps/ (when present) and the
// project's maps/{grid,barricades,open_spaces,fig1}.yaml that exist, relative to the working
// directory (make bench runs it from the repository root).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "../reference_data.h"
#include "bench_util.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace {

using mrg_bench::Clock;
using mrg_bench::median;
constexpr int kRuns = 5;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// CPU time of the whole process (all threads) so far, in seconds: less sensitive than wall time
// to other programs running on the machine.
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Runs in the child: prints one table row.
int benchmarkMap(const std::string& path) {
  try {
    const auto load_start = Clock::now();
    const mrg::OccupancyGrid grid = mrg::loadMap(path);
    const double load = seconds(load_start, Clock::now());
    // Stage ends, in the order buildTopologicalGraph reports them.
    const std::vector<std::string> marks = {"voronoi", "regions", "G3", "G4"};
    std::vector<double> total, cpu, voronoi, regions, passes_1_3, nudge, rest;
    mrg::GraphBuildResult result;
    for (int run = 0; run < kRuns; ++run) {
      std::vector<Clock::time_point> at;
      size_t next = 0;
      const double cpu_start = processCpuSeconds();
      const auto start = Clock::now();
      result = mrg::buildTopologicalGraph(grid, mrg::GraphBuilderParams{}, [&](const std::string& line) {
        if (next < marks.size() && line.rfind(marks[next], 0) == 0) {
          at.push_back(Clock::now());
          ++next;
        }
      });
      const auto end = Clock::now();
      if (at.size() != marks.size()) throw std::runtime_error("unexpected progress lines");
      total.push_back(seconds(start, end));
      cpu.push_back(processCpuSeconds() - cpu_start);
      voronoi.push_back(seconds(start, at[0]));
      regions.push_back(seconds(at[0], at[1]));
      passes_1_3.push_back(seconds(at[1], at[2]));
      nudge.push_back(seconds(at[2], at[3]));
      rest.push_back(seconds(at[3], end));
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("| %s | %d x %d | %zu / %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.1f |\n",
                path.c_str(), grid.width, grid.height, result.graph.numVertices(),
                result.graph.numEdges(), median(total), median(cpu), load, median(voronoi), median(regions), median(passes_1_3),
                median(nudge), median(rest), usage.ru_maxrss / 1024.0);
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
