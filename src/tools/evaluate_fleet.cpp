// evaluate_fleet: the fleet domain's batch experiment (docs/fleet.md). Random paired instances on
// a map + graph are run by each planner (single_robot, heuristic, uct) at each robot speed and
// utility weight; writes instances.csv (one row per instance, planner, speed and weight),
// summary.csv and summary.md (means, standard errors, paired t-tests against single_robot) into
// --out-dir. Progress with an estimate of the time left goes to stderr. --instance-range A..B runs
// only instances A..B of the --num-instances (a shard: every instance's seeds depend on the seed
// and its id alone); --merge DIR,... merges the instances.csv of such shards into the tables of a
// single run (scripts/dask_evaluate_fleet.py runs the shards on a Dask cluster).
//
// Exit codes: 0 done, 1 an input or the output failed (nothing written), 2 bad command line.
#include <algorithm>
#include <chrono>
#include <memory>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.h"
#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/fleet/fleet_experiment.h"
#include "multi_robot_guidance/fleet/fleet_planners.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/files.h"
#include "multi_robot_guidance/util/parallel.h"

namespace {

using mrg::UsageError;

const std::vector<std::string> kPlanners = {"single_robot", "heuristic", "uct"};

// The parameter fields the tool takes as flags: FleetParams but the two swept ones (robot_speed
// and utility_weight are --robot-speeds / --utility-weights), UctParams but the three the tool
// reads itself (--budget-factor, --rollouts, --threads).
std::vector<mrg::ParamField> flagFields(mrg::FleetParams& fleet, mrg::UctParams& uct) {
  std::vector<mrg::ParamField> fields;
  for (const auto& f : fleet.fields()) {
    if (f.name != "robot_speed" && f.name != "utility_weight") fields.push_back(f);
  }
  for (const auto& f : uct.fields()) {
    if (f.name != "budget_factor" && f.name != "rollouts" && f.name != "threads") fields.push_back(f);
  }
  return fields;
}

void printUsage(std::ostream& out) {
  mrg::FleetParams fleet;
  mrg::UctParams uct;
  out << "Usage: evaluate_fleet --map MAP.yaml --graph GRAPH.yaml --out-dir DIR [--planners LIST]\n"
         "                      [--robot-speeds LIST] [--utility-weights LIST] [--num-instances N]\n"
         "                      [--seed S] [--budget-factor F | --rollouts R] [--threads T] [--jobs J]\n"
         "                      [--robots N] [--home-bases LIST] [--instance-range A..B]\n"
         "                      [--merge DIR,DIR,...] [parameters]\n"
         "\n"
         "The fleet domain of Khandelwal, Barrett and Stone (AAMAS 2015): robots with background tasks\n"
         "guide a person. Each of --num-instances random instances (a robot drawn uniformly, the person\n"
         "at its home base with it sent to them, a goal uniform over the other vertices, the person's\n"
         "previous node uniform among the start's neighbours, seeds of the person's moves and of the\n"
         "robots' tasks) runs once per planner, robot speed and utility weight, with the same seeds for\n"
         "every planner (paired). Writes into --out-dir (created if missing):\n"
         "  instances.csv  instance,planner,robot_speed,utility_weight,start_node,goal_node,time,\n"
         "                 utility_loss,reward,distance,normalised_time,capped (time in s; utility_loss\n"
         "                 what the tasks lost whatever the weight; reward with the weight;\n"
         "                 normalised_time = time / (pathDist(start, goal) / person speed))\n"
         "  summary.csv    per planner, speed and weight: n, means and standard errors of normalised\n"
         "                 time, utility loss, reward and time, capped count, the mean paired reward\n"
         "                 difference to single_robot with the paired t-test's t and p\n"
         "  summary.md     the same as a Markdown table, with the run's settings\n"
         "Plots: scripts/plot_fleet.py --summary DIR/summary.csv --out FILE.png.\n"
         "\n"
         "Options:\n"
         "  --map FILE            map_server YAML (required; lines of sight for ASSIGN)\n"
         "  --graph FILE          topological graph YAML (required)\n"
         "  --out-dir DIR         output folder (required)\n"
         "  --planners LIST       of single_robot, heuristic, uct (default all three)\n"
         "  --robot-speeds LIST   m/s (default 0.5)\n"
         "  --utility-weights LIST  weights of the lost utility in the reward (default 0,1)\n"
         "  --num-instances N     (default 1000)\n"
         "  --seed S              seed of the instances, the person's moves, tasks and UCT (default 0)\n"
         "  --budget-factor F     UCT plans each decision for F x the person's current edge time\n"
         "                        (default 1: real time)\n"
         "  --rollouts R          UCT runs exactly R simulations per decision instead (reproducible)\n"
         "  --threads T           UCT's trees searched in parallel (default 1)\n"
         "  --jobs J              episodes run in parallel (default 1; results do not depend on it,\n"
         "                        but with --budget-factor the jobs share the cores)\n"
         "  --robots N            fleet size, home bases spread over the graph (default 10)\n"
         "  --home-bases LIST     the home base vertex of each robot instead\n"
         "  --instance-range A..B run only the instances A to B (0-based, inclusive) of the\n"
         "                        --num-instances: a shard; its rows are those of a whole run\n"
         "  --merge DIR,...       run nothing: merge the instances.csv of the shards in these folders\n"
         "                        (run with the same flags and --instance-range) into the files of a\n"
         "                        single run; every (setting, instance) exactly once, else exit 1\n"
         "  --preset NAME         fleet parameter preset: aamas2015 (the default values below)\n"
         "  --help                this text\n"
         "\n"
         "Fleet parameters (default in brackets):\n"
      << mrg::describeFields(flagFields(fleet, uct));
}

std::vector<double> parseNumberList(const std::string& option, const std::string& text, double min, double max) {
  std::vector<double> values;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size() || !(v >= min && v <= max)) {
      throw UsageError(option + ": '" + item + "' is not a number in [" + mrg::shortestDecimal(min) + ", " +
                       mrg::shortestDecimal(max) + "]");
    }
    values.push_back(v);
  }
  if (values.empty()) throw UsageError(option + ": empty list");
  return values;
}

