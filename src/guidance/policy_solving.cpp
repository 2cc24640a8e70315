#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/util/files.h"
#include "multi_robot_guidance/util/numbers.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/yaml_checks.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/util/parallel.h"

namespace mrg {
namespace fs = std::filesystem;

namespace {

constexpr const char* kIndexFormat = "multi_robot_guidance_policy_index";
constexpr int kIndexVersion = 1;

// Shortest text that reads back to the same double.
std::string numberText(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  return shortestDecimal(v);
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// A parameter's value as it appears in the index (YAML spelling of infinity and flags).
std::string fieldText(const ParamField& f) {
  if (f.kind == ParamField::Kind::Flag) return *f.flag ? "true" : "false";
  if (f.kind == ParamField::Kind::Integer) return std::to_string(*f.integer);
  return numberText(*f.real);
}

std::vector<std::pair<std::string, std::string>> fieldTexts(const std::vector<ParamField>& fields) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& f : fields) out.emplace_back(f.name, fieldText(f));
  return out;
}

uint64_t parseHex(const YAML::Node& node, const std::string& key, const std::string& source) {
  const std::string text = node.as<std::string>();
  if (text.size() != 18 || text.rfind("0x", 0) != 0) {
    throw PolicyIndexError(source + ": '" + key + "' must be a 0x-prefixed 16-digit hash, got '" +
                           text + "'");
  }
  uint64_t v = 0;
  auto res = std::from_chars(text.data() + 2, text.data() + text.size(), v, 16);
  if (res.ec != std::errc() || res.ptr != text.data() + text.size()) {
    throw PolicyIndexError(source + ": '" + key + "' is not a hexadecimal hash: '" + text + "'");
  }
  return v;
}

YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& source) {
  const YAML::Node n = map[key];
  if (!n) throw PolicyIndexError(source + ": missing '" + key + "'");
  return n;
}

template <typename T>
T requiredAs(const YAML::Node& map, const std::string& key, const std::string& source) {
  try {
    return required(map, key, source).as<T>();
  } catch (const YAML::Exception& e) {
    throw PolicyIndexError(source + ": '" + key + "' has the wrong type (" + e.msg + ")");
  }
}

std::vector<std::pair<std::string, std::string>> parseParams(const YAML::Node& node,
                                                             const std::string& key,
                                                             const std::string& source) {
  if (!node.IsMap()) throw PolicyIndexError(source + ": '" + key + "' must be a map");
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& kv : node) out.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
  return out;
}

// Whether two indexes describe the same run (everything but the shard and the entries).
std::string runDifference(const PolicyIndex& a, const PolicyIndex& b) {
  if (a.graph_hash != b.graph_hash) return "graph hash";
  if (a.visibility_hash != b.visibility_hash) return "visibility hash";
  if (a.model_hash != b.model_hash) return "model hash";
  if (a.model_name != b.model_name) return "model name";
  if (a.model_params != b.model_params) return "model parameters";
  if (a.solver != b.solver) return "solver";
  if (a.solver_hash != b.solver_hash) return "solver hash";
  if (a.solver_params != b.solver_params) return "solver parameters";
  if (a.max_robots != b.max_robots) return "max_robots";
  if (a.num_vertices != b.num_vertices) return "num_vertices";
  if (a.num_states != b.num_states) return "num_states";
  if (a.goals != b.goals) return "goal list";
  return {};
}


}  // namespace

PolicyFileExpectation expectationFromIndex(const PolicyIndex& index, VertexId goal) {
  PolicyFileExpectation e;
  e.graph_hash = index.graph_hash;
  e.visibility_hash = index.visibility_hash;
  e.model_hash = index.model_hash;
  e.solver_hash = index.solver_hash;
  e.goal = goal;
  e.max_robots = index.max_robots;
  e.num_states = index.num_states;
  return e;
}

// ---- shards and goal lists -------------------------------------------------------------------

