#pragma once
// The human motion model checked against people: the log-likelihood of observed decisions (the
// adjacent node a person chose at a node, in the state the controller had) under a ModelParams,
// and the maximum-likelihood fit of its four numeric parameters (robot_follow_probability,
// gaussian_variance, gaussian_share, visibility_cone; the other fields stay as given), with
// standard errors and cross-validation by participant. docs/study.md#the-human-model-fitted.
//
// How the fit works. For a given cone every decision falls in Case 1 (a robot or, with
// goal_attracts, the goal inside the cone) or Case 2 (the Gaussian); Case-1 probabilities depend
// only on the follow probability f and are linear in it, Case-2 probabilities only on (variance,
// share) and linear in the share. So the log-likelihood separates, and is concave in f and in the
// share: f and, for a given variance, the share by Newton on the derivative (concave on [0, 1]:
// at a bound when the derivative there points out); the variance by a grid over log variance
// (kVarianceSearchMin .. kVarianceSearchMax) refined by Brent, the share's search inside.
// The likelihood is a step function of the cone, constant between the observed angle differences
// (robot or goal direction against the bin centre), so the cone is profiled over those intervals.
// Standard errors from the observed information: the numerical Hessian (central differences) of
// the log-likelihood at the optimum, given the fitted cone.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/guidance/guidance_model.h"

