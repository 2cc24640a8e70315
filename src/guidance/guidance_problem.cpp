#include "multi_robot_guidance/guidance/guidance_problem.h"

#include <sstream>
#include <utility>

#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/hash.h"

namespace mrg {

GuidanceProblemParams GuidanceProblemParams::fromPreset(const std::string& preset) {
  GuidanceProblemParams p;
  p.preset = preset;
  p.model = ModelParams::preset(preset);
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
  model_ = std::make_unique<GuidanceModel>(graph, grid_, params_.model, params_.max_robots);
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
      << "), max_robots " << params_.max_robots << ", " << model_->numStates()
      << " states per goal";
  return out.str();
}

}  // namespace mrg
