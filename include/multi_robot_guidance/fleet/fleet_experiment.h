#pragma once
// Batch experiments of the fleet domain (the evaluate_fleet tool): paired instances, episodes
// of a planner, the per-instance table and the summary with paired tests.
#include <cstdint>
#include <functional>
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
};

// The header and rows of instances.csv: instance,planner,robot_speed,utility_weight,start_node,
// goal_node,time,utility_loss,reward,distance,normalised_time,capped.
std::string fleetInstancesCsv(const std::vector<FleetRun>& runs);

// Per (planner, robot speed, utility weight): means and standard errors, and the paired t-test
// of each planner against `baseline` (single_robot) on reward over the same instances.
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
