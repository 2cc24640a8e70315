// bench_scale: how the guidance MDP grows with the building. Larger buildings are made at run
// time by scripts/make_building.py (the project's grid of corridors extended to more blocks,
// with barricades and halls) into a temporary folder; for each building, visibility range and
// robot count it reports the state count, the model build time, the time to solve one goal
// (median over several goals), the sweeps, and the peak memory.
//
// Every configuration runs in a child process (this program started again with --child-...),
// so its peak resident memory (getrusage of the child, ru_maxrss) is that configuration's alone.
//
// Usage: bench_scale [--sizes 7x6,10x9,14x13,20x19] [--ranges 15,30,inf] [--robots 1,2,3,5,10]
//                    [--goals 3] [--csv FILE] [--source-dir DIR] [--keep DIR] [--full]
//                    [--no-by-component]
//   --full      robots 1..10 on every building and range (about 8 minutes on 2 cores)
//   --no-by-component  whole-level Gauss-Seidel sweeps instead of the strongly-connected-component
//               order (the cost then grows as states x sweeps)
//   --csv FILE  also write the rows as CSV (for scripts/plot_scaling.py)
// Default: the four buildings (about 50, 100, 200, 400 vertices) x the three ranges x robots
// 1, 2, 3, 5, 10.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench_util.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/topological_map.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

using namespace mrg;
using mrg_bench::median;
using mrg_bench::secondsSince;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, sep)) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double parseRange(const std::string& text) {
  if (text == "inf" || text == "unlimited") return kInfinity;
  return std::stod(text);
}

std::string rangeText(double range) {
  if (std::isinf(range)) return "unlimited";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%g m", range);
  return buffer;
}

// ---- Child modes -------------------------------------------------------------------------------

// --child-build MAP OUT: builds the graph; prints "vertices edges seconds".
int childBuild(const std::string& map, const std::string& out) {
  const OccupancyGrid grid = loadMap(map);
  GraphBuilderParams params;
  params.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  const GraphBuildResult result = buildTopologicalGraph(grid, params);
  const double seconds = secondsSince(t0);
  saveGraphYaml(result.graph, out);
  std::printf("%zu %zu %.6f\n", result.graph.numVertices(), result.graph.numEdges(), seconds);
  return 0;
}

// --child-solve MAP GRAPH RANGE ROBOTS GOALS BY_COMPONENT: builds the model and solves GOALS goals
// one after another on one thread; prints one line of numbers (read back by the parent). Each
// goal's solve is timed by Google Benchmark (wall and thread CPU); the visibility table and the
// model are built once by the plain clock, as is the graph in childBuild: each configuration is
// a process of its own for its peak memory, and repeating the builds would multiply the sweep's
// run time (minutes) for figures that are not the subject of this table.
int childSolve(const std::string& map, const std::string& graph_path, double range, int robots, int goals,
               bool by_component) {
  const OccupancyGrid grid = loadMap(map);
  const Graph graph = loadGraphYaml(graph_path);
  ModelParams params;
  params.visibility_range = range;
  auto t0 = std::chrono::steady_clock::now();
  const VisibilityTable visibility(graph, grid, params.visibilityOptions());
  const double visibility_seconds = secondsSince(t0);
  double visible_sum = 0.0;
  for (size_t v = 0; v < graph.numVertices(); ++v) {
    visible_sum += static_cast<double>(visibility.visibleNodes(static_cast<VertexId>(v)).size() - 1);
  }
  t0 = std::chrono::steady_clock::now();
  const GuidanceModel model(graph, visibility, params, robots);
  const double model_seconds = secondsSince(t0);

  const size_t n = graph.numVertices();
  ValueIterationParams solver;
  solver.by_component = by_component;
  std::vector<double> solve_seconds, solve_cpu, sweeps, backups;
  for (int i = 0; i < goals; ++i) {
    // Goals spread over the ids (the builder numbers vertices across the building).
    const VertexId goal = static_cast<VertexId>((n * static_cast<size_t>(2 * i + 1)) / static_cast<size_t>(2 * goals));
    ValueIterationStats stats;
    const mrg_bench::Measured solve = mrg_bench::measure("solve goal " + std::to_string(goal), 1, [&](benchmark::State&) {
      stats = solveValueIteration(model, goal, solver).stats;
    });
    solve_cpu.push_back(solve.medianCpu());
    solve_seconds.push_back(solve.medianWall());
    sweeps.push_back(stats.sweeps);
    backups.push_back(stats.backups);
  }
  const size_t solution_bytes = model.numStates() * (sizeof(float) + sizeof(uint16_t));
  std::printf("%zu %zu %zu %.6f %.6f %.6f %.1f %.1f %.3f %zu %.6f\n", model.numStates(), model.numCombos(),
              model.memoryBytes(), visibility_seconds, model_seconds, median(solve_seconds), median(sweeps),
              median(backups), visible_sum / static_cast<double>(n), solution_bytes, median(solve_cpu));
  return 0;
}

