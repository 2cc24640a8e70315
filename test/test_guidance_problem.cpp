// GuidanceProblem: the problem's parameter fields (model fields and max_robots), its hash, and
// how a policy index gives back the problem it was solved for and names what differs.
#include <gtest/gtest.h>

#include <algorithm>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "guidance_test_graphs.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/map/map_loader.h"

using namespace mrg;
using mrg_test::freeGrid;
using mrg_test::gridGraph;

namespace {

ParamField fieldNamed(std::vector<ParamField> fields, const std::string& name) {
  auto it = std::find_if(fields.begin(), fields.end(),
                         [&](const ParamField& f) { return f.name == name; });
  if (it == fields.end()) throw std::runtime_error("no field " + name);
  return *it;
}

std::string message(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GuidanceProblemParams, FieldsAreTheModelsAndMaxRobotsWithBounds) {
  GuidanceProblemParams p;
  ModelParams model;
  EXPECT_EQ(p.fields().size(), model.fields().size() + 1);
  ParamField max_robots = fieldNamed(p.fields(), "max_robots");
  max_robots.set("3");
  EXPECT_EQ(p.max_robots, 3);
  EXPECT_THROW(max_robots.set("0"), ParameterError);
  EXPECT_THROW(max_robots.set(std::to_string(kMaxRobotsLimit + 1)), ParameterError);
  fieldNamed(p.fields(), "gaussian_variance").set("0.2");
  EXPECT_DOUBLE_EQ(p.model.gaussian_variance, 0.2);
}

TEST(GuidanceProblemParams, PresetsAndTheirNames) {
  EXPECT_EQ(GuidanceProblemParams::fromPreset("exp1").modelName(), "exp1");
  GuidanceProblemParams exp2 = GuidanceProblemParams::fromPreset("exp2");
  EXPECT_EQ(exp2.preset, "exp2");
  EXPECT_EQ(exp2.model.visibility_range, 30.0);
  EXPECT_EQ(exp2.modelName(), "exp2");
  exp2.model.gaussian_share = 0.5;
  EXPECT_EQ(exp2.modelName(), "custom");
  EXPECT_THROW(GuidanceProblemParams::fromPreset("exp3"), ParameterError);
}

TEST(GuidanceProblemParams, MaxRobotsIsPartOfTheHash) {
  GuidanceProblemParams a, b;
  EXPECT_EQ(a.hash(), b.hash());
  b.max_robots = 4;
  EXPECT_NE(a.hash(), b.hash());
  b = a;
  b.model.robot_follow_probability = 0.9;
  EXPECT_NE(a.hash(), b.hash());
}

TEST(GuidanceProblem, BuildsTheModelWithMaxRobotsAndHashesEveryPart) {
  GuidanceProblemParams params;
  params.max_robots = 2;
  const GuidanceProblem problem(gridGraph(), freeGrid(), params, "maps/m.yaml", "g.yaml");
  EXPECT_EQ(problem.model().maxRobots(), 2);
  EXPECT_EQ(problem.graph().numVertices(), 9u);
  EXPECT_EQ(problem.mapFile(), "maps/m.yaml");
  EXPECT_NE(problem.summary().find("max_robots 2"), std::string::npos) << problem.summary();

  params.max_robots = 3;
  const GuidanceProblem more_robots(gridGraph(), freeGrid(), params);
  EXPECT_NE(problem.hash(), more_robots.hash());
  Graph moved = gridGraph();
  moved.vertex(4).x += 0.5;
  params.max_robots = 2;
  EXPECT_NE(problem.hash(), GuidanceProblem(moved, freeGrid(), params).hash());
  EXPECT_EQ(problem.hash(), GuidanceProblem(gridGraph(), freeGrid(), params).hash());

  params.max_robots = 0;  // filled in code, not through a field: still checked
  EXPECT_NE(message([&] { GuidanceProblem(gridGraph(), freeGrid(), params); }).find("max_robots"),
            std::string::npos);
}

// The state count is estimated before the model is built (as GuidanceModel lays it out), and a
// problem above kMaxProblemStates is refused giving the states and the memory of a solve.
TEST(GuidanceProblem, TooManyStatesAreRefusedBeforeTheModelIsBuilt) {
  GuidanceProblemParams params;
  params.max_robots = 3;
  const GuidanceProblem small(gridGraph(), freeGrid(), params);
  EXPECT_EQ(estimateNumStates(small.graph(), small.model().visibility(), 3), small.model().numStates());

  // 20 x 20 vertices 1 m apart on an all-free 25 m square: every vertex sees the 399 others, so
  // 100 robots ask for 16 (400 + 100 x 400 x sum(adj + 2) = 2320) = 1.48 G states (9 GB a solve).
  Graph big;
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 20; ++c) big.addVertex(2 + c, 2 + r);
  }
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 20; ++c) {
      if (c < 19) big.addEdge(r * 20 + c, r * 20 + c + 1);
      if (r < 19) big.addEdge(r * 20 + c, (r + 1) * 20 + c);
    }
  }
  params.max_robots = 100;
  const std::string what = message([&] { GuidanceProblem(big, freeGrid(250), params, "m.yaml", "big.yaml"); });
  EXPECT_NE(what.find("max_robots 100 on big.yaml (400 vertices): the model would have 1484806400 "
                      "states per goal, 8908 MB for one solve's value and action tables, above the "
                      "limit of 200000000 states (1200 MB)"),
            std::string::npos)
      << what;
}

