// The graph presets and parameter files (graph_presets.h, parameter_file.h), and the free-part
// rules they switch: every free part of min_part_area covered, the outside of a floor plan not
// (free_parts.h), on the project's map maps/wings.yaml (a CAD-like plan with a white outside
// and a wing the plan does not join to the main building).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "multi_robot_guidance/map/free_parts.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/topology/graph_pipeline.h"
#include "multi_robot_guidance/topology/graph_presets.h"
#include "multi_robot_guidance/topology/graph_sanity.h"
#include "multi_robot_guidance/topology/refinement.h"
#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/util/parameter_file.h"

using namespace mrg;

namespace {

const std::string kSourceDir = MRG_SOURCE_DIR;

// Every field a preset may name: pipeline fields then sanity fields, pointing into the structs.
struct AllParams {
  GraphPipelineParams pipeline;
  GraphSanityParams sanity;
  std::vector<ParamField> fields() {
    std::vector<ParamField> all = pipeline.fields();
    for (const ParamField& f : sanity.fields()) all.push_back(f);
    return all;
  }
};

std::string writeTemp(const std::string& text) {
  std::string name = (std::filesystem::temp_directory_path() / "mrg_test_presets_XXXXXX").string();
  const int fd = mkstemp(name.data());
  if (fd >= 0) close(fd);
  std::ofstream(name) << text;
  return name;
}

}  // namespace

TEST(GraphPresets, PaperIsTheDefaultsAndBothNameTheSameFields) {
  AllParams defaults;
  const std::vector<ParamField> fields = defaults.fields();
  const auto& presets = graphPresets();
  ASSERT_EQ(presets.size(), 2u);
  EXPECT_EQ(presets[0].name, "paper");
  EXPECT_EQ(presets[1].name, "slam");
  ASSERT_EQ(presets[0].values.size(), presets[1].values.size());
  for (size_t i = 0; i < presets[0].values.size(); ++i) {
    const std::string& name = presets[0].values[i].first;
    EXPECT_EQ(presets[1].values[i].first, name);
    bool found = false;
    for (const ParamField& f : fields) {
      if (f.name != name) continue;
      found = true;
      AllParams probe;
      for (const ParamField& p : probe.fields()) {
        if (p.name == name) p.set(presets[0].values[i].second);
      }
      for (const ParamField& p : probe.fields()) {
        if (p.name == name) EXPECT_EQ(p.number(), f.number()) << name << ": paper is not the default";
      }
    }
    EXPECT_TRUE(found) << "preset value for no field: " << name;
  }
}

TEST(GraphPresets, SlamSetsTheFixesAndPaperUndoesThem) {
  AllParams params;
  const std::vector<ParamField> fields = params.fields();
  applyGraphPreset(graphPreset("slam"), fields);
  EXPECT_FALSE(params.pipeline.builder.merge_along_edges_only);
  EXPECT_TRUE(params.pipeline.builder.merge_repeat);
  EXPECT_TRUE(params.pipeline.builder.nudge_keep_separation);
  EXPECT_TRUE(params.pipeline.builder.repair_blocked_edges);
  EXPECT_DOUBLE_EQ(params.pipeline.builder.min_part_area, 40.0);
  EXPECT_DOUBLE_EQ(params.sanity.min_part_area, 40.0);  // a shared name sets both
  EXPECT_TRUE(params.pipeline.preprocess.enabled());
  EXPECT_DOUBLE_EQ(params.pipeline.preprocess.close_gap_width, 0.3);
  applyGraphPreset(graphPreset("paper"), fields);
  EXPECT_TRUE(params.pipeline.builder.merge_along_edges_only);
  EXPECT_FALSE(params.pipeline.preprocess.enabled());
  EXPECT_TRUE(std::isinf(params.pipeline.builder.min_part_area));
  try {
    graphPreset("slum");
    FAIL() << "no error for an unknown preset";
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "unknown graph preset 'slum' (paper, slam)");
  }
}

