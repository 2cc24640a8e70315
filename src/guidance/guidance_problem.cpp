#include "multi_robot_guidance/guidance/guidance_problem.h"

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <utility>

#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/hash.h"
#include "multi_robot_guidance/util/parameter_file.h"

namespace mrg {

GuidanceProblemParams GuidanceProblemParams::fromPreset(const std::string& preset) {
  GuidanceProblemParams p;
  p.preset = preset;
  p.model = ModelParams::preset(preset);
  return p;
}

GuidanceProblemParams GuidanceProblemParams::fromModelOption(const std::string& value) {
  if (value == "exp1" || value == "exp2") return fromPreset(value);
  std::error_code error;
  if (value.empty() || !std::filesystem::exists(value, error)) {
    throw ParameterError("model preset '" + value +
                         "' is unknown (expected exp1, exp2 or a model parameter file)");
  }
  const ParameterFile file = readParameterFile(value);
  GuidanceProblemParams p;
  try {
    p = fromPreset(file.value("preset", "exp1"));
  } catch (const ParameterError& e) {
    throw ParameterError(value + ": preset: " + e.what());
  }
  applyParameterFile(file, p.model.fields(), {"preset"});
  p.model_file = value;
  return p;
}

std::vector<ParamField> GuidanceProblemParams::fields() {
  std::vector<ParamField> all = model.fields();
  all.push_back(ParamField::integerField(
      "max_robots", "maxRobots of the MDP: episodes may use 1 .. max_robots robots", &max_robots,
      1, kMaxRobotsLimit));
  return all;
}

uint64_t GuidanceProblemParams::hash() const {
  return fnv1a64Int(max_robots, model.hash());
}

std::string GuidanceProblemParams::modelName() const {
  for (const char* name : {"exp1", "exp2"}) {
    if (ModelParams::preset(name).hash() == model.hash()) return name;
  }
  return "custom";
}

std::optional<ProblemParamsConflict> firstConflict(const GuidanceProblemParams& given,
                                                   const std::set<std::string>& given_names,
                                                   bool preset_given,
                                                   const GuidanceProblemParams& solved) {
  GuidanceProblemParams a = given, b = solved;  // fields() points into the structs
  const std::vector<ParamField> given_fields = a.fields(), solved_fields = b.fields();
  for (size_t i = 0; i < given_fields.size(); ++i) {
    const bool named = given_names.count(given_fields[i].name) > 0;
    const bool by_preset = preset_given && given_fields[i].name != "max_robots";
    if (!named && !by_preset) continue;
    if (given_fields[i].valueString() == solved_fields[i].valueString()) continue;
    return ProblemParamsConflict{given_fields[i].name, !named, given_fields[i].valueString(),
                                 solved_fields[i].valueString()};
  }
  return std::nullopt;
}

GuidanceProblem::GuidanceProblem(const std::string& map_file, const std::string& graph_file,
                                 const GuidanceProblemParams& params)
    : map_file_(map_file), graph_file_(graph_file), params_(params) {
  // The graph first: of two bad files, the graph's error is the one reported.
  GraphLoadReport load_report;
  const Graph graph = loadGraphYaml(graph_file, &load_report);
  graph_warnings_ = std::move(load_report.warnings);
  grid_ = loadMap(map_file);
  checkGraphWithinMap(graph, grid_, graph_file, map_file);
  buildModel(graph);
}

GuidanceProblem::GuidanceProblem(Graph graph, OccupancyGrid grid,
                                 const GuidanceProblemParams& params, std::string map_file,
                                 std::string graph_file)
    : map_file_(std::move(map_file)),
      graph_file_(std::move(graph_file)),
      params_(params),
      grid_(std::move(grid)) {
  checkGraphWithinMap(graph, grid_, graph_file_.empty() ? "graph (in memory)" : graph_file_,
                      map_file_.empty() ? "(in memory)" : map_file_);
  buildModel(graph);
}

void GuidanceProblem::buildModel(const Graph& graph) {
  // Bounds are checked where fields are set from text; a struct filled in code is checked here.
  if (params_.max_robots < 1 || params_.max_robots > kMaxRobotsLimit) {
    throw ParameterError("max_robots: must be 1.." + std::to_string(kMaxRobotsLimit) + ", got " +
                         std::to_string(params_.max_robots));
  }
  VisibilityTable visibility(graph, grid_, params_.model.visibilityOptions());
  const uint64_t states = estimateNumStates(graph, visibility, params_.max_robots);
  if (states > kMaxProblemStates) {
    throw ParameterError(
        "max_robots " + std::to_string(params_.max_robots) + " on " +
        (graph_file_.empty() ? std::string("this graph") : graph_file_) + " (" +
        std::to_string(graph.numVertices()) + " vertices): the model would have " +
        std::to_string(states) + " states per goal, " +
        std::to_string(states * kSolveBytesPerState / 1000000) +
        " MB for one solve's value and action tables, above the limit of " +
        std::to_string(kMaxProblemStates) + " states (" +
        std::to_string(kMaxProblemStates * kSolveBytesPerState / 1000000) +
        " MB); use fewer robots or a shorter visibility_range");
  }
  model_ = std::make_unique<GuidanceModel>(graph, std::move(visibility), params_.model,
                                           params_.max_robots);
}

uint64_t estimateNumStates(const Graph& graph, const VisibilityTable& visibility, int max_robots) {
  uint64_t states = 0;
  const uint64_t m = static_cast<uint64_t>(std::max(max_robots, 0));
  for (size_t v = 0; v < graph.numVertices(); ++v) {
    const auto id = static_cast<VertexId>(v);
    const uint64_t adj = graph.adjacentNodes(id).size();
    const auto& seen = visibility.visibleNodes(id);
    const uint64_t others = seen.size() - static_cast<uint64_t>(
                                              std::count(seen.begin(), seen.end(), id));
    states += 16 * (1 + m * (adj + 2) * (others + 1));
  }
  return states;
}

uint64_t GuidanceProblem::hash() const {
  uint64_t h = fnv1a64Int(static_cast<int64_t>(graph().hash()), kFnvOffsetBasis);
  h = fnv1a64Int(static_cast<int64_t>(visibilityHash(model_->visibility())), h);
  return fnv1a64Int(static_cast<int64_t>(params_.hash()), h);
}

std::string GuidanceProblem::summary() const {
  std::ostringstream out;
  out << "map " << (map_file_.empty() ? "(in memory)" : map_file_) << ", graph "
      << (graph_file_.empty() ? "(in memory)" : graph_file_) << " (" << graph().numVertices()
      << " vertices), model " << params_.modelName() << " (preset " << params_.preset
      << (params_.model_file.empty() ? "" : " + " + params_.model_file) << "), max_robots " << params_.max_robots << ", " << model_->numStates()
      << " states per goal";
  return out.str();
}

}  // namespace mrg
