#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/util/hash.h"
#include "multi_robot_guidance/util/files.h"

#include <algorithm>
#include <tuple>
#include <unordered_map>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/csv.h"
#include "multi_robot_guidance/util/parallel.h"

namespace mrg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string formatNumber(double v, const char* format = "%.6g") {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

}  // namespace

uint64_t uniformIndex(std::mt19937_64& rng, uint64_t n) {
  const uint64_t max = std::numeric_limits<uint64_t>::max();
  const uint64_t limit = max - max % n;
  uint64_t draw;
  do {
    draw = rng();
  } while (draw >= limit);
  return draw % n;
}

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::vector<ParamField> EpisodeOptions::fields() {
  return {
      ParamField::realField("distance_cap", "m",
                            "an episode ends once the person has walked this far (crossing step counted)",
                            &distance_cap, 0.0),
      ParamField::integerField("max_actions_between_moves",
                               "more placements/arrows in a row than this is a policy error",
                               &max_actions_between_moves, 1),
  };
}

// ---- Problem instances ------------------------------------------------------------------------

std::vector<ProblemInstance> randomInstances(const Graph& graph, int count, uint64_t seed) {
  if (count < 0) throw std::invalid_argument("randomInstances: count must be >= 0");
  const size_t n = graph.numVertices();
  bool any_pair = false;
  for (const auto& component : graph.connectedComponents()) any_pair |= component.size() >= 2;
  if (count > 0 && !any_pair) {
    throw std::invalid_argument("randomInstances: the graph has no two connected vertices");
  }
  std::vector<std::vector<double>> distance_cache(n);
  std::mt19937_64 rng(seed);
  std::vector<ProblemInstance> instances;
  instances.reserve(static_cast<size_t>(count));
  while (static_cast<int>(instances.size()) < count) {
    ProblemInstance inst;
    inst.id = static_cast<int>(instances.size());
    inst.start_node = static_cast<VertexId>(uniformIndex(rng, n));
    // goal uniform over the other n - 1 vertices
    VertexId goal = static_cast<VertexId>(uniformIndex(rng, n - 1));
    if (goal >= inst.start_node) ++goal;
    inst.goal_node = goal;
    inst.start_dir = static_cast<DirectionBin>(uniformIndex(rng, kNumDirections));
    auto& dist = distance_cache[static_cast<size_t>(inst.start_node)];
    if (dist.empty()) dist = shortestPathDistances(graph, inst.start_node);
    if (std::isinf(dist[static_cast<size_t>(goal)])) continue;  // unreachable: draw again
    instances.push_back(inst);
  }
  return instances;
}

namespace {

// The text of a CSV as the reader takes it: a UTF-8 byte-order mark dropped; what csvTextProblem
// refuses (UTF-16, NUL bytes, CR-only line endings) refused, saying so.
std::string csvTextOf(const std::string& text, const std::string& source_name) {
  const std::string problem = csvTextProblem(text);
  if (!problem.empty()) throw InstanceFormatError(source_name + ": " + problem);
  return withoutUtf8Bom(text);
}

}  // namespace

