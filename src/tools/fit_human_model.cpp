// fit_human_model: the human motion model checked against observed decisions (the adjacent node a
// person chose at each node, e.g. from the browser study): the log-likelihood under the given
// (hand-coded) model and under the same model with robot_follow_probability, gaussian_variance,
// gaussian_share and visibility_cone fitted by maximum likelihood, cross-validated by participant;
// the fitted parameters as a model parameter file that --model of solve_policies, evaluate,
// print_motion and this tool accept (core: guidance/human_model_fit.h).
//
//   fit_human_model --map M --graph G --decisions FILE.csv [--model NAME|FILE] [--FIELD value]
//                   [--folds K] [--seed S] --out-dir DIR
//
// Exit codes: 0 done, 1 a file could not be read or written (or holds a bad value), or no row of
// the decisions file is a decision; 2 bad command line.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/guidance/human_model_fit.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/numbers.h"

using namespace mrg;
namespace fs = std::filesystem;

namespace {

void usage(std::ostream& out) {
  out << "usage: fit_human_model --map MAP.yaml --graph GRAPH.yaml --decisions FILE.csv\n"
         "                       [--model NAME|FILE] [model flags] [--folds K] [--seed S] --out-dir DIR\n"
         "\n"
         "The log-likelihood of observed decisions under the human model given by --model and the\n"
         "flags (the hand-coded model) and under the same model with robot_follow_probability,\n"
         "gaussian_variance, gaussian_share and visibility_cone fitted by maximum likelihood;\n"
         "cross-validated by participant. Writes DIR/human_model.md, DIR/human_model.csv and\n"
         "DIR/fitted_model.yaml (a model parameter file for --model of solve_policies, evaluate,\n"
         "print_motion).\n"
         "\n"
         "options:\n"
         "  --map FILE          map_server YAML of the map (visibility)\n"
         "  --graph FILE        graph YAML the decisions' node ids refer to\n"
         "  --decisions FILE    CSV with the columns participant,node,dir,vis_robot,point_to,goal,next\n"
         "                      (any order, others ignored; vis_robot -1 none; point_to -2 none,\n"
         "                      -1 unassigned, else the node pointed to)\n"
         "  --model NAME|FILE   the hand-coded model: preset exp1 (default) or exp2, or a model\n"
         "                      parameter file (preset: NAME and fields name: value)\n"
         "  --folds K           cross-validation folds of whole participants (default 5; fewer\n"
         "                      when there are fewer participants; 0 = none)\n"
         "  --seed S            seed of the participants' assignment to folds (default 0)\n"
         "  --out-dir DIR       where the outputs go (created)\n"
         "  --help              this text\n"
         "\n"
         "model flags (the fitted ones start from these; the others stay as given):\n";
  ModelParams params;
  out << describeFields(params.fields());
}

std::string number(double v, int digits = 6) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream out;
  out << std::setprecision(digits) << v;
  return out.str();
}

std::string perDecision(double total, size_t n) { return n == 0 ? "nan" : number(total / static_cast<double>(n)); }

std::string fittedModelYaml(const GuidanceProblemParams& given, ModelParams fitted) {
  std::ostringstream out;
  out << "# The human model fitted by fit_human_model: a model parameter file for --model of\n"
         "# solve_policies, evaluate, print_motion and fit_human_model (its fields over the preset).\n"
      << "preset: " << given.preset << "\n";
  for (const ParamField& f : fitted.fields()) out << f.name << ": " << f.valueString() << "\n";
  return out.str();
}

std::string parametersCsv(const HumanModelFit& fit) {
  std::ostringstream out;
  out << "parameter,hand_coded,fitted,standard_error,lower,upper\n";
  for (const FittedParameter& p : fit.parameters) {
    out << p.name << "," << shortestDecimal(p.hand_coded) << "," << shortestDecimal(p.fitted) << ","
        << shortestDecimal(p.standard_error) << "," << shortestDecimal(p.lower) << "," << shortestDecimal(p.upper)
        << "\n";
  }
  return out.str();
}

