#pragma once
// Policy files: one value-iteration solution per (graph, visibility, model parameters, solver
// parameters, goal, maxRobots), stored as a compact little-endian binary file so a solve done
// once (offline, by solve_policies or the policy_solver node) is looked up by every later run.
//
// Layout (format version 1; docs/policy_files.md has the table):
//   bytes [0, 128)    deterministic header: magic, version, sizes, hashes, solver parameters,
//                     goal, maxRobots, state count, solver name, sweeps, flags (converged),
//                     final residual, payload checksum
//   bytes [128, 144)  timing region: solve seconds, wall-clock time of the solve (the only bytes
//                     that differ between two solves of the same problem)
//   bytes [144, 152)  checksum of the timing region
//   bytes [152, 160)  checksum of the deterministic header (bytes [0, 128))
//   then state_count float32 values, then state_count uint16 action indices
// Loading checks every part and throws PolicyFileError naming the file and what is wrong.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "multi_robot_guidance/util/hash.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

namespace mrg {

constexpr uint32_t kPolicyFileVersion = 1;
constexpr size_t kPolicyHeaderSize = 160;
// The timing region, [kPolicyTimingOffset, kPolicyTimingOffset + kPolicyTimingSize): compare
// two files byte for byte outside it to check that two solves agree.
constexpr size_t kPolicyTimingOffset = 128;
constexpr size_t kPolicyTimingSize = 24;  // solve seconds, solved-at time, their checksum

struct PolicyFileError : std::runtime_error {
  enum class Kind {
    Unreadable,        // missing file, cannot open or read
    BadMagic,          // not a policy file
    UnknownVersion,    // a format version this build does not read
    Truncated,         // shorter than its header says (or than a header)
    TrailingData,      // longer than its header says
    Corrupted,         // a checksum does not match
    GraphMismatch,     // solved for another graph
    VisibilityMismatch,// solved with other visibility (another map or visibility options)
    ModelMismatch,     // solved with other model parameters
    SolverMismatch,    // solved with other solver parameters
    GoalMismatch,
    MaxRobotsMismatch,
    StateCountMismatch,
  };
  PolicyFileError(Kind kind, const std::string& path, const std::string& what)
      : std::runtime_error(path + ": " + what), kind(kind), path(path) {}
  Kind kind;
  std::string path;
};
const char* toString(PolicyFileError::Kind kind);

struct PolicyFileHeader {
  uint32_t version = kPolicyFileVersion;
  uint64_t graph_hash = 0;       // Graph::hash()
  uint64_t visibility_hash = 0;  // visibilityHash(model.visibility())
  uint64_t model_hash = 0;       // ModelParams::hash()
  uint64_t solver_hash = 0;      // solverParamsHash(params)
  double gamma = 0.0;            // the solver parameters themselves, for people reading it
  double epsilon = 0.0;
  double value_floor = 0.0;
  int32_t max_sweeps = 0;
  VertexId goal = kNoVertex;
  int32_t max_robots = 0;
  uint64_t num_states = 0;
  uint32_t num_vertices = 0;
  std::string solver = "vi";     // up to 8 characters
  int32_t sweeps = 0;
  bool converged = true;         // false when max_sweeps stopped the solve first
  double final_residual = 0.0;
  uint64_t payload_checksum = 0; // FNV-1a 64 of the payload bytes
  // Timing region: not covered by the header checksum, excluded from comparisons.
  double solve_seconds = 0.0;
  double solved_at_unix = 0.0;   // wall-clock time the solve finished (seconds since 1970)
};

// What a caller expects of a file; fields left empty are not checked.
struct PolicyFileExpectation {
  std::optional<uint64_t> graph_hash;
  std::optional<uint64_t> visibility_hash;
  std::optional<uint64_t> model_hash;
  std::optional<uint64_t> solver_hash;
  std::optional<VertexId> goal;
  std::optional<int> max_robots;
  std::optional<uint64_t> num_states;

