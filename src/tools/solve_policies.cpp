// solve_policies: precomputes the value-iteration policy of every goal (or of the goals given)
// of a map and graph into a directory: one policy file per goal and an index
// (docs/policy_files.md). Files whose header still matches are reused. With --shard I/N only the
// goals at sorted positions p with p % N == I are solved and an index part is written;
// --merge-shards then merges the parts into the index a single run writes.
//
// Exit codes: 0 done, 1 an input or an output failed (a goal not in the graph, a file, solving),
// 2 bad command line.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "multi_robot_guidance/util/atomic_file.h"
#include "command_line.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/guidance/policy_solving.h"

namespace fs = std::filesystem;
using namespace mrg;

namespace {

void usage(std::ostream& out, ModelParams& model, ValueIterationParams& solver) {
  out << "usage: solve_policies --map MAP.yaml --graph GRAPH.yaml --out DIR [options]\n"
         "       solve_policies --out DIR --merge-shards\n"
         "Solves the guidance MDP by value iteration for each goal and writes DIR/goal_<id>.policy\n"
         "and DIR/index.yaml (docs/policy_files.md).\n"
         "options:\n"
         "  --goals all|3,7,12   goals to solve (default all)\n"
         "  --max-robots N       maxRobots of the model (default 5)\n"
         "  --model NAME|FILE    model preset (exp1, the default, or exp2) or model parameter file\n"
         "                       (preset: NAME and fields name: value, e.g. fitted_model.yaml of\n"
         "                       fit_human_model) the flags below start from\n"
         "  --threads N          worker threads (default 0: every core)\n"
         "  --shard I/N          solve only the goals at sorted positions p, p % N == I, and write\n"
         "                       DIR/index.part-I-of-N.yaml\n"
         "  --merge-shards       merge DIR/index.part-*-of-N.yaml into DIR/index.yaml\n"
         "  --no-reuse           solve every goal again even when its file matches\n"
         "  --quiet              no progress lines\n"
         "model parameters:\n"
      << describeFields(model.fields()) << "solver parameters:\n"
      << describeFields(solver.fields());
}

// At least `min`; the messages are solve_policies' own.
int parseIntAtLeast(const std::string& flag, const std::string& text, int min) {
  const int v = parseInteger(flag, text);
  if (v < min) throw UsageError(flag + ": must be at least " + std::to_string(min) + ", got " + text);
  return v;
}

// One progress line per goal as it finishes.
void printGoalReport(const GoalSolveReport& r) {
  if (r.reused) {
    std::printf("goal %d (%zu/%zu): reused %s (%d sweeps, %.3f s when solved)\n", r.goal, r.done,
                r.total, fs::path(r.path).filename().c_str(), r.sweeps, r.seconds);
  } else {
    std::printf("goal %d (%zu/%zu): %d sweeps, %.3f s%s%s\n", r.goal, r.done, r.total, r.sweeps,
                r.seconds, r.resolve_reason.empty() ? "" : " (re-solved: ",
                r.resolve_reason.empty() ? "" : (r.resolve_reason + ")").c_str());
  }
  std::fflush(stdout);
}

// The output folder and the index (part) it gets must not be the map, its image or the graph.
void refuseOverwritingMapOrGraph(const std::string& map_file, const std::string& graph_file,
                                 const std::string& out_dir, const Shard& shard) {
  std::vector<ToolFile> inputs = mapInputFiles("--map", map_file);
  inputs.push_back({"--graph", graph_file});
  std::vector<ToolFile> outputs = {{"--out", out_dir},
                                   {"the index", (fs::path(out_dir) / kPolicyIndexFileName).string()}};
  if (!shard.whole()) {
    outputs.push_back({"the index part", (fs::path(out_dir) / policyIndexPartFileName(shard)).string()});
  }
  refuseOverwritingInputs(outputs, inputs);
}

int run(const std::vector<std::string>& args) {
  GuidanceProblemParams problem_params = problemParamsFromPreset(args);
  ValueIterationParams solver;
  std::vector<ParamField> fields = problem_params.fields();  // the model's and --max-robots
  for (auto& f : solver.fields()) fields.push_back(f);

  std::string map_file, graph_file, out_dir, goals_text = "all", model_preset;
  PolicySolveOptions options;
  bool help = false, merge = false, quiet = false, no_reuse = false;
  CommandLine command_line;
  command_line.params(fields)
      .flag("--help", &help)
      .flag("-h", &help)
      .option("--map", &map_file)
      .option("--graph", &graph_file)
      .option("--out", &out_dir)
      .option("--goals", &goals_text)
      .option("--model", &model_preset)  // applied above
      .option("--threads", [&](const std::string& text) { options.threads = parseIntAtLeast("--threads", text, 0); })
      .option("--shard", [&](const std::string& text) { options.shard = parseShard(text, "--shard"); })
      .flag("--merge-shards", &merge)
      .flag("--no-reuse", &no_reuse)
      .flag("--quiet", &quiet);
  command_line.parse(args);
  if (help) {
    usage(std::cout, problem_params.model, solver);
    return 0;
  }
  if (no_reuse) options.reuse = false;
  // solve_policies' own wording (naming the value) of the required options.
  if (out_dir.empty()) throw UsageError("--out DIR is required (see --help)");

  if (merge) {
    const PolicyIndex index = mergePolicyIndexPartsInDir(out_dir, /*write_index=*/true);
    std::cout << "merged " << index.entries.size() << " policies into "
              << (fs::path(out_dir) / kPolicyIndexFileName).string() << "\n";
    return 0;
  }
  if (map_file.empty()) throw UsageError("--map MAP.yaml is required (see --help)");
  if (graph_file.empty()) throw UsageError("--graph GRAPH.yaml is required (see --help)");
  refuseOverwritingMapOrGraph(map_file, graph_file, out_dir, options.shard);

  const auto t0 = std::chrono::steady_clock::now();
  const GuidanceProblem problem(map_file, graph_file, problem_params);
  for (const std::string& warning : problem.graphWarnings()) std::cerr << "solve_policies: warning: " << warning << "\n";
  const double model_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  options.goals = parseGoalList(goals_text, problem.graph().numVertices(), "--goals");
  options.out_dir = out_dir;
  options.solver = solver;
  // The output directory is created before any solve, so that a path that cannot be created
  // fails at once, before minutes of solving.
  makeDirectories(out_dir);
  if (!quiet) {
    std::printf("model: %zu vertices, max robots %d, %zu states per goal, built in %.2f s\n",
                problem.graph().numVertices(), problem.maxRobots(), problem.model().numStates(),
                model_seconds);
    std::fflush(stdout);
  }
  const PolicySolveResult result = solvePolicies(problem, options, [&](const GoalSolveReport& r) {
    if (!quiet) printGoalReport(r);
  });
  if (!quiet) {
    std::printf("%zu solved, %zu reused, %.2f s on %d threads; index %s\n", result.solved,
                result.reused, result.wall_seconds, result.threads, result.index_path.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runTool(argc, argv, "solve_policies", run); }