Shard parseShard(const std::string& text, const std::string& what) {
  const auto slash = text.find('/');
  Shard s;
  auto parseInt = [&](const std::string& part, int& out) {
    auto res = std::from_chars(part.data(), part.data() + part.size(), out);
    return !part.empty() && res.ec == std::errc() && res.ptr == part.data() + part.size();
  };
  if (slash == std::string::npos || !parseInt(text.substr(0, slash), s.index) ||
      !parseInt(text.substr(slash + 1), s.count)) {
    throw ParameterError(what + ": expected I/N (shard I of N, 0 <= I < N), got '" + text + "'");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw ParameterError(what + ": shard " + text + " is not in 0/N .. (N-1)/N with N >= 1");
  }
  return s;
}

std::string toString(const Shard& shard) {
  return std::to_string(shard.index) + "/" + std::to_string(shard.count);
}

std::vector<VertexId> shardGoals(const std::vector<VertexId>& sorted_goals, const Shard& shard) {
  std::vector<VertexId> out;
  for (size_t p = 0; p < sorted_goals.size(); ++p) {
    if (static_cast<int>(p % static_cast<size_t>(shard.count)) == shard.index) {
      out.push_back(sorted_goals[p]);
    }
  }
  return out;
}

std::vector<VertexId> parseGoalList(const std::string& text, size_t num_vertices,
                                    const std::string& what) {
  std::vector<VertexId> goals;
  std::string trimmed = text;
  trimmed.erase(0, trimmed.find_first_not_of(" \t"));
  trimmed.erase(trimmed.find_last_not_of(" \t") + 1);
  if (trimmed == "all") {
    for (size_t v = 0; v < num_vertices; ++v) goals.push_back(static_cast<VertexId>(v));
    return goals;
  }
  std::string token;
  auto flush = [&]() {
    if (token.empty()) return;
    long long id = 0;
    auto res = std::from_chars(token.data(), token.data() + token.size(), id);
    if (res.ec != std::errc() || res.ptr != token.data() + token.size()) {
      throw ParameterError(what + ": '" + token + "' is not a vertex id (expected \"all\" or a "
                           "list like 3,7,12)");
    }
    if (id < 0 || static_cast<unsigned long long>(id) >= num_vertices) {
      throw ParameterError(what + ": goal " + token + " is not a vertex of the graph (ids 0.." +
                           std::to_string(static_cast<long long>(num_vertices) - 1) + ")");
    }
    goals.push_back(static_cast<VertexId>(id));
    token.clear();
  };
  for (char c : trimmed) {
    if (c == ',' || c == ' ' || c == '\t' || c == '[' || c == ']') {
      flush();
    } else {
      token += c;
    }
  }
  flush();
  if (goals.empty()) throw ParameterError(what + ": no goals given (expected \"all\" or 3,7,12)");
  std::sort(goals.begin(), goals.end());
  goals.erase(std::unique(goals.begin(), goals.end()), goals.end());
  return goals;
}

std::string policyFileName(VertexId goal) { return "goal_" + std::to_string(goal) + ".policy"; }

std::string policyIndexPartFileName(const Shard& shard) {
  return "index.part-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) +
         ".yaml";
}

bool isPolicyFolderFileName(const std::string& name) {
  static const std::regex own(R"(goal_\d+\.policy|index\.yaml|index\.part-\d+-of-\d+\.yaml)");
  return std::regex_match(name, own);
}

std::vector<std::string> removeAbandonedPolicyTemporaries(const std::string& dir) {
  return removeAbandonedTemporaries(dir, isPolicyFolderFileName);
}

// ---- the index --------------------------------------------------------------------------------

bool PolicyIndexEntry::operator==(const PolicyIndexEntry& o) const {
  return goal == o.goal && file == o.file && num_states == o.num_states && sweeps == o.sweeps &&
         converged == o.converged && final_residual == o.final_residual && seconds == o.seconds;
}

const PolicyIndexEntry* PolicyIndex::find(VertexId goal) const {
  for (const auto& e : entries) {
    if (e.goal == goal) return &e;
  }
  return nullptr;
}

