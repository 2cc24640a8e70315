#pragma once
// The paper's Experiment 1 ("Simulated Human Agent"): a simulated person who draws every move
// from the hand-coded human motion model, guided by a Policy (value iteration or the heuristic)
// until the goal or a distance cap; problem instances <startNode, startDir, goalNode>; and the
// statistics of Fig. 4 (normalised distance means with standard errors, heuristic/VI ratio,
// Student's t-test, capped episodes).
//
// Determinism: every episode has its own std::mt19937_64, seeded from (global seed, instance id,
// robot count, policy name) by episodeSeed(), so results do not depend on the number of threads
// or on the order in which episodes run.
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/guidance/policy.h"
#include "multi_robot_guidance/experiment/statistics.h"
#include "multi_robot_guidance/guidance/value_iteration.h"
#include "multi_robot_guidance/experiment/uct_policy.h"

namespace mrg {

// ---- Problem instances ----------------------------------------------------------------------

struct ProblemInstance {
  int id = 0;
  VertexId start_node = kNoVertex;
  DirectionBin start_dir = 0;
  VertexId goal_node = kNoVertex;
};

struct InstanceFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `count` instances: start != goal drawn uniformly over the vertices, start_dir uniformly over
// the 16 bins, ids 0..count-1. Pairs whose goal cannot be reached from the start are drawn again
// (on a connected graph this never happens). Deterministic for a seed on every platform.
// Throws std::invalid_argument when the graph has no two connected vertices.
std::vector<ProblemInstance> randomInstances(const Graph& graph, int count, uint64_t seed);

// Reads a CSV with a header naming at least id, start_node, start_dir, goal_node (found by
// name; other columns, such as a previous run's results, are ignored). UTF-8 or ASCII (a UTF-8
// byte-order mark is skipped), LF or CRLF line endings. Throws InstanceFormatError naming the
// file, the line and what is wrong (UTF-16 or NUL bytes, CR-only line endings, a column named
// twice, missing column, not an integer, an integer out of range -- named with its column --,
// node outside the graph, direction outside 0..15, start == goal, duplicate id; for the file: not
// a regular file, above kMaxWholeFileBytes). `graph` may be null: nodes are then only checked
// against the range of a vertex id.
std::vector<ProblemInstance> loadInstancesCsv(const std::string& path, const Graph* graph = nullptr);
std::vector<ProblemInstance> parseInstancesCsv(const std::string& text, const std::string& source_name,
                                               const Graph* graph = nullptr);

// ---- One episode ------------------------------------------------------------------------------

struct EpisodeOptions {
  double distance_cap = 300.0;  // m: the episode ends once this much is walked (crossing step counted)
  // Guard against a policy that never waits: more deterministic actions in a row than this
  // (placing robots and giving arrows can take at most robots + 1) throws std::logic_error.
  int max_actions_between_moves = 64;
  std::vector<ParamField> fields();
};

struct EpisodeOutcome {
  double distance = 0.0;  // metres walked, including the step that crossed the cap
  int steps = 0;          // moves from node to node
  int robots_placed = 0;
  bool reached_goal = false;
  bool capped = false;    // ended by the distance cap (then reached_goal is false)
};

// What happened in an episode, for tests, logs and the ROS comparison.
struct EpisodeEvent {
  State state;          // the state the action was taken in
  Action action;
  VertexId moved_to = kNoVertex;  // for wait: the node the person walked to
  double distance = 0.0;          // metres walked after this event
};

// A uniform double in [0, 1) from the top 53 bits of one draw (the same on every platform,
// unlike std::uniform_real_distribution).
double uniformUnit(std::mt19937_64& rng);
// An unbiased integer in [0, n), n > 0 (rejection sampling; std::uniform_int_distribution
// differs between standard libraries, and instances must be the same everywhere for a seed).
uint64_t uniformIndex(std::mt19937_64& rng, uint64_t n);
// The splitmix64 mixing function (seeds derived from several inputs).
uint64_t splitmix64(uint64_t x);
// Draws a node from a motion distribution (one uniform draw; the probabilities need not sum
// to exactly 1: the last outcome with positive probability takes the rest). Throws
// std::invalid_argument for an empty distribution or one with no positive probability.
VertexId sampleMotion(const std::vector<MotionOutcome>& outcomes, std::mt19937_64& rng);

// One move of the person from s (not the goal) on wait: a node drawn from
// model.humanMotion(s, goal) (one draw of rng), s moved there (Alg. 1), the edge's length added
// to *walked. Returns the node walked to.
VertexId walkOneStep(const GuidanceModel& model, State& s, VertexId goal, std::mt19937_64& rng, double* walked);

// Runs the policy from `start` until the policy's goal or the cap: the policy acts until it
// waits, then the person moves to a node drawn from model.humanMotion (policy.startEpisode()
// first). `trace` (optional) receives every action.
EpisodeOutcome simulateEpisode(const GuidanceModel& model, const Policy& policy, const State& start,
                               std::mt19937_64& rng, const EpisodeOptions& options = {},
                               std::vector<EpisodeEvent>* trace = nullptr);

// The exact expected distance walked from `start` under `policy` (any Policy; a random one is
// asked once per state): the states reachable from start under it are gathered (at most
// max_states, else std::length_error), then their values are swept (Gauss-Seidel) until no value
// changes by more than epsilon metres, each kept at most `floor` metres (VI's value floor).
// For the value-iteration policy this is its own minus V within epsilon. A policy with memory
// (Policy::startEpisode) is asked as if each state began an episode: for the tree search that
// is its search with a fresh tree per decision (the kept tree's decisions depend on the episode's
// history; evaluate's episodes measure those).
double expectedDistanceUnderPolicy(const GuidanceModel& model, const Policy& policy, const State& start,
                                   double epsilon = 0.01, double floor = 500.0, size_t max_states = 2000000);

// The seed of one episode (splitmix64 mixing of the four inputs).
uint64_t episodeSeed(uint64_t global_seed, int instance_id, int robots, const std::string& policy_name);

// ---- Experiment 1 -----------------------------------------------------------------------------

struct Experiment1Options {
  // The robot-count sweep: every instance runs with first_robot_count .. last_robot_count
  // robots; last_robot_count <= the model's maxRobots (one VI solve per goal serves every count).
  int first_robot_count = 1;
  int last_robot_count = 5;
  uint64_t seed = 0;
  int threads = 0;     // 0 = std::thread::hardware_concurrency()
  bool run_vi = true;
  bool run_heuristic = true;
  bool run_uct = false;  // the tree search on the model (experiment/uct_policy.h)
  EpisodeOptions episode;
  ValueIterationParams vi;
  GuidanceUctParams uct;  // its seed is replaced by `seed`
};

// Results of one instance; the vectors are indexed by robots - first_robot_count.
struct InstanceRuns {
  ProblemInstance instance;
  double path_distance = 0.0;  // pathDist(start, goal), the normaliser
  std::vector<EpisodeOutcome> vi;
  std::vector<EpisodeOutcome> heuristic;
  std::vector<EpisodeOutcome> uct;
  std::vector<double> vi_expected;  // minus V(start state): expected metres under VI
};

struct RobotCountSummary {
  int robots = 0;
  SampleStats vi;           // normalised distance (distance / pathDist)
  SampleStats heuristic;
  SampleStats vi_expected;  // normalised expected distance
  double ratio = 0.0;       // heuristic mean / VI mean
  TTestResult ttest;        // Student's two-sample t-test, heuristic vs VI
  int vi_capped = 0;
  int heuristic_capped = 0;
  SampleStats uct;          // normalised distance of the tree search (n = 0 when not run)
  int uct_capped = 0;
  // The tree search against VI, paired by instance: mean of the per-instance differences of the
  // normalised distances over VI's mean (the relative gap), and its standard error.
  double uct_gap = 0.0;
  double uct_gap_se = 0.0;
};

struct Experiment1Progress {
  size_t done = 0;   // instances finished
  size_t total = 0;
  size_t goals_solved = 0;
  double elapsed_seconds = 0.0;
  double remaining_seconds = 0.0;  // estimate: elapsed / done * (total - done); NaN before the first
};
using Experiment1ProgressCallback = std::function<void(const Experiment1Progress&)>;

struct Experiment1Result {
  int first_robot_count = 1;  // the sweep's robot counts, as in Experiment1Options
  int last_robot_count = 5;
  bool have_uct = false;  // the tree search ran (its columns are in the tables)
  std::vector<InstanceRuns> runs;  // in the order of the instances given
  std::vector<RobotCountSummary> summary;  // per robot count, first_robot_count first
  size_t goals_solved = 0;
  double vi_seconds = 0.0;     // summed over threads
  double wall_seconds = 0.0;
};

// Runs every instance once per policy for each robot count, in parallel over goals (one VI
// solve per goal with the model's maxRobots, shared by every instance and robot count with that
// goal). The episode of (instance, k, policy) uses episodeSeed(seed, instance.id, k, policy), the
// tree search's that of VI (common random numbers: the paired gap then has a small variance).
// The callback is called (serialised, from worker threads) after each instance.
// Throws std::invalid_argument for bad options or an instance outside the model's graph.
Experiment1Result runExperiment1(const GuidanceModel& model, const std::vector<ProblemInstance>& instances,
                                 const Experiment1Options& options,
                                 const Experiment1ProgressCallback& progress = {});

// ---- Many instances, without holding their runs ------------------------------------------------
// A million instances' runs take about 1 GB in memory (and as much again as CSV text): the
// evaluate tool keeps them in an InstanceRunsStore on disk instead and streams the tables.

// Receives each instance's runs as it finishes (serialised, from worker threads); `index` is
// the instance's position in the instances given. They finish goal by goal, not in order.
using InstanceRunsSink = std::function<void(size_t index, const InstanceRuns& runs)>;
// runExperiment1 handing every instance's runs to `sink` instead of keeping them: the result
// has no runs and no summary (summarizeExperiment1 of the runs as the sink kept them).
Experiment1Result runExperiment1Streaming(const GuidanceModel& model,
                                          const std::vector<ProblemInstance>& instances,
                                          const Experiment1Options& options, const InstanceRunsSink& sink,
                                          const Experiment1ProgressCallback& progress = {});

// Calls its argument with every instance's runs, in instance order; may be called more than once
// (the summary reads the runs twice), each time in the same order.
using InstanceRunsVisitor = std::function<void(const std::function<void(const InstanceRuns&)>&)>;

// Every instance's runs as fixed-size records in a ScratchFile (util/atomic_file.h) in `dir`,
// which disappears with the store (or its process): put in any order from any thread, read
// back in instance order. Memory does not grow with the number of instances. With `with_uct`
// the records carry the tree search's runs too (without, they are dropped). Throws FileError
// naming `dir`.
class InstanceRunsStore {
 public:
  InstanceRunsStore(const std::string& dir, size_t count, int first_robot_count, int last_robot_count,
                    bool with_uct = false);
  ~InstanceRunsStore();
  void put(size_t index, const InstanceRuns& runs);
  // Every instance's runs in instance order (each one put before).
  void forEach(const std::function<void(const InstanceRuns&)>& visit) const;
  InstanceRunsVisitor visitor() const;

