// The acceptance check of graph generation: on the paper's four maps (read from the shared
// reference folder, never copied into the repository) the graph built with the shipped defaults
// is close to the authors' graph: at least 85% of the reference vertices have a generated vertex
// within 2.5 m, and at least 85% of the generated vertices have a reference vertex within 2.5 m.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/topological_map.h"
#include "reference_data.h"

namespace mrg {
namespace {

const std::string kReference = mrg_test::referenceDir();
constexpr double kRadius = 2.5;      // m
constexpr double kMinShare = 0.85;

// Share of the vertices of `a` with a vertex of `b` within `radius`.
double coveredShare(const Graph& a, const Graph& b, double radius) {
  if (a.numVertices() == 0) return 0.0;
  size_t covered = 0;
  for (const Vertex& p : a.vertices()) {
    for (const Vertex& q : b.vertices()) {
      if (std::hypot(p.x - q.x, p.y - q.y) <= radius) {
        ++covered;
        break;
      }
    }
  }
  return static_cast<double>(covered) / static_cast<double>(a.numVertices());
}

TEST(CoveredShare, CountsVerticesWithAPartnerWithinTheRadius) {
  Graph a, b;
  a.addVertex(0, 0);
  a.addVertex(10, 0);
  b.addVertex(2.5, 0);  // exactly at the radius: covered
  EXPECT_DOUBLE_EQ(coveredShare(a, b, 2.5), 0.5);
  EXPECT_DOUBLE_EQ(coveredShare(b, a, 2.5), 1.0);
  EXPECT_DOUBLE_EQ(coveredShare(a, b, 2.4), 0.0);
}

// Share of the edges of `reference` whose ends' nearest vertices in `generated` are joined there
// (a check of the connectivity beyond the vertex positions the acceptance criterion looks at).
double edgeShare(const Graph& reference, const Graph& generated) {
  size_t total = 0, kept = 0;
  for (size_t u = 0; u < reference.numVertices(); ++u) {
    for (VertexId v : reference.adjacentNodes(static_cast<VertexId>(u))) {
      if (static_cast<size_t>(v) < u) continue;
      ++total;
      const VertexId a = nearestVertex(generated, reference.position(static_cast<VertexId>(u)));
      const VertexId b = nearestVertex(generated, reference.position(v));
      if (generated.hasEdge(a, b)) ++kept;
    }
  }
  return total == 0 ? 1.0 : static_cast<double>(kept) / static_cast<double>(total);
}

class ReferenceGraph : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferenceGraph, GeneratedGraphAgreesWithTheAuthors) {
  const std::string map_yaml = kReference + "/maps/" + GetParam() + ".yaml";
  const std::string graph_yaml = kReference + "/graphs/" + GetParam() + ".yaml";
  if (!std::filesystem::exists(map_yaml) || !std::filesystem::exists(graph_yaml)) {
    GTEST_SKIP() << mrg_test::referenceMissing(map_yaml);
  }
  const OccupancyGrid grid = loadMap(map_yaml);
  const Graph reference = loadGraphYaml(graph_yaml);
  const GraphBuildResult result = buildTopologicalGraph(grid, GraphBuilderParams{});
  const Graph& generated = result.graph;
  const double reference_covered = coveredShare(reference, generated, kRadius);
  const double generated_covered = coveredShare(generated, reference, kRadius);
  std::string log;
  for (const std::string& line : result.log) log += "  " + line + "\n";
  EXPECT_GE(reference_covered, kMinShare) << GetParam() << ": reference vertices covered\n" << log;
  EXPECT_GE(generated_covered, kMinShare) << GetParam() << ": generated vertices covered\n" << log;
  const double edges_kept = edgeShare(reference, generated);
  EXPECT_GE(edges_kept, kMinShare) << GetParam() << ": reference edges found in the generated graph\n" << log;
  std::printf("%s: reference V=%zu E=%zu, generated V=%zu E=%zu, vertex shares %.3f / %.3f, edges %.3f\n",
              GetParam().c_str(), reference.numVertices(), reference.numEdges(), generated.numVertices(),
              generated.numEdges(), reference_covered, generated_covered, edges_kept);
  EXPECT_EQ(generated.connectedComponents().size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(PaperMaps, ReferenceGraph, ::testing::Values("map1", "map2", "map3", "fig1"));

}  // namespace
}  // namespace mrg
