// evaluate: problem instances on a map + graph -> per-instance results of the guidance policies.
//
// --expected-only: the value-iteration expected distance (minus V of the start state) for every
// instance and k = 1 .. --max-robots robots, from ONE solve per goal with maxRobots = --max-robots
// (goals solved once each, in parallel over --threads), as the authors' vi_expected_k.
// Every ModelParams and ValueIterationParams field is a flag, generated from their fields().
//
// Exit codes: 0 done, 1 an input or the output failed (nothing written), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "multi_robot_guidance/atomic_file.h"
#include "multi_robot_guidance/experiment.h"
#include "multi_robot_guidance/graph_io.h"
#include "multi_robot_guidance/guidance_model.h"
#include "multi_robot_guidance/map_loader.h"
#include "multi_robot_guidance/parameters.h"
#include "multi_robot_guidance/value_iteration.h"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void printUsage(std::ostream& out, mrg::ModelParams model, mrg::ValueIterationParams vi) {
  out << "Usage: evaluate --map MAP.yaml --graph GRAPH.yaml --instances FILE.csv --out OUT.csv\n"
         "                --expected-only [options] [parameters]\n"
         "\n"
         "Reads problem instances (a CSV with a header naming id, start_node, start_dir, goal_node\n"
         "in any order; other columns are ignored) and writes, atomically, one row per instance:\n"
         "  id,start_node,start_dir,goal_node,path_distance,vi_expected_k1,...,vi_expected_kM\n"
         "vi_expected_k is minus the value-iteration value of the start state\n"
         "<start_node, start_dir, NONE, NONE, k> in the one solve of the instance's goal with\n"
         "maxRobots = M: the expected distance in metres under the VI policy. path_distance is\n"
         "the shortest-path distance from start to goal.\n"
         "\n"
         "Options:\n"
         "  --map FILE          map_server YAML of the occupancy grid (required; for visibility)\n"
         "  --graph FILE        topological graph YAML (required)\n"
         "  --instances FILE    instance CSV (required)\n"
         "  --out FILE          output CSV, written atomically (required)\n"
         "  --expected-only     compute the VI expected distances only (no simulated episodes)\n"
         "  --max-robots M      robots 1..M (default 5); one solve per goal with maxRobots = M\n"
         "  --model NAME        parameter preset: exp1 (default, the paper's Experiment 1) or exp2\n"
         "                      (30 m visibility, no placement at the current node, the goal\n"
         "                      attracts); flags below override single fields\n"
         "  --threads N         worker threads over goals (default 0: all cores)\n"
         "  --help              this text\n"
         "\n"
         "Model parameters (default in brackets):\n"
      << mrg::describeFields(model.fields())
      << "\nValue iteration parameters:\n"
      << mrg::describeFields(vi.fields());
}

struct ToolOptions {
  std::string map_path, graph_path, instances_path, out_path;
  bool expected_only = false;
  int max_robots = 5;
  int threads = 0;
  bool help = false;
};

int parseInt(const std::string& flag, const std::string& text) {
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
    return value;
  } catch (const std::exception&) {
    throw UsageError(flag + ": '" + text + "' is not an integer");
  }
}

// The preset named by --model (applied before the single-field flags, so those override it).
mrg::ModelParams presetFromArgs(const std::vector<std::string>& args) {
  std::string name = "exp1";
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--model") {
      if (i + 1 >= args.size()) throw UsageError("--model: missing value");
      name = args[i + 1];
    } else if (args[i].rfind("--model=", 0) == 0) {
      name = args[i].substr(8);
    }
  }
  try {
    return mrg::ModelParams::preset(name);
  } catch (const mrg::ParameterError& e) {
    throw UsageError(std::string("--model: ") + e.what());
  }
}

ToolOptions parseToolOptions(const std::vector<std::string>& rest) {
  ToolOptions options;
  for (size_t i = 0; i < rest.size(); ++i) {
    std::string arg = rest[i];
    std::string value;
    bool has_value = false;
    const auto eq = arg.find('=');
    if (arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1);
      arg = arg.substr(0, eq);
      has_value = true;
    }
    auto take = [&]() -> std::string {
      if (has_value) return value;
      if (i + 1 >= rest.size()) throw UsageError(arg + ": missing value");
      return rest[++i];
    };
    if (arg == "--help" || arg == "-h") {
      options.help = true;
    } else if (arg == "--expected-only" && !has_value) {
      options.expected_only = true;
    } else if (arg == "--map") {
      options.map_path = take();
    } else if (arg == "--graph") {
      options.graph_path = take();
    } else if (arg == "--instances") {
      options.instances_path = take();
    } else if (arg == "--out") {
      options.out_path = take();
    } else if (arg == "--model") {
      take();  // applied first, by presetFromArgs
    } else if (arg == "--max-robots") {
      options.max_robots = parseInt(arg, take());
      if (options.max_robots < 1) throw UsageError("--max-robots: must be at least 1, got " + std::to_string(options.max_robots));
    } else if (arg == "--threads") {
      options.threads = parseInt(arg, take());
      if (options.threads < 0) throw UsageError("--threads: must be >= 0 (0: all cores), got " + std::to_string(options.threads));
    } else if (arg.rfind("-", 0) == 0) {
      throw UsageError("unknown option '" + arg + "' (see --help)");
    } else {
      throw UsageError("unexpected argument '" + arg + "' (see --help)");
    }
  }
  if (options.help) return options;
  if (options.map_path.empty()) throw UsageError("--map is required (see --help)");
  if (options.graph_path.empty()) throw UsageError("--graph is required (see --help)");
  if (options.instances_path.empty()) throw UsageError("--instances is required (see --help)");
  if (options.out_path.empty()) throw UsageError("--out is required (see --help)");
  if (!options.expected_only) {
    throw UsageError("only --expected-only is available in this build (simulated episodes are not implemented yet)");
  }
  return options;
}