TEST(ParameterFile, PresetThenFileThenWhatComesAfter) {
  const std::string path = writeTemp("# my building\npreset: slam\nclose_gap_width: 0.2\nmin_part_area: .inf\n"
                                     "merge_distance: 1.5\nsplit_region_size: 20\n");
  const ParameterFile file = readParameterFile(path);
  EXPECT_EQ(file.value("preset", ""), "slam");
  AllParams params;
  EXPECT_EQ(applyGraphPresetAndFile("", &file, params.fields()), "slam");
  EXPECT_TRUE(params.pipeline.builder.repair_blocked_edges);           // the preset
  EXPECT_DOUBLE_EQ(params.pipeline.preprocess.close_gap_width, 0.2);   // the file over it
  EXPECT_TRUE(std::isinf(params.pipeline.builder.min_part_area));      // YAML's .inf
  EXPECT_DOUBLE_EQ(params.sanity.merge_distance, 1.5);
  EXPECT_DOUBLE_EQ(params.pipeline.builder.split_region_size, 20.0);
  // A preset given by the caller wins over the file's; the file's values still apply.
  AllParams paper;
  EXPECT_EQ(applyGraphPresetAndFile("paper", &file, paper.fields()), "paper");
  EXPECT_TRUE(paper.pipeline.builder.merge_along_edges_only);
  EXPECT_DOUBLE_EQ(paper.pipeline.preprocess.close_gap_width, 0.2);
  // A reader of only some of the fields (check_graph: sanity + preprocessing) skips the others.
  GraphSanityParams sanity;
  PreprocessParams pre;
  std::vector<ParamField> some = sanity.fields();
  for (const ParamField& f : pre.fields()) some.push_back(f);
  EXPECT_NO_THROW(applyGraphPresetAndFile("", &file, some));
  EXPECT_DOUBLE_EQ(pre.close_gap_width, 0.2);
  std::filesystem::remove(path);
}

TEST(ParameterFile, BadFilesAreNamed) {
  const auto message = [](const std::string& text) {
    const std::string path = writeTemp(text);
    std::string what;
    try {
      const ParameterFile file = readParameterFile(path);
      AllParams params;
      applyGraphPresetAndFile("", &file, params.fields());
    } catch (const std::exception& e) {
      what = e.what();
    }
    std::filesystem::remove(path);
    return std::make_pair(path, what);
  };
  auto [p1, unknown] = message("min_clearence: 0.4\n");
  EXPECT_EQ(unknown, p1 + ": unknown parameter 'min_clearence'");
  auto [p2, nested] = message("intel:\n  preprocess:\n    min_free_area: 2\n");
  EXPECT_EQ(nested, p2 + ": parameter 'intel' has a nested value; a parameter file is flat (name: value per line)");
  auto [p3, bad] = message("min_clearance: -1\n");
  EXPECT_EQ(bad, p3 + ": parameter 'min_clearance': -1 is outside [0, 100]");
  auto [p4, preset] = message("preset: slum\n");
  EXPECT_EQ(preset, p4 + ": unknown graph preset 'slum' (paper, slam)");
  auto [p5, twice] = message("seed: 1\nseed: 2\n");
  EXPECT_NE(twice.find(p5 + ": duplicate key 'seed'"), std::string::npos) << twice;
  EXPECT_THROW(readParameterFile("/nonexistent/params.yaml"), FileError);
}

// ---- Free parts: maps/wings.yaml ------------------------------------------------------------

namespace {

// wings.txt: main building x, y = 2 .. 24, wing x = 28 .. 38, y = 2 .. 14, the rest outside.
bool inMain(const Point2& p) { return p.x > 2 && p.x < 24 && p.y > 2 && p.y < 24; }
bool inWing(const Point2& p) { return p.x > 28 && p.x < 38 && p.y > 2 && p.y < 14; }

GraphBuildResult buildWings(const std::string& preset) {
  GraphPipelineParams params;
  applyGraphPreset(graphPreset(preset), params.fields());
  params.builder.threads = 2;
  return buildGraphFromMap(loadMap(kSourceDir + "/maps/wings.yaml"), params).build;
}

}  // namespace

TEST(FreeParts, TheOutsideOfAPlanIsTheExterior) {
  const OccupancyGrid grid = loadMap(kSourceDir + "/maps/wings.yaml");
  const FreeParts parts = findFreeParts(grid, 0.25);
  int exterior = 0;
  for (const FreePart& p : parts.parts) {
    if (!p.exterior) continue;
    ++exterior;
    EXPECT_NEAR(p.border_share, 1.0, 1e-12);  // white up to the image border all round
    EXPECT_GT(p.area, 400.0);
  }
  EXPECT_EQ(exterior, 1);
  EXPECT_EQ(parts.label[static_cast<size_t>(grid.index(grid.worldToCell(1.0, 1.0).x, grid.worldToCell(1.0, 1.0).y))],
            parts.label[static_cast<size_t>(grid.index(grid.worldToCell(39.0, 25.0).x, grid.worldToCell(39.0, 25.0).y))]);
  // Above 1: no part is the exterior.
  for (const FreePart& p : findFreeParts(grid, 1.5).parts) EXPECT_FALSE(p.exterior);
}

TEST(FreeParts, PaperKeepsTheBuildingNotTheOutside) {
  // Before the exterior rule the builder kept the outside (the largest set of regions).
  const GraphBuildResult built = buildWings("paper");
  ASSERT_GT(built.graph.numVertices(), 0u);
  for (size_t v = 0; v < built.graph.numVertices(); ++v) {
    EXPECT_TRUE(inMain(built.graph.position(static_cast<VertexId>(v)))) << "vertex " << v;
  }
  EXPECT_EQ(built.graph.connectedComponents().size(), 1u);
}

