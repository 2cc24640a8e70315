// bench_evaluate: the evaluate tool (Experiment 1) as a whole process on maps/fig1 with
// 10,000 and 1,000,000 random instances (seed 0, robots 1..5, VI and heuristic, 2 threads, no
// plot): wall time and the process's peak resident memory (wait4's ru_maxrss), which must not
// grow with the instance count (the runs go to a scratch file and the rows are streamed; when
// the whole CSV was built in memory, 1,000,000 instances peaked at 1039 MB). Runs the evaluate
// executable beside this program (or the one given as the first argument), once per count:
// each run is a whole job of minutes, and ru_maxrss needs a fresh process.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_util.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/topological_map.h"

extern char** environ;

using namespace mrg_bench;

namespace {

struct ProcessRun {
  int status = -1;
  double wall_seconds = 0.0;
  double peak_megabytes = 0.0;
};

// Runs `args` (args[0] the program) with stdout and stderr to /dev/null; its exit status,
// wall time and peak resident memory.
ProcessRun runProcess(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  ProcessRun run;
  const auto t0 = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) == 0) {
    rusage usage{};
    int status = 0;
    if (wait4(pid, &status, 0, &usage) == pid) {
      run.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      run.peak_megabytes = usage.ru_maxrss / 1024.0;  // KiB on Linux
    }
  }
  run.wall_seconds = secondsSince(t0);
  posix_spawn_file_actions_destroy(&actions);
  return run;
}

std::string evaluateExecutable(int argc, char** argv) {
  namespace fs = std::filesystem;
  if (argc > 1) return argv[1];
  std::error_code ec;
  return (fs::read_symlink("/proc/self/exe", ec).parent_path() / "evaluate").string();
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const std::string evaluate = evaluateExecutable(argc, argv);
  const std::string map = "maps/fig1.yaml";
  if (!fs::exists(map) || access(evaluate.c_str(), X_OK) != 0) {
    std::fprintf(stderr, "bench_evaluate: needs %s (run from the repository root) and the evaluate tool (%s)\n",
                 map.c_str(), evaluate.c_str());
    return 1;
  }
  const fs::path dir = fs::temp_directory_path() / ("bench_evaluate." + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string graph = (dir / "fig1_graph.yaml").string();
  mrg::saveGraphYaml(mrg::buildTopologicalGraph(mrg::loadMap(map), mrg::GraphBuilderParams{}).graph, graph);

  std::printf("`evaluate` (Experiment 1) as a whole process on %s: N random instances (seed 0) x robots "
              "1..5 x VI and heuristic, 2 threads, no plot; the peak resident memory of the process "
              "(it stays flat: the runs go to a scratch file and the rows are streamed; with the whole CSV "
              "built in memory, 1,000,000 instances peaked at 1039 MB).\n\n",
              map.c_str());
  std::printf("| instances | wall s | peak MB | instances.csv MB |\n|---|---|---|---|\n");
  int failed = 0;
  for (const int n : {10000, 1000000}) {
    const fs::path out = dir / ("n" + std::to_string(n));
    const ProcessRun run = runProcess({evaluate, "--map", map, "--graph", graph, "--num-instances", std::to_string(n),
                                       "--seed", "0", "--threads", "2", "--no-plot", "--out-dir", out.string()});
    if (run.status != 0) {
      std::fprintf(stderr, "bench_evaluate: evaluate with %d instances exited with status %d\n", n, run.status);
      failed = 1;
      continue;
    }
    std::error_code ec;
    const double csv_megabytes = static_cast<double>(fs::file_size(out / "instances.csv", ec)) / 1e6;
    std::printf("| %d | %.1f | %.0f | %.0f |\n", n, run.wall_seconds, run.peak_megabytes, csv_megabytes);
    std::fflush(stdout);
    fs::remove_all(out, ec);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return failed;
}
