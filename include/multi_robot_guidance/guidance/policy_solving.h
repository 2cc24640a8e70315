#pragma once
// Precomputing the policies of a map: one value-iteration solve per goal, run in parallel over
// threads that share one GuidanceModel, each written to its own policy file (goal_<id>.policy)
// and listed in an index (index.yaml), reusing files whose header still matches.
//
// Shards: a run with shard I/N solves only the goals at positions p (in the sorted goal list)
// with p % N == I and writes an index part (index.part-I-of-N.yaml) instead of index.yaml;
// mergePolicyIndexParts() then writes the index.yaml a single run would have written. The index
// is a pure function of the goal list and the policy files' headers, so a merged index and a
// single run's index are the same text whenever the policy files are the same.
//
// Interrupted runs: before the first policy file is written, a run replaces its index (and
// index.yaml, which its files would make stale) by an *incomplete* index, and writes the whole
// index last; loadPolicyIndex refuses an incomplete one (IncompletePolicyIndexError), so a
// killed run never leaves an index that lists other files than the folder holds. A whole run and
// a merge also remove the temporaries of earlier writers that were killed (util/atomic_file.h).
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

namespace mrg {

struct PolicyIndexError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The index of a run that has not finished writing its folder (interrupted, or still running).
struct IncompletePolicyIndexError : PolicyIndexError {
  using PolicyIndexError::PolicyIndexError;
};

// Goals at sorted positions p with p % count == index.
struct Shard {
  int index = 0;
  int count = 1;
  bool whole() const { return count == 1; }
};
// "I/N" with 0 <= I < N; throws ParameterError naming `what` otherwise.
Shard parseShard(const std::string& text, const std::string& what = "--shard");
std::string toString(const Shard& shard);
std::vector<VertexId> shardGoals(const std::vector<VertexId>& sorted_goals, const Shard& shard);

// "all" (every vertex) or a comma / space separated list of vertex ids ("3,7,12", YAML-ish
// "[3, 7]" also accepted); sorted, duplicates removed. Throws ParameterError naming `what` for
// a malformed list or an id that is not a vertex of a graph with `num_vertices` vertices.
std::vector<VertexId> parseGoalList(const std::string& text, size_t num_vertices,
                                    const std::string& what = "--goals");

std::string policyFileName(VertexId goal);  // "goal_<id>.policy"
constexpr const char* kPolicyIndexFileName = "index.yaml";
std::string policyIndexPartFileName(const Shard& shard);  // "index.part-I-of-N.yaml"
// Whether `name` is one of the files a policy folder gets from this code: goal_<id>.policy,
// index.yaml, index.part-I-of-N.yaml.
bool isPolicyFolderFileName(const std::string& name);
// Removes the temporaries that killed writers left in a policy folder (only those of its own
// file names); returns their paths.
std::vector<std::string> removeAbandonedPolicyTemporaries(const std::string& dir);

struct PolicyIndexEntry {
  VertexId goal = kNoVertex;
  std::string file;  // relative to the index's directory
  uint64_t num_states = 0;
  int sweeps = 0;
  bool converged = true;
  double final_residual = 0.0;
  double seconds = 0.0;  // solve time recorded in the policy file
  bool operator==(const PolicyIndexEntry& o) const;
};

struct PolicyIndex {
  std::string map_file;
  std::string graph_file;
  uint64_t graph_hash = 0;
  uint64_t visibility_hash = 0;
  std::string model_name;  // "exp1", "exp2" or "custom"
  uint64_t model_hash = 0;
  std::vector<std::pair<std::string, std::string>> model_params;   // ModelParams::fields()
  std::string solver = "vi";
  uint64_t solver_hash = 0;
  std::vector<std::pair<std::string, std::string>> solver_params;  // ValueIterationParams::fields()
  int max_robots = 0;
  size_t num_vertices = 0;
  uint64_t num_states = 0;
  std::vector<VertexId> goals;  // every goal of the whole run (all shards), sorted
  Shard shard;                  // whole (0/1) for index.yaml
  std::vector<PolicyIndexEntry> entries;  // the goals solved (this shard's), sorted by goal