  // Everything a solve of `goal` on `model` with `params` fixes.
  static PolicyFileExpectation forModel(const GuidanceModel& model, VertexId goal,
                                        const ValueIterationParams& params);
};

uint64_t visibilityHash(const VisibilityTable& visibility);
// Over every field of ValueIterationParams::fields() (names and values).
uint64_t solverParamsHash(const ValueIterationParams& params);
// "0x" + 16 lower-case hex digits.
std::string hashToHex(uint64_t hash);
// Seconds since 1970 (for solved_at_unix).
double unixTimeNow();

// The header a solve of `solution` on `model` with `params` gets (the payload checksum is
// filled in by savePolicyFile).
PolicyFileHeader makePolicyFileHeader(const GuidanceModel& model,
                                      const ValueIterationParams& params,
                                      const ValueIterationSolution& solution);

// Writes header + payload atomically (writeFileAtomically), computing the payload checksum.
// Throws PolicyFileError when the solution's sizes do not match the header (or the model),
// FileError when the write fails.
void savePolicyFile(const std::string& path, const PolicyFileHeader& header,
                    const ValueIterationSolution& solution);
void savePolicyFile(const std::string& path, const GuidanceModel& model,
                    const ValueIterationParams& params, const ValueIterationSolution& solution);

// Reads and checks the header only: magic, version, header checksum, timing checksum, and that
// the file size matches the state count. Does not read the payload.
PolicyFileHeader readPolicyFileHeader(const std::string& path);

// Throws the PolicyFileError for the first field of `header` that differs from `expected`.
void checkPolicyFileHeader(const PolicyFileHeader& header, const PolicyFileExpectation& expected,
                           const std::string& path);
// The same as a test: empty when it matches, else the reason.
std::string policyFileMismatch(const PolicyFileHeader& header,
                               const PolicyFileExpectation& expected, const std::string& path);

// Reads the whole file, checks everything (header, sizes, payload checksum, `expected`).
// The solution's stats come from the header.
ValueIterationSolution loadPolicyFile(const std::string& path,
                                      const PolicyFileExpectation& expected = {},
                                      PolicyFileHeader* header_out = nullptr);

// Reads the whole file and checks the header and the payload checksum, without expectations:
// true when the file is intact. Used before reusing a file.
bool policyFileIntact(const std::string& path, std::string* reason = nullptr);

// ---- Glue to the model, inline so that the file format code above does not depend on the
// model's implementation (it is written and read without one).

inline PolicyFileExpectation PolicyFileExpectation::forModel(const GuidanceModel& model,
                                                             VertexId goal,
                                                             const ValueIterationParams& params) {
  PolicyFileExpectation e;
  e.graph_hash = model.graph().hash();
  e.visibility_hash = visibilityHash(model.visibility());
  e.model_hash = model.params().hash();
  e.solver_hash = solverParamsHash(params);
  e.goal = goal;
  e.max_robots = model.maxRobots();
  e.num_states = model.numStates();
  return e;
}

inline PolicyFileHeader makePolicyFileHeader(const GuidanceModel& model,
                                             const ValueIterationParams& params,
                                             const ValueIterationSolution& solution) {
  PolicyFileHeader h;
  h.graph_hash = model.graph().hash();
  h.visibility_hash = visibilityHash(model.visibility());
  h.model_hash = model.params().hash();
  h.solver_hash = solverParamsHash(params);
  h.gamma = params.gamma;
  h.epsilon = params.epsilon;
  h.value_floor = params.value_floor;
  h.max_sweeps = params.max_sweeps;
  h.goal = solution.goal;
  h.max_robots = model.maxRobots();
  h.num_states = model.numStates();
  h.num_vertices = static_cast<uint32_t>(model.graph().numVertices());
  h.solver = "vi";
  h.sweeps = solution.stats.sweeps;
  h.converged = solution.stats.converged;
  h.final_residual = solution.stats.final_residual;
  h.solve_seconds = solution.stats.seconds;
  h.solved_at_unix = unixTimeNow();
  return h;
}

inline void savePolicyFile(const std::string& path, const GuidanceModel& model,
                           const ValueIterationParams& params,
                           const ValueIterationSolution& solution) {
  if (solution.max_robots != 0 && solution.max_robots != model.maxRobots()) {
    throw PolicyFileError(PolicyFileError::Kind::MaxRobotsMismatch, path,
                          "cannot write: the solution is for maxRobots " +
                              std::to_string(solution.max_robots) + ", the model for " +
                              std::to_string(model.maxRobots()));
  }
  savePolicyFile(path, makePolicyFileHeader(model, params, solution), solution);
}

}  // namespace mrg
