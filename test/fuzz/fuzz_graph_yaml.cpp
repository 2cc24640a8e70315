// libFuzzer target: the graph YAML reader (graph/graph_io.h), in memory (parseGraphYaml).
// Every input must either be refused with GraphFormatError or give a graph that writes back
// (graphToYaml) to YAML the reader takes again, unchanged and without warnings.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "multi_robot_guidance/graph/graph_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  mrg::Graph graph;
  mrg::GraphLoadReport report;
  try {
    graph = mrg::parseGraphYaml(text, "fuzz.yaml", &report);
  } catch (const mrg::GraphFormatError&) {
    return 0;
  }
  mrg::GraphLoadReport again;
  const mrg::Graph reread = mrg::parseGraphYaml(mrg::graphToYaml(graph), "written.yaml", &again);
  if (reread.hash() != graph.hash() || !again.warnings.empty()) std::abort();
  return 0;
}
