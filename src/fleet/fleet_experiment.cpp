#include "multi_robot_guidance/fleet/fleet_experiment.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "multi_robot_guidance/experiment/experiment.h"

namespace mrg {

std::vector<FleetInstance> randomFleetInstances(const Graph& graph, const std::vector<VertexId>& home_bases,
                                                int count, uint64_t seed) {
  if (count < 0) throw std::invalid_argument("randomFleetInstances: count must be >= 0");
  if (home_bases.empty()) throw std::invalid_argument("randomFleetInstances: no home bases");
  std::vector<FleetInstance> instances;
  std::mt19937_64 rng(seed);
  std::map<VertexId, std::vector<VertexId>> reachable;  // per home base: the other vertices reachable from it
  for (VertexId h : home_bases) {
    if (reachable.count(h)) continue;
    const std::vector<double> d = shortestPathDistances(graph, h);
    auto& list = reachable[h];
    for (size_t v = 0; v < d.size(); ++v) {
      if (static_cast<VertexId>(v) != h && std::isfinite(d[v])) list.push_back(static_cast<VertexId>(v));
    }
  }
  for (int id = 0; id < count; ++id) {
    FleetInstance inst;
    inst.id = id;
    int guard = 0;
    do {
      if (++guard > 1000) throw std::invalid_argument("randomFleetInstances: no home base reaches another vertex");
      inst.assigned = static_cast<int>(uniformIndex(rng, home_bases.size()));
      inst.start = home_bases[static_cast<size_t>(inst.assigned)];
    } while (reachable[inst.start].empty());
    const auto& goals = reachable[inst.start];
    inst.goal = goals[uniformIndex(rng, goals.size())];
    const auto& adj = graph.adjacentNodes(inst.start);
    inst.prev = adj[uniformIndex(rng, adj.size())];
    inst.person_seed = splitmix64(seed ^ splitmix64(2 * static_cast<uint64_t>(id) + 1));
    inst.task_seed = splitmix64(seed ^ splitmix64(2 * static_cast<uint64_t>(id) + 2));
    instances.push_back(inst);
  }
  return instances;
}

std::unique_ptr<FleetPlanner> makeFleetPlanner(const std::string& name, const FleetDomain& domain,
                                               const UctParams& uct, const FleetInstance& instance) {
  if (name == "single_robot") return std::make_unique<SingleRobotPlanner>(domain);
  if (name == "heuristic") return std::make_unique<HeuristicPlanner>(domain);
  if (name == "uct") return std::make_unique<UctPlanner>(domain, uct, splitmix64(instance.person_seed ^ 0x75637475ULL));
  throw std::invalid_argument("makeFleetPlanner: unknown planner '" + name + "' (single_robot, heuristic, uct)");
}

FleetEpisodeResult runFleetEpisode(const FleetDomain& domain, FleetPlanner& planner, const FleetInstance& instance,
                                   int max_instant, std::vector<std::pair<FleetAction, FleetStep>>* trace) {
  FleetState s = domain.startState(instance.start, instance.prev, instance.goal, instance.assigned, instance.task_seed);
  std::mt19937_64 rng(instance.person_seed);
  planner.reset();
  FleetEpisodeResult result;
  result.shortest_time = domain.pathDistance(instance.start, instance.goal) / domain.params().person_speed;
  int instant = 0;
  while (!domain.isTerminal(s)) {
    const FleetAction a = planner.decide(s);
    std::string why;
    if (!domain.isApplicable(s, a, &why)) {
      throw std::logic_error(planner.name() + " chose " + toString(a) + ", which does not apply: " + why);
    }
    const FleetStep step = domain.apply(s, a, rng);
    planner.observe(a, s);
    ++result.actions;
    if (trace) trace->emplace_back(a, step);
    if (a.type == FleetActionType::Wait) {
      instant = 0;
      ++result.steps;
      result.time += step.duration;
      result.distance += step.distance;
      result.utility_loss += step.utility_loss;
      result.reward += step.reward;
    } else if (++instant > max_instant) {
      throw std::logic_error(planner.name() + " took more than " + std::to_string(max_instant) +
                             " actions in a row without WAIT");
    }
  }
  result.capped = s.person().node != s.goal;
  return result;
}

namespace {

std::string number(double v, const char* format = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

namespace {

const char* const kInstancesHeader =
    "instance,planner,robot_speed,utility_weight,start_node,goal_node,time,utility_loss,reward,distance,"
    "normalised_time,capped";

}  // namespace

FleetRun makeFleetRun(const FleetInstance& instance, const std::string& planner, const FleetParams& params,
                      const FleetEpisodeResult& result) {
  FleetRun run;
  run.instance = instance.id;
  run.planner = planner;
  run.robot_speed = params.robot_speed;
  run.utility_weight = params.utility_weight;
  run.start_node = instance.start;
  run.goal_node = instance.goal;
  run.result = result;
  run.normalised_time = result.shortest_time > 0 ? result.time / result.shortest_time : 0.0;
  return run;
}

std::string fleetInstancesCsv(const std::vector<FleetRun>& runs) {
  std::ostringstream out;
  out << kInstancesHeader << "\n";
  for (const FleetRun& r : runs) {
    const FleetEpisodeResult& e = r.result;
    out << r.instance << "," << r.planner << "," << number(r.robot_speed) << "," << number(r.utility_weight) << ","
        << r.start_node << "," << r.goal_node << "," << number(e.time, "%.4f") << "," << number(e.utility_loss, "%.4f")
        << "," << number(e.reward, "%.4f") << "," << number(e.distance, "%.4f") << ","
        << number(r.normalised_time, "%.5f") << "," << (e.capped ? 1 : 0) << "\n";
  }
  return out.str();
}

std::vector<FleetRun> parseFleetInstancesCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line) || line != kInstancesHeader) {
    throw std::runtime_error(source + ": line 1: not an evaluate_fleet instances.csv (expected the header '" +
                             std::string(kInstancesHeader) + "')");
  }
  std::vector<FleetRun> runs;
  while (std::getline(in, line)) {
    ++line_no;
    const auto bad = [&](const std::string& why) {
      return std::runtime_error(source + ": line " + std::to_string(line_no) + ": " + why + ": '" + line + "'");
    };
    std::vector<std::string> cells;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    if (cells.size() != 12) throw bad("expected 12 columns, got " + std::to_string(cells.size()));
    const auto real = [&](size_t i) {
      size_t used = 0;
      double v = 0.0;
      try {
        v = std::stod(cells[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != cells[i].size() || !std::isfinite(v)) throw bad("column " + std::to_string(i + 1) + " is not a number");
      return v;
    };
    const auto integer = [&](size_t i) {
      const double v = real(i);
      if (v != std::floor(v) || std::fabs(v) > 2e9) throw bad("column " + std::to_string(i + 1) + " is not an integer");
      return static_cast<int>(v);
    };
    FleetRun r;
    r.instance = integer(0);
    r.planner = cells[1];
    if (r.planner.empty()) throw bad("no planner");
    r.robot_speed = real(2);
    r.utility_weight = real(3);
    r.start_node = integer(4);
    r.goal_node = integer(5);
    r.result.time = real(6);
    r.result.utility_loss = real(7);
    r.result.reward = real(8);
    r.result.distance = real(9);
    r.normalised_time = real(10);
    const int capped = integer(11);
    if (capped != 0 && capped != 1) throw bad("capped is not 0 or 1");
    r.result.capped = capped == 1;
    runs.push_back(r);
  }
  return runs;
}

std::vector<FleetSettingSummary> summarizeFleetRuns(const std::vector<FleetRun>& runs, const std::string& baseline) {
  using Key = std::tuple<double, double, std::string>;  // speed, weight, planner
  std::map<Key, std::vector<const FleetRun*>> groups;
  std::vector<Key> order;
  for (const FleetRun& r : runs) {
    const Key key{r.robot_speed, r.utility_weight, r.planner};
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<FleetSettingSummary> summary;
  for (const Key& key : order) {
    const auto& group = groups[key];
    FleetSettingSummary s;
    std::tie(s.robot_speed, s.utility_weight, s.planner) = key;
    std::vector<double> normalised, loss, reward, time;
    std::map<int, double> reward_by_instance;
    for (const FleetRun* r : group) {
      const FleetEpisodeResult& e = r->result;
      normalised.push_back(r->normalised_time);
      loss.push_back(e.utility_loss);
      reward.push_back(e.reward);
      time.push_back(e.time);
      s.capped += e.capped ? 1 : 0;
      reward_by_instance[r->instance] = e.reward;
    }
    s.normalised_time = sampleStats(normalised);
    s.utility_loss = sampleStats(loss);
    s.reward = sampleStats(reward);
    s.time = sampleStats(time);
    const auto base = groups.find(Key{s.robot_speed, s.utility_weight, baseline});
    if (base != groups.end() && s.planner != baseline) {
      std::vector<double> mine, theirs;
      for (const FleetRun* b : base->second) {
        const auto it = reward_by_instance.find(b->instance);
        if (it == reward_by_instance.end()) continue;
        mine.push_back(it->second);
        theirs.push_back(b->result.reward);
      }
      if (mine.size() >= 2) {
        s.compared = true;
        s.reward_vs_baseline = pairedTTest(mine, theirs);
        double sum = 0.0;
        for (size_t i = 0; i < mine.size(); ++i) sum += mine[i] - theirs[i];
        s.reward_difference = sum / static_cast<double>(mine.size());
      }
    }
    summary.push_back(s);
  }
  return summary;
}

std::string fleetSummaryCsv(const std::vector<FleetSettingSummary>& summary) {
  std::ostringstream out;
  out << "planner,robot_speed,utility_weight,n,normalised_time_mean,normalised_time_se,utility_loss_mean,"
         "utility_loss_se,reward_mean,reward_se,time_mean,time_se,capped,reward_difference_vs_single_robot,"
         "paired_t,paired_p\n";
  for (const auto& s : summary) {
    out << s.planner << "," << number(s.robot_speed) << "," << number(s.utility_weight) << "," << s.reward.n << ","
        << number(s.normalised_time.mean) << "," << number(s.normalised_time.standard_error) << ","
        << number(s.utility_loss.mean) << "," << number(s.utility_loss.standard_error) << "," << number(s.reward.mean)
        << "," << number(s.reward.standard_error) << "," << number(s.time.mean) << ","
        << number(s.time.standard_error) << "," << s.capped << ",";
    if (s.compared) {
      out << number(s.reward_difference) << "," << number(s.reward_vs_baseline.t) << ","
          << number(s.reward_vs_baseline.p, "%.3g");
    } else {
      out << ",,";
    }
    out << "\n";
  }
  return out.str();
}

std::string fleetSummaryMarkdown(const std::vector<FleetSettingSummary>& summary, const std::string& title) {
  std::ostringstream out;
  out << "# " << title << "\n\n"
      << "| robot speed (m/s) | utility weight | planner | n | normalised time | utility loss | reward | capped | "
         "reward - single_robot (paired t, p) |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : summary) {
    out << "| " << number(s.robot_speed) << " | " << number(s.utility_weight) << " | " << s.planner << " | "
        << s.reward.n << " | " << number(s.normalised_time.mean, "%.3f") << " ± "
        << number(s.normalised_time.standard_error, "%.3f") << " | " << number(s.utility_loss.mean, "%.2f") << " ± "
        << number(s.utility_loss.standard_error, "%.2f") << " | " << number(s.reward.mean, "%.2f") << " ± "
        << number(s.reward.standard_error, "%.2f") << " | " << s.capped << " | ";
    if (!s.compared) {
      out << "- |\n";
    } else {
      out << number(s.reward_difference, "%.2f") << " (t " << number(s.reward_vs_baseline.t, "%.2f") << ", p "
          << number(s.reward_vs_baseline.p, "%.2g") << ") |\n";
    }
  }
  return out.str();
}

}  // namespace mrg