std::string policyIndexToYaml(const PolicyIndex& index) {
  std::ostringstream out;
  out << "# Policy index (docs/policy_files.md): one value-iteration policy file per goal.\n";
  out << "format: " << kIndexFormat << "\n";
  out << "version: " << kIndexVersion << "\n";
  out << "map_file: " << quoted(index.map_file) << "\n";
  out << "graph_file: " << quoted(index.graph_file) << "\n";
  out << "graph_hash: " << quoted(hashToHex(index.graph_hash)) << "\n";
  out << "visibility_hash: " << quoted(hashToHex(index.visibility_hash)) << "\n";
  out << "num_vertices: " << index.num_vertices << "\n";
  out << "model: " << quoted(index.model_name) << "\n";
  out << "model_hash: " << quoted(hashToHex(index.model_hash)) << "\n";
  out << "model_params:\n";
  for (const auto& [name, value] : index.model_params) out << "  " << name << ": " << value << "\n";
  out << "solver: " << quoted(index.solver) << "\n";
  out << "solver_hash: " << quoted(hashToHex(index.solver_hash)) << "\n";
  out << "solver_params:\n";
  for (const auto& [name, value] : index.solver_params) out << "  " << name << ": " << value << "\n";
  out << "max_robots: " << index.max_robots << "\n";
  out << "num_states: " << index.num_states << "\n";
  if (!index.shard.whole()) out << "shard: " << quoted(toString(index.shard)) << "\n";
  out << "goals: [";
  for (size_t i = 0; i < index.goals.size(); ++i) out << (i ? ", " : "") << index.goals[i];
  out << "]\n";
  out << "policies:" << (index.entries.empty() ? " []" : "") << "\n";
  for (const auto& e : index.entries) {
    out << "  - goal: " << e.goal << "\n";
    out << "    file: " << quoted(e.file) << "\n";
    out << "    states: " << e.num_states << "\n";
    out << "    sweeps: " << e.sweeps << "\n";
    out << "    converged: " << (e.converged ? "true" : "false") << "\n";
    out << "    final_residual: " << numberText(e.final_residual) << "\n";
    out << "    seconds: " << numberText(e.seconds) << "\n";
  }
  return out.str();
}

PolicyIndex parsePolicyIndexYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw PolicyIndexError(source + ": not valid YAML (" + e.msg + ")");
  }
  if (const std::string duplicate = duplicateYamlKeyProblem(root); !duplicate.empty()) {
    throw PolicyIndexError(source + ": " + duplicate);
  }
  if (!root.IsMap()) throw PolicyIndexError(source + ": not a policy index (expected a map)");
  if (!root["format"] || root["format"].as<std::string>() != kIndexFormat) {
    throw PolicyIndexError(source + ": not a policy index (format is not " +
                           std::string(kIndexFormat) + ")");
  }
  const int version = requiredAs<int>(root, "version", source);
  if (version != kIndexVersion) {
    throw PolicyIndexError(source + ": unknown policy index version " + std::to_string(version));
  }
  if (root["incomplete"]) {
    const std::string dir = fs::path(source).has_parent_path()
                                ? fs::path(source).parent_path().string()
                                : std::string(".");
    throw IncompletePolicyIndexError(
        source + ": incomplete policy index: " + requiredAs<std::string>(root, "incomplete", source) +
        "; its policy files may not match it: run solve_policies into " + dir +
        " again (it reuses the policy files that are complete)");
  }
  PolicyIndex index;
  index.map_file = requiredAs<std::string>(root, "map_file", source);
  index.graph_file = requiredAs<std::string>(root, "graph_file", source);
  index.graph_hash = parseHex(required(root, "graph_hash", source), "graph_hash", source);
  index.visibility_hash =
      parseHex(required(root, "visibility_hash", source), "visibility_hash", source);
  index.num_vertices = requiredAs<size_t>(root, "num_vertices", source);
  index.model_name = requiredAs<std::string>(root, "model", source);
  index.model_hash = parseHex(required(root, "model_hash", source), "model_hash", source);
  index.model_params = parseParams(required(root, "model_params", source), "model_params", source);
  index.solver = requiredAs<std::string>(root, "solver", source);
  index.solver_hash = parseHex(required(root, "solver_hash", source), "solver_hash", source);
  index.solver_params =
      parseParams(required(root, "solver_params", source), "solver_params", source);
  index.max_robots = requiredAs<int>(root, "max_robots", source);
  index.num_states = requiredAs<uint64_t>(root, "num_states", source);
  if (root["shard"]) {
    try {
      index.shard = parseShard(root["shard"].as<std::string>(), source + ": shard");
    } catch (const ParameterError& e) {
      throw PolicyIndexError(e.what());
    }
  }
  index.goals = requiredAs<std::vector<VertexId>>(root, "goals", source);
  const YAML::Node policies = required(root, "policies", source);
  if (!policies.IsSequence()) throw PolicyIndexError(source + ": 'policies' must be a list");
  for (size_t i = 0; i < policies.size(); ++i) {
    const YAML::Node p = policies[i];
    const std::string where = source + ": policies[" + std::to_string(i) + "]";
    if (!p.IsMap()) throw PolicyIndexError(where + " must be a map");
    PolicyIndexEntry e;
    e.goal = requiredAs<VertexId>(p, "goal", where);
    e.file = requiredAs<std::string>(p, "file", where);
    e.num_states = requiredAs<uint64_t>(p, "states", where);
    e.sweeps = requiredAs<int>(p, "sweeps", where);
    e.converged = requiredAs<bool>(p, "converged", where);
    e.final_residual = requiredAs<double>(p, "final_residual", where);
    e.seconds = requiredAs<double>(p, "seconds", where);
    index.entries.push_back(e);
  }
  return index;
}