// Fails before the solves when the output cannot be written.
void checkOutput(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path out(path);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw mrg::FileError(path + ": directory " + dir.string() + " does not exist");
  if (fs::is_directory(out, ec)) throw mrg::FileError(path + ": is a directory");
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int runExpectedOnly(const ToolOptions& options, const mrg::ModelParams& model_params,
                    const mrg::ValueIterationParams& vi_params) {
  const auto t0 = std::chrono::steady_clock::now();
  checkOutput(options.out_path);
  const mrg::OccupancyGrid grid = mrg::loadMap(options.map_path);
  const mrg::Graph graph = mrg::loadGraphYaml(options.graph_path);
  const std::vector<mrg::ProblemInstance> instances = mrg::loadInstancesCsv(options.instances_path, &graph);

  const auto t_model = std::chrono::steady_clock::now();
  const mrg::GuidanceModel model(graph, grid, model_params, options.max_robots);
  std::cerr << "evaluate: " << graph.numVertices() << " vertices, " << model.numStates() << " states with "
            << options.max_robots << " robots, model tables " << std::fixed << std::setprecision(1)
            << model.memoryBytes() / 1e6 << " MB, built in " << std::setprecision(3) << secondsSince(t_model) << " s\n";

  std::vector<mrg::ExpectedDistanceQuery> queries;
  queries.reserve(instances.size());
  for (const auto& inst : instances) queries.push_back({inst.start_node, inst.start_dir, inst.goal_node});
  const int threads = options.threads > 0 ? options.threads
                                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto t_solve = std::chrono::steady_clock::now();
  const auto expected = mrg::expectedDistances(model, queries, vi_params, threads);
  std::set<mrg::VertexId> goals;
  for (const auto& q : queries) goals.insert(q.goal);
  std::cerr << "evaluate: " << instances.size() << " instances, " << goals.size() << " goals solved on " << threads
            << " threads in " << std::setprecision(2) << secondsSince(t_solve) << " s\n";

  mrg::writeFileAtomically(options.out_path, [&](std::ostream& out) {
    out << "id,start_node,start_dir,goal_node,path_distance";
    for (int k = 1; k <= options.max_robots; ++k) out << ",vi_expected_k" << k;
    out << "\n" << std::fixed << std::setprecision(4);
    std::map<mrg::VertexId, std::vector<double>> distances;  // per goal, Dijkstra once
    for (size_t i = 0; i < instances.size(); ++i) {
      const auto& inst = instances[i];
      auto it = distances.find(inst.goal_node);
      if (it == distances.end()) {
        it = distances.emplace(inst.goal_node, mrg::shortestPathDistances(graph, inst.goal_node)).first;
      }
      out << inst.id << "," << inst.start_node << "," << inst.start_dir << "," << inst.goal_node << ","
          << it->second[static_cast<size_t>(inst.start_node)];
      for (double d : expected[i]) out << "," << d;
      out << "\n";
    }
  });
  std::cerr << "evaluate: wrote " << options.out_path << " (" << std::setprecision(2) << secondsSince(t0) << " s in all)\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  mrg::ModelParams model_params;
  mrg::ValueIterationParams vi_params;
  ToolOptions options;
  try {
    model_params = presetFromArgs(args);
    std::vector<mrg::ParamField> fields = model_params.fields();
    for (const auto& f : vi_params.fields()) fields.push_back(f);
    options = parseToolOptions(mrg::applyFlags(fields, args));
  } catch (const UsageError& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return kExitUsage;
  } catch (const mrg::ParameterError& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return kExitUsage;
  }
  if (options.help) {
    printUsage(std::cout, mrg::ModelParams{}, mrg::ValueIterationParams{});
    return 0;
  }
  try {
    return runExpectedOnly(options, model_params, vi_params);
  } catch (const std::exception& e) {
    std::cerr << "evaluate: " << e.what() << "\n";
    return kExitFailure;
  }
}
