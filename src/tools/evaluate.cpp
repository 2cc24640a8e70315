// evaluate: problem instances on a map + graph -> per-instance results of the guidance policies.
//
// Default mode (Experiment 1 of the paper): every instance (from --instances, or --num-instances
// random ones for --seed) is run once per policy (VI and the heuristic; with --policies ...,uct
// also the tree search on the model) for each robot count of --robots, by a simulated person
// drawing each move from the human motion model; writes instances.csv, summary.csv, summary.md
// and (with scripts/plot_experiment.py) exp1.png into
// --out-dir. Progress with an estimate of the time left goes to stderr.
//
// --expected-only: the value-iteration expected distance (minus V of the start state) for every
// instance and k = 1 .. --max-robots robots, from ONE solve per goal with maxRobots = --max-robots
// (goals solved once each, in parallel over --threads), as the authors' vi_expected_k.
// Every ModelParams and ValueIterationParams field is a flag, generated from their fields().
//
// Exit codes: 0 done, 1 an input or the output failed (nothing written), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "multi_robot_guidance/util/atomic_file.h"
#include "command_line.h"
#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/util/parallel.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

namespace {

using mrg::UsageError;

void printUsage(std::ostream& out, mrg::ModelParams model, mrg::ValueIterationParams vi,
                mrg::EpisodeOptions episode, mrg::GuidanceUctParams uct) {
  out << "Usage: evaluate --map MAP.yaml --graph GRAPH.yaml [--instances FILE.csv | --num-instances N\n"
         "                [--seed S]] [--robots A..B] --out-dir DIR [options] [parameters]\n"
         "       evaluate --map MAP.yaml --graph GRAPH.yaml --instances FILE.csv --out OUT.csv\n"
         "                --expected-only [options] [parameters]\n"
         "\n"
         "Simulation (the paper's Experiment 1, default mode): each instance is run once per policy\n"
         "(vi, heuristic; uct on request) for each robot count, with one VI solve per goal\n"
         "(maxRobots = --max-robots)\n"
         "shared by every count. An episode ends at the goal or once --distance-cap metres are walked\n"
         "(the crossing step counted); distances are normalised by pathDist(start, goal). Episode\n"
         "(instance, k, policy) draws from its own generator seeded from (--seed, id, k, policy; uct\n"
         "draws the person's moves from VI's: common random numbers), so results do not depend on\n"
         "--threads. Writes into --out-dir (created if missing):\n"
         "  instances.csv  id,start_node,start_dir,goal_node,path_distance, then per k:\n"
         "                 vi_distance_kK,heuristic_distance_kK,vi_expected_kK,vi_capped_kK,\n"
         "                 heuristic_capped_kK (metres; capped 1 = ended by the cap); with uct also\n"
         "                 uct_distance_kK,uct_capped_kK\n"
         "  summary.csv    per robot count: means and standard errors of the normalised distance\n"
         "                 of both policies, heuristic/VI ratio, Student t-test t, dof, p, capped\n"
         "                 counts, mean normalised VI expected distance; with uct also uct_mean,\n"
         "                 uct_se, uct_capped, uct_gap, uct_gap_se (gap: mean paired difference\n"
         "                 UCT - VI of the normalised distances over VI's mean)\n"
         "  summary.md     the same as a Markdown table, with the run's settings and timings\n"
         "  exp1.png       Fig. 4-style plot (scripts/plot_experiment.py; skipped with --no-plot)\n"
         "\n"
         "Simulation options:\n"
         "  --out-dir DIR       output folder (required in this mode)\n"
         "  --instances FILE    instance CSV (columns id,start_node,start_dir,goal_node by name)\n"
         "  --num-instances N   else N random instances (default 1000): start != goal uniform over\n"
         "                      the vertices, start_dir uniform over the 16 bins\n"
         "  --seed S            seed of the random instances and of the episodes (default 0)\n"
         "  --robots A..B       robot counts (default 1..5; a single number for one count)\n"
         "  --policies LIST     some of vi,heuristic,uct (default vi,heuristic); uct is the tree\n"
         "                      search on the model (--uct-rollouts simulations per decision, its\n"
         "                      generator seeded from --seed and the state; see docs/fleet.md)\n"
         "  --title TEXT        title of summary.md and the plot (default: the graph file's name)\n"
         "  --no-plot           do not call plot_experiment.py\n"
         "  --plot-script FILE  plot_experiment.py to use (default: found beside the executable or\n"
         "                      in a scripts/ folder above it)\n"
         "\n"
         "Expected-only mode reads problem instances (a CSV with a header naming id, start_node, start_dir, goal_node\n"
         "in any order; other columns are ignored) and writes, atomically, one row per instance:\n"
         "  id,start_node,start_dir,goal_node,path_distance,vi_expected_k1,...,vi_expected_kM\n"
         "vi_expected_k is minus the value-iteration value of the start state\n"
         "<start_node, start_dir, NONE, NONE, k> in the one solve of the instance's goal with\n"
         "maxRobots = M: the expected distance in metres under the VI policy. path_distance is\n"
         "the shortest-path distance from start to goal. In both modes an instance whose goal cannot\n"
         "be reached from its start is refused (exit 1, nothing written), naming the file and its id.\n"
         "\n"
         "Options:\n"
         "  --map FILE          map_server YAML of the occupancy grid (required; for visibility)\n"
         "  --graph FILE        topological graph YAML (required)\n"
         "  --instances FILE    instance CSV (required)\n"
         "  --out FILE          output CSV, written atomically (required)\n"
         "  --expected-only     compute the VI expected distances only (no simulated episodes)\n"
         "  --max-robots M      robots 1..M (default 5); one solve per goal with maxRobots = M\n"
         "  --model NAME|FILE   parameter preset: exp1 (default, the paper's Experiment 1) or exp2\n"
         "                      (30 m visibility, no placement at the current node, the goal\n"
         "                      attracts), or a model parameter file (preset: NAME and fields\n"
         "                      name: value, e.g. fit_human_model's fitted_model.yaml); flags\n"
         "                      below override single fields\n"
         "  --threads N         worker threads over goals (default 0: all cores)\n"
         "  --help              this text\n"
         "\n"
         "Model parameters (default in brackets):\n"
      << mrg::describeFields(model.fields())
      << "\nValue iteration parameters:\n"
      << mrg::describeFields(vi.fields())
      << "\nEpisode parameters (simulation):\n"
      << mrg::describeFields(episode.fields())
      << "\nTree search parameters (--policies with uct):\n"
      << mrg::describeFields(uct.fields());
}

struct ToolOptions {
  std::string map_path, graph_path, instances_path, out_path;
  bool expected_only = false;
  int threads = 0;
  bool help = false;
  // simulation
  std::string out_dir, title, plot_script;
  int num_instances = -1;  // -1: not given (default 1000 without --instances)
  uint64_t seed = 0;
  int min_robots = 1, last_robots = -1;  // --robots A..B; -1: up to the problem's max_robots
  bool run_vi = true, run_heuristic = true, run_uct = false;
  bool plot = true;
};

// The parameter flags into `fields`' structs (among them the problem's max_robots, which the
// robot range is checked against), the tool's own options into the result.
ToolOptions parseToolOptions(const std::vector<mrg::ParamField>& fields, const int& max_robots,
                             const std::vector<std::string>& args) {
  using mrg::parseInteger;
  ToolOptions options;
  std::string model_preset;  // applied first, by presetFromArgs
  mrg::CommandLine command_line;
  command_line.params(fields)
      .flag("--help", &options.help)
      .flag("-h", &options.help)
      .flag("--expected-only", &options.expected_only)
      .option("--map", &options.map_path)
      .option("--graph", &options.graph_path)
      .option("--instances", &options.instances_path)
      .option("--out", &options.out_path)
      .option("--model", &model_preset)
      .option("--out-dir", &options.out_dir)
      .option("--num-instances", [&](const std::string& text) {
        options.num_instances = parseInteger("--num-instances", text);
        if (options.num_instances < 1) throw UsageError("--num-instances: must be at least 1, got " + std::to_string(options.num_instances));
      })
      .option("--seed", [&](const std::string& text) { options.seed = mrg::parseSeed("--seed", text); })
      .option("--robots", [&](const std::string& text) {
        const auto dots = text.find("..");
        if (dots == std::string::npos) {
          options.min_robots = options.last_robots = parseInteger("--robots", text);
        } else {
          options.min_robots = parseInteger("--robots", text.substr(0, dots));
          options.last_robots = parseInteger("--robots", text.substr(dots + 2));
        }
        if (options.min_robots < 0 || options.last_robots < options.min_robots) {
          throw UsageError("--robots: '" + text + "' is not a range A..B with 0 <= A <= B");
        }
      })
      .option("--policies", [&](const std::string& text) {
        options.run_vi = options.run_heuristic = options.run_uct = false;
        std::stringstream list(text);
        std::string name;
        while (std::getline(list, name, ',')) {
          if (name == "vi") options.run_vi = true;
          else if (name == "heuristic") options.run_heuristic = true;
          else if (name == "uct") options.run_uct = true;
          else throw UsageError("--policies: unknown policy '" + name + "' (vi, heuristic, uct)");
        }
        if (!options.run_vi && !options.run_heuristic && !options.run_uct) throw UsageError("--policies: empty list");
      })
      .option("--title", &options.title)
      .flag("--no-plot", &options.plot, false)
      .option("--plot-script", &options.plot_script)
      .option("--threads", [&](const std::string& text) {
        options.threads = parseInteger("--threads", text);
        if (options.threads < 0) throw UsageError("--threads: must be >= 0 (0: all cores), got " + std::to_string(options.threads));
      });
  command_line.parse(args);
  if (options.help) return options;
  command_line.require("--map");
  command_line.require("--graph");
  if (options.expected_only) {
    command_line.require("--instances", "with --expected-only");
    command_line.require("--out", "with --expected-only");
    return options;
  }
  if (!options.out_path.empty()) throw UsageError("--out is for --expected-only; the simulation writes into --out-dir");
  command_line.require("--out-dir");
  if (!options.instances_path.empty() && options.num_instances > 0) {
    throw UsageError("give either --instances or --num-instances, not both");
  }
  if (options.instances_path.empty() && options.num_instances < 0) options.num_instances = 1000;
  if (options.last_robots < 0) options.last_robots = max_robots;
  if (options.last_robots > max_robots) {
    throw UsageError("--robots: " + std::to_string(options.last_robots) + " robots needs --max-robots " +
                     std::to_string(options.last_robots) + " or more (it is " + std::to_string(max_robots) + ")");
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

// pathDist(., goal) for each goal of `instances` (Dijkstra once per goal). An instance whose goal
// cannot be reached from its start is refused, naming the file and its id (exit 1): no row is
// written for it, since its VI value would be the value floor, not an expected distance.
std::map<mrg::VertexId, std::vector<double>> distancesToGoals(const mrg::Graph& graph,
                                                              const std::vector<mrg::ProblemInstance>& instances,
                                                              const std::string& source) {
  std::map<mrg::VertexId, std::vector<double>> distances;
  for (const auto& inst : instances) {
    auto it = distances.find(inst.goal_node);
    if (it == distances.end()) {
      it = distances.emplace(inst.goal_node, mrg::shortestPathDistances(graph, inst.goal_node)).first;
    }
    if (std::isinf(it->second[static_cast<size_t>(inst.start_node)])) {
      throw mrg::InstanceFormatError(source + ": instance " + std::to_string(inst.id) + " (start_node " +
                                     std::to_string(inst.start_node) + ", goal_node " +
                                     std::to_string(inst.goal_node) +
                                     "): the goal cannot be reached from the start in the graph (" +
                                     mrg::unreachableReason(graph, inst.start_node, inst.goal_node) + ")");
    }
  }
  return distances;
}

// The files the simulation writes into --out-dir.
constexpr const char* kSimulationOutputs[] = {"instances.csv", "summary.csv", "summary.md", "exp1.png"};

// Before anything is read: no output (--out, or the files written into --out-dir) may replace an
// input (the map YAML, its image, the graph, the instances, the plot script).
void refuseOverwritingInputs(const ToolOptions& options) {
  namespace fs = std::filesystem;
  std::vector<mrg::ToolFile> inputs = mrg::mapInputFiles("--map", options.map_path);
  inputs.push_back({"--graph", options.graph_path});
  inputs.push_back({"--instances", options.instances_path});
  inputs.push_back({"--plot-script", options.plot_script});
  std::vector<mrg::ToolFile> outputs = {{"--out", options.out_path}};
  if (!options.expected_only) {
    outputs.push_back({"--out-dir", options.out_dir});
    for (const char* name : kSimulationOutputs) {
      outputs.push_back({"--out-dir's", (fs::path(options.out_dir) / name).string()});
    }
  }
  mrg::refuseOverwritingInputs(outputs, inputs);
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int runExpectedOnly(const ToolOptions& options, const mrg::GuidanceProblemParams& problem_params,
                    const mrg::ValueIterationParams& vi_params) {
  const auto t0 = std::chrono::steady_clock::now();
  checkOutput(options.out_path);
  const auto t_model = std::chrono::steady_clock::now();
  const mrg::GuidanceProblem problem(options.map_path, options.graph_path, problem_params);
  for (const std::string& warning : problem.graphWarnings()) std::cerr << "evaluate: warning: " << warning << "\n";
  const mrg::Graph& graph = problem.graph();
  const mrg::GuidanceModel& model = problem.model();
  const std::vector<mrg::ProblemInstance> instances = mrg::loadInstancesCsv(options.instances_path, &graph);
  const auto distances = distancesToGoals(graph, instances, options.instances_path);
  std::cerr << "evaluate: " << graph.numVertices() << " vertices, " << model.numStates() << " states with "
            << problem.maxRobots() << " robots, model tables " << std::fixed << std::setprecision(1)
            << model.memoryBytes() / 1e6 << " MB, built in " << std::setprecision(3) << secondsSince(t_model) << " s\n";

  std::vector<mrg::ExpectedDistanceQuery> queries;
  queries.reserve(instances.size());
  for (const auto& inst : instances) queries.push_back({inst.start_node, inst.start_dir, inst.goal_node});
  const int threads = mrg::workerThreads(options.threads, queries.size());
  const auto t_solve = std::chrono::steady_clock::now();
  const auto expected = mrg::expectedDistances(model, queries, vi_params, threads);
  std::set<mrg::VertexId> goals;
  for (const auto& q : queries) goals.insert(q.goal);
  std::cerr << "evaluate: " << instances.size() << " instances, " << goals.size() << " goals solved on " << threads
            << " threads in " << std::setprecision(2) << secondsSince(t_solve) << " s\n";

  mrg::writeFileAtomically(options.out_path, [&](std::ostream& out) {
    out << "id,start_node,start_dir,goal_node,path_distance";
    for (int k = 1; k <= problem.maxRobots(); ++k) out << ",vi_expected_k" << k;
    out << "\n" << std::fixed << std::setprecision(4);
    for (size_t i = 0; i < instances.size(); ++i) {
      const auto& inst = instances[i];
      out << inst.id << "," << inst.start_node << "," << inst.start_dir << "," << inst.goal_node << ","
          << distances.at(inst.goal_node)[static_cast<size_t>(inst.start_node)];
      for (double d : expected[i]) out << "," << d;
      out << "\n";
    }
  });
  std::cerr << "evaluate: wrote " << options.out_path << " (" << std::setprecision(2) << secondsSince(t0) << " s in all)\n";
  return 0;
}


// ---- Simulation (Experiment 1) ----------------------------------------------------------------

// plot_experiment.py: --plot-script, else beside the executable (an install puts both in
// lib/multi_robot_guidance), else scripts/ in a folder above it (a build folder in the source tree).
std::string findPlotScript(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) return given;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  if (fs::exists(exe.parent_path() / "plot_experiment.py", ec)) return (exe.parent_path() / "plot_experiment.py").string();
  for (fs::path dir = exe.parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path()) {
    const fs::path candidate = dir / "scripts" / "plot_experiment.py";
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return "";
}

std::string shellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string settingsText(const ToolOptions& options, const mrg::GuidanceProblemParams& problem_params,
                         const mrg::ValueIterationParams& vi_params, const mrg::EpisodeOptions& episode,
                         const mrg::GuidanceUctParams& uct_params) {
  mrg::ModelParams m = problem_params.model;
  mrg::ValueIterationParams v = vi_params;
  mrg::EpisodeOptions e = episode;
  std::ostringstream out;
  out << "- map: `" << options.map_path << "`, graph: `" << options.graph_path << "`\n";
  if (!options.instances_path.empty()) {
    out << "- instances: `" << options.instances_path << "`\n";
  } else {
    out << "- instances: " << options.num_instances << " random (seed " << options.seed << ")\n";
  }
  out << "- episode seed: " << options.seed << "; robots " << options.min_robots << ".." << options.last_robots
      << "; one VI solve per goal with maxRobots = " << problem_params.max_robots << "; model preset "
      << problem_params.preset
      << (problem_params.model_file.empty() ? "" : " + `" + problem_params.model_file + "`") << "\n";
  out << "- parameters:\n```\n" << mrg::describeFields(m.fields()) << mrg::describeFields(v.fields())
      << mrg::describeFields(e.fields());
  if (options.run_uct) {
    mrg::GuidanceUctParams u = uct_params;
    out << mrg::describeFields(u.fields());
  }
  out << "```\n";
  return out.str();
}

int runSimulation(const ToolOptions& options, const mrg::GuidanceProblemParams& problem_params,
                  const mrg::ValueIterationParams& vi_params, const mrg::EpisodeOptions& episode,
                  const mrg::GuidanceUctParams& uct_params) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  const auto t_model = std::chrono::steady_clock::now();
  const mrg::GuidanceProblem problem(options.map_path, options.graph_path, problem_params);
  for (const std::string& warning : problem.graphWarnings()) std::cerr << "evaluate: warning: " << warning << "\n";
  const mrg::Graph& graph = problem.graph();
  const mrg::GuidanceModel& model = problem.model();
  std::vector<mrg::ProblemInstance> instances;
  if (!options.instances_path.empty()) {
    instances = mrg::loadInstancesCsv(options.instances_path, &graph);
    if (instances.empty()) throw mrg::InstanceFormatError(options.instances_path + ": no instances");
    distancesToGoals(graph, instances, options.instances_path);  // refuses an unreachable goal
  } else {
    instances = mrg::randomInstances(graph, options.num_instances, options.seed);
  }
  mrg::makeDirectories(options.out_dir);
  // What an earlier run killed while writing its tables left behind.
  mrg::removeAbandonedTemporaries(options.out_dir, [](const std::string& name) {
    return std::find(std::begin(kSimulationOutputs), std::end(kSimulationOutputs), name) != std::end(kSimulationOutputs);
  });

  std::cerr << "evaluate: " << graph.numVertices() << " vertices, " << model.numStates() << " states with "
            << problem.maxRobots() << " robots, model built in " << std::fixed << std::setprecision(2)
            << secondsSince(t_model) << " s; " << instances.size() << " instances, robots " << options.min_robots
            << ".." << options.last_robots << "\n";

  mrg::Experiment1Options run;
  run.first_robot_count = options.min_robots;
  run.last_robot_count = options.last_robots;
  run.seed = options.seed;
  run.threads = options.threads;
  run.run_vi = options.run_vi;
  run.run_heuristic = options.run_heuristic;
  run.run_uct = options.run_uct;
  run.uct = uct_params;
  run.episode = episode;
  run.vi = vi_params;
  auto last_report = std::chrono::steady_clock::now();
  const auto progress = [&](const mrg::Experiment1Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (p.done != p.total && std::chrono::duration<double>(now - last_report).count() < 5.0) return;
    last_report = now;
    std::cerr << "evaluate: " << p.done << "/" << p.total << " instances, " << p.goals_solved << " goals solved, "
              << mrg::formatDuration(p.elapsed_seconds) << " elapsed, about "
              << mrg::formatDuration(p.remaining_seconds) << " left\n";
  };
  // The runs go to a scratch file in --out-dir as they finish and are read back in instance
  // order, for the summary and the rows of instances.csv (streamed into its temporary file):
  // memory does not grow with the number of instances.
  mrg::InstanceRunsStore store(options.out_dir, instances.size(), options.min_robots, options.last_robots,
                               options.run_uct);
  mrg::Experiment1Result result = mrg::runExperiment1Streaming(
      model, instances, run, [&](size_t index, const mrg::InstanceRuns& runs) { store.put(index, runs); }, progress);
  result.summary = mrg::summarizeExperiment1(store.visitor(), options.min_robots, options.last_robots,
                                             options.run_vi, options.run_heuristic, options.run_uct);

  const std::string title = options.title.empty() ? fs::path(options.graph_path).stem().string() : options.title;
  const fs::path dir(options.out_dir);
  mrg::writeFileAtomically((dir / "instances.csv").string(), [&](std::ostream& out) {
    mrg::writeExperiment1InstancesCsv(out, store.visitor(), options.min_robots, options.last_robots,
                                      options.run_uct);
  });
  mrg::writeFileAtomically((dir / "summary.csv").string(), mrg::experiment1SummaryCsv(result));
  std::ostringstream md;
  md << mrg::experiment1SummaryMarkdown(result, title) << "\n"
     << settingsText(options, problem_params, vi_params, episode, uct_params)
     << "- time: " << std::setprecision(1) << result.wall_seconds << " s wall on " << mrg::workerThreads(options.threads, std::numeric_limits<size_t>::max())
     << " threads, " << result.goals_solved << " VI solves taking " << result.vi_seconds << " s in all ("
     << (result.goals_solved ? result.vi_seconds / result.goals_solved : 0.0) << " s each)\n";
  mrg::writeFileAtomically((dir / "summary.md").string(), md.str());
  std::cout << mrg::experiment1SummaryMarkdown(result, title);

  if (options.plot && options.run_vi && options.run_heuristic) {
    const std::string script = findPlotScript(options.plot_script);
    if (script.empty()) {
      std::cerr << "evaluate: plot_experiment.py not found (give --plot-script); no plot written\n";
    } else {
      const std::string command = "/usr/bin/python3 " + shellQuote(script) + " --summary " +
                                  shellQuote((dir / "summary.csv").string()) + " --label " + shellQuote(title) +
                                  " --out " + shellQuote((dir / "exp1.png").string()) + " >&2";
      if (std::system(command.c_str()) != 0) {
        std::cerr << "evaluate: the plot failed (" << command << "); the tables are written\n";
      }
    }
  }
  std::cerr << "evaluate: wrote " << (dir / "instances.csv").string() << ", summary.csv, summary.md in "
            << std::setprecision(1) << secondsSince(t0) << " s\n";
  return 0;
}

int run(const std::vector<std::string>& args) {
  mrg::GuidanceProblemParams problem_params = mrg::problemParamsFromPreset(args);
  mrg::ValueIterationParams vi_params;
  mrg::EpisodeOptions episode;
  mrg::GuidanceUctParams uct_params;
  std::vector<mrg::ParamField> fields = problem_params.fields();  // the model's and --max-robots
  for (const auto& f : vi_params.fields()) fields.push_back(f);
  for (const auto& f : episode.fields()) fields.push_back(f);
  for (const auto& f : uct_params.fields()) fields.push_back(f);
  const ToolOptions options = parseToolOptions(fields, problem_params.max_robots, args);
  if (options.help) {
    printUsage(std::cout, mrg::ModelParams{}, mrg::ValueIterationParams{}, mrg::EpisodeOptions{},
               mrg::GuidanceUctParams{});
    return 0;
  }
  refuseOverwritingInputs(options);
  if (!options.expected_only) return runSimulation(options, problem_params, vi_params, episode, uct_params);
  return runExpectedOnly(options, problem_params, vi_params);
}

}  // namespace

int main(int argc, char** argv) { return mrg::runTool(argc, argv, "evaluate", run); }