struct ToolOptions {
  std::string map_path, graph_path, out_dir;
  std::vector<std::string> planners = kPlanners;
  std::vector<double> robot_speeds = {0.5};
  std::vector<double> utility_weights = {0.0, 1.0};
  int num_instances = 1000;
  uint64_t seed = 0;
  int jobs = 1;
  int robots = 10;
  std::vector<mrg::VertexId> home_bases;
  int first_instance = 0, last_instance = -1;  // --instance-range (-1: to the last one)
  std::vector<std::string> merge_dirs;          // --merge
  bool help = false;
};

ToolOptions parseOptions(const std::vector<std::string>& args, mrg::FleetParams& fleet, mrg::UctParams& uct) {
  using mrg::parseInteger;
  ToolOptions o;
  std::string preset;
  mrg::CommandLine cl;
  cl.params(flagFields(fleet, uct))
      .flag("--help", &o.help)
      .flag("-h", &o.help)
      .option("--map", &o.map_path)
      .option("--graph", &o.graph_path)
      .option("--out-dir", &o.out_dir)
      .option("--preset", &preset)
      .option("--planners", [&](const std::string& text) {
        o.planners.clear();
        std::stringstream list(text);
        std::string name;
        while (std::getline(list, name, ',')) {
          if (std::find(kPlanners.begin(), kPlanners.end(), name) == kPlanners.end()) {
            throw UsageError("--planners: unknown planner '" + name + "' (single_robot, heuristic, uct)");
          }
          if (std::find(o.planners.begin(), o.planners.end(), name) == o.planners.end()) o.planners.push_back(name);
        }
        if (o.planners.empty()) throw UsageError("--planners: empty list");
      })
      .option("--robot-speeds", [&](const std::string& t) { o.robot_speeds = parseNumberList("--robot-speeds", t, 1e-3, 100.0); })
      .option("--utility-weights", [&](const std::string& t) { o.utility_weights = parseNumberList("--utility-weights", t, 0.0, 1e6); })
      .option("--num-instances", [&](const std::string& t) {
        o.num_instances = parseInteger("--num-instances", t);
        if (o.num_instances < 1) throw UsageError("--num-instances: must be at least 1, got " + t);
      })
      .option("--seed", [&](const std::string& t) { o.seed = mrg::parseSeed("--seed", t); })
      .option("--budget-factor", [&](const std::string& t) {
        const auto v = parseNumberList("--budget-factor", t, 1e-6, 1e6);
        if (v.size() != 1) throw UsageError("--budget-factor: one number, got '" + t + "'");
        uct.budget_factor = v[0];
      })
      .option("--rollouts", [&](const std::string& t) {
        uct.rollouts = parseInteger("--rollouts", t);
        if (uct.rollouts < 1) throw UsageError("--rollouts: must be at least 1, got " + t);
      })
      .option("--threads", [&](const std::string& t) {
        uct.threads = parseInteger("--threads", t);
        if (uct.threads < 1 || uct.threads > 256) throw UsageError("--threads: must be 1..256, got " + t);
      })
      .option("--jobs", [&](const std::string& t) {
        o.jobs = parseInteger("--jobs", t);
        if (o.jobs < 1) throw UsageError("--jobs: must be at least 1, got " + t);
      })
      .option("--robots", [&](const std::string& t) {
        o.robots = parseInteger("--robots", t);
        if (o.robots < 1) throw UsageError("--robots: must be at least 1, got " + t);
      })
      .option("--home-bases", [&](const std::string& t) {
        o.home_bases.clear();
        std::stringstream list(t);
        std::string item;
        while (std::getline(list, item, ',')) o.home_bases.push_back(parseInteger("--home-bases", item));
        if (o.home_bases.empty()) throw UsageError("--home-bases: empty list");
      })
      .option("--instance-range", [&](const std::string& t) {
        const auto dots = t.find("..");
        if (dots == std::string::npos) throw UsageError("--instance-range: '" + t + "' is not a range A..B");
        o.first_instance = parseInteger("--instance-range", t.substr(0, dots));
        o.last_instance = parseInteger("--instance-range", t.substr(dots + 2));
        if (o.first_instance < 0 || o.last_instance < o.first_instance) {
          throw UsageError("--instance-range: '" + t + "' is not a range A..B with 0 <= A <= B");
        }
      })
      .option("--merge", [&](const std::string& t) {
        std::stringstream list(t);
        std::string dir;
        while (std::getline(list, dir, ',')) {
          if (!dir.empty()) o.merge_dirs.push_back(dir);
        }
        if (o.merge_dirs.empty()) throw UsageError("--merge: empty list");
      });
  if (!mrg::wantsHelp(args)) {
    // The preset first, so that the field flags change it.
    const std::string name = mrg::peekOption(args, "--preset", "aamas2015");
    fleet = mrg::readOptionValue("--preset", [&] { return mrg::FleetParams::preset(name); });
  }
  cl.parse(args);
  if (o.help) return o;
  cl.require("--map");
  cl.require("--graph");
  cl.require("--out-dir");
  if (cl.given("--budget-factor") && cl.given("--rollouts")) {
    throw UsageError("give either --budget-factor or --rollouts, not both");
  }
  if (o.last_instance >= o.num_instances) {
    throw UsageError("--instance-range: instance " + std::to_string(o.last_instance) + " but --num-instances is " +
                     std::to_string(o.num_instances) + " (instances 0.." + std::to_string(o.num_instances - 1) + ")");
  }
  if (!o.merge_dirs.empty() && cl.given("--instance-range")) {
    throw UsageError("give either --merge or --instance-range, not both");
  }
  if (cl.given("--robots") && !o.home_bases.empty() && static_cast<int>(o.home_bases.size()) != o.robots) {
    throw UsageError("--robots " + std::to_string(o.robots) + " but --home-bases lists " +
                     std::to_string(o.home_bases.size()) + " vertices");
  }
  if (o.last_instance < 0) o.last_instance = o.num_instances - 1;
  return o;
}