TEST(GuidanceProblem, AnIndexGivesBackItsProblemAndNamesADifference) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mrg_problem_" + std::to_string(::getpid()));
  GuidanceProblemParams params = GuidanceProblemParams::fromPreset("exp2");
  params.model.gaussian_variance = 0.25;
  params.max_robots = 2;
  const GuidanceProblem problem(gridGraph(), freeGrid(), params, "maps/m.yaml", "g.yaml");
  PolicySolveOptions options;
  options.out_dir = dir.string();
  options.goals = {8};
  const PolicySolveResult result = solvePolicies(problem, options);
  const PolicyIndex index = loadPolicyIndex(result.index_path);
  EXPECT_EQ(index.map_file, "maps/m.yaml");
  EXPECT_EQ(index.graph_file, "g.yaml");
  EXPECT_EQ(index.model_name, "exp2");

  const GuidanceProblemParams back = problemParamsFromIndex(index, result.index_path);
  EXPECT_EQ(back.hash(), params.hash());
  EXPECT_EQ(back.max_robots, 2);
  EXPECT_EQ(back.model.visibility_range, 30.0);  // from ".inf"-style YAML numbers too
  EXPECT_EQ(problemMismatch(index, problem), "");

  GuidanceProblemParams other = params;
  other.max_robots = 3;
  const std::string robots =
      problemMismatch(index, GuidanceProblem(gridGraph(), freeGrid(), other));
  EXPECT_NE(robots.find("max_robots: the index has 2, this problem 3"), std::string::npos) << robots;
  other = params;
  other.model.gaussian_variance = 0.5;
  const std::string variance =
      problemMismatch(index, GuidanceProblem(gridGraph(), freeGrid(), other));
  EXPECT_NE(variance.find("gaussian_variance: the index has 0.25, this problem 0.5"),
            std::string::npos)
      << variance;
  Graph moved = gridGraph();
  moved.vertex(0).y += 0.3;
  EXPECT_NE(problemMismatch(index, GuidanceProblem(moved, freeGrid(), params)).find("graph hash"),
            std::string::npos);

  PolicyIndex bad = index;
  bad.model_params.emplace_back("no_such_field", "1");
  EXPECT_NE(message([&] { problemParamsFromIndex(bad, "idx.yaml"); }).find("no_such_field"),
            std::string::npos);
  std::filesystem::remove_all(dir);
}

// A graph with a vertex far off its map (1e8 m: the wrong frame or units) is refused, naming
// the graph, the map and the vertex, instead of walking lines of sight far beyond the map.
TEST(GuidanceProblem, AVertexFarOffTheMapIsRefused) {
  Graph far = gridGraph();
  far.vertex(7).y = 1e8;
  const std::string what = message([&] { GuidanceProblem(far, freeGrid(), GuidanceProblemParams(), "maps/m.yaml", "g.yaml"); });
  EXPECT_NE(what.find("g.yaml: vertex 7"), std::string::npos) << what;
  EXPECT_NE(what.find("maps/m.yaml"), std::string::npos) << what;
}

// A problem loaded from files keeps what the graph reader changed, for the tools to print and
// the nodes to log.
TEST(GuidanceProblem, KeepsTheGraphReadersWarnings) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mrg_problem_warn_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  saveMap(freeGrid(), (dir / "m.yaml").string());
  {
    std::ofstream out(dir / "g.yaml");
    out << "- {id: 0, x: 1, y: 1, edges: [1]}\n- {id: 1, x: 3, y: 1, edges: []}\n";
  }
  const GuidanceProblem problem((dir / "m.yaml").string(), (dir / "g.yaml").string(), GuidanceProblemParams());
  ASSERT_EQ(problem.graphWarnings().size(), 1u);
  EXPECT_NE(problem.graphWarnings()[0].find("g.yaml: vertex 0 lists an edge to 1"), std::string::npos)
      << problem.graphWarnings()[0];
  EXPECT_TRUE(problem.graph().hasEdge(1, 0));
  std::filesystem::remove_all(dir);
}

TEST(GuidanceProblemParams, FirstConflictComparesOnlyWhatWasGiven) {
  GuidanceProblemParams solved = GuidanceProblemParams::fromPreset("exp1");
  solved.max_robots = 4;
  GuidanceProblemParams given = GuidanceProblemParams::fromPreset("exp1");  // max_robots 5
  EXPECT_FALSE(firstConflict(given, {}, false, solved).has_value()) << "nothing was given";
  const auto robots = firstConflict(given, {"max_robots"}, false, solved);
  ASSERT_TRUE(robots.has_value());
  EXPECT_EQ(robots->field, "max_robots");
  EXPECT_FALSE(robots->from_preset);
  EXPECT_EQ(robots->given_value, "5");
  EXPECT_EQ(robots->solved_value, "4");
  // A given preset fixes every model field (but not max_robots): exp2 differs from exp1.
  GuidanceProblemParams exp2 = GuidanceProblemParams::fromPreset("exp2");
  exp2.max_robots = 4;
  const auto preset = firstConflict(exp2, {}, true, solved);
  ASSERT_TRUE(preset.has_value());
  EXPECT_TRUE(preset->from_preset);
  EXPECT_EQ(preset->field, "visibility_range");
  given.max_robots = 4;
  EXPECT_FALSE(firstConflict(given, {"max_robots"}, true, solved).has_value());
}
