#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/util/files.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {
namespace {

constexpr char kMagic[8] = {'M', 'R', 'G', 'P', 'O', 'L', 'C', 'Y'};
constexpr size_t kSolverNameSize = 8;
// Byte offsets of the header fields (format version 1); see docs/policy_files.md.
constexpr size_t kOffMagic = 0;
constexpr size_t kOffVersion = 8;
constexpr size_t kOffHeaderSize = 12;
constexpr size_t kOffGraphHash = 16;
constexpr size_t kOffVisibilityHash = 24;
constexpr size_t kOffModelHash = 32;
constexpr size_t kOffSolverHash = 40;
constexpr size_t kOffGamma = 48;
constexpr size_t kOffEpsilon = 56;
constexpr size_t kOffValueFloor = 64;
constexpr size_t kOffMaxSweeps = 72;
constexpr size_t kOffGoal = 76;
constexpr size_t kOffMaxRobots = 80;
constexpr size_t kOffNumVertices = 84;
constexpr size_t kOffNumStates = 88;
constexpr size_t kOffSolver = 96;
constexpr size_t kOffSweeps = 104;
constexpr size_t kOffFlags = 108;  // bit 0: the solve stopped at max_sweeps
constexpr uint32_t kFlagNotConverged = 1;
constexpr size_t kOffFinalResidual = 112;
constexpr size_t kOffPayloadChecksum = 120;
constexpr size_t kOffSolveSeconds = 128;
constexpr size_t kOffSolvedAt = 136;
constexpr size_t kOffTimingChecksum = 144;
constexpr size_t kOffHeaderChecksum = 152;
static_assert(kOffSolveSeconds == kPolicyTimingOffset, "timing region moved");
static_assert(kOffHeaderChecksum == kPolicyTimingOffset + kPolicyTimingSize, "layout");
static_assert(kOffHeaderChecksum + 8 == kPolicyHeaderSize, "layout");
// A bound far above any real model (map3 with 5 robots has 333,424 states) that keeps the
// size arithmetic away from overflow on a corrupted count.
constexpr uint64_t kMaxStates = uint64_t(1) << 40;
constexpr size_t kBytesPerState = sizeof(float) + sizeof(uint16_t);

void putU16(unsigned char* p, uint16_t v) {
  p[0] = static_cast<unsigned char>(v);
  p[1] = static_cast<unsigned char>(v >> 8);
}
void putU32(unsigned char* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void putU64(unsigned char* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void putF64(unsigned char* p, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  putU64(p, bits);
}
uint16_t getU16(const unsigned char* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t getU32(const unsigned char* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
uint64_t getU64(const unsigned char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
double getF64(const unsigned char* p) {
  const uint64_t bits = getU64(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

using Kind = PolicyFileError::Kind;

std::string encodeHeader(const PolicyFileHeader& h) {
  if (h.solver.size() > kSolverNameSize) {
    throw std::invalid_argument("policy file: solver name '" + h.solver + "' is longer than 8");
  }
  std::string bytes(kPolicyHeaderSize, '\0');
  auto* p = reinterpret_cast<unsigned char*>(&bytes[0]);
  std::memcpy(p + kOffMagic, kMagic, sizeof kMagic);
  putU32(p + kOffVersion, h.version);
  putU32(p + kOffHeaderSize, static_cast<uint32_t>(kPolicyHeaderSize));
  putU64(p + kOffGraphHash, h.graph_hash);
  putU64(p + kOffVisibilityHash, h.visibility_hash);
  putU64(p + kOffModelHash, h.model_hash);
  putU64(p + kOffSolverHash, h.solver_hash);
  putF64(p + kOffGamma, h.gamma);
  putF64(p + kOffEpsilon, h.epsilon);
  putF64(p + kOffValueFloor, h.value_floor);
  putU32(p + kOffMaxSweeps, static_cast<uint32_t>(h.max_sweeps));
  putU32(p + kOffGoal, static_cast<uint32_t>(h.goal));
  putU32(p + kOffMaxRobots, static_cast<uint32_t>(h.max_robots));
  putU32(p + kOffNumVertices, h.num_vertices);
  putU64(p + kOffNumStates, h.num_states);
  std::memcpy(p + kOffSolver, h.solver.data(), h.solver.size());
  putU32(p + kOffSweeps, static_cast<uint32_t>(h.sweeps));
  putU32(p + kOffFlags, h.converged ? 0u : kFlagNotConverged);
  putF64(p + kOffFinalResidual, h.final_residual);
  putU64(p + kOffPayloadChecksum, h.payload_checksum);
  putF64(p + kOffSolveSeconds, h.solve_seconds);
  putF64(p + kOffSolvedAt, h.solved_at_unix);
  putU64(p + kOffTimingChecksum, fnv1a64(p + kOffSolveSeconds, kOffTimingChecksum - kOffSolveSeconds));
  putU64(p + kOffHeaderChecksum, fnv1a64(p, kPolicyTimingOffset));
  return bytes;
}

// Checks and decodes the header bytes (at least kPolicyHeaderSize of them unless the file is
// shorter, `file_size` being the whole file's size).
PolicyFileHeader decodeHeader(const unsigned char* p, size_t available, uint64_t file_size,
                              const std::string& path) {
  if (available < sizeof kMagic || std::memcmp(p + kOffMagic, kMagic, sizeof kMagic) != 0) {
    if (available < sizeof kMagic && std::memcmp(p, kMagic, available) == 0) {
      throw PolicyFileError(Kind::Truncated, path,
                            "truncated: " + std::to_string(file_size) +
                                " bytes, shorter than a policy file header");
    }
    throw PolicyFileError(Kind::BadMagic, path,
                          "not a policy file (bad magic number; expected \"MRGPOLCY\")");
  }
  if (available < kOffHeaderSize) {
    throw PolicyFileError(Kind::Truncated, path,
                          "truncated: " + std::to_string(file_size) +
                              " bytes, shorter than a policy file header");
  }
  PolicyFileHeader h;
  h.version = getU32(p + kOffVersion);
  if (h.version != kPolicyFileVersion) {
    throw PolicyFileError(Kind::UnknownVersion, path,
                          "unknown policy file format version " + std::to_string(h.version) +
                              " (this build reads version " +
                              std::to_string(kPolicyFileVersion) + ")");
  }
  if (available < kPolicyHeaderSize) {
    throw PolicyFileError(Kind::Truncated, path,
                          "truncated: " + std::to_string(file_size) + " bytes, the header alone is " +
                              std::to_string(kPolicyHeaderSize));
  }
  if (getU32(p + kOffHeaderSize) != kPolicyHeaderSize ||
      getU64(p + kOffHeaderChecksum) != fnv1a64(p, kPolicyTimingOffset)) {
    throw PolicyFileError(Kind::Corrupted, path, "corrupted: header checksum mismatch");
  }
  if (getU64(p + kOffTimingChecksum) !=
      fnv1a64(p + kOffSolveSeconds, kOffTimingChecksum - kOffSolveSeconds)) {
    throw PolicyFileError(Kind::Corrupted, path, "corrupted: timing fields checksum mismatch");
  }
  h.graph_hash = getU64(p + kOffGraphHash);
  h.visibility_hash = getU64(p + kOffVisibilityHash);
  h.model_hash = getU64(p + kOffModelHash);
  h.solver_hash = getU64(p + kOffSolverHash);
  h.gamma = getF64(p + kOffGamma);
  h.epsilon = getF64(p + kOffEpsilon);
  h.value_floor = getF64(p + kOffValueFloor);
  h.max_sweeps = static_cast<int32_t>(getU32(p + kOffMaxSweeps));
  h.goal = static_cast<int32_t>(getU32(p + kOffGoal));
  h.max_robots = static_cast<int32_t>(getU32(p + kOffMaxRobots));
  h.num_vertices = getU32(p + kOffNumVertices);
  h.num_states = getU64(p + kOffNumStates);
  const char* name = reinterpret_cast<const char*>(p + kOffSolver);
  h.solver.assign(name, strnlen(name, kSolverNameSize));
  h.sweeps = static_cast<int32_t>(getU32(p + kOffSweeps));
  h.converged = (getU32(p + kOffFlags) & kFlagNotConverged) == 0;
  h.final_residual = getF64(p + kOffFinalResidual);
  h.payload_checksum = getU64(p + kOffPayloadChecksum);
  h.solve_seconds = getF64(p + kOffSolveSeconds);
  h.solved_at_unix = getF64(p + kOffSolvedAt);
  if (h.num_states > kMaxStates) {
    throw PolicyFileError(Kind::Corrupted, path,
                          "corrupted: implausible state count " + std::to_string(h.num_states));
  }
  const uint64_t expected_size = kPolicyHeaderSize + h.num_states * kBytesPerState;
  if (file_size < expected_size) {
    throw PolicyFileError(Kind::Truncated, path,
                          "truncated: " + std::to_string(file_size) + " bytes, expected " +
                              std::to_string(expected_size) + " for " +
                              std::to_string(h.num_states) + " states");
  }
  if (file_size > expected_size) {
    throw PolicyFileError(Kind::TrailingData, path,
                          std::to_string(file_size - expected_size) +
                              " unexpected bytes after the payload (" +
                              std::to_string(h.num_states) + " states)");
  }
  return h;
}

// The whole file; a FIFO or a device is refused before it is opened (it would block or never
// end), and running out of memory names the file. The header's state count bounds the size.
std::string readPolicyBytes(const std::string& path) {
  try {
    return readWholeFile(path, kPolicyHeaderSize + kMaxStates * kBytesPerState);
  } catch (const FileReadError& e) {
    switch (e.problem) {
      case FileReadError::Problem::CannotOpen:
        throw PolicyFileError(Kind::Unreadable, path, "cannot open policy file");
      case FileReadError::Problem::ReadFailed:
        throw PolicyFileError(Kind::Unreadable, path, "error reading policy file");
      default:
        throw PolicyFileError(Kind::Unreadable, path, "policy file " + e.detail);
    }
  }
}

// The payload (every value as little-endian float bits, then every action as uint16) in pieces
// of at most kPayloadChunk states, each handed to `use` (bytes, size): the writer hashes it once
// and writes it once, so no copy of the whole payload (10 MB for a large building) is built.
// A piece is 1 MiB of values: large enough that writing a file takes a few system calls.
constexpr size_t kPayloadChunk = size_t(1) << 18;

template <class Use>
void forEachPayloadChunk(const ValueIterationSolution& s, Use&& use) {
  const size_t n = s.values.size();
  std::vector<unsigned char> buf(std::min(kPayloadChunk, std::max<size_t>(n, 1)) * sizeof(float));
  for (size_t begin = 0; begin < n; begin += kPayloadChunk) {
    const size_t count = std::min(kPayloadChunk, n - begin);
    for (size_t i = 0; i < count; ++i) {
      uint32_t bits;
      std::memcpy(&bits, &s.values[begin + i], sizeof bits);
      putU32(buf.data() + 4 * i, bits);
    }
    use(buf.data(), 4 * count);
  }
  for (size_t begin = 0; begin < n; begin += kPayloadChunk) {
    const size_t count = std::min(kPayloadChunk, n - begin);
    for (size_t i = 0; i < count; ++i) putU16(buf.data() + 2 * i, s.action_index[begin + i]);
    use(buf.data(), 2 * count);
  }
}

std::string hexFields(uint64_t got, uint64_t want) {
  return "file has " + hashToHex(got) + ", expected " + hashToHex(want);
}

}  // namespace

const char* toString(PolicyFileError::Kind kind) {
  switch (kind) {
    case Kind::Unreadable: return "unreadable";
    case Kind::BadMagic: return "bad magic";
    case Kind::UnknownVersion: return "unknown version";
    case Kind::Truncated: return "truncated";
    case Kind::TrailingData: return "trailing data";
    case Kind::Corrupted: return "corrupted";
    case Kind::GraphMismatch: return "graph mismatch";
    case Kind::VisibilityMismatch: return "visibility mismatch";
    case Kind::ModelMismatch: return "model mismatch";
    case Kind::SolverMismatch: return "solver mismatch";
    case Kind::GoalMismatch: return "goal mismatch";
    case Kind::MaxRobotsMismatch: return "max robots mismatch";
    case Kind::StateCountMismatch: return "state count mismatch";
  }
  return "?";
}

uint64_t visibilityHash(const VisibilityTable& visibility) {
  // The sorted visible lists determine the table; hash their lengths and ids as 32-bit words.
  const uint32_t n = static_cast<uint32_t>(visibility.size());
  uint64_t h = fnv1a64(&n, sizeof n);
  for (uint32_t v = 0; v < n; ++v) {
    const auto& list = visibility.visibleNodes(static_cast<VertexId>(v));
    const uint32_t len = static_cast<uint32_t>(list.size());
    h = fnv1a64(&len, sizeof len, h);
    for (VertexId u : list) {
      const int32_t id = u;
      h = fnv1a64(&id, sizeof id, h);
    }
  }
  return h;
}

uint64_t solverParamsHash(const ValueIterationParams& params) {
  // Every field of the solver's parameter list (name and value), so that a field added to
  // ValueIterationParams later changes the hash without a change here.
  ValueIterationParams copy = params;
  uint64_t h = fnv1a64("vi", 2);
  for (const ParamField& f : copy.fields()) {
    h = fnv1a64(f.name.data(), f.name.size(), h);
    unsigned char value[8];
    putF64(value, f.number());
    h = fnv1a64(value, sizeof value, h);
  }
  return h;
}

std::string hashToHex(uint64_t hash) {
  static const char* digits = "0123456789abcdef";
  std::string s = "0x";
  for (int i = 15; i >= 0; --i) s += digits[(hash >> (4 * i)) & 0xf];
  return s;
}

void savePolicyFile(const std::string& path, const PolicyFileHeader& header_in,
                    const ValueIterationSolution& solution) {
  if (solution.values.size() != header_in.num_states ||
      solution.action_index.size() != header_in.num_states) {
    throw PolicyFileError(Kind::StateCountMismatch, path,
                          "cannot write: the solution has " + std::to_string(solution.values.size()) +
                              " values and " + std::to_string(solution.action_index.size()) +
                              " actions for " + std::to_string(header_in.num_states) + " states");
  }
  PolicyFileHeader header = header_in;
  header.payload_checksum = kFnvOffsetBasis;
  forEachPayloadChunk(solution, [&](const unsigned char* bytes, size_t size) {
    header.payload_checksum = fnv1a64(bytes, size, header.payload_checksum);
  });
  const std::string head = encodeHeader(header);
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        out.write(head.data(), static_cast<std::streamsize>(head.size()));
        forEachPayloadChunk(solution, [&](const unsigned char* bytes, size_t size) {
          out.write(reinterpret_cast<const char*>(bytes), static_cast<std::streamsize>(size));
        });
      },
      /*binary=*/true);
}

double unixTimeNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

PolicyFileHeader readPolicyFileHeader(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw PolicyFileError(Kind::Unreadable, path, "policy file does not exist");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw PolicyFileError(Kind::Unreadable, path, "not a regular file");
  }
  const uint64_t file_size = std::filesystem::file_size(path, ec);
  if (ec) throw PolicyFileError(Kind::Unreadable, path, "cannot read its size: " + ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) throw PolicyFileError(Kind::Unreadable, path, "cannot open policy file");
  unsigned char head[kPolicyHeaderSize] = {};
  in.read(reinterpret_cast<char*>(head), kPolicyHeaderSize);
  const size_t got = static_cast<size_t>(in.gcount());
  return decodeHeader(head, got, file_size, path);
}

std::string policyFileMismatch(const PolicyFileHeader& h, const PolicyFileExpectation& e,
                               const std::string& path) {
  try {
    checkPolicyFileHeader(h, e, path);
  } catch (const PolicyFileError& err) {
    return err.what();
  }
  return {};
}

void checkPolicyFileHeader(const PolicyFileHeader& h, const PolicyFileExpectation& e,
                           const std::string& path) {
  if (e.graph_hash && h.graph_hash != *e.graph_hash) {
    throw PolicyFileError(Kind::GraphMismatch, path,
                          "was solved for another graph (graph hash: " +
                              hexFields(h.graph_hash, *e.graph_hash) + ")");
  }
  if (e.visibility_hash && h.visibility_hash != *e.visibility_hash) {
    throw PolicyFileError(Kind::VisibilityMismatch, path,
                          "was solved with other visibility (another map or visibility range; "
                          "visibility hash: " +
                              hexFields(h.visibility_hash, *e.visibility_hash) + ")");
  }
  if (e.model_hash && h.model_hash != *e.model_hash) {
    throw PolicyFileError(Kind::ModelMismatch, path,
                          "was solved with other model parameters (model hash: " +
                              hexFields(h.model_hash, *e.model_hash) + ")");
  }
  if (e.solver_hash && h.solver_hash != *e.solver_hash) {
    std::ostringstream msg;
    msg << "was solved with other solver parameters (file: gamma " << h.gamma << ", epsilon "
        << h.epsilon << ", value floor " << h.value_floor << ", max sweeps " << h.max_sweeps
        << "; solver hash: " << hexFields(h.solver_hash, *e.solver_hash) << ")";
    throw PolicyFileError(Kind::SolverMismatch, path, msg.str());
  }
  if (e.goal && h.goal != *e.goal) {
    throw PolicyFileError(Kind::GoalMismatch, path,
                          "is the policy for goal " + std::to_string(h.goal) + ", expected goal " +
                              std::to_string(*e.goal));
  }
  if (e.max_robots && h.max_robots != *e.max_robots) {
    throw PolicyFileError(Kind::MaxRobotsMismatch, path,
                          "was solved for maxRobots " + std::to_string(h.max_robots) +
                              ", expected " + std::to_string(*e.max_robots));
  }
  if (e.num_states && h.num_states != *e.num_states) {
    throw PolicyFileError(Kind::StateCountMismatch, path,
                          "has " + std::to_string(h.num_states) + " states, expected " +
                              std::to_string(*e.num_states));
  }
}

ValueIterationSolution loadPolicyFile(const std::string& path,
                                      const PolicyFileExpectation& expected,
                                      PolicyFileHeader* header_out) {
  const std::string bytes = readPolicyBytes(path);
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const PolicyFileHeader h =
      decodeHeader(p, std::min(bytes.size(), kPolicyHeaderSize), bytes.size(), path);
  const unsigned char* payload = p + kPolicyHeaderSize;
  const size_t n = static_cast<size_t>(h.num_states);
  if (fnv1a64(payload, n * kBytesPerState) != h.payload_checksum) {
    throw PolicyFileError(Kind::Corrupted, path, "corrupted: payload checksum mismatch");
  }
  checkPolicyFileHeader(h, expected, path);
  ValueIterationSolution s;
  s.goal = h.goal;
  s.max_robots = h.max_robots;
  s.values.resize(n);
  s.action_index.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint32_t bits = getU32(payload + 4 * i);
    std::memcpy(&s.values[i], &bits, sizeof bits);
  }
  const unsigned char* actions = payload + 4 * n;
  for (size_t i = 0; i < n; ++i) s.action_index[i] = getU16(actions + 2 * i);
  s.stats.sweeps = h.sweeps;
  s.stats.final_residual = h.final_residual;
  s.stats.seconds = h.solve_seconds;
  if (header_out) *header_out = h;
  return s;
}

bool policyFileIntact(const std::string& path, std::string* reason) {
  try {
    loadPolicyFile(path);
    return true;
  } catch (const PolicyFileError& e) {
    if (reason) *reason = e.what();
    return false;
  }
}

}  // namespace mrg
