#pragma once
// Batch experiments of the fleet domain (the evaluate_fleet tool): paired instances, episodes
// of a planner, the per-instance table and the summary with paired tests.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "multi_robot_guidance/experiment/statistics.h"
#include "multi_robot_guidance/fleet/fleet_domain.h"
#include "multi_robot_guidance/fleet/fleet_planners.h"

namespace mrg {

// An instance: the person at robot `assigned`'s home base (that robot sent to them), a goal,
// and the seeds of the person's moves and of the robots' tasks. Every planner and setting runs
// the same instance (paired).
struct FleetInstance {
  int id = 0;
  int assigned = 0;
  VertexId start = kNoVertex;
  VertexId prev = kNoVertex;  // the node the person came from (their heading)
  VertexId goal = kNoVertex;
  uint64_t person_seed = 0;
  uint64_t task_seed = 0;
};

// `count` instances for a fleet of `home_bases`: a robot uniform among them, the start its home
// base, the goal uniform among the other vertices reachable from it, the previous node uniform
// among the start's neighbours; seeds derived from (seed, id). Deterministic on every platform.
std::vector<FleetInstance> randomFleetInstances(const Graph& graph, const std::vector<VertexId>& home_bases,
                                                int count, uint64_t seed);

struct FleetEpisodeResult {
  double time = 0.0;          // s until the goal (or the cap)
  double utility_loss = 0.0;  // utility the tasks lost (their utilities times the delay)
  double reward = 0.0;        // summed reward (utility weighted by the domain's utility_weight)
  double distance = 0.0;      // m walked by the person
  double shortest_time = 0.0; // pathDistance(start, goal) / person speed
  int steps = 0;              // WAITs
  int actions = 0;            // every action
  bool capped = false;        // ended by the time cap
};

// The planner `name` (single_robot, heuristic, uct) as evaluate_fleet runs it on `instance`: UCT
// seeded from the instance's person seed (so a run does not depend on which others run).
// Throws std::invalid_argument for another name.
std::unique_ptr<FleetPlanner> makeFleetPlanner(const std::string& name, const FleetDomain& domain,
                                               const UctParams& uct, const FleetInstance& instance);

// One episode: the planner decides until WAIT, each action applied (and observed), until the
// goal or the cap. Throws std::logic_error when a planner returns an inapplicable action or more
// than max_instant actions in a row without WAIT.
FleetEpisodeResult runFleetEpisode(const FleetDomain& domain, FleetPlanner& planner, const FleetInstance& instance,
                                   int max_instant = 1000,
                                   std::vector<std::pair<FleetAction, FleetStep>>* trace = nullptr);

// One row of instances.csv.
struct FleetRun {
  int instance = 0;
  std::string planner;
  double robot_speed = 0.0;
  double utility_weight = 0.0;
  VertexId start_node = kNoVertex, goal_node = kNoVertex;
  FleetEpisodeResult result;
  double normalised_time = 0.0;  // result.time / result.shortest_time (0 when that is 0)
};

// A run of `planner` on `instance` with its result (normalised_time filled in).
FleetRun makeFleetRun(const FleetInstance& instance, const std::string& planner, const FleetParams& params,
                      const FleetEpisodeResult& result);

// The header and rows of instances.csv: instance,planner,robot_speed,utility_weight,start_node,
// goal_node,time,utility_loss,reward,distance,normalised_time,capped.
std::string fleetInstancesCsv(const std::vector<FleetRun>& runs);
// The rows of an instances.csv text (its header checked) with the values as printed (time,
// utility_loss, reward, distance, normalised_time, capped; shortest_time, steps and actions 0).
// fleetInstancesCsv of the result gives the same text. Throws std::runtime_error naming `source`
// and the line on a malformed table.
std::vector<FleetRun> parseFleetInstancesCsv(const std::string& text, const std::string& source);

// Per (planner, robot speed, utility weight): means and standard errors, and the paired t-test
// of each planner against `baseline` (single_robot) on reward over the same instances.
// evaluate_fleet summarises the runs as parsed back from its instances.csv, so that a merge of
// shards (which has only their tables) gives the same summary as a single run.
struct FleetSettingSummary {
  std::string planner;
  double robot_speed = 0.0, utility_weight = 0.0;
  SampleStats normalised_time, utility_loss, reward, time;
  int capped = 0;
  bool compared = false;              // the baseline ran on the same instances (not for itself)
  TTestResult reward_vs_baseline;     // planner minus baseline
  double reward_difference = 0.0;     // mean paired difference
};
std::vector<FleetSettingSummary> summarizeFleetRuns(const std::vector<FleetRun>& runs,
                                                    const std::string& baseline = "single_robot");
std::string fleetSummaryCsv(const std::vector<FleetSettingSummary>& summary);
std::string fleetSummaryMarkdown(const std::vector<FleetSettingSummary>& summary, const std::string& title);

}  // namespace mrg