namespace mrg {

// One observed decision: the state of the controller when the person left `node` (as in
// msg/GuidanceState.msg: vis_robot kNoVertex = none; point_to kPointNone, kPointUnassigned or
// the node the robot at `node` points to) and the adjacent node they walked to.
struct ObservedDecision {
  std::string participant;
  VertexId node = kNoVertex;
  DirectionBin dir = 0;
  VertexId vis_robot = kNoVertex;
  int point_to = kPointNone;
  VertexId goal = kNoVertex;
  VertexId next = kNoVertex;
};

// Why `d` is not a decision of the model on this graph, "" when it is one: node, goal or next not
// a vertex, dir outside 0..15, the node is the goal (the walk is over), next not adjacent to node,
// vis_robot the node itself or not visible from it, point_to neither -2, -1 nor adjacent.
std::string decisionProblem(const Graph& graph, const VisibilityTable& visibility,
                            const ObservedDecision& d);

struct DecisionFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct DecisionsRead {
  std::vector<ObservedDecision> decisions;  // the rows that are decisions, in file order
  std::vector<std::string> skipped;         // "FILE:LINE: why" per row that is not (decisionProblem)
  size_t rows = 0;                          // data rows read
};

// A CSV whose header names (in any order; other columns are ignored) participant, node, dir,
// vis_robot, point_to, goal, next; one decision per row. Throws DecisionFormatError "FILE:LINE:
// what" for a missing column, a missing value or a value that is not an integer (and for a file
// that cannot be read or is not UTF-8/ASCII text, as the instance reader); a row that parses but
// is not a decision on `graph` is skipped and listed.
DecisionsRead readDecisionsCsv(const std::string& path, const Graph& graph,
                               const VisibilityTable& visibility);
DecisionsRead parseDecisionsCsv(const std::string& text, const std::string& source_name,
                                const Graph& graph, const VisibilityTable& visibility);

// The sum of log P(next | state) under `params` (the hand-coded model of human_motion.h, with the
// visibility table built for params). Throws std::invalid_argument naming the decision for one
// that decisionProblem() refuses.
double decisionLogLikelihood(const Graph& graph, const VisibilityTable& visibility,
                             const ModelParams& params, const std::vector<ObservedDecision>& decisions);

// The variance search range of the fit (rad^2): below 0.01 the Gaussian weight exp(-d^2 / (2
// sigma^2)) of an edge opposite the expected direction (d = pi) underflows to 0, and with every
// edge of a node far from it the model's probabilities are 0 / 0; above 1000 the weights are
// uniform to the precision of any data.
constexpr double kVarianceSearchMin = 1e-2;
constexpr double kVarianceSearchMax = 1e3;
// Half the 95 % quantile of chi-squared with one degree of freedom (3.841 / 2): the drop of the
// profile log-likelihood that bounds the cone's likelihood-ratio confidence set.
constexpr double kConeLikelihoodDrop = 1.920729;

struct FittedParameter {
  std::string name;  // the ModelParams field
  double hand_coded = 0.0;
  double fitted = 0.0;
  // From the observed information; NaN where it is not defined (see note): the parameter at a
  // bound of its range or of the search, not identified by the decisions (no decision of its
  // case; the variance when the fitted share is 0), or the Hessian not negative definite. The
  // cone has none (the likelihood is a step function of it).
  double standard_error = 0.0;
  // fitted -+ 1.96 standard errors, within the field's bounds (NaN with the standard error);
  // for the cone the likelihood-ratio 95 % confidence set (the cones whose profile
  // log-likelihood is within kConeLikelihoodDrop of the best; its hull where it has gaps).
  double lower = 0.0, upper = 0.0;
  std::string note;  // why the standard error is NaN or the value was kept, "" otherwise
};

struct HumanModelFit {
  ModelParams params;  // the given parameters with the four fitted ones
  size_t decisions = 0, case1_decisions = 0, case2_decisions = 0;  // cases with the fitted cone
  double hand_coded_log_likelihood = 0.0;                         // under the given parameters
  double log_likelihood = 0.0;                                    // under params
  // Every cone in [cone_lower, cone_upper] gives log_likelihood (the lower end excluded when it
  // is an observed angle difference, cone_lower_open); params.visibility_cone is the given value
  // when it lies inside, else the midpoint.
  double cone_lower = 0.0, cone_upper = 0.0;
  bool cone_lower_open = false;
  // The cones whose profile log-likelihood (follow probability, variance and share fitted
  // again for each) is within kConeLikelihoodDrop of the best: the likelihood-ratio confidence
  // set, as an interval (its hull). The best interval alone says little when the decisions
  // barely tell cones apart: on a grid map nearly every robot is straight ahead or far to the
  // side, and a few hundred decisions leave the best interval anywhere in a wide flat range.
  double cone_confidence_lower = 0.0, cone_confidence_upper = 0.0;
  // robot_follow_probability, gaussian_variance, gaussian_share, visibility_cone.
  std::vector<FittedParameter> parameters;
};

// The maximum-likelihood fit starting from `given` (whose other fields, and whose values where a
// parameter is not identified, are kept). Throws std::invalid_argument for a decision that
// decisionProblem() refuses.
HumanModelFit fitHumanModel(const Graph& graph, const VisibilityTable& visibility,
                            const ModelParams& given, const std::vector<ObservedDecision>& decisions);

struct CrossValidationFold {
  std::vector<std::string> participants;  // held out, by name
  size_t decisions = 0;                   // held out
  double hand_coded_log_likelihood = 0.0; // of the held-out decisions
  double fitted_log_likelihood = 0.0;     // under the model fitted to the other folds
};

struct CrossValidation {
  std::vector<CrossValidationFold> folds;  // empty with fewer than two participants
  size_t decisions = 0;
  double hand_coded_log_likelihood = 0.0, fitted_log_likelihood = 0.0;  // summed over the folds
};

// The participants (names, each once) in k = min(folds, participants) folds: ordered by a seeded
// hash of their name (fnv1a64 over the name from the seed's hash), participant i of that order in
// fold i mod k; each fold's names sorted. folds >= 1.
std::vector<std::vector<std::string>> participantFolds(std::vector<std::string> participants, int folds,
                                                       uint64_t seed);

// The participantFolds of the decisions' participants (none with fewer than two); each fold's
// decisions evaluated under `given` and under the model fitted to the other folds' decisions.
CrossValidation crossValidateHumanModel(const Graph& graph, const VisibilityTable& visibility,
                                        const ModelParams& given,
                                        const std::vector<ObservedDecision>& decisions, int folds,
                                        uint64_t seed);

}  // namespace mrg