std::vector<ProblemInstance> parseInstancesCsv(const std::string& text, const std::string& source_name,
                                               const Graph* graph) {
  std::istringstream in(csvTextOf(text, source_name));
  int line_number = 0;
  auto fail = [&](const std::string& what) -> InstanceFormatError {
    return InstanceFormatError(source_name + ":" + std::to_string(line_number) + ": " + what);
  };
  // header: the first non-empty line; a name given twice is refused, not resolved to the first
  const std::vector<std::string> header = readCsvHeader(in, &line_number);
  if (header.empty()) {
    throw InstanceFormatError(source_name + ": empty file (expected a header with id,start_node,start_dir,goal_node)");
  }
  const std::vector<std::string> required{"id", "start_node", "start_dir", "goal_node"};
  std::string column_problem;
  const std::vector<size_t> column = csvColumns(header, required, &column_problem);
  if (!column_problem.empty()) throw fail(column_problem);
  // Every field is range-checked as read (a 64-bit value is never narrowed to an int unseen):
  // the message names the file, the line and the column (number and name).
  const long long max_node = graph ? static_cast<long long>(graph->numVertices()) - 1
                                   : static_cast<long long>(std::numeric_limits<VertexId>::max());
  const long long lowest[4] = {0, 0, 0, 0};
  const long long highest[4] = {std::numeric_limits<int>::max(), max_node, kNumDirections - 1, max_node};
  const std::string node_wrong = graph ? "is not a vertex of the graph" : "is out of range for a vertex id";
  const std::string what_is_wrong[4] = {"is out of range for an id", node_wrong, "is not a direction bin",
                                        node_wrong};
  std::vector<ProblemInstance> instances;
  std::set<int> ids;
  std::vector<std::string> fields;
  while (readCsvRow(in, &line_number, &fields)) {
    long long values[4];
    for (size_t r = 0; r < required.size(); ++r) {
      const std::string where = "column " + std::to_string(column[r] + 1) + " ('" + required[r] + "')";
      if (column[r] >= fields.size()) throw fail("missing value for '" + required[r] + "' (" + where + ")");
      const std::string& text = fields[column[r]];
      const IntParse parsed = parseInt(text, &values[r]);
      if (parsed == IntParse::NotInteger) {
        throw fail("'" + required[r] + "' is not an integer: '" + text + "' (" + where + ")");
      }
      if (parsed == IntParse::OutOfRange || values[r] < lowest[r] || values[r] > highest[r]) {
        const std::string shown = parsed == IntParse::OutOfRange ? text : std::to_string(values[r]);
        const std::string noun = r == 1 || r == 3 ? "node " : r == 2 ? "start_dir " : "id ";
        throw fail(where + ": " + noun + shown + " " + what_is_wrong[r] + " (" + std::to_string(lowest[r]) + ".." +
                   std::to_string(highest[r]) + ")");
      }
    }
    ProblemInstance inst;
    inst.id = static_cast<int>(values[0]);
    inst.start_node = static_cast<VertexId>(values[1]);
    inst.start_dir = static_cast<DirectionBin>(values[2]);
    inst.goal_node = static_cast<VertexId>(values[3]);
    if (!ids.insert(inst.id).second) throw fail("duplicate id " + std::to_string(inst.id));
    if (inst.start_node == inst.goal_node) throw fail("start_node equals goal_node");
    instances.push_back(inst);
  }
  return instances;
}

std::vector<ProblemInstance> loadInstancesCsv(const std::string& path, const Graph* graph) {
  std::string text;
  try {
    text = readWholeFile(path);
  } catch (const FileReadError& e) {
    using Problem = FileReadError::Problem;
    throw InstanceFormatError(path + (e.problem == Problem::CannotOpen   ? ": cannot open the instance file"
                                      : e.problem == Problem::ReadFailed ? ": error while reading the instance file"
                                                                         : ": instance file " + e.detail));
  }
  return parseInstancesCsv(text, path, graph);
}

// ---- Episodes ---------------------------------------------------------------------------------

double uniformUnit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

VertexId sampleMotion(const std::vector<MotionOutcome>& outcomes, std::mt19937_64& rng) {
  VertexId last_positive = kNoVertex;
  for (const auto& o : outcomes) {
    if (o.probability > 0.0) last_positive = o.next;
  }
  if (last_positive == kNoVertex) {
    throw std::invalid_argument("sampleMotion: the motion distribution has no outcome with positive probability");
  }
  const double u = uniformUnit(rng);
  double cumulative = 0.0;
  for (const auto& o : outcomes) {
    if (o.probability <= 0.0) continue;
    cumulative += o.probability;
    if (u < cumulative) return o.next;
  }
  return last_positive;  // rounding: the sum fell just short of 1
}

uint64_t episodeSeed(uint64_t global_seed, int instance_id, int robots, const std::string& policy_name) {
  const uint64_t name_hash = fnv1a64(policy_name.data(), policy_name.size(), kFnvRecordSeed);
  uint64_t h = splitmix64(global_seed);
  h = splitmix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(instance_id)));
  h = splitmix64(h ^ static_cast<uint64_t>(static_cast<uint32_t>(robots)));
  return splitmix64(h ^ name_hash);
}

// ---- Episodes: simulation -----------------------------------------------------------------------

VertexId walkOneStep(const GuidanceModel& model, State& s, VertexId goal, std::mt19937_64& rng, double* walked) {
  const VertexId next = sampleMotion(model.humanMotion(s, goal), rng);
  *walked += euclidDist(model.graph(), s.cur_node, next);
  s = model.moveTo(s, next);
  return next;
}