TEST(FreeParts, SlamCoversTheWingAndCheckGraphSaysWhenNot) {
  const GraphBuildResult built = buildWings("slam");
  const auto components = built.graph.connectedComponents();
  ASSERT_EQ(components.size(), 2u);
  size_t main_vertices = 0, wing_vertices = 0;
  for (size_t v = 0; v < built.graph.numVertices(); ++v) {
    const Point2 p = built.graph.position(static_cast<VertexId>(v));
    main_vertices += inMain(p) ? 1 : 0;
    wing_vertices += inWing(p) ? 1 : 0;
  }
  EXPECT_EQ(main_vertices + wing_vertices, built.graph.numVertices());  // none outside
  EXPECT_GT(wing_vertices, 0u);
  EXPECT_GT(main_vertices, 0u);

  const OccupancyGrid grid = loadMap(kSourceDir + "/maps/wings.yaml");
  GraphSanityParams sanity;
  applyGraphPreset(graphPreset("slam"), sanity.fields());
  const GraphSanityReport good = checkGraphSanity(grid, built.graph, sanity);
  EXPECT_TRUE(good.passed()) << good.text(sanity);
  EXPECT_GT(good.exterior_area, 300.0);
  // The paper's graph (the main building alone) leaves the 89 m^2 wing without a vertex.
  const GraphSanityReport bad = checkGraphSanity(grid, buildWings("paper").graph, sanity);
  ASSERT_NE(bad.rule("covered"), nullptr);
  EXPECT_FALSE(bad.rule("covered")->passed);
  ASSERT_EQ(bad.uncovered_parts.size(), 1u);
  EXPECT_TRUE(inWing(bad.uncovered_parts[0].centroid));
  EXPECT_NE(bad.text(sanity).find("covered: free part of 89.0 m^2 around (33.00, 8.00) has no vertex"),
            std::string::npos)
      << bad.text(sanity);
  // With min_part_area above the wing's area the paper graph covers what is asked.
  sanity.min_part_area = 100.0;
  EXPECT_TRUE(checkGraphSanity(grid, buildWings("paper").graph, sanity).rule("covered")->passed);
}

TEST(GraphSanity, ShapeCountsCrossingEdgesDegreeAndCliques) {
  OccupancyGrid grid;
  grid.width = grid.height = 40;
  grid.resolution = 0.1;
  grid.data.assign(1600, kCellFree);
  Graph g;  // a square with both diagonals (a 4-clique, the diagonals cross) and a tail
  g.addVertex(1, 1);
  g.addVertex(3, 1);
  g.addVertex(3, 3);
  g.addVertex(1, 3);
  g.addVertex(3.8, 3.8);
  for (VertexId a = 0; a < 4; ++a)
    for (VertexId b = a + 1; b < 4; ++b) g.addEdge(a, b);
  g.addEdge(2, 4);
  const GraphSanityReport r = checkGraphSanity(grid, g);
  EXPECT_EQ(r.max_degree, 4u);
  EXPECT_EQ(r.max_degree_vertex, 2);
  EXPECT_EQ(r.crossing_edges, 2u);  // the diagonals; sides meet only at their ends
  EXPECT_EQ(r.largest_clique, 4u);
}

TEST(GraphPresets, CrossingEdgesGoWhereADetourIsLeft) {
  Graph g;  // a 2 m square with both diagonals: they cross; around two sides is 1.41 x a diagonal
  g.addVertex(1, 1);
  g.addVertex(3, 1);
  g.addVertex(3, 3);
  g.addVertex(1, 3);
  for (VertexId a = 0; a < 4; ++a)
    for (VertexId b = a + 1; b < 4; ++b) g.addEdge(a, b);
  EXPECT_TRUE(edgesCross(g, 0, 2, 1, 3));
  EXPECT_FALSE(edgesCross(g, 0, 1, 1, 2));  // sharing an end is no crossing
  int removed = -1;
  const Graph kept = removeCrossingEdges(g, 1.3, &removed);
  EXPECT_EQ(removed, 0);
  EXPECT_EQ(kept.numEdges(), 6u);
  const Graph thinned = removeCrossingEdges(g, 1.5, &removed);
  EXPECT_EQ(removed, 1);  // the first diagonal; the other then crosses nothing
  EXPECT_EQ(thinned.numEdges(), 5u);
  EXPECT_FALSE(thinned.hasEdge(0, 2));
  EXPECT_TRUE(thinned.hasEdge(1, 3));
}