  const PolicyIndexEntry* find(VertexId goal) const;
};

// Deterministic text: the same index gives the same bytes.
std::string policyIndexToYaml(const PolicyIndex& index);
PolicyIndex parsePolicyIndexYaml(const std::string& text, const std::string& source_name);
// Throws PolicyIndexError naming the file (IncompletePolicyIndexError for an incomplete one).
PolicyIndex loadPolicyIndex(const std::string& path);
void savePolicyIndex(const PolicyIndex& index, const std::string& path);  // atomically
// Writes (atomically) the incomplete index a run leaves at `path` while it writes policy files;
// `writer` says which run ("solve_policies (pid 123)").
void savePolicyIndexIncomplete(const std::string& path, const std::string& writer);

// Reads the index parts of `dir` (index.part-*-of-N.yaml), checks that they are every shard of
// one run (same N, each I once, same graph / model / solver / maxRobots / goal list) and cover
// every goal, and returns the whole index (written by the caller or by writePolicyIndex).
// Throws PolicyIndexError naming what is missing or inconsistent.
PolicyIndex mergePolicyIndexParts(const std::vector<PolicyIndex>& parts);
// Also removes the folder's abandoned temporaries (the shards have all finished then).
PolicyIndex mergePolicyIndexPartsInDir(const std::string& dir, bool write_index = true);

struct PolicySolveOptions {
  std::string out_dir;
  std::vector<VertexId> goals;  // empty: every vertex
  ValueIterationParams solver;
  int threads = 0;              // 0: std::thread::hardware_concurrency()
  Shard shard;
  bool reuse = true;            // keep files whose header and checksum still match
  bool write_index = true;
  // Recorded in the index only; solvePolicies(problem, ...) fills them from the problem.
  std::string map_file;
  std::string graph_file;
  std::string model_name = "exp1";
};

struct GoalSolveReport {
  VertexId goal = kNoVertex;
  size_t done = 0;   // goals finished so far in this run, this one included
  size_t total = 0;  // goals of this run (this shard)
  std::string path;  // the policy file
  bool reused = false;
  std::string resolve_reason;  // why an existing file was not reused (empty when none existed)
  int sweeps = 0;
  bool converged = true;
  double final_residual = 0.0;
  double seconds = 0.0;
};
// Called once per goal as it finishes, never concurrently.
using PolicyProgressCallback = std::function<void(const GoalSolveReport&)>;

struct PolicySolveResult {
  PolicyIndex index;
  std::string index_path;  // empty when not written
  size_t solved = 0;
  size_t reused = 0;
  int threads = 0;
  double wall_seconds = 0.0;
};

// The index of `model` before any goal is added (hashes, parameters, goal list).
PolicyIndex makePolicyIndex(const GuidanceModel& model, const PolicySolveOptions& options,
                            const std::vector<VertexId>& goals);
PolicyIndexEntry indexEntryFromHeader(const PolicyFileHeader& header, VertexId goal);

// Reuses `dir/goal_<goal>.policy` when its header matches model + solver and its payload is
// intact, else solves and writes it. Safe to call from several threads for different goals.
GoalSolveReport solveOrReusePolicy(const GuidanceModel& model, VertexId goal,
                                   const std::string& dir, const ValueIterationParams& solver,
                                   bool reuse, PolicyIndexEntry* entry = nullptr);

// Solves (or reuses) every goal of the options' shard over `threads` threads; then writes the
// index (or the index part for a shard). Errors in the options (goal not in the graph, bad
// shard, out dir not creatable) are thrown (ParameterError / FileError) before any solve.
// Before the first solve the index (for a shard: its part and index.yaml) is replaced by an
// incomplete one, and a whole run removes abandoned temporaries of the folder. A failure
// during solving (or a kill) stops the run; every policy file already written is complete and
// the index stays incomplete until a run finishes.
PolicySolveResult solvePolicies(const GuidanceModel& model, const PolicySolveOptions& options,
                                const PolicyProgressCallback& progress = {});

// solvePolicies for the model of `problem`, recording its map, graph and preset in the index
// (the tools and nodes call this one).
PolicySolveResult solvePolicies(const GuidanceProblem& problem, PolicySolveOptions options,
                                const PolicyProgressCallback& progress = {});

// The problem parameters an index was solved with: its preset, model fields and maxRobots.
// Throws PolicyIndexError naming `source` when a field is unknown or its value is bad.
GuidanceProblemParams problemParamsFromIndex(const PolicyIndex& index, const std::string& source);
// What the policy file of `goal` listed in `index` must match (hashes, maxRobots, states).
PolicyFileExpectation expectationFromIndex(const PolicyIndex& index, VertexId goal);
// Empty when `problem` is the one the index was solved for; else the first difference, naming
// the index's value and the problem's (graph, map visibility, model fields, maxRobots).
std::string problemMismatch(const PolicyIndex& index, const GuidanceProblem& problem);

// Adds (or replaces) an entry, keeping the entries sorted by goal and the goal list in step.
void addIndexEntry(PolicyIndex& index, const PolicyIndexEntry& entry);

}  // namespace mrg