PolicyIndex loadPolicyIndex(const std::string& path) {
  std::string text;
  try {
    text = readWholeFile(path);
  } catch (const FileReadError& e) {
    throw PolicyIndexError(path + (e.problem == FileReadError::Problem::CannotOpen
                                       ? ": cannot open policy index"
                                       : ": policy index " + e.detail));
  }
  return parsePolicyIndexYaml(text, path);
}

void savePolicyIndex(const PolicyIndex& index, const std::string& path) {
  writeFileAtomically(path, policyIndexToYaml(index));
}

void savePolicyIndexIncomplete(const std::string& path, const std::string& writer) {
  std::ostringstream out;
  out << "# Policy index (docs/policy_files.md): INCOMPLETE, the run writing this folder has not "
         "finished.\n";
  out << "format: " << kIndexFormat << "\n";
  out << "version: " << kIndexVersion << "\n";
  out << "incomplete: "
      << quoted(writer + " began writing policy files here and has not finished (it was "
                         "interrupted, or is still running)")
      << "\n";
  writeFileAtomically(path, out.str());
}

void addIndexEntry(PolicyIndex& index, const PolicyIndexEntry& entry) {
  auto it = std::lower_bound(index.entries.begin(), index.entries.end(), entry.goal,
                             [](const PolicyIndexEntry& e, VertexId g) { return e.goal < g; });
  if (it != index.entries.end() && it->goal == entry.goal) {
    *it = entry;
  } else {
    index.entries.insert(it, entry);
  }
  auto git = std::lower_bound(index.goals.begin(), index.goals.end(), entry.goal);
  if (git == index.goals.end() || *git != entry.goal) index.goals.insert(git, entry.goal);
}