std::string report(const std::string& decisions_path, const GuidanceProblem& problem, const DecisionsRead& read,
                   const HumanModelFit& fit, const CrossValidation& cv, int folds, uint64_t seed) {
  std::ostringstream out;
  const GuidanceProblemParams& given = problem.params();
  out << "# The human model fitted to observed decisions\n\n"
      << "Decisions `" << decisions_path << "` on graph `" << problem.graphFile() << "` (map `" << problem.mapFile()
      << "`); hand-coded model: preset " << given.preset
      << (given.model_file.empty() ? "" : " + `" + given.model_file + "`") << " (" << given.modelName() << ").\n\n"
      << "## Decisions\n\n"
      << "- rows read: " << read.rows << "\n"
      << "- used: " << fit.decisions << " (Case 1, a robot or the goal inside the fitted cone: "
      << fit.case1_decisions << "; Case 2, the Gaussian: " << fit.case2_decisions << ")\n"
      << "- skipped (not a decision of the model on this graph): " << read.skipped.size() << "\n";
  const size_t shown = std::min<size_t>(read.skipped.size(), 20);
  for (size_t i = 0; i < shown; ++i) out << "  - " << read.skipped[i] << "\n";
  if (shown < read.skipped.size()) out << "  - ... and " << read.skipped.size() - shown << " more\n";
  out << "\n## Log-likelihood\n\n"
      << "| model | total | per decision |\n|---|---|---|\n"
      << "| hand-coded | " << number(fit.hand_coded_log_likelihood, 8) << " | "
      << perDecision(fit.hand_coded_log_likelihood, fit.decisions) << " |\n"
      << "| fitted | " << number(fit.log_likelihood, 8) << " | " << perDecision(fit.log_likelihood, fit.decisions)
      << " |\n\n"
      << "## Parameters\n\n"
      << "Fitted +- standard error (from the observed information, the numerical Hessian of the "
         "log-likelihood at the optimum); lower..upper is fitted -+ 1.96 standard errors, for the cone "
         "its likelihood-ratio 95 % confidence set (the cones whose profile log-likelihood is within "
         "1.92 of the best; the hull of them).\n\n"
      << "| parameter | hand-coded | fitted | standard error | lower | upper | note |\n|---|---|---|---|---|---|---|\n";
  for (const FittedParameter& p : fit.parameters) {
    out << "| " << p.name << " | " << number(p.hand_coded) << " | " << number(p.fitted) << " | "
        << number(p.standard_error, 3) << " | " << number(p.lower) << " | " << number(p.upper) << " | " << p.note
        << " |\n";
  }
  out << "\nCones with the best likelihood: " << (fit.cone_lower_open ? "(" : "[") << number(fit.cone_lower) << ", "
      << number(fit.cone_upper) << "] rad; the fitted model uses " << number(fit.params.visibility_cone)
      << "; their likelihood-ratio 95 % confidence set (hull): " << number(fit.cone_confidence_lower)
      << " .. " << number(fit.cone_confidence_upper) << " rad.\n\n"
      << "## Cross-validated by participant\n\n";
  if (cv.folds.empty()) {
    out << (folds == 0 ? "Not asked for (--folds 0).\n" : "Needs at least two participants.\n");
  } else {
    out << cv.folds.size() << " folds of whole participants (seed " << seed
        << "): each fold's decisions under the hand-coded model and under the model fitted to the other folds.\n\n"
        << "| fold | participants | decisions | hand-coded per decision | fitted per decision |\n|---|---|---|---|---|\n";
    for (size_t f = 0; f < cv.folds.size(); ++f) {
      const CrossValidationFold& fold = cv.folds[f];
      out << "| " << f + 1 << " | " << fold.participants.size() << " | " << fold.decisions << " | "
          << perDecision(fold.hand_coded_log_likelihood, fold.decisions) << " | "
          << perDecision(fold.fitted_log_likelihood, fold.decisions) << " |\n";
    }
    out << "| all | | " << cv.decisions << " | " << perDecision(cv.hand_coded_log_likelihood, cv.decisions) << " | "
        << perDecision(cv.fitted_log_likelihood, cv.decisions) << " |\n\n"
        << "Held-out log-likelihood in total: hand-coded " << number(cv.hand_coded_log_likelihood, 8) << ", fitted "
        << number(cv.fitted_log_likelihood, 8) << ".\n";
  }
  out << "\nThe fitted model is `fitted_model.yaml` beside this file (`--model fitted_model.yaml`).\n";
  return out.str();
}