EpisodeOutcome simulateEpisode(const GuidanceModel& model, const Policy& policy, const State& start,
                               std::mt19937_64& rng, const EpisodeOptions& options,
                               std::vector<EpisodeEvent>* trace) {
  const VertexId goal = policy.goal();
  EpisodeOutcome outcome;
  State s = start;
  int actions_since_move = 0;
  policy.startEpisode();
  while (s.cur_node != goal) {
    const Action a = policy.act(s);
    if (a.type != ActionType::Wait) {
      if (++actions_since_move > options.max_actions_between_moves) {
        throw std::logic_error("simulateEpisode: policy '" + policy.name() + "' took more than " +
                               std::to_string(options.max_actions_between_moves) +
                               " actions without waiting, at " + toString(s));
      }
      if (a.type == ActionType::PlaceRobot) ++outcome.robots_placed;
      if (trace) trace->push_back(EpisodeEvent{s, a, kNoVertex, outcome.distance});
      s = model.applyDeterministic(s, a);
      continue;
    }
    actions_since_move = 0;
    const State before = s;
    const VertexId next = walkOneStep(model, s, goal, rng, &outcome.distance);
    ++outcome.steps;
    if (trace) trace->push_back(EpisodeEvent{before, a, next, outcome.distance});
    if (s.cur_node != goal && outcome.distance >= options.distance_cap) {
      outcome.capped = true;
      break;
    }
  }
  outcome.reached_goal = s.cur_node == goal;
  return outcome;
}

double expectedDistanceUnderPolicy(const GuidanceModel& model, const Policy& policy, const State& start,
                                   double epsilon, double floor, size_t max_states) {
  const VertexId goal = policy.goal();
  // Reachable states under the policy, each with its successors: (local index, probability, metres).
  struct Entry {
    std::vector<std::tuple<size_t, double, double>> next;
  };
  std::unordered_map<size_t, size_t> local;
  std::vector<State> states;
  std::vector<Entry> entries;
  const auto indexOf = [&](const State& s) {
    const auto [it, added] = local.emplace(model.stateIndex(s), states.size());
    if (added) {
      if (states.size() >= max_states) {
        throw std::length_error("expectedDistanceUnderPolicy: more than " + std::to_string(max_states) +
                                " states reachable");
      }
      states.push_back(s);
      entries.emplace_back();
    }
    return it->second;
  };
  indexOf(start);
  for (size_t i = 0; i < states.size(); ++i) {
    const State s = states[i];
    if (s.cur_node == goal) continue;
    policy.startEpisode();  // a policy with memory is asked as if each state began an episode
    const Action a = policy.act(s);
    if (a.type != ActionType::Wait) {
      const size_t j = indexOf(model.applyDeterministic(s, a));
      entries[i].next.emplace_back(j, 1.0, 0.0);
      continue;
    }
    for (const MotionOutcome& o : model.humanMotion(s, goal)) {
      if (o.probability <= 0.0) continue;
      const size_t j = indexOf(model.moveTo(s, o.next));
      entries[i].next.emplace_back(j, o.probability, euclidDist(model.graph(), s.cur_node, o.next));
    }
  }
  std::vector<double> value(states.size(), 0.0);
  for (double change = kInfinity; change > epsilon;) {
    change = 0.0;
    for (size_t i = states.size(); i-- > 0;) {
      if (states[i].cur_node == goal) continue;
      double v = 0.0;
      for (const auto& [j, p, metres] : entries[i].next) v += p * (metres + value[j]);
      v = std::min(v, floor);
      change = std::max(change, std::abs(v - value[i]));
      value[i] = v;
    }
  }
  return value[0];
}

// ---- Experiment 1 ---------------------------------------------------------------------------------

