#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "multi_robot_guidance/topology/graph_pipeline.h"

using namespace mrg;

namespace {
// An L-shaped pair of 2 m corridors (0.1 m cells) with one obstacle speck in the free space.
OccupancyGrid lCorridorWithSpeck() {
  OccupancyGrid g;
  g.width = 100;
  g.height = 100;
  g.resolution = 0.1;
  g.data.assign(static_cast<size_t>(g.width * g.height), kCellOccupied);
  for (int y = 5; y < 25; ++y)
    for (int x = 5; x < 95; ++x) g.data[static_cast<size_t>(g.index(x, y))] = kCellFree;
  for (int y = 5; y < 95; ++y)
    for (int x = 75; x < 95; ++x) g.data[static_cast<size_t>(g.index(x, y))] = kCellFree;
  g.data[static_cast<size_t>(g.index(40, 15))] = kCellOccupied;
  return g;
}
}  // namespace

TEST(GraphPipeline, PreprocessesThenBuildsLikeTheStepsAlone) {
  const OccupancyGrid map = lCorridorWithSpeck();
  GraphPipelineParams params;
  params.preprocess.min_obstacle_area = 0.05;
  std::vector<std::string> lines;
  const GraphPipelineResult result =
      buildGraphFromMap(map, params, [&](const std::string& line) { lines.push_back(line); });
  EXPECT_TRUE(result.preprocessed);
  EXPECT_EQ(result.preprocess_report.obstacle_specks_removed, 1);
  EXPECT_EQ(result.grid.at(40, 15), kCellFree);
  EXPECT_EQ(result.loaded.at(40, 15), kCellOccupied);
  const GraphBuildResult direct =
      buildTopologicalGraph(preprocessMap(map, params.preprocess), params.builder);
  EXPECT_EQ(result.build.graph.hash(), direct.graph.hash());
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().rfind("preprocess: ", 0), 0u);

  GraphPipelineParams plain;
  const GraphPipelineResult unprocessed = buildGraphFromMap(map, plain);
  EXPECT_FALSE(unprocessed.preprocessed);
  EXPECT_EQ(unprocessed.grid.data, map.data);
}

TEST(GraphPipeline, PicturesIncludePreprocessingOnlyWhenItRan) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("mrg_pipeline_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const OccupancyGrid map = lCorridorWithSpeck();
  GraphPipelineParams params;
  StageImageOptions options;
  options.scale = 2;
  auto paths = writePipelineImages(buildGraphFromMap(map, params), params, dir.string(), options);
  EXPECT_EQ(paths.size(), 9u);
  EXPECT_FALSE(fs::exists(dir / "00_preprocessing.png"));
  params.preprocess.min_obstacle_area = 0.05;
  paths = writePipelineImages(buildGraphFromMap(map, params), params, dir.string(), options);
  ASSERT_EQ(paths.size(), 10u);
  EXPECT_EQ(fs::path(paths.front()).filename(), "00_preprocessing.png");
  for (const auto& p : paths) EXPECT_TRUE(fs::exists(p)) << p;
  fs::remove_all(dir);
}