int run(const std::vector<std::string>& args) {
  if (wantsHelp(args)) {
    usage(std::cout);
    return 0;
  }
  GuidanceProblemParams params = problemParamsFromPreset(args);
  params.max_robots = 1;  // only the model's fields matter here; the MDP is not solved
  std::string map_path, graph_path, decisions_path, out_dir, model;
  int folds = 5;
  uint64_t seed = 0;
  CommandLine command_line;
  command_line.params(params.model.fields())
      .option("--map", &map_path)
      .option("--graph", &graph_path)
      .option("--decisions", &decisions_path)
      .option("--model", &model)  // applied above
      .option("--out-dir", &out_dir)
      .option("--folds", [&](const std::string& text) {
        folds = parseInteger("--folds", text);
        if (folds < 0 || folds == 1) throw UsageError("--folds: " + text + " (expected 0 or at least 2)");
      })
      .option("--seed", [&](const std::string& text) { seed = parseSeed("--seed", text); });
  command_line.parse(args);
  for (const char* required : {"--map", "--graph", "--decisions", "--out-dir"}) command_line.require(required);

  const fs::path dir(out_dir);
  const std::vector<ToolFile> outputs = {{"--out-dir", out_dir},
                                         {"the report", (dir / "human_model.md").string()},
                                         {"the table", (dir / "human_model.csv").string()},
                                         {"the fitted model", (dir / "fitted_model.yaml").string()}};
  std::vector<ToolFile> inputs = mapInputFiles("--map", map_path);
  inputs.push_back({"--graph", graph_path});
  inputs.push_back({"--decisions", decisions_path});
  if (!params.model_file.empty()) inputs.push_back({"--model", params.model_file});
  refuseOverwritingInputs(outputs, inputs);

  const GuidanceProblem problem(map_path, graph_path, params);
  for (const std::string& warning : problem.graphWarnings()) std::cerr << "fit_human_model: warning: " << warning << "\n";
  const DecisionsRead read = readDecisionsCsv(decisions_path, problem.graph(), problem.model().visibility());
  for (const std::string& skipped : read.skipped) std::cerr << "fit_human_model: skipped " << skipped << "\n";
  if (read.decisions.empty()) {
    throw DecisionFormatError(decisions_path + ": no row is a decision on " + graph_path + " (" +
                              std::to_string(read.rows) + " rows, " + std::to_string(read.skipped.size()) +
                              " skipped)");
  }
  const VisibilityTable& visibility = problem.model().visibility();
  const HumanModelFit fit = fitHumanModel(problem.graph(), visibility, params.model, read.decisions);
  const CrossValidation cv = folds == 0 ? CrossValidation{}
                                        : crossValidateHumanModel(problem.graph(), visibility, params.model,
                                                                  read.decisions, folds, seed);
  makeDirectories(out_dir);
  writeFileAtomically((dir / "human_model.md").string(), report(decisions_path, problem, read, fit, cv, folds, seed));
  writeFileAtomically((dir / "human_model.csv").string(), parametersCsv(fit));
  writeFileAtomically((dir / "fitted_model.yaml").string(), fittedModelYaml(params, fit.params));
  std::printf("%zu decisions (%zu skipped): log-likelihood per decision hand-coded %s, fitted %s; wrote %s\n",
              fit.decisions, read.skipped.size(), perDecision(fit.hand_coded_log_likelihood, fit.decisions).c_str(),
              perDecision(fit.log_likelihood, fit.decisions).c_str(), out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return runTool(argc, argv, "fit_human_model", run); }