namespace {

// Throws std::invalid_argument for a robot range the model cannot serve or an instance that does
// not fit its graph, before any solve.
void checkExperiment1Input(const GuidanceModel& model, const std::vector<ProblemInstance>& instances,
                           const Experiment1Options& options) {
  const Graph& graph = model.graph();
  if (options.first_robot_count < 0 || options.last_robot_count < options.first_robot_count) {
    throw std::invalid_argument("runExperiment1: robot counts " + std::to_string(options.first_robot_count) + ".." +
                                std::to_string(options.last_robot_count) + " are not a range");
  }
  if (options.last_robot_count > model.maxRobots()) {
    throw std::invalid_argument("runExperiment1: " + std::to_string(options.last_robot_count) +
                                " robots asked, the model has maxRobots = " + std::to_string(model.maxRobots()));
  }
  for (const auto& inst : instances) {
    if (!graph.contains(inst.start_node) || !graph.contains(inst.goal_node) || inst.start_node == inst.goal_node ||
        inst.start_dir < 0 || inst.start_dir >= kNumDirections) {
      throw std::invalid_argument("runExperiment1: instance " + std::to_string(inst.id) + " (start " +
                                  std::to_string(inst.start_node) + ", dir " + std::to_string(inst.start_dir) +
                                  ", goal " + std::to_string(inst.goal_node) + ") does not fit the graph of " +
                                  std::to_string(graph.numVertices()) + " vertices");
    }
  }
}

// One instance's episodes with every robot count of the sweep, under each policy given (null:
// not run); `to_goal` is pathDist(., goal), the normaliser.
InstanceRuns runInstance(const GuidanceModel& model, const ProblemInstance& inst,
                         const std::vector<double>& to_goal, const ValueIterationPolicy* vi,
                         const HeuristicPolicy* heuristic, const UctPolicy* uct,
                         const Experiment1Options& options) {
  InstanceRuns runs;
  runs.instance = inst;
  runs.path_distance = to_goal[static_cast<size_t>(inst.start_node)];
  // The rule: the results are distances divided by path_distance, so it must be finite and > 0.
  // Infinite (or NaN) means the goal cannot be reached; 0 means it can (start != goal is
  // checked before) but through edges of length 0, and the ratio is undefined: a distinct error.
  if (std::isinf(runs.path_distance) || std::isnan(runs.path_distance)) {
    throw std::invalid_argument("runExperiment1: instance " + std::to_string(inst.id) +
                                ": the goal cannot be reached from the start (" +
                                unreachableReason(model.graph(), inst.start_node, inst.goal_node) + ")");
  }
  if (!(runs.path_distance > 0.0)) {
    throw std::invalid_argument("runExperiment1: instance " + std::to_string(inst.id) + ": start " +
                                std::to_string(inst.start_node) + " and goal " +
                                std::to_string(inst.goal_node) +
                                " are at path distance 0 (edges of length 0); the distance ratios are undefined");
  }
  for (int k = options.first_robot_count; k <= options.last_robot_count; ++k) {
    const State start = model.startState(inst.start_node, inst.start_dir, k);
    if (vi) {
      std::mt19937_64 rng(episodeSeed(options.seed, inst.id, k, vi->name()));
      runs.vi.push_back(simulateEpisode(model, *vi, start, rng, options.episode));
      runs.vi_expected.push_back(vi->expectedDistance(start));
    }
    if (heuristic) {
      std::mt19937_64 rng(episodeSeed(options.seed, inst.id, k, heuristic->name()));
      runs.heuristic.push_back(simulateEpisode(model, *heuristic, start, rng, options.episode));
    }
    if (uct) {
      // Common random numbers: the person's moves come from the generator of VI's episode, so
      // where both policies act alike they walk alike and the paired gap shows the policies'
      // difference, not the draws' (the search's own generators are separate).
      std::mt19937_64 rng(episodeSeed(options.seed, inst.id, k, "vi"));
      runs.uct.push_back(simulateEpisode(model, *uct, start, rng, options.episode));
    }
  }
  return runs;
}

}  // namespace