// A (planner, robot speed, utility weight) as a name for messages and lookups.
std::string settingKey(const std::string& planner, double speed, double weight) {
  return planner + " at robot speed " + mrg::shortestDecimal(speed) + ", utility weight " + mrg::shortestDecimal(weight);
}

// The rows of the shards' instances.csv in the order of a single run (setting by setting, each
// instance once), or an error naming the folder when a row is foreign, repeated or missing.
std::vector<mrg::FleetRun> mergeShards(const std::vector<std::string>& dirs, const std::vector<std::string>& settings,
                                       int num_instances) {
  namespace fs = std::filesystem;
  std::map<std::string, size_t> setting_index;
  for (size_t i = 0; i < settings.size(); ++i) setting_index[settings[i]] = i;
  std::vector<mrg::FleetRun> runs(settings.size() * static_cast<size_t>(num_instances));
  std::vector<std::string> source(runs.size());
  for (const std::string& dir : dirs) {
    const std::string path = (fs::path(dir) / "instances.csv").string();
    for (mrg::FleetRun& r : mrg::parseFleetInstancesCsv(mrg::readWholeFile(path), path)) {
      const auto it = setting_index.find(settingKey(r.planner, r.robot_speed, r.utility_weight));
      if (it == setting_index.end()) {
        throw std::runtime_error(path + ": " + settingKey(r.planner, r.robot_speed, r.utility_weight) +
                                 " is not a setting of this run (give the shards' flags)");
      }
      if (r.instance < 0 || r.instance >= num_instances) {
        throw std::runtime_error(path + ": instance " + std::to_string(r.instance) + " is not among the " +
                                 std::to_string(num_instances) + " of --num-instances");
      }
      const size_t k = it->second * static_cast<size_t>(num_instances) + static_cast<size_t>(r.instance);
      if (!source[k].empty()) {
        throw std::runtime_error(path + ": instance " + std::to_string(r.instance) + " of " + settings[it->second] +
                                 " is also in " + source[k]);
      }
      source[k] = path;
      runs[k] = std::move(r);
    }
  }
  for (size_t k = 0; k < runs.size(); ++k) {
    if (source[k].empty()) {
      throw std::runtime_error("--merge: no shard has instance " + std::to_string(k % static_cast<size_t>(num_instances)) +
                               " of " + settings[k / static_cast<size_t>(num_instances)]);
    }
  }
  return runs;
}

