#pragma once
// Graph YAML: a list of {id, x, y, edges: [ids]} in world metres (the authors' format), with an
// optional `size` (m^2). Ids must be 0..n-1; every edge is written at both ends.
#include <stdexcept>
#include <string>
#include <vector>

#include "multi_robot_guidance/graph/graph.h"

namespace mrg {

struct GraphFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What the reader changed in a graph it accepted: each warning names the file and the vertex.
// An edge listed at one end only is kept (edges are undirected), an edge of a vertex to itself
// is dropped, an edge listed twice at one vertex is kept once. Tools print the warnings to
// stderr, nodes log them, check_graph reports them as notes.
struct GraphLoadReport {
  std::vector<std::string> warnings;
};

// Throws GraphFormatError naming the file and what is wrong (unreadable, not a list, missing,
// non-numeric or non-finite field, ids not 0..n-1, an edge to an unknown id, an edge of length
// 0). When `report` is given, the warnings above are added to it.
Graph loadGraphYaml(const std::string& path, GraphLoadReport* report = nullptr);
Graph parseGraphYaml(const std::string& text, const std::string& source_name,
                     GraphLoadReport* report = nullptr);
std::string graphToYaml(const Graph& g);
// Written atomically (temporary file + rename).
void saveGraphYaml(const Graph& g, const std::string& path);

}  // namespace mrg