Experiment1Result runExperiment1Streaming(const GuidanceModel& model,
                                          const std::vector<ProblemInstance>& instances,
                                          const Experiment1Options& options, const InstanceRunsSink& sink,
                                          const Experiment1ProgressCallback& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Graph& graph = model.graph();
  checkExperiment1Input(model, instances, options);

  Experiment1Result result;
  result.first_robot_count = options.first_robot_count;
  result.last_robot_count = options.last_robot_count;
  result.have_uct = options.run_uct;
  std::map<VertexId, std::vector<size_t>> by_goal;
  for (size_t i = 0; i < instances.size(); ++i) by_goal[instances[i].goal_node].push_back(i);
  std::vector<std::pair<VertexId, std::vector<size_t>>> goals(by_goal.begin(), by_goal.end());

  std::mutex mutex;  // guards the sink, the progress counters and the callback
  size_t done = 0;
  double vi_seconds = 0.0;

  parallelFor(goals.size(), options.threads, [&](size_t g) {
    const VertexId goal = goals[g].first;
    std::unique_ptr<ValueIterationPolicy> vi;
    if (options.run_vi) {
      auto solution = std::make_shared<ValueIterationSolution>(solveValueIteration(model, goal, options.vi));
      {
        std::lock_guard<std::mutex> lock(mutex);
        vi_seconds += solution->stats.seconds;
        ++result.goals_solved;
      }
      vi = std::make_unique<ValueIterationPolicy>(model, solution);
    }
    std::unique_ptr<HeuristicPolicy> heuristic;
    if (options.run_heuristic) heuristic = std::make_unique<HeuristicPolicy>(model, goal);
    std::unique_ptr<UctPolicy> uct;
    if (options.run_uct) {
      GuidanceUctParams uct_params = options.uct;
      uct_params.seed = options.seed;
      uct = std::make_unique<UctPolicy>(model, goal, uct_params);
    }
    const std::vector<double> to_goal = shortestPathDistances(graph, goal);
    for (size_t index : goals[g].second) {
      const InstanceRuns runs =
          runInstance(model, instances[index], to_goal, vi.get(), heuristic.get(), uct.get(), options);
      std::lock_guard<std::mutex> lock(mutex);
      if (sink) sink(index, runs);
      ++done;
      if (progress) {
        Experiment1Progress p;
        p.done = done;
        p.total = instances.size();
        p.goals_solved = result.goals_solved;
        p.elapsed_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        p.remaining_seconds = p.elapsed_seconds / static_cast<double>(done) *
                              static_cast<double>(p.total - done);
        progress(p);
      }
    }
  });
  result.vi_seconds = vi_seconds;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

Experiment1Result runExperiment1(const GuidanceModel& model, const std::vector<ProblemInstance>& instances,
                                 const Experiment1Options& options,
                                 const Experiment1ProgressCallback& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<InstanceRuns> runs(instances.size());
  Experiment1Result result = runExperiment1Streaming(
      model, instances, options, [&](size_t index, const InstanceRuns& r) { runs[index] = r; }, progress);
  result.runs = std::move(runs);
  result.summary = summarizeExperiment1(result.runs, options.first_robot_count, options.last_robot_count, options.run_vi,
                                        options.run_heuristic, options.run_uct);
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

// ---- Many instances: the runs on disk -----------------------------------------------------------

namespace {

// One instance's record: id, start_node, start_dir, goal_node (int32 each), path_distance
// (f64), then per robot count: flags (u8), the VI episode (distance f64, steps i32, robots
// placed i32), the heuristic's (the same), the VI expected distance (f64); in a store with the
// tree search also its flags (u8) and episode (the same as VI's).
constexpr size_t kRecordHead = 4 * 4 + 8;
constexpr size_t kRecordPerCount = 1 + 2 * (8 + 4 + 4) + 8;
constexpr size_t kRecordPerCountUct = 1 + 8 + 4 + 4;
enum RecordFlag : uint8_t {
  kHasVi = 1, kViCapped = 2, kViReached = 4, kHasHeuristic = 8, kHeuristicCapped = 16,
  kHeuristicReached = 32, kHasExpected = 64
};
enum UctRecordFlag : uint8_t { kHasUct = 1, kUctCapped = 2, kUctReached = 4 };

template <typename T>
void putField(char*& p, T value) {
  std::memcpy(p, &value, sizeof value);
  p += sizeof value;
}

template <typename T>
T takeField(const char*& p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  p += sizeof value;
  return value;
}

void putOutcome(char*& p, const EpisodeOutcome& e) {
  putField<double>(p, e.distance);
  putField<int32_t>(p, e.steps);
  putField<int32_t>(p, e.robots_placed);
}

EpisodeOutcome takeOutcome(const char*& p, bool capped, bool reached) {
  EpisodeOutcome e;
  e.distance = takeField<double>(p);
  e.steps = takeField<int32_t>(p);
  e.robots_placed = takeField<int32_t>(p);
  e.capped = capped;
  e.reached_goal = reached;
  return e;
}

InstanceRunsVisitor visitorOf(const std::vector<InstanceRuns>& runs) {
  return [&runs](const std::function<void(const InstanceRuns&)>& visit) {
    for (const auto& r : runs) visit(r);
  };
}

}  // namespace

struct InstanceRunsStore::Scratch {
  explicit Scratch(const std::string& dir) : file(dir) {}
  ScratchFile file;
};

InstanceRunsStore::InstanceRunsStore(const std::string& dir, size_t count, int first_robot_count,
                                     int last_robot_count, bool with_uct)
    : scratch_(std::make_unique<Scratch>(dir)),
      count_(count),
      first_robot_count_(first_robot_count),
      last_robot_count_(last_robot_count),
      with_uct_(with_uct),
      record_size_(kRecordHead + (kRecordPerCount + (with_uct ? kRecordPerCountUct : 0)) *
                                     static_cast<size_t>(std::max(0, last_robot_count - first_robot_count + 1))) {}

InstanceRunsStore::~InstanceRunsStore() = default;

void InstanceRunsStore::put(size_t index, const InstanceRuns& runs) {
  if (index >= count_) {
    throw std::out_of_range("InstanceRunsStore: instance " + std::to_string(index) + " of " + std::to_string(count_));
  }
  std::vector<char> record(record_size_);
  char* p = record.data();
  putField<int32_t>(p, runs.instance.id);
  putField<int32_t>(p, runs.instance.start_node);
  putField<int32_t>(p, runs.instance.start_dir);
  putField<int32_t>(p, runs.instance.goal_node);
  putField<double>(p, runs.path_distance);
  for (size_t i = 0; i < static_cast<size_t>(last_robot_count_ - first_robot_count_ + 1); ++i) {
    const bool vi = i < runs.vi.size(), h = i < runs.heuristic.size(), e = i < runs.vi_expected.size();
    const EpisodeOutcome none;
    const EpisodeOutcome& v = vi ? runs.vi[i] : none;
    const EpisodeOutcome& hh = h ? runs.heuristic[i] : none;
    putField<uint8_t>(p, static_cast<uint8_t>((vi ? kHasVi : 0) | (v.capped ? kViCapped : 0) |
                                              (v.reached_goal ? kViReached : 0) | (h ? kHasHeuristic : 0) |
                                              (hh.capped ? kHeuristicCapped : 0) |
                                              (hh.reached_goal ? kHeuristicReached : 0) | (e ? kHasExpected : 0)));
    putOutcome(p, v);
    putOutcome(p, hh);
    putField<double>(p, e ? runs.vi_expected[i] : 0.0);
    if (with_uct_) {
      const bool u = i < runs.uct.size();
      const EpisodeOutcome& t = u ? runs.uct[i] : none;
      putField<uint8_t>(p, static_cast<uint8_t>((u ? kHasUct : 0) | (t.capped ? kUctCapped : 0) |
                                                (t.reached_goal ? kUctReached : 0)));
      putOutcome(p, t);
    }
  }
  scratch_->file.write(static_cast<uint64_t>(index) * record_size_, record.data(), record_size_);
}

void InstanceRunsStore::forEach(const std::function<void(const InstanceRuns&)>& visit) const {
  constexpr size_t kBlock = 4096;  // records per read
  std::vector<char> block;
  const size_t counts = static_cast<size_t>(std::max(0, last_robot_count_ - first_robot_count_ + 1));
  for (size_t first = 0; first < count_; first += kBlock) {
    const size_t n = std::min(kBlock, count_ - first);
    block.resize(n * record_size_);
    scratch_->file.read(static_cast<uint64_t>(first) * record_size_, block.data(), block.size());
    for (size_t r = 0; r < n; ++r) {
      const char* p = block.data() + r * record_size_;
      InstanceRuns runs;
      runs.instance.id = takeField<int32_t>(p);
      runs.instance.start_node = takeField<int32_t>(p);
      runs.instance.start_dir = takeField<int32_t>(p);
      runs.instance.goal_node = takeField<int32_t>(p);
      runs.path_distance = takeField<double>(p);
      for (size_t i = 0; i < counts; ++i) {
        const uint8_t flags = takeField<uint8_t>(p);
        const EpisodeOutcome v = takeOutcome(p, flags & kViCapped, flags & kViReached);
        const EpisodeOutcome h = takeOutcome(p, flags & kHeuristicCapped, flags & kHeuristicReached);
        const double expected = takeField<double>(p);
        if (flags & kHasVi) runs.vi.push_back(v);
        if (flags & kHasHeuristic) runs.heuristic.push_back(h);
        if (flags & kHasExpected) runs.vi_expected.push_back(expected);
        if (with_uct_) {
          const uint8_t uct_flags = takeField<uint8_t>(p);
          const EpisodeOutcome u = takeOutcome(p, uct_flags & kUctCapped, uct_flags & kUctReached);
          if (uct_flags & kHasUct) runs.uct.push_back(u);
        }
      }
      visit(runs);
    }
  }
}

InstanceRunsVisitor InstanceRunsStore::visitor() const {
  return [this](const std::function<void(const InstanceRuns&)>& visit) { forEach(visit); };
}

// ---- Statistics and tables ----------------------------------------------------------------------

std::vector<RobotCountSummary> summarizeExperiment1(const std::vector<InstanceRuns>& runs, int first_robot_count,
                                                    int last_robot_count, bool have_vi, bool have_heuristic,
                                                    bool have_uct) {
  return summarizeExperiment1(visitorOf(runs), first_robot_count, last_robot_count, have_vi, have_heuristic,
                              have_uct);
}

std::vector<RobotCountSummary> summarizeExperiment1(const InstanceRunsVisitor& runs, int first_robot_count,
                                                    int last_robot_count, bool have_vi, bool have_heuristic,
                                                    bool have_uct) {
  const size_t counts = static_cast<size_t>(std::max(0, last_robot_count - first_robot_count + 1));
  struct Samples {  // normalised distances (distance / pathDist) of one robot count
    TwoPassStats vi, heuristic, expected, uct;
    TwoPassStats uct_minus_vi;  // paired by instance: UCT - VI
    int vi_capped = 0, heuristic_capped = 0, uct_capped = 0;
  };
  std::vector<Samples> samples(counts);
  // The first pass sums (and counts the capped episodes), the second the squared deviations.
  for (const bool again : {false, true}) {
    const auto feed = [again](TwoPassStats& stats, double x) { again ? stats.addAgain(x) : stats.add(x); };
    runs([&](const InstanceRuns& r) {
      for (size_t i = 0; i < counts; ++i) {
        Samples& s = samples[i];
        if (have_vi && i < r.vi.size()) {
          feed(s.vi, r.vi[i].distance / r.path_distance);
          if (!again) s.vi_capped += r.vi[i].capped ? 1 : 0;
        }
        if (have_vi && i < r.vi_expected.size()) feed(s.expected, r.vi_expected[i] / r.path_distance);
        if (have_heuristic && i < r.heuristic.size()) {
          feed(s.heuristic, r.heuristic[i].distance / r.path_distance);
          if (!again) s.heuristic_capped += r.heuristic[i].capped ? 1 : 0;
        }
        if (have_uct && i < r.uct.size()) {
          const double u = r.uct[i].distance / r.path_distance;
          feed(s.uct, u);
          if (!again) s.uct_capped += r.uct[i].capped ? 1 : 0;
          if (have_vi && i < r.vi.size()) feed(s.uct_minus_vi, u - r.vi[i].distance / r.path_distance);
        }
      }
    });
  }
  std::vector<RobotCountSummary> summary;
  for (size_t i = 0; i < counts; ++i) {
    RobotCountSummary s;
    s.robots = first_robot_count + static_cast<int>(i);
    s.vi = samples[i].vi.result();
    s.heuristic = samples[i].heuristic.result();
    s.vi_expected = samples[i].expected.result();
    s.vi_capped = samples[i].vi_capped;
    s.heuristic_capped = samples[i].heuristic_capped;
    s.uct = samples[i].uct.result();
    s.uct_capped = samples[i].uct_capped;
    const SampleStats gap = samples[i].uct_minus_vi.result();
    s.uct_gap = gap.n > 0 ? gap.mean / s.vi.mean : kNaN;
    s.uct_gap_se = gap.n > 1 ? gap.standard_error / s.vi.mean : kNaN;
    const bool both = s.vi.n > 0 && s.heuristic.n > 0;
    s.ratio = both ? s.heuristic.mean / s.vi.mean : kNaN;
    if (both && s.vi.n + s.heuristic.n >= 3) {
      s.ttest = studentTTestFromStats(s.heuristic, s.vi);
    } else {
      s.ttest.t = s.ttest.dof = s.ttest.p = kNaN;
    }
    summary.push_back(s);
  }
  return summary;
}

void writeExperiment1InstancesCsv(std::ostream& out, const InstanceRunsVisitor& runs, int first_robot_count,
                                  int last_robot_count, bool have_uct) {
  out << "id,start_node,start_dir,goal_node,path_distance";
  for (int k = first_robot_count; k <= last_robot_count; ++k) {
    out << ",vi_distance_k" << k << ",heuristic_distance_k" << k << ",vi_expected_k" << k << ",vi_capped_k"
        << k << ",heuristic_capped_k" << k;
    if (have_uct) out << ",uct_distance_k" << k << ",uct_capped_k" << k;
  }
  out << "\n";
  runs([&](const InstanceRuns& r) {
    out << r.instance.id << "," << r.instance.start_node << "," << r.instance.start_dir << ","
        << r.instance.goal_node << "," << formatNumber(r.path_distance, "%.6f");
    for (int k = first_robot_count; k <= last_robot_count; ++k) {
      const size_t i = static_cast<size_t>(k - first_robot_count);
      const bool vi = i < r.vi.size(), h = i < r.heuristic.size(), e = i < r.vi_expected.size();
      out << "," << (vi ? formatNumber(r.vi[i].distance, "%.6f") : "")
          << "," << (h ? formatNumber(r.heuristic[i].distance, "%.6f") : "")
          << "," << (e ? formatNumber(r.vi_expected[i], "%.6f") : "")
          << "," << (vi ? (r.vi[i].capped ? "1" : "0") : "")
          << "," << (h ? (r.heuristic[i].capped ? "1" : "0") : "");
      if (have_uct) {
        const bool u = i < r.uct.size();
        out << "," << (u ? formatNumber(r.uct[i].distance, "%.6f") : "") << ","
            << (u ? (r.uct[i].capped ? "1" : "0") : "");
      }
    }
    out << "\n";
  });
}

std::string experiment1InstancesCsv(const Experiment1Result& result) {
  std::ostringstream out;
  writeExperiment1InstancesCsv(out, visitorOf(result.runs), result.first_robot_count, result.last_robot_count,
                               result.have_uct);
  return out.str();
}

std::string experiment1SummaryCsv(const Experiment1Result& result) {
  std::ostringstream out;
  out << "robots,instances,heuristic_mean,heuristic_se,vi_mean,vi_se,ratio,t,dof,p,"
         "heuristic_capped,vi_capped,vi_expected_mean,vi_expected_se"
      << (result.have_uct ? ",uct_mean,uct_se,uct_capped,uct_gap,uct_gap_se" : "") << "\n";
  for (const auto& s : result.summary) {
    out << s.robots << "," << std::max(s.vi.n, s.heuristic.n) << "," << formatNumber(s.heuristic.mean)
        << "," << formatNumber(s.heuristic.standard_error) << "," << formatNumber(s.vi.mean) << ","
        << formatNumber(s.vi.standard_error) << "," << formatNumber(s.ratio) << ","
        << formatNumber(s.ttest.t) << "," << formatNumber(s.ttest.dof) << ","
        << formatNumber(s.ttest.p, "%.3e") << "," << s.heuristic_capped << "," << s.vi_capped << ","
        << formatNumber(s.vi_expected.mean) << "," << formatNumber(s.vi_expected.standard_error);
    if (result.have_uct) {
      out << "," << formatNumber(s.uct.mean) << "," << formatNumber(s.uct.standard_error) << "," << s.uct_capped
          << "," << formatNumber(s.uct_gap) << "," << formatNumber(s.uct_gap_se);
    }
    out << "\n";
  }
  return out.str();
}

std::string experiment1SummaryMarkdown(const Experiment1Result& result, const std::string& title) {
  auto meanSe = [](const SampleStats& s) {
    if (s.n == 0) return std::string("-");
    return formatNumber(s.mean, "%.3f") + " ± " + formatNumber(s.standard_error, "%.3f");
  };
  std::ostringstream out;
  out << "### " << title << "\n\n";
  const size_t n = result.summary.empty() ? 0 : std::max(result.summary[0].vi.n, result.summary[0].heuristic.n);
  out << n << " instances; distance normalised by pathDist(start, goal); Student two-sample t-test; "
      << "bold p < 0.05.\n\n";
  out << "| robots | heuristic mean ± s.e. | VI mean ± s.e. | heuristic/VI | t-test p | episodes capped "
         "(heuristic/VI) | VI expected mean ± s.e. |\n";
  out << "|---|---|---|---|---|---|---|\n";
  for (const auto& s : result.summary) {
    std::string p = std::isnan(s.ttest.p) ? "-" : formatNumber(s.ttest.p, "%.1e");
    if (!std::isnan(s.ttest.p) && s.ttest.p < 0.05) p = "**" + p + "**";
    out << "| " << s.robots << " | " << meanSe(s.heuristic) << " | " << meanSe(s.vi) << " | "
        << (std::isnan(s.ratio) ? "-" : formatNumber(s.ratio, "%.3f")) << " | " << p << " | "
        << (s.heuristic.n ? std::to_string(s.heuristic_capped) : "-") << "/"
        << (s.vi.n ? std::to_string(s.vi_capped) : "-") << " | " << meanSe(s.vi_expected) << " |\n";
  }
  if (result.have_uct) {
    out << "\nTree search (UCT) on the model; gap: mean paired difference of the normalised distances "
           "over VI's mean.\n\n";
    out << "| robots | UCT mean ± s.e. | VI mean ± s.e. | UCT - VI gap ± s.e. | episodes capped (UCT) |\n";
    out << "|---|---|---|---|---|\n";
    for (const auto& s : result.summary) {
      const std::string gap = std::isnan(s.uct_gap) ? "-"
                              : formatNumber(100.0 * s.uct_gap, "%.2f") + " % ± " +
                                    formatNumber(100.0 * s.uct_gap_se, "%.2f") + " %";
      out << "| " << s.robots << " | " << meanSe(s.uct) << " | " << meanSe(s.vi) << " | " << gap << " | "
          << (s.uct.n ? std::to_string(s.uct_capped) : "-") << " |\n";
    }
  }
  return out.str();
}

std::string formatDuration(double seconds) {
  if (std::isnan(seconds) || seconds < 0) return "?";
  const long long total = static_cast<long long>(std::llround(seconds));
  char buf[64];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh %02lldm", total / 3600, (total % 3600) / 60);
  } else if (total >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm %02llds", total / 60, total % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", total);
  }
  return buf;
}

}  // namespace mrg