PolicyIndex mergePolicyIndexParts(const std::vector<PolicyIndex>& parts) {
  if (parts.empty()) throw PolicyIndexError("merging policy index parts: no parts given");
  const int count = parts.front().shard.count;
  std::vector<const PolicyIndex*> by_shard(static_cast<size_t>(count), nullptr);
  for (const auto& part : parts) {
    if (part.shard.count != count) {
      throw PolicyIndexError("merging policy index parts: parts of runs with different shard "
                             "counts (" + std::to_string(count) + " and " +
                             std::to_string(part.shard.count) + "); remove the stale ones");
    }
    if (by_shard[static_cast<size_t>(part.shard.index)]) {
      throw PolicyIndexError("merging policy index parts: shard " + toString(part.shard) +
                             " given twice");
    }
    by_shard[static_cast<size_t>(part.shard.index)] = &part;
  }
  for (int i = 0; i < count; ++i) {
    if (!by_shard[static_cast<size_t>(i)]) {
      throw PolicyIndexError("merging policy index parts: shard " + std::to_string(i) + "/" +
                             std::to_string(count) + " is missing");
    }
  }
  PolicyIndex merged = *by_shard[0];
  merged.shard = Shard{};
  merged.entries.clear();
  std::set<VertexId> seen;
  for (int i = 0; i < count; ++i) {
    const PolicyIndex& part = *by_shard[static_cast<size_t>(i)];
    const std::string diff = runDifference(merged, part);
    if (!diff.empty()) {
      throw PolicyIndexError("merging policy index parts: shard " + toString(part.shard) +
                             " differs from shard 0/" + std::to_string(count) + " in its " + diff);
    }
    const std::vector<VertexId> own = shardGoals(part.goals, part.shard);
    for (const auto& e : part.entries) {
      if (!std::binary_search(own.begin(), own.end(), e.goal)) {
        throw PolicyIndexError("merging policy index parts: shard " + toString(part.shard) +
                               " lists goal " + std::to_string(e.goal) + ", which is not its own");
      }
      if (!seen.insert(e.goal).second) {
        throw PolicyIndexError("merging policy index parts: goal " + std::to_string(e.goal) +
                               " listed twice");
      }
      merged.entries.push_back(e);
    }
  }
  for (VertexId g : merged.goals) {
    if (!seen.count(g)) {
      throw PolicyIndexError("merging policy index parts: goal " + std::to_string(g) +
                             " has no policy in any part");
    }
  }
  std::sort(merged.entries.begin(), merged.entries.end(),
            [](const PolicyIndexEntry& a, const PolicyIndexEntry& b) { return a.goal < b.goal; });
  return merged;
}

PolicyIndex mergePolicyIndexPartsInDir(const std::string& dir, bool write_index) {
  static const std::regex part_name(R"(index\.part-(\d+)-of-(\d+)\.yaml)");
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, part_name)) paths.push_back(entry.path().string());
  }
  if (ec) throw PolicyIndexError(dir + ": cannot list the directory: " + ec.message());
  if (paths.empty()) throw PolicyIndexError(dir + ": no index parts (index.part-I-of-N.yaml)");
  removeAbandonedPolicyTemporaries(dir);
  std::sort(paths.begin(), paths.end());
  std::vector<PolicyIndex> parts;
  for (const auto& p : paths) parts.push_back(loadPolicyIndex(p));
  PolicyIndex merged = mergePolicyIndexParts(parts);
  // Every file the index lists must be there and be the policy it claims to be.
  for (const auto& e : merged.entries) {
    const std::string path = (fs::path(dir) / e.file).string();
    const PolicyFileHeader h = readPolicyFileHeader(path);
    checkPolicyFileHeader(h, expectationFromIndex(merged, e.goal), path);
    if (!(indexEntryFromHeader(h, e.goal) == e)) {
      throw PolicyIndexError(path + ": does not match its index entry (rewritten after the "
                             "index part?)");
    }
  }
  if (write_index) savePolicyIndex(merged, (fs::path(dir) / kPolicyIndexFileName).string());
  return merged;
}

// ---- solving ------------------------------------------------------------------------------

PolicyIndex makePolicyIndex(const GuidanceModel& model, const PolicySolveOptions& options,
                            const std::vector<VertexId>& goals) {
  PolicyIndex index;
  index.map_file = options.map_file;
  index.graph_file = options.graph_file;
  index.graph_hash = model.graph().hash();
  index.visibility_hash = visibilityHash(model.visibility());
  index.model_name = options.model_name;
  index.model_hash = model.params().hash();
  ModelParams params = model.params();
  index.model_params = fieldTexts(params.fields());
  index.solver = "vi";
  ValueIterationParams solver = options.solver;
  index.solver_hash = solverParamsHash(solver);
  index.solver_params = fieldTexts(solver.fields());
  index.max_robots = model.maxRobots();
  index.num_vertices = model.graph().numVertices();
  index.num_states = model.numStates();
  index.goals = goals;
  index.shard = options.shard;
  return index;
}