std::string listText(const std::vector<double>& values) {
  std::string text;
  for (double v : values) text += (text.empty() ? "" : ",") + mrg::shortestDecimal(v);
  return text;
}

int run(const std::vector<std::string>& args) {
  namespace fs = std::filesystem;
  mrg::FleetParams fleet;
  mrg::UctParams uct;
  const ToolOptions o = parseOptions(args, fleet, uct);
  if (o.help) {
    printUsage(std::cout);
    return 0;
  }
  std::vector<mrg::ToolFile> inputs = mrg::mapInputFiles("--map", o.map_path);
  inputs.push_back({"--graph", o.graph_path});
  for (const std::string& dir : o.merge_dirs) inputs.push_back({"--merge", (std::filesystem::path(dir) / "instances.csv").string()});
  std::vector<mrg::ToolFile> outputs = {{"--out-dir", o.out_dir}};
  for (const char* name : {"instances.csv", "summary.csv", "summary.md"}) {
    outputs.push_back({"--out-dir's", (fs::path(o.out_dir) / name).string()});
  }
  mrg::refuseOverwritingInputs(outputs, inputs);

  const auto t0 = std::chrono::steady_clock::now();
  mrg::GraphLoadReport report;
  const mrg::Graph graph = mrg::loadGraphYaml(o.graph_path, &report);
  for (const std::string& warning : report.warnings) std::cerr << "evaluate_fleet: warning: " << warning << "\n";
  const mrg::OccupancyGrid grid = mrg::loadMap(o.map_path);
  mrg::checkGraphWithinMap(graph, grid, o.graph_path, o.map_path);
  std::vector<mrg::VertexId> homes = o.home_bases;
  if (homes.empty()) {
    if (static_cast<size_t>(o.robots) > graph.numVertices()) {
      throw UsageError("--robots " + std::to_string(o.robots) + ": the graph " + o.graph_path + " has only " +
                       std::to_string(graph.numVertices()) + " vertices");
    }
    homes = mrg::spreadHomeBases(graph, o.robots);
  }
  for (mrg::VertexId h : homes) {
    if (!graph.contains(h)) {
      throw UsageError("--home-bases: " + std::to_string(h) + " is not a vertex of " + o.graph_path + " (" +
                       std::to_string(graph.numVertices()) + " vertices)");
    }
  }
  const mrg::VisibilityTable visibility(graph, grid);
  const std::vector<mrg::FleetInstance> all_instances =
      mrg::randomFleetInstances(graph, homes, o.num_instances, o.seed);
  const std::vector<mrg::FleetInstance> instances(all_instances.begin() + o.first_instance,
                                                  all_instances.begin() + o.last_instance + 1);

  // Every (speed, weight) domain first (their constructors check the graph), then the runs.
  std::vector<mrg::FleetDomain> domains;
  struct Setting { size_t domain; std::string planner; };
  std::vector<Setting> settings;
  for (double speed : o.robot_speeds) {
    for (double weight : o.utility_weights) {
      mrg::FleetParams p = fleet;
      p.robot_speed = speed;
      p.utility_weight = weight;
      domains.emplace_back(graph, visibility, p, homes);
      for (const std::string& planner : o.planners) settings.push_back({domains.size() - 1, planner});
    }
  }
  std::vector<std::string> setting_keys;
  for (const Setting& setting : settings) {
    const mrg::FleetParams& p = domains[setting.domain].params();
    setting_keys.push_back(settingKey(setting.planner, p.robot_speed, p.utility_weight));
  }
  std::vector<mrg::FleetRun> runs;
  if (!o.merge_dirs.empty()) runs = mergeShards(o.merge_dirs, setting_keys, o.num_instances);
  mrg::makeDirectories(o.out_dir);
  const size_t total = o.merge_dirs.empty() ? settings.size() * instances.size() : 0;
  if (total > 0) {
    std::cerr << "evaluate_fleet: " << graph.numVertices() << " vertices, " << homes.size() << " robots, "
              << instances.size() << " instances x " << settings.size() << " settings\n";
    runs.resize(total);
  }
  std::mutex progress_mutex;
  size_t done = 0;
  auto last_report = std::chrono::steady_clock::now();
  mrg::parallelFor(total, o.jobs, [&](size_t k) {
    const Setting& setting = settings[k / instances.size()];
    const mrg::FleetInstance& inst = instances[k % instances.size()];
    const mrg::FleetDomain& domain = domains[setting.domain];
    const std::unique_ptr<mrg::FleetPlanner> planner = mrg::makeFleetPlanner(setting.planner, domain, uct, inst);
    runs[k] = mrg::makeFleetRun(inst, setting.planner, domain.params(), mrg::runFleetEpisode(domain, *planner, inst));
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    const auto now = std::chrono::steady_clock::now();
    if (done != total && std::chrono::duration<double>(now - last_report).count() < 5.0) return;
    last_report = now;
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    std::cerr << "evaluate_fleet: " << done << "/" << total << " episodes, " << mrg::formatDuration(elapsed)
              << " elapsed, about " << mrg::formatDuration(elapsed / static_cast<double>(done) * static_cast<double>(total - done))
              << " left\n";
  });

  // The summary of the table as written (values as printed), so that merged shards give the
  // same summary as a single run.
  const std::string table = mrg::fleetInstancesCsv(runs);
  const auto summary = mrg::summarizeFleetRuns(mrg::parseFleetInstancesCsv(table, "instances.csv"));
  const fs::path dir(o.out_dir);
  mrg::writeFileAtomically((dir / "instances.csv").string(), table);
  mrg::writeFileAtomically((dir / "summary.csv").string(), mrg::fleetSummaryCsv(summary));
  const std::string title = "Fleet guidance on " + fs::path(o.graph_path).stem().string();
  std::ostringstream md;
  md << mrg::fleetSummaryMarkdown(summary, title) << "\n"
     << "- map: `" << o.map_path << "`, graph: `" << o.graph_path << "`; ";
  if (!o.merge_dirs.empty()) {
    md << o.num_instances << " random instances merged from " << o.merge_dirs.size() << " shard(s)";
  } else if (static_cast<int>(instances.size()) == o.num_instances) {
    md << o.num_instances << " random instances";
  } else {
    md << "instances " << o.first_instance << ".." << o.last_instance << " of " << o.num_instances << " random ones";
  }
  md << " (seed " << o.seed << "); home bases";
  for (mrg::VertexId h : homes) md << " " << h;
  md << "\n- robot speeds " << listText(o.robot_speeds) << " m/s, utility weights " << listText(o.utility_weights)
     << "; UCT: " << (uct.rollouts > 0 ? std::to_string(uct.rollouts) + " rollouts per decision"
                                       : "budget " + mrg::shortestDecimal(uct.budget_factor) + " x the edge time")
     << " on " << uct.threads << " thread(s)\n- parameters:\n```\n";
  mrg::FleetParams shown = fleet;
  mrg::UctParams shown_uct = uct;
  md << mrg::describeFields(flagFields(shown, shown_uct)) << "```\n- time: " << std::fixed << std::setprecision(1)
     << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s wall"
     << (o.merge_dirs.empty() ? ", " + std::to_string(o.jobs) + " job(s)" : std::string(" (the merge)")) << "\n";
  mrg::writeFileAtomically((dir / "summary.md").string(), md.str());
  std::cout << mrg::fleetSummaryMarkdown(summary, title);
  std::cerr << "evaluate_fleet: wrote " << (dir / "instances.csv").string() << ", summary.csv, summary.md\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return mrg::runTool(argc, argv, "evaluate_fleet", run); }
