// The human model fitted to observed decisions (guidance/human_model_fit.h) and the model
// parameter files --model accepts (GuidanceProblemParams::fromModelOption).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/guidance/human_model_fit.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "test_files.h"

namespace mrg {
namespace {

namespace fs = std::filesystem;
const std::string kSourceDir = MRG_SOURCE_DIR;

// The exp2 model on the project's grid map (30 m range, the goal attracts) with `model`'s values.
GuidanceProblem gridProblem(const ModelParams& model) {
  GuidanceProblemParams params = GuidanceProblemParams::fromPreset("exp2");
  params.model = model;
  params.max_robots = 1;
  return GuidanceProblem(kSourceDir + "/maps/grid.yaml", kSourceDir + "/maps/graphs/grid.yaml", params);
}

ModelParams trueModel() {
  ModelParams m = ModelParams::preset("exp2");
  m.robot_follow_probability = 0.8;
  m.gaussian_variance = 0.3;
  m.gaussian_share = 0.7;
  return m;  // the cone stays pi/3
}

State stateOf(const ObservedDecision& d) {
  State s;
  s.cur_node = d.node;
  s.cur_dir = d.dir;
  s.vis_robot = d.vis_robot;
  s.point_to = d.point_to;
  s.robots_left = 0;
  return s;
}

// `count` decisions drawn by `model` itself: random states (a tracked robot half of the time, an
// arrow a third of the time, a random goal), the next node drawn from humanMotion; 20
// participants.
std::vector<ObservedDecision> drawDecisions(const GuidanceModel& model, size_t count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Graph& graph = model.graph();
  const size_t n = graph.numVertices();
  std::vector<ObservedDecision> out;
  while (out.size() < count) {
    ObservedDecision d;
    d.participant = "p" + std::to_string(out.size() % 20);
    d.node = static_cast<VertexId>(uniformIndex(rng, n));
    d.dir = static_cast<DirectionBin>(uniformIndex(rng, kNumDirections));
    d.goal = static_cast<VertexId>(uniformIndex(rng, n));
    if (d.goal == d.node || graph.adjacentNodes(d.node).empty()) continue;
    std::vector<VertexId> others;
    for (VertexId u : model.visibility().visibleNodes(d.node)) {
      if (u != d.node) others.push_back(u);
    }
    if (!others.empty() && uniformIndex(rng, 2) == 0) d.vis_robot = others[uniformIndex(rng, others.size())];
    const auto& adj = graph.adjacentNodes(d.node);
    if (uniformIndex(rng, 3) == 0) d.point_to = adj[uniformIndex(rng, adj.size())];
    d.next = sampleMotion(model.humanMotion(stateOf(d), d.goal), rng);
    out.push_back(d);
  }
  return out;
}

const FittedParameter& parameter(const HumanModelFit& fit, const std::string& name) {
  for (const FittedParameter& p : fit.parameters) {
    if (p.name == name) return p;
  }
  throw std::out_of_range(name);
}

TEST(HumanModelFit, LogLikelihoodIsTheSumOfTheModelsLogProbabilities) {
  for (const ModelParams& m : {ModelParams::preset("exp2"), trueModel(), ModelParams::preset("exp1")}) {
    SCOPED_TRACE(m.hash());
    const GuidanceProblem problem = gridProblem(m);
    const std::vector<ObservedDecision> decisions = drawDecisions(problem.model(), 500, 7);
    double expected = 0.0;
    for (const ObservedDecision& d : decisions) {
      bool found = false;
      for (const MotionOutcome& o : problem.model().humanMotion(stateOf(d), d.goal)) {
        if (o.next == d.next) {
          expected += std::log(o.probability);
          found = true;
        }
      }
      ASSERT_TRUE(found);
    }
    EXPECT_DOUBLE_EQ(decisionLogLikelihood(problem.graph(), problem.model().visibility(), m, decisions), expected);
  }
}

TEST(HumanModelFit, RecoversTheParametersThatDrewTheDecisions) {
  const ModelParams truth = trueModel();
  const GuidanceProblem problem = gridProblem(truth);
  const std::vector<ObservedDecision> decisions = drawDecisions(problem.model(), 6000, 11);
  const ModelParams hand_coded = ModelParams::preset("exp2");
  const HumanModelFit fit = fitHumanModel(problem.graph(), problem.model().visibility(), hand_coded, decisions);
  EXPECT_EQ(fit.decisions, decisions.size());
  EXPECT_GT(fit.case1_decisions, 1000u);
  EXPECT_GT(fit.case2_decisions, 1000u);
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{
           {"robot_follow_probability", truth.robot_follow_probability},
           {"gaussian_variance", truth.gaussian_variance},
           {"gaussian_share", truth.gaussian_share}}) {
    const FittedParameter& p = parameter(fit, name);
    ASSERT_TRUE(std::isfinite(p.standard_error)) << name << ": " << p.note;
    EXPECT_GT(p.standard_error, 0.0) << name;
    EXPECT_LT(std::fabs(p.fitted - value), 3 * p.standard_error)
        << name << ": fitted " << p.fitted << " +- " << p.standard_error << ", true " << value;
    EXPECT_LE(p.lower, p.fitted);
    EXPECT_GE(p.upper, p.fitted);
  }
  // The true cone lies in the interval of the best cones, so the given (equal) one is kept.
  EXPECT_LE(fit.cone_lower, truth.visibility_cone);
  EXPECT_GE(fit.cone_upper, truth.visibility_cone);
  EXPECT_LT(fit.cone_lower, fit.cone_upper);
  EXPECT_EQ(fit.params.visibility_cone, hand_coded.visibility_cone);
  // The other fields stay as given; the likelihood is the fitted model's and better.
  EXPECT_EQ(fit.params.visibility_range, hand_coded.visibility_range);
  EXPECT_EQ(fit.params.goal_attracts, hand_coded.goal_attracts);
  EXPECT_EQ(fit.params.allow_place_at_current, hand_coded.allow_place_at_current);
  EXPECT_DOUBLE_EQ(fit.log_likelihood,
                   decisionLogLikelihood(problem.graph(), problem.model().visibility(), fit.params, decisions));
  EXPECT_DOUBLE_EQ(fit.hand_coded_log_likelihood,
                   decisionLogLikelihood(problem.graph(), problem.model().visibility(), hand_coded, decisions));
  EXPECT_GT(fit.log_likelihood, fit.hand_coded_log_likelihood + 100);
  // A maximum: a step away in any fitted parameter is no better.
  for (double step : {-0.01, 0.01}) {
    ModelParams m = fit.params;
    m.robot_follow_probability += step;
    m.gaussian_share += step;
    m.gaussian_variance *= 1 + step;
    EXPECT_LT(decisionLogLikelihood(problem.graph(), problem.model().visibility(), m, decisions), fit.log_likelihood);
  }
}

TEST(HumanModelFit, AConeOutsideTheBestIntervalIsMovedIntoIt) {
  const ModelParams truth = trueModel();
  const GuidanceProblem problem = gridProblem(truth);
  const std::vector<ObservedDecision> decisions = drawDecisions(problem.model(), 3000, 5);
  ModelParams given = ModelParams::preset("exp2");
  given.visibility_cone = 0.1;
  const VisibilityTable& visibility = problem.model().visibility();
  const HumanModelFit fit = fitHumanModel(problem.graph(), visibility, given, decisions);
  EXPECT_GT(fit.cone_lower, given.visibility_cone);
  EXPECT_LT(fit.cone_lower, fit.cone_upper);
  EXPECT_DOUBLE_EQ(fit.params.visibility_cone, 0.5 * (fit.cone_lower + fit.cone_upper));
  EXPECT_EQ(parameter(fit, "visibility_cone").hand_coded, 0.1);
  // The reported range is the likelihood-ratio confidence set: it holds the best interval and
  // the true cone (pi/3), and not the given 0.1, whose likelihood is far below the best.
  const FittedParameter& cone = parameter(fit, "visibility_cone");
  EXPECT_EQ(cone.lower, fit.cone_confidence_lower);
  EXPECT_EQ(cone.upper, fit.cone_confidence_upper);
  EXPECT_LE(cone.lower, fit.cone_lower);
  EXPECT_GE(cone.upper, fit.cone_upper);
  EXPECT_LT(cone.lower, truth.visibility_cone);
  EXPECT_GE(cone.upper, truth.visibility_cone);
  EXPECT_GT(cone.lower, given.visibility_cone);
  // The likelihood is the same over the interval (its upper end included, its lower end
  // excluded: an observed difference) and no better just outside it or at the given cone.
  auto at_cone = [&](double cone) {
    ModelParams m = fit.params;
    m.visibility_cone = cone;
    return decisionLogLikelihood(problem.graph(), visibility, m, decisions);
  };
  EXPECT_TRUE(fit.cone_lower_open);
  EXPECT_DOUBLE_EQ(at_cone(fit.cone_upper), fit.log_likelihood);
  EXPECT_DOUBLE_EQ(at_cone(std::nextafter(fit.cone_lower, 10.0)), fit.log_likelihood);
  EXPECT_LT(at_cone(fit.cone_lower), fit.log_likelihood);
  if (fit.cone_upper < kPi) {
    EXPECT_LT(at_cone(std::nextafter(fit.cone_upper, 10.0)), fit.log_likelihood);
  }
  EXPECT_LT(at_cone(given.visibility_cone), fit.log_likelihood);
}

TEST(HumanModelFit, UnidentifiedParametersKeepTheirValuesWithoutStandardErrors) {
  // Only Case 2 decisions (no robot, the goal not attracting): the follow probability is not
  // identified.
  ModelParams m = ModelParams::preset("exp1");
  const GuidanceProblem problem = gridProblem(m);
  std::vector<ObservedDecision> decisions = drawDecisions(problem.model(), 400, 3);
  for (ObservedDecision& d : decisions) d.vis_robot = kNoVertex;
  const HumanModelFit fit = fitHumanModel(problem.graph(), problem.model().visibility(), m, decisions);
  const FittedParameter& follow = parameter(fit, "robot_follow_probability");
  EXPECT_EQ(fit.case1_decisions, 0u);
  EXPECT_EQ(follow.fitted, m.robot_follow_probability);
  EXPECT_TRUE(std::isnan(follow.standard_error));
  EXPECT_NE(follow.note.find("not identified"), std::string::npos) << follow.note;
}

TEST(HumanModelFit, CrossValidationHoldsOutWholeParticipantsSeeded) {
  const ModelParams truth = trueModel();
  const GuidanceProblem problem = gridProblem(truth);
  const std::vector<ObservedDecision> decisions = drawDecisions(problem.model(), 1500, 13);
  const ModelParams hand_coded = ModelParams::preset("exp2");
  const CrossValidation cv =
      crossValidateHumanModel(problem.graph(), problem.model().visibility(), hand_coded, decisions, 5, 1);
  ASSERT_EQ(cv.folds.size(), 5u);
  std::set<std::string> seen;
  size_t held_out = 0;
  for (const CrossValidationFold& fold : cv.folds) {
    EXPECT_EQ(fold.participants.size(), 4u);  // 20 participants in 5 folds
    for (const std::string& p : fold.participants) EXPECT_TRUE(seen.insert(p).second) << p << " in two folds";
    held_out += fold.decisions;
  }
  EXPECT_EQ(seen.size(), 20u);
  EXPECT_EQ(held_out, decisions.size());
  EXPECT_EQ(cv.decisions, decisions.size());
  EXPECT_NEAR(cv.hand_coded_log_likelihood,
              decisionLogLikelihood(problem.graph(), problem.model().visibility(), hand_coded, decisions), 1e-9);
  EXPECT_GT(cv.fitted_log_likelihood, cv.hand_coded_log_likelihood);
  // Fold 1 under the model fitted to the others' decisions alone (up to Brent's tolerance: the
  // sums run in another order).
  const std::set<std::string> held(cv.folds[0].participants.begin(), cv.folds[0].participants.end());
  std::vector<ObservedDecision> train, test;
  for (const ObservedDecision& d : decisions) (held.count(d.participant) ? test : train).push_back(d);
  const HumanModelFit fit = fitHumanModel(problem.graph(), problem.model().visibility(), hand_coded, train);
  EXPECT_EQ(cv.folds[0].decisions, test.size());
  EXPECT_NEAR(cv.folds[0].fitted_log_likelihood,
              decisionLogLikelihood(problem.graph(), problem.model().visibility(), fit.params, test), 1e-4);
}

TEST(HumanModelFit, FoldsOfParticipantsAreSeeded) {
  std::vector<std::string> names;
  for (int i = 0; i < 20; ++i) names.push_back("p" + std::to_string(i));
  names.push_back("p3");  // a name given twice is one participant
  const auto a = participantFolds(names, 5, 1);
  ASSERT_EQ(a.size(), 5u);
  std::set<std::string> seen;
  for (const auto& fold : a) {
    EXPECT_EQ(fold.size(), 4u);
    for (const std::string& p : fold) EXPECT_TRUE(seen.insert(p).second) << p << " in two folds";
  }
  EXPECT_EQ(seen.size(), 20u);
  EXPECT_EQ(participantFolds(names, 5, 1), a);
  EXPECT_NE(participantFolds(names, 5, 2), a);
  // Fewer participants than folds: one fold each.
  EXPECT_EQ(participantFolds({"a", "b", "c"}, 5, 0).size(), 3u);
}

class DecisionsCsv : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mrg_test_human_model_fit_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    mrg_test::writeBytes(path, text);
    return path;
  }
  std::string errorOf(const std::string& path, const GuidanceProblem& problem) {
    try {
      readDecisionsCsv(path, problem.graph(), problem.model().visibility());
    } catch (const DecisionFormatError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

TEST_F(DecisionsCsv, ReadsColumnsByNameAndSkipsWhatIsNotADecision) {
  const GuidanceProblem problem = gridProblem(ModelParams::preset("exp2"));
  const Graph& g = problem.graph();
  const VertexId a = 0, b = g.adjacentNodes(0).front();
  VertexId far = 0;  // a node not adjacent to 0
  while (far == a || std::binary_search(g.adjacentNodes(a).begin(), g.adjacentNodes(a).end(), far)) ++far;
  const std::string path = write(
      "d.csv", "extra,next,goal,point_to,vis_robot,dir,node,participant\n"
               "x," + std::to_string(b) + ",5,-2,-1,3,0,alice\n" +
               "y," + std::to_string(far) + ",5,-2,-1,3,0,bob\n" +
               "\n"
               "z," + std::to_string(b) + ",0,-2,-1,3,0,bob\n");
  const DecisionsRead read = readDecisionsCsv(path, g, problem.model().visibility());
  EXPECT_EQ(read.rows, 3u);
  ASSERT_EQ(read.decisions.size(), 1u);
  EXPECT_EQ(read.decisions[0].participant, "alice");
  EXPECT_EQ(read.decisions[0].next, b);
  EXPECT_EQ(read.decisions[0].dir, 3);
  EXPECT_EQ(read.decisions[0].goal, 5);
  EXPECT_EQ(read.decisions[0].vis_robot, kNoVertex);
  EXPECT_EQ(read.decisions[0].point_to, kPointNone);
  ASSERT_EQ(read.skipped.size(), 2u);
  EXPECT_EQ(read.skipped[0], path + ":3: next " + std::to_string(far) + " is not adjacent to node 0");
  EXPECT_EQ(read.skipped[1], path + ":5: node 0 is the goal (the walk is over)");
  // The likelihood refuses what the reader skips.
  ObservedDecision bad = read.decisions[0];
  bad.next = far;
  EXPECT_THROW(decisionLogLikelihood(g, problem.model().visibility(), ModelParams(), {bad}), std::invalid_argument);
}

TEST_F(DecisionsCsv, MalformedFilesAreNamedWithTheLine) {
  const GuidanceProblem problem = gridProblem(ModelParams::preset("exp2"));
  const std::string missing = write("missing.csv", "participant,node,dir,vis_robot,point_to,goal\np,0,0,-1,-2,5\n");
  EXPECT_EQ(errorOf(missing, problem), missing + ":1: the header has no column 'next'");
  const std::string bad_number = write("bad.csv", "participant,node,dir,vis_robot,point_to,goal,next\n"
                                                  "p,0,0,-1,-2,5,1\np,0,x,-1,-2,5,1\n");
  EXPECT_EQ(errorOf(bad_number, problem), bad_number + ":3: 'dir' is not an integer: 'x' (column 3)");
  const std::string short_row = write("short.csv", "participant,node,dir,vis_robot,point_to,goal,next\np,0,0\n");
  EXPECT_EQ(errorOf(short_row, problem), short_row + ":2: missing value for 'vis_robot' (column 4)");
  EXPECT_NE(errorOf((dir_ / "absent.csv").string(), problem).find("absent.csv"), std::string::npos);
}

TEST_F(DecisionsCsv, AModelParameterFileIsAModelOption) {
  const std::string path = write("fitted.yaml", "preset: exp2\nrobot_follow_probability: 0.8\ngaussian_variance: 0.3\n");
  const GuidanceProblemParams p = GuidanceProblemParams::fromModelOption(path);
  EXPECT_EQ(p.preset, "exp2");
  EXPECT_EQ(p.model_file, path);
  EXPECT_EQ(p.model.robot_follow_probability, 0.8);
  EXPECT_EQ(p.model.gaussian_variance, 0.3);
  EXPECT_EQ(p.model.visibility_range, 30.0);  // from the preset
  EXPECT_TRUE(p.model.goal_attracts);
  EXPECT_EQ(p.modelName(), "custom");
  EXPECT_NE(p.hash(), GuidanceProblemParams::fromPreset("exp2").hash());
  EXPECT_EQ(GuidanceProblemParams::fromModelOption("exp2").hash(), GuidanceProblemParams::fromPreset("exp2").hash());
  auto message = [](const std::string& value) {
    try {
      GuidanceProblemParams::fromModelOption(value);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message("exp3"), "model preset 'exp3' is unknown (expected exp1, exp2 or a model parameter file)");
  const std::string unknown = write("unknown.yaml", "preset: exp2\nrobot_follow: 0.8\n");
  EXPECT_EQ(message(unknown), unknown + ": unknown parameter 'robot_follow'");
  const std::string bad_value = write("bad_value.yaml", "gaussian_share: 2\n");
  EXPECT_EQ(message(bad_value), bad_value + ": parameter 'gaussian_share': 2 is outside [0, 1]");
  const std::string bad_preset = write("bad_preset.yaml", "preset: exp9\n");
  EXPECT_NE(message(bad_preset).find(bad_preset + ": preset: model preset 'exp9' is unknown"), std::string::npos)
      << message(bad_preset);
}

}  // namespace
}  // namespace mrg
