// libFuzzer target: the observed-decision CSV reader of fit_human_model (guidance/
// human_model_fit.h), in memory (parseDecisionsCsv), on a 4-vertex graph in a free room. Every
// input must either be refused with DecisionFormatError or give decisions that decisionProblem()
// accepts (next adjacent, node not the goal ...), the rows skipped counted, and a log-likelihood
// that is finite and <= 0 under the exp2 model.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "multi_robot_guidance/guidance/human_model_fit.h"

namespace {
struct Problem {
  mrg::Graph graph;
  mrg::VisibilityTable visibility;
};

const Problem& smallProblem() {
  static const Problem problem = [] {
    Problem p;
    p.graph.addVertex(1.0, 1.0);
    p.graph.addVertex(3.0, 1.0);
    p.graph.addVertex(3.0, 3.0);
    p.graph.addVertex(1.0, 3.0);
    p.graph.addEdge(0, 1);
    p.graph.addEdge(1, 2);
    p.graph.addEdge(2, 3);
    p.graph.addEdge(0, 2);
    mrg::OccupancyGrid grid;
    grid.width = grid.height = 40;
    grid.resolution = 0.1;
    grid.data.assign(40 * 40, mrg::kCellFree);
    p.visibility = mrg::VisibilityTable(p.graph, grid);
    return p;
  }();
  return problem;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const Problem& p = smallProblem();
  try {
    const mrg::DecisionsRead read = mrg::parseDecisionsCsv(text, "fuzz.csv", p.graph, p.visibility);
    if (read.decisions.size() + read.skipped.size() != read.rows) std::abort();
    for (const mrg::ObservedDecision& d : read.decisions) {
      if (!mrg::decisionProblem(p.graph, p.visibility, d).empty()) std::abort();
    }
    const double ll =
        mrg::decisionLogLikelihood(p.graph, p.visibility, mrg::ModelParams::preset("exp2"), read.decisions);
    if (!std::isfinite(ll) || ll > 0) std::abort();
  } catch (const mrg::DecisionFormatError&) {
  }
  return 0;
}
