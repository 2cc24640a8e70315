#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/util/numbers.h"
#include "multi_robot_guidance/util/files.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <utility>
#include <fstream>
#include <sstream>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/yaml_checks.h"

namespace mrg {

namespace {
double number(const YAML::Node& entry, const char* key, size_t index, const std::string& src) {
  const YAML::Node field = entry[key];
  if (!field) {
    throw GraphFormatError(src + ": vertex entry " + std::to_string(index) + " has no '" + key + "'");
  }
  try {
    return field.as<double>();
  } catch (const YAML::Exception&) {
    throw GraphFormatError(src + ": vertex entry " + std::to_string(index) + ": '" + key +
                           "' is not a number");
  }
}

// yaml-cpp keeps the first of two equal keys silently: a repeated key is refused instead.
void refuseDuplicateKeys(const YAML::Node& root, const std::string& src) {
  const std::string duplicate = duplicateYamlKeyProblem(root);
  if (!duplicate.empty()) throw GraphFormatError(src + ": " + duplicate);
}

// What addEdge silently normalises in the lists as written (ids already checked).
void addNormalisationWarnings(const std::vector<std::vector<long>>& edges, const std::string& src,
                              GraphLoadReport& report) {
  auto lists = [&edges](size_t at, long id) {
    return std::count(edges[at].begin(), edges[at].end(), id);
  };
  for (size_t i = 0; i < edges.size(); ++i) {
    const std::string vertex = src + ": vertex " + std::to_string(i);
    std::vector<long> seen;
    for (long nb : edges[i]) {
      if (std::find(seen.begin(), seen.end(), nb) != seen.end()) continue;
      seen.push_back(nb);
      const long count = lists(i, nb);
      if (static_cast<size_t>(nb) == i) {
        report.warnings.push_back(vertex + " lists an edge to itself (dropped)");
        continue;
      }
      if (count > 1) {
        report.warnings.push_back(vertex + " lists the edge to " + std::to_string(nb) + " " +
                                  std::to_string(count) + " times (kept once)");
      }
      if (lists(static_cast<size_t>(nb), static_cast<long>(i)) == 0) {
        report.warnings.push_back(vertex + " lists an edge to " + std::to_string(nb) + " that vertex " +
                                  std::to_string(nb) + " does not list (kept: edges are undirected)");
      }
    }
  }
}
}  // namespace

Graph parseGraphYaml(const std::string& text, const std::string& src, GraphLoadReport* report) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw GraphFormatError(src + ": not valid YAML: " + e.what());
  }
  refuseDuplicateKeys(root, src);
  if (!root.IsSequence()) throw GraphFormatError(src + ": expected a YAML list of vertices");
  if (root.size() == 0) throw GraphFormatError(src + ": the graph has no vertices");
  Graph g;
  std::vector<std::vector<long>> edges(root.size());
  for (size_t i = 0; i < root.size(); ++i) {
    const YAML::Node entry = root[i];
    if (!entry.IsMap()) throw GraphFormatError(src + ": vertex entry " + std::to_string(i) + " is not a map");
    const double id = number(entry, "id", i, src);
    if (id != static_cast<double>(i)) {
      throw GraphFormatError(src + ": vertex entry " + std::to_string(i) + " has id " +
                             shortestDecimal(id) + "; ids must be 0..n-1 in order");
    }
    const double x = number(entry, "x", i, src), y = number(entry, "y", i, src);
    const double size = entry["size"] ? number(entry, "size", i, src) : 0.0;
    // NaN or infinite positions would poison every distance, angle and line of sight after.
    for (const auto& [key, value] : {std::pair<const char*, double>{"x", x}, {"y", y}, {"size", size}}) {
      if (!std::isfinite(value)) {
        throw GraphFormatError(src + ": vertex " + std::to_string(i) + ": '" + key + "' is " +
                               shortestDecimal(value) + "; coordinates and sizes must be finite");
      }
    }
    g.addVertex(x, y, size);
    const YAML::Node e = entry["edges"];
    if (e && !e.IsNull()) {
      if (!e.IsSequence()) throw GraphFormatError(src + ": vertex " + std::to_string(i) + ": 'edges' is not a list");
      for (const auto& nb : e) {
        try {
          edges[i].push_back(nb.as<long>());
        } catch (const YAML::Exception&) {
          throw GraphFormatError(src + ": vertex " + std::to_string(i) + ": edge '" + nb.Scalar() + "' is not an id");
        }
      }
    }
  }
  for (size_t i = 0; i < edges.size(); ++i) {
    for (long nb : edges[i]) {
      if (nb < 0 || static_cast<size_t>(nb) >= g.numVertices()) {
        throw GraphFormatError(src + ": vertex " + std::to_string(i) + " has an edge to unknown id " + std::to_string(nb));
      }
      g.addEdge(static_cast<VertexId>(i), static_cast<VertexId>(nb));
    }
  }
  if (report) addNormalisationWarnings(edges, src, *report);
  // An edge of length 0 (two vertices at one position) gives shortest paths without a strict
  // order and a person no direction to walk; the graph builder merges such vertices.
  for (size_t i = 0; i < g.numVertices(); ++i) {
    for (VertexId nb : g.adjacentNodes(static_cast<VertexId>(i))) {
      if (static_cast<size_t>(nb) > i && euclidDist(g, static_cast<VertexId>(i), nb) == 0.0) {
        const Vertex& v = g.vertices()[i];
        throw GraphFormatError(src + ": vertices " + std::to_string(i) + " and " + std::to_string(nb) +
                               " are joined by an edge but lie at the same position (" +
                               shortestDecimal(v.x) + ", " + shortestDecimal(v.y) +
                               "); an edge must have a length");
      }
    }
  }
  return g;
}

Graph loadGraphYaml(const std::string& path, GraphLoadReport* report) {
  std::string text;
  try {
    text = readWholeFile(path);
  } catch (const FileReadError& e) {
    using Problem = FileReadError::Problem;
    throw GraphFormatError(path + (e.problem == Problem::CannotOpen   ? ": cannot open graph file"
                                   : e.problem == Problem::ReadFailed ? ": error while reading graph file"
                                                                      : ": graph file " + e.detail));
  }
  return parseGraphYaml(text, path, report);
}

std::string graphToYaml(const Graph& g) {
  std::ostringstream out;
  for (size_t i = 0; i < g.numVertices(); ++i) {
    const Vertex& v = g.vertices()[i];
    out << "- id: " << i << "\n  x: " << shortestDecimal(v.x) << "\n  y: " << shortestDecimal(v.y) << "\n";
    if (v.size > 0) out << "  size: " << shortestDecimal(v.size) << "\n";
    out << "  edges: [";
    const auto& adj = g.adjacentNodes(static_cast<VertexId>(i));
    for (size_t k = 0; k < adj.size(); ++k) out << (k ? ", " : "") << adj[k];
    out << "]\n";
  }
  return out.str();
}

void saveGraphYaml(const Graph& g, const std::string& path) {
  writeFileAtomically(path, graphToYaml(g));
}

}  // namespace mrg
