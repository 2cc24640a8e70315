// libFuzzer target: the instance CSV reader of evaluate (experiment/experiment.h), in memory
// (parseInstancesCsv), without a graph and with a 3-vertex one. Every input must either be
// refused with InstanceFormatError or give instances inside the graph, start != goal.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "multi_robot_guidance/experiment/experiment.h"

namespace {
const mrg::Graph& smallGraph() {
  static const mrg::Graph graph = [] {
    mrg::Graph g;
    g.addVertex(0.0, 0.0);
    g.addVertex(2.0, 0.0);
    g.addVertex(4.0, 0.0);
    g.addEdge(0, 1);
    g.addEdge(1, 2);
    return g;
  }();
  return graph;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const mrg::Graph* graph : {static_cast<const mrg::Graph*>(nullptr), &smallGraph()}) {
    try {
      for (const mrg::ProblemInstance& inst : mrg::parseInstancesCsv(text, "fuzz.csv", graph)) {
        const bool bad_node = graph && (static_cast<size_t>(inst.start_node) >= graph->numVertices() ||
                                        static_cast<size_t>(inst.goal_node) >= graph->numVertices());
        if (bad_node || inst.start_node < 0 || inst.goal_node < 0 || inst.start_node == inst.goal_node ||
            inst.start_dir < 0 || inst.start_dir >= mrg::kNumDirections || inst.id < 0) {
          std::abort();
        }
      }
    } catch (const mrg::InstanceFormatError&) {
    }
  }
  return 0;
}
