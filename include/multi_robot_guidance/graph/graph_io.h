#pragma once
// Graph YAML: a list of {id, x, y, edges: [ids]} in world metres (the authors' format), with an
// optional `size` (m^2). Ids must be 0..n-1; every edge is written at both ends.
#include <stdexcept>
#include <string>

#include "multi_robot_guidance/graph/graph.h"

namespace mrg {

struct GraphFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws GraphFormatError naming the file and what is wrong (unreadable, not a list, missing
// or non-numeric field, ids not 0..n-1, an edge to an unknown id).
Graph loadGraphYaml(const std::string& path);
Graph parseGraphYaml(const std::string& text, const std::string& source_name);
std::string graphToYaml(const Graph& g);
// Written atomically (temporary file + rename).
void saveGraphYaml(const Graph& g, const std::string& path);

}  // namespace mrg