PolicySolveResult solvePolicies(const GuidanceProblem& problem, PolicySolveOptions options,
                                const PolicyProgressCallback& progress) {
  options.map_file = problem.mapFile();
  options.graph_file = problem.graphFile();
  options.model_name = problem.params().preset;
  return solvePolicies(problem.model(), options, progress);
}

GuidanceProblemParams problemParamsFromIndex(const PolicyIndex& index, const std::string& source) {
  GuidanceProblemParams params;
  try {
    params = GuidanceProblemParams::fromPreset(index.model_name);
  } catch (const ParameterError&) {
    // A custom model: every field is in model_params, so any starting point will do.
    params.preset = index.model_name;
  }
  std::vector<ParamField> fields = params.model.fields();
  for (const auto& [name, text] : index.model_params) {
    auto it = std::find_if(fields.begin(), fields.end(),
                           [&name = name](const ParamField& f) { return f.name == name; });  // clang 14: no capture of a binding
    if (it == fields.end()) {
      throw PolicyIndexError(source + ": model_params: '" + name + "' is not a model parameter");
    }
    try {
      // The index writes numbers as YAML does (.inf), the fields read them as flags do (inf).
      it->set(text == ".inf" ? "inf" : text == "-.inf" ? "-inf" : text);
    } catch (const ParameterError& e) {
      throw PolicyIndexError(source + ": model_params: " + e.what());
    }
  }
  if (index.max_robots < 1 || index.max_robots > kMaxRobotsLimit) {
    throw PolicyIndexError(source + ": max_robots " + std::to_string(index.max_robots) +
                           " is outside 1.." + std::to_string(kMaxRobotsLimit));
  }
  params.max_robots = index.max_robots;
  return params;
}

std::string problemMismatch(const PolicyIndex& index, const GuidanceProblem& problem) {
  const GuidanceModel& model = problem.model();
  auto differs = [](const std::string& what, const std::string& in_index, const std::string& here) {
    return what + ": the index has " + in_index + ", this problem " + here;
  };
  if (index.max_robots != problem.maxRobots()) {
    return differs("max_robots", std::to_string(index.max_robots),
                   std::to_string(problem.maxRobots()));
  }
  if (index.graph_hash != model.graph().hash()) {
    return differs("graph hash", hashToHex(index.graph_hash), hashToHex(model.graph().hash()) +
                   " (graph " + problem.graphFile() + ")");
  }
  if (index.visibility_hash != visibilityHash(model.visibility())) {
    return differs("visibility hash", hashToHex(index.visibility_hash),
                   hashToHex(visibilityHash(model.visibility())) + " (map " + problem.mapFile() +
                       ")");
  }
  ModelParams params = problem.params().model;
  const auto here = fieldTexts(params.fields());
  for (const auto& [name, text] : here) {
    for (const auto& [index_name, index_text] : index.model_params) {
      if (index_name == name && index_text != text) return differs(name, index_text, text);
    }
  }
  if (index.model_hash != model.params().hash()) {
    return differs("model hash", hashToHex(index.model_hash), hashToHex(model.params().hash()));
  }
  return {};
}

PolicyIndexEntry indexEntryFromHeader(const PolicyFileHeader& header, VertexId goal) {
  PolicyIndexEntry e;
  e.goal = goal;
  e.file = policyFileName(goal);
  e.num_states = header.num_states;
  e.sweeps = header.sweeps;
  e.converged = header.converged;
  e.final_residual = header.final_residual;
  e.seconds = header.solve_seconds;
  return e;
}