 private:
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
  size_t count_ = 0;
  int first_robot_count_ = 1, last_robot_count_ = 0;
  bool with_uct_ = false;
  size_t record_size_ = 0;
};

// Fig. 4 statistics from the runs (robot counts first_robot_count..last_robot_count).
std::vector<RobotCountSummary> summarizeExperiment1(const std::vector<InstanceRuns>& runs,
                                                    int first_robot_count, int last_robot_count,
                                                    bool have_vi = true,
                                                    bool have_heuristic = true,
                                                    bool have_uct = false);
// The same statistics (the same bits) from runs that are visited, not held: two passes.
std::vector<RobotCountSummary> summarizeExperiment1(const InstanceRunsVisitor& runs,
                                                    int first_robot_count, int last_robot_count,
                                                    bool have_vi, bool have_heuristic,
                                                    bool have_uct = false);

// Output tables. Per-instance CSV (the reference instance files' naming): id,start_node,
// start_dir,goal_node,path_distance, then for each k: vi_distance_kK,heuristic_distance_kK,
// vi_expected_kK,vi_capped_kK,heuristic_capped_kK (empty where a policy was not run), and where
// the tree search ran uct_distance_kK,uct_capped_kK.
std::string experiment1InstancesCsv(const Experiment1Result& result);
// The same text written row by row as the runs are visited.
void writeExperiment1InstancesCsv(std::ostream& out, const InstanceRunsVisitor& runs,
                                  int first_robot_count, int last_robot_count, bool have_uct = false);
// Per robot count: robots, means and s.e. of both policies, ratio, t, p, capped counts,
// mean normalised expected distance; where the tree search ran also uct_mean, uct_se,
// uct_capped, uct_gap, uct_gap_se.
std::string experiment1SummaryCsv(const Experiment1Result& result);
// The same as a Markdown table (the reference README's layout), with a title line.
std::string experiment1SummaryMarkdown(const Experiment1Result& result, const std::string& title);

// "1h 02m", "3m 05s", "12s".
std::string formatDuration(double seconds);

}  // namespace mrg