// ---- Parent ------------------------------------------------------------------------------------

struct ChildResult {
  int status = -1;
  std::string out;
  double peak_mib = 0.0;
  double wall_seconds = 0.0;
};

std::string selfPath(const char* argv0) {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

// Runs `args` (args[0] the program) with stdout captured; peak memory from wait4's rusage.
ChildResult runChild(const std::vector<std::string>& args) {
  ChildResult r;
  int fds[2];
  if (pipe(fds) != 0) {
    r.out = "pipe failed";
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    std::perror("bench_scale: exec");
    _exit(127);
  }
  close(fds[1]);
  char buffer[4096];
  ssize_t got;
  while ((got = read(fds[0], buffer, sizeof(buffer))) > 0) r.out.append(buffer, static_cast<size_t>(got));
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall_seconds = secondsSince(t0);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.peak_mib = usage.ru_maxrss / 1024.0;  // KiB on Linux
  return r;
}

struct Building {
  std::string name;  // "20x19"
  int nx = 0, ny = 0;
  std::string map, graph;
  size_t vertices = 0, edges = 0;
  double build_seconds = 0.0, build_peak_mib = 0.0;
};

struct Row {
  std::string building;
  size_t vertices = 0;
  double range = 0.0;
  int robots = 0;
  size_t states = 0, combos = 0, model_bytes = 0, solution_bytes = 0;
  double visibility_seconds = 0, model_seconds = 0, solve_seconds = 0, solve_cpu = 0, sweeps = 0, backups = 0;
  double mean_visible = 0, peak_mib = 0;
  bool ok = false;
  std::string error;
};

void usage() {
  std::printf(
      "Usage: bench_scale [--sizes 7x6,10x9,14x13,20x19] [--ranges 15,30,inf] [--robots 1,2,3,5,10]\n"
      "                   [--goals 3] [--csv FILE] [--source-dir DIR] [--keep DIR] [--full] [--no-by-component]\n");
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (!args.empty() && args[0] == "--child-build" && args.size() == 3) return childBuild(args[1], args[2]);
    if (!args.empty() && args[0] == "--child-solve" && args.size() == 7) {
      return childSolve(args[1], args[2], parseRange(args[3]), std::stoi(args[4]), std::stoi(args[5]),
                        args[6] == "1");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scale child: %s\n", e.what());
    return 1;
  }

  std::vector<std::string> sizes = {"7x6", "10x9", "14x13", "20x19"};
  std::vector<double> ranges = {15.0, 30.0, kInfinity};
  std::vector<int> robots = {1, 2, 3, 5, 10};
  int goals = 3;
  bool by_component = true;
  std::string csv_path, source_dir, keep_dir;
  try {
    for (size_t i = 0; i < args.size(); ++i) {
      auto value = [&]() -> std::string {
        if (i + 1 >= args.size()) throw std::invalid_argument(args[i] + ": missing value");
        return args[++i];
      };
      if (args[i] == "--help" || args[i] == "-h") {
        usage();
        return 0;
      } else if (args[i] == "--sizes") {
        sizes = split(value(), ',');
      } else if (args[i] == "--ranges") {
        ranges.clear();
        for (const std::string& r : split(value(), ',')) ranges.push_back(parseRange(r));
      } else if (args[i] == "--robots") {
        robots.clear();
        for (const std::string& r : split(value(), ',')) robots.push_back(std::stoi(r));
      } else if (args[i] == "--full") {
        robots = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
      } else if (args[i] == "--no-by-component") {
        by_component = false;
      } else if (args[i] == "--goals") {
        goals = std::stoi(value());
      } else if (args[i] == "--csv") {
        csv_path = value();
      } else if (args[i] == "--source-dir") {
        source_dir = value();
      } else if (args[i] == "--keep") {
        keep_dir = value();
      } else {
        throw std::invalid_argument("unknown option '" + args[i] + "'");
      }
    }
    if (goals < 1) throw std::invalid_argument("--goals must be >= 1");
    for (int r : robots) {
      if (r < 1 || r > 10) throw std::invalid_argument("--robots: counts must be 1..10");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_scale: %s\n", e.what());
    usage();
    return 2;
  }

  // The building generator: --source-dir, $MRG_SOURCE_DIR, or the working directory (make bench
  // runs benchmarks from the repository root).
  if (source_dir.empty() && std::getenv("MRG_SOURCE_DIR")) source_dir = std::getenv("MRG_SOURCE_DIR");
  if (source_dir.empty()) source_dir = ".";
  const std::string generator = source_dir + "/scripts/make_building.py";
  if (!fs::exists(generator)) {
    std::printf("(scripts/make_building.py not found under '%s': skipped; run from the repository root or "
                "give --source-dir)\n",
                source_dir.c_str());
    return 0;
  }
  std::string work_dir;
  if (keep_dir.empty()) {
    char templ[] = "/tmp/bench_scale.XXXXXX";
    if (!mkdtemp(templ)) {
      std::perror("bench_scale: mkdtemp");
      return 1;
    }
    work_dir = templ;
  } else {
    fs::create_directories(keep_dir);
    work_dir = keep_dir;
  }
  const std::string self = selfPath(argv[0]);

  // Buildings and their graphs.
  std::vector<Building> buildings;
  for (const std::string& size : sizes) {
    Building b;
    b.name = size;
    if (std::sscanf(size.c_str(), "%dx%d", &b.nx, &b.ny) != 2 || b.nx < 1 || b.ny < 1) {
      std::fprintf(stderr, "bench_scale: --sizes: '%s' is not NXxNY\n", size.c_str());
      return 2;
    }
    b.map = work_dir + "/building_" + size + ".yaml";
    b.graph = work_dir + "/building_" + size + "_graph.yaml";
    const std::string command = "/usr/bin/python3 '" + generator + "' --blocks " + std::to_string(b.nx) + " " +
                                std::to_string(b.ny) + " --out '" + b.map + "'";
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "bench_scale: '%s' failed\n", command.c_str());
      return 1;
    }
    const ChildResult built = runChild({self, "--child-build", b.map, b.graph});
    if (built.status != 0 ||
        std::sscanf(built.out.c_str(), "%zu %zu %lf", &b.vertices, &b.edges, &b.build_seconds) != 3) {
      std::fprintf(stderr, "bench_scale: building the graph of %s failed (status %d)\n", b.map.c_str(), built.status);
      return 1;
    }
    b.build_peak_mib = built.peak_mib;
    buildings.push_back(b);
  }

  std::printf("Buildings (scripts/make_building.py --blocks NX NY: barricades 0.15, halls 0.05, seed 1, 0.1 m cells):\n\n");
  std::printf("| building | vertices | edges | graph build s | build peak MiB |\n|---|---|---|---|---|\n");
  for (const Building& b : buildings) {
    std::printf("| %s blocks | %zu | %zu | %.2f | %.0f |\n", b.name.c_str(), b.vertices, b.edges, b.build_seconds,
                b.build_peak_mib);
  }
  std::printf("\nOne goal solved by value iteration (exp1 model with the range set, epsilon 0.05 m, Gauss-Seidel "
              "by level%s, one thread); median over %d goals of the wall and the thread CPU time; backups per "
              "state = state backups / states; ns per backup from the CPU time; peak = the child process's "
              "maximum resident set (model build included).\n\n",
              by_component ? ", by strongly connected component" : ", whole-level sweeps (--no-by-component)", goals);
  std::printf("| vertices | range | robots | mean visible | states | model MiB | model build s | solve s | solve CPU s | "
              "sweeps | backups per state | ns per backup | peak MiB |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);

  std::vector<Row> rows;
  for (const Building& b : buildings) {
    for (double range : ranges) {
      for (int m : robots) {
        Row row;
        row.building = b.name;
        row.vertices = b.vertices;
        row.range = range;
        row.robots = m;
        const std::string range_arg = std::isinf(range) ? "inf" : std::to_string(range);
        const ChildResult solved =
            runChild({self, "--child-solve", b.map, b.graph, range_arg, std::to_string(m), std::to_string(goals),
                      by_component ? "1" : "0"});
        row.peak_mib = solved.peak_mib;
        if (solved.status == 0 &&
            std::sscanf(solved.out.c_str(), "%zu %zu %zu %lf %lf %lf %lf %lf %lf %zu %lf", &row.states, &row.combos,
                        &row.model_bytes, &row.visibility_seconds, &row.model_seconds, &row.solve_seconds,
                        &row.sweeps, &row.backups, &row.mean_visible, &row.solution_bytes, &row.solve_cpu) == 11) {
          row.ok = true;
          std::printf("| %zu | %s | %d | %.1f | %zu | %.1f | %.2f | %.3f | %.3f | %.0f | %.2f | %.1f | %.0f |\n",
                      row.vertices, rangeText(range).c_str(), m, row.mean_visible, row.states,
                      row.model_bytes / 1048576.0, row.visibility_seconds + row.model_seconds, row.solve_seconds,
                      row.solve_cpu, row.sweeps, row.states > 0 ? row.backups / static_cast<double>(row.states) : 0.0,
                      row.backups > 0 ? 1e9 * row.solve_cpu / row.backups : 0.0, row.peak_mib);
        } else {
          row.error = "child exit " + std::to_string(solved.status);
          std::printf("| %zu | %s | %d | - | - | - | - | failed (%s) | - | - | - | - | %.0f |\n", row.vertices,
                      rangeText(range).c_str(), m, row.error.c_str(), row.peak_mib);
        }
        std::fflush(stdout);
        rows.push_back(row);
      }
    }
  }

  if (!csv_path.empty()) {
    std::ostringstream csv;
    csv << "building,vertices,edges,range_m,robots,mean_visible,states,combos,model_bytes,solution_bytes,"
           "visibility_seconds,model_seconds,solve_seconds,solve_cpu_seconds,sweeps,backups,peak_mib,by_component\n";
    for (const Row& r : rows) {
      if (!r.ok) continue;
      size_t edges = 0;
      for (const Building& b : buildings) {
        if (b.name == r.building) edges = b.edges;
      }
      csv << r.building << "," << r.vertices << "," << edges << "," << (std::isinf(r.range) ? "inf" : std::to_string(r.range))
          << "," << r.robots << "," << r.mean_visible << "," << r.states << "," << r.combos << "," << r.model_bytes << ","
          << r.solution_bytes << "," << r.visibility_seconds << "," << r.model_seconds << "," << r.solve_seconds << ","
          << r.solve_cpu << "," << r.sweeps << "," << r.backups << "," << r.peak_mib << "," << (by_component ? 1 : 0)
          << "\n";
    }
    try {
      writeFileAtomically(csv_path, csv.str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_scale: %s\n", e.what());
      return 1;
    }
  }
  if (keep_dir.empty()) {
    std::error_code ec;
    fs::remove_all(work_dir, ec);
  }
  return 0;
}