GoalSolveReport solveOrReusePolicy(const GuidanceModel& model, VertexId goal,
                                   const std::string& dir, const ValueIterationParams& solver,
                                   bool reuse, PolicyIndexEntry* entry) {
  GoalSolveReport report;
  report.goal = goal;
  report.path = (fs::path(dir) / policyFileName(goal)).string();
  const PolicyFileExpectation expected = PolicyFileExpectation::forModel(model, goal, solver);
  std::error_code ec;
  if (reuse && fs::exists(report.path, ec)) {
    try {
      // The header alone rejects most stale files; the full read checks the payload.
      checkPolicyFileHeader(readPolicyFileHeader(report.path), expected, report.path);
      PolicyFileHeader header;
      loadPolicyFile(report.path, expected, &header);
      report.reused = true;
      report.sweeps = header.sweeps;
      report.converged = header.converged;
      report.final_residual = header.final_residual;
      report.seconds = header.solve_seconds;
      if (entry) *entry = indexEntryFromHeader(header, goal);
      return report;
    } catch (const PolicyFileError& e) {
      report.resolve_reason = e.what();
    }
  }
  const auto start = std::chrono::steady_clock::now();
  ValueIterationSolution solution = solveValueIteration(model, goal, solver);
  if (solution.stats.seconds <= 0.0) {
    solution.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  solution.goal = goal;
  solution.max_robots = model.maxRobots();
  PolicyFileHeader header = makePolicyFileHeader(model, solver, solution);
  savePolicyFile(report.path, header, solution);
  report.sweeps = header.sweeps;
  report.converged = header.converged;
  report.final_residual = header.final_residual;
  report.seconds = header.solve_seconds;
  if (entry) *entry = indexEntryFromHeader(header, goal);
  return report;
}

PolicySolveResult solvePolicies(const GuidanceModel& model, const PolicySolveOptions& options,
                                const PolicyProgressCallback& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Check everything before the first solve so that a bad request writes nothing.
  const size_t n = model.graph().numVertices();
  std::vector<VertexId> goals = options.goals;
  if (goals.empty()) {
    for (size_t v = 0; v < n; ++v) goals.push_back(static_cast<VertexId>(v));
  }
  std::sort(goals.begin(), goals.end());
  goals.erase(std::unique(goals.begin(), goals.end()), goals.end());
  for (VertexId g : goals) {
    if (!model.graph().contains(g)) {
      throw ParameterError("goal " + std::to_string(g) + " is not a vertex of the graph (ids 0.." +
                           std::to_string(static_cast<long long>(n) - 1) + ")");
    }
  }
  if (options.shard.count < 1 || options.shard.index < 0 ||
      options.shard.index >= options.shard.count) {
    throw ParameterError("shard " + toString(options.shard) + " is not in 0/N .. (N-1)/N");
  }
  if (options.out_dir.empty()) throw ParameterError("no output directory given");
  makeDirectories(options.out_dir);
  // Shards of one run may write the folder at once, from other machines too, where a process
  // id says nothing: only a whole run (and the merge) clears abandoned temporaries.
  if (options.shard.whole()) removeAbandonedPolicyTemporaries(options.out_dir);
  const std::string index_name = options.shard.whole() ? std::string(kPolicyIndexFileName)
                                                       : policyIndexPartFileName(options.shard);
  const std::string writer =
      "the run of process " + std::to_string(::getpid()) +
      (options.shard.whole() ? std::string() : " for shard " + toString(options.shard));
  // The files written below would make the old index (and index.yaml beside a part) stale.
  savePolicyIndexIncomplete((fs::path(options.out_dir) / index_name).string(), writer);
  if (!options.shard.whole()) {
    savePolicyIndexIncomplete((fs::path(options.out_dir) / kPolicyIndexFileName).string(), writer);
  }

  const std::vector<VertexId> mine = shardGoals(goals, options.shard);
  PolicySolveResult result;
  result.index = makePolicyIndex(model, options, goals);
  std::vector<PolicyIndexEntry> entries(mine.size());
  std::mutex mutex;  // guards done, the counters and the callback
  size_t done = 0;
  result.threads = parallelFor(mine.size(), options.threads, [&](size_t i) {
    GoalSolveReport report = solveOrReusePolicy(model, mine[i], options.out_dir, options.solver,
                                                options.reuse, &entries[i]);
    std::lock_guard<std::mutex> lock(mutex);
    report.done = ++done;
    report.total = mine.size();
    (report.reused ? result.reused : result.solved) += 1;
    if (progress) progress(report);
  });

  result.index.entries = entries;  // already in goal order: `mine` is sorted
  if (options.write_index) {
    result.index_path = (fs::path(options.out_dir) / index_name).string();
    savePolicyIndex(result.index, result.index_path);
  }
  result.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace mrg
