#pragma once
// The guidance problem: everything that defines the MDP a policy is solved for and an episode
// runs on, gathered once for every tool and node. The map and graph files, the human model (a
// preset plus field overrides) and maxRobots; loading them builds the visibility table and the
// model. Its hash covers all of it, maxRobots included, so that a solver and a controller that
// were given different problems find out at start-up, not when the first episode loads a policy.
#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

// The parameter fields of a problem: the model preset they start from, the model's fields and
// maxRobots. Tools take them as flags (--model NAME first, then --FIELD), nodes as private ROS
// parameters (~model, ~FIELD).
struct GuidanceProblemParams {
  std::string preset = "exp1";  // ModelParams::preset() the model fields start from
  std::string model_file;       // the model parameter file applied over the preset, "" for none
  ModelParams model;            // the preset's values with any overrides
  int max_robots = 5;           // maxRobots: episodes may use 1 .. max_robots robots

  // The preset's model values (throws ParameterError for an unknown preset name).
  static GuidanceProblemParams fromPreset(const std::string& preset);
  // What a --model / ~model value names: a preset (exp1, exp2), else a model parameter file
  // (util/parameter_file.h: `preset: NAME`, default exp1, and model fields `name: value`, e.g.
  // the fitted_model.yaml of fit_human_model) whose fields are applied over its preset. Throws
  // ParameterError "model preset 'X' is unknown (expected exp1, exp2 or a model parameter file)"
  // for a value that is neither, and the FileError / ParameterError of the file reader naming the
  // file (and the field) for a bad file.
  static GuidanceProblemParams fromModelOption(const std::string& value);
  // model.fields() followed by max_robots (1 .. kMaxRobotsLimit).
  std::vector<ParamField> fields();
  // The model's hash mixed with max_robots.
  uint64_t hash() const;
  // "exp1" / "exp2" when the model fields equal that preset's, else "custom".
  std::string modelName() const;
};

// A field on which a problem stated by hand (a node's own parameters) disagrees with the one a
// policy was solved for.
struct ProblemParamsConflict {
  std::string field;         // e.g. "max_robots"
  bool from_preset = false;  // the value came from the preset, not from the field itself
  std::string given_value, solved_value;
};
// The first field, in fields() order, of `given` that differs from `solved` among those named in
// `given_names` and, when `preset_given`, every model field (a preset fixes them all); nullopt
// when they agree. Fields neither named nor fixed by a given preset are not compared.
std::optional<ProblemParamsConflict> firstConflict(const GuidanceProblemParams& given,
                                                   const std::set<std::string>& given_names,
                                                   bool preset_given,
                                                   const GuidanceProblemParams& solved);

// maxRobots above this is refused: the state count grows with m and the tables with it
// (docs/scaling.md), and no building needs more guides at once.
constexpr int kMaxRobotsLimit = 100;

// Problems above this many states per goal are refused before the model is built: one solve
// alone holds 6 bytes per state (float32 values, uint16 actions), 1.2 GB at the limit, and the
// model's tables grow with the states too. The target building (400 vertices, 30 m, 5 robots)
// has 1.7 M; a large graph with 100 robots and long sight could ask for billions.
constexpr uint64_t kMaxProblemStates = 200000000;
constexpr uint64_t kSolveBytesPerState = 6;

// The state count of the model of `graph` with this visibility and maxRobots m, as
// GuidanceModel lays it out: per node v, 16 (1 + m (|adj(v)|+2) (|visible(v) \ v|+1)).
uint64_t estimateNumStates(const Graph& graph, const VisibilityTable& visibility, int max_robots);

class GuidanceProblem {
 public:
  // Loads the map and the graph (their readers' errors name the file) and builds the model;
  // throws ParameterError, giving the state count and the memory of one solve's tables, when the
  // model would have more than kMaxProblemStates states.
  GuidanceProblem(const std::string& map_file, const std::string& graph_file,
                  const GuidanceProblemParams& params);
  // A problem from a graph and grid in memory (tests, benchmarks); files are recorded as given.
  GuidanceProblem(Graph graph, OccupancyGrid grid, const GuidanceProblemParams& params,
                  std::string map_file = "", std::string graph_file = "");

  const std::string& mapFile() const { return map_file_; }
  const std::string& graphFile() const { return graph_file_; }
  const GuidanceProblemParams& params() const { return params_; }
  const OccupancyGrid& grid() const { return grid_; }
  const Graph& graph() const { return model_->graph(); }
  const GuidanceModel& model() const { return *model_; }
  int maxRobots() const { return params_.max_robots; }
  // What the graph reader changed in the file (GraphLoadReport, each naming the file and the
  // vertex); empty for a problem built in memory. Tools print them, nodes log them.
  const std::vector<std::string>& graphWarnings() const { return graph_warnings_; }

  // Graph, visibility, model fields and maxRobots (the map enters through visibility).
  uint64_t hash() const;
  // One line for logs: files, vertex count, model name, maxRobots, state count.
  std::string summary() const;

 private:
  void buildModel(const Graph& graph);

  std::string map_file_, graph_file_;
  std::vector<std::string> graph_warnings_;
  GuidanceProblemParams params_;
  OccupancyGrid grid_;
  std::unique_ptr<GuidanceModel> model_;
};

}  // namespace mrg
