// Stage pictures: files, sizes, the pixel convention and the colours, on a small synthetic map
// and a hand-made build result (no graph builder involved).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "multi_robot_guidance/util/atomic_file.h"
#include "multi_robot_guidance/topology/stage_images.h"

namespace fs = std::filesystem;
using namespace mrg;

namespace {

// 20 x 10 cells at 0.1 m, origin (1, -2): a wall border, one unknown cell at (18, 8).
OccupancyGrid makeGrid() {
  OccupancyGrid g;
  g.width = 20;
  g.height = 10;
  g.resolution = 0.1;
  g.origin_x = 1.0;
  g.origin_y = -2.0;
  g.data.assign(200, kCellFree);
  for (int x = 0; x < g.width; ++x) {
    g.data[g.index(x, 0)] = kCellOccupied;
    g.data[g.index(x, g.height - 1)] = kCellOccupied;
  }
  for (int y = 0; y < g.height; ++y) {
    g.data[g.index(0, y)] = kCellOccupied;
    g.data[g.index(g.width - 1, y)] = kCellOccupied;
  }
  g.data[g.index(18, 8)] = kCellUnknown;
  return g;
}

Point2 centre(const OccupancyGrid& g, int x, int y) { return g.cellToWorld(x, y); }

// Voronoi along row 5, one critical point at (10, 5) with basis cells on the top and bottom
// walls, region 0 left of column 10 and region 1 right of it; G0..G5 and the graph are two or
// three vertices at cell centres.
GraphBuildResult makeResult(const OccupancyGrid& grid) {
  GraphBuildResult r;
  for (int x = 2; x < 18; ++x) {
    VoronoiPoint p;
    p.cell = Cell{x, 5};
    p.clearance = 0.4;
    p.basis = {Cell{x, 0}, Cell{x, 9}};
    r.voronoi.push_back(p);
  }
  CriticalPoint cp;
  cp.cell = Cell{10, 5};
  cp.clearance = 0.4;
  cp.basis = {Cell{10, 0}, Cell{10, 9}};
  r.critical_points.push_back(cp);
  r.region_of_cell.assign(200, -1);
  for (int y = 1; y < 9; ++y) {
    for (int x = 1; x < 19; ++x) {
      if (x == 10) continue;  // the critical line
      r.region_of_cell[grid.index(x, y)] = x < 10 ? 0 : 1;
    }
  }
  r.num_regions = 2;
  Graph g;
  const Point2 a = centre(grid, 5, 5), b = centre(grid, 14, 5), c = centre(grid, 14, 2);
  g.addVertex(a.x, a.y, 1.0);
  g.addVertex(b.x, b.y, 1.0);
  for (auto& stage : r.stages) stage = g;
  r.stages[5].addVertex(c.x, c.y);
  r.stages[5].addEdge(0, 1);
  r.stages[5].addEdge(1, 2);
  r.graph = r.stages[5];
  r.log = {"G0: 2 vertices, 0 edges"};
  return r;
}

std::string tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("mrg_test_stage_images_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir.string();
}

cv::Vec3b pixel(const cv::Mat& image, int col, int row) { return image.at<cv::Vec3b>(row, col); }

}  // namespace

TEST(StageImages, ScaleMakesSmallMapsLargeAndKeepsLargeOnes) {
  OccupancyGrid g = makeGrid();
  EXPECT_EQ(stageImageScale(g), 50);  // ceil(1000 / 20)
  StageImageOptions o;
  o.scale = 3;
  EXPECT_EQ(stageImageScale(g, o), 3);
  g.width = 1200;
  EXPECT_EQ(stageImageScale(g), 1);
  g.width = 2;
  EXPECT_EQ(stageImageScale(g), 64);  // capped
}

TEST(StageImages, RenderMapFollowsTheImageConvention) {
  const OccupancyGrid g = makeGrid();
  const MapCanvas c = renderMap(g, 3);
  ASSERT_EQ(c.image.cols, 60);
  ASSERT_EQ(c.image.rows, 30);
  // Cell (18, 8) is near the top right: rows (10-1-8)*3 .. +2, columns 54 .. 56.
  for (int row = 3; row < 6; ++row) {
    for (int col = 54; col < 57; ++col) EXPECT_EQ(pixel(c.image, col, row), kColourUnknown);
  }
  EXPECT_EQ(pixel(c.image, 55, 7), kColourFree);       // cell (18, 7)
  EXPECT_EQ(pixel(c.image, 0, 0), kColourOccupied);    // cell (0, 9)
  EXPECT_EQ(pixel(c.image, 30, 29), kColourOccupied);  // cell (10, 0), the bottom wall
  // The centre of cell (5, 5) is column 5*3+1, row (10-1-5)*3+1.
  EXPECT_EQ(c.pixelOf(centre(g, 5, 5)), cv::Point(16, 13));
  EXPECT_EQ(c.pixelOf(Cell{5, 5}), cv::Point(16, 13));
}

TEST(StageImages, WritesEveryStageWithTheMapSizeAndColours) {
  const OccupancyGrid grid = makeGrid();
  const GraphBuildResult result = makeResult(grid);
  const std::string dir = tempDir("all");
  StageImageOptions options;
  options.scale = 4;
  options.captions = false;  // a caption box would cover most of this tiny image
  const std::vector<std::string> paths = writeStageImages(grid, result, dir, options);
  ASSERT_EQ(paths.size(), 9u);
  const std::vector<std::string> names = stageImageNames();
  std::vector<cv::Mat> images;
  for (size_t i = 0; i < paths.size(); ++i) {
    EXPECT_EQ(fs::path(paths[i]).filename().string(), names[i]);
    ASSERT_TRUE(fs::exists(paths[i])) << paths[i];
    cv::Mat image = cv::imread(paths[i], cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << paths[i] << " does not decode";
    EXPECT_EQ(image.cols, 80) << paths[i];
    EXPECT_EQ(image.rows, 40) << paths[i];
    images.push_back(image);
  }
  EXPECT_EQ(names.front(), "01_voronoi.png");
  EXPECT_EQ(names[2], "03_g0.png");
  EXPECT_EQ(names[7], "08_g5.png");
  EXPECT_EQ(names.back(), "09_graph.png");

  // 01: Voronoi cell (3, 5) is blue: columns 12..15, rows (10-1-5)*4 = 16..19. Free cell
  // (3, 7) stays white, the wall black.
  EXPECT_EQ(pixel(images[0], 13, 17), kColourVoronoi);
  EXPECT_EQ(pixel(images[0], 13, 9), kColourFree);
  EXPECT_EQ(pixel(images[0], 40, 38), kColourOccupied);

  // 02: region 0 at cell (3, 7), region 1 at cell (16, 7), in their own, different colours; the
  // critical point at (10, 5) in its colour.
  EXPECT_EQ(pixel(images[1], 13, 9), regionColour(0));
  EXPECT_EQ(pixel(images[1], 65, 9), regionColour(1));
  EXPECT_NE(regionColour(0), regionColour(1));
  EXPECT_EQ(pixel(images[1], 42, 18), kColourCriticalPoint);
  // The critical line runs from (10, 0) to (10, 9) through the point; cell (10, 2) is on it.
  EXPECT_EQ(pixel(images[1], 42, 30), kColourCriticalLine);

  // 09: vertex 0 at the centre of cell (5, 5) -> pixel (5*4+2, 4*4+2); vertex 2 at cell (14, 2)
  // -> (58, 30). The edge 0-1 runs along row 18: its midpoint (cell 9/10) is edge-coloured.
  EXPECT_EQ(pixel(images[8], 22, 18), kColourVertex);
  EXPECT_EQ(pixel(images[8], 58, 30), kColourVertex);
  EXPECT_EQ(pixel(images[8], 40, 18), kColourEdge);
  // G0 (03) has no edge there, and no vertex 2.
  EXPECT_NE(pixel(images[2], 40, 18), kColourEdge);
  EXPECT_NE(pixel(images[2], 58, 30), kColourVertex);
  EXPECT_EQ(pixel(images[2], 22, 18), kColourVertex);
  fs::remove_all(dir);
}

TEST(StageImages, AutomaticScaleEnlargesSmallMaps) {
  const OccupancyGrid grid = makeGrid();
  const GraphBuildResult result = makeResult(grid);
  const std::string dir = tempDir("auto");
  const std::vector<std::string> paths = writeStageImages(grid, result, dir);
  ASSERT_EQ(paths.size(), 9u);
  const cv::Mat image = cv::imread(paths.back(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 20 * 50);
  EXPECT_EQ(image.rows, 10 * 50);
  // Vertex 1 at cell (14, 5): pixel (14*50+25, 4*50+25).
  EXPECT_EQ(pixel(image, 725, 225), kColourVertex);
  // The caption box sits in the top-left corner (no drawing there): white with dark text.
  EXPECT_EQ(pixel(image, 2, 2), kColourFree);
  fs::remove_all(dir);
}

TEST(StageImages, LabelsDrawDarkPixelsNearVertices) {
  const OccupancyGrid grid = makeGrid();
  Graph g;
  const Point2 a = centre(grid, 5, 5);
  g.addVertex(a.x, a.y);
  StageImageOptions options;
  options.scale = 20;
  options.captions = false;
  auto darkPixelsRightOfVertex = [&](const cv::Mat& image) {
    // The label sits to the upper right of the vertex at pixel (110, 90).
    int dark = 0;
    for (int row = 60; row < 90; ++row) {
      for (int col = 116; col < 160; ++col) {
        const cv::Vec3b p = image.at<cv::Vec3b>(row, col);
        if (p[0] < 80 && p[1] < 80 && p[2] < 80) ++dark;
      }
    }
    return dark;
  };
  EXPECT_GT(darkPixelsRightOfVertex(renderGraph(grid, g, options)), 10);
  options.labels = false;
  EXPECT_EQ(darkPixelsRightOfVertex(renderGraph(grid, g, options)), 0);
}

TEST(StageImages, CaptionGoesToTheCornerHidingTheLeastDrawing) {
  const OccupancyGrid grid = makeGrid();
  // A vertex at pixel (75, 10), inside the top-left caption box: the caption moves to the top right.
  Graph g;
  g.addVertex(grid.origin_x + 1.5 * grid.resolution, grid.origin_y + (10.0 - 0.2 - 0.01) * grid.resolution);
  StageImageOptions options;
  options.scale = 50;
  const cv::Mat image = renderGraph(grid, g, options, "caption");
  EXPECT_EQ(pixel(image, 75, 10), kColourVertex);   // vertex 0 is not covered
  EXPECT_EQ(pixel(image, 997, 3), kColourFree);   // the white box on the top-right wall
  EXPECT_EQ(pixel(image, 2, 2), kColourOccupied);   // the top-left wall is left alone
}

TEST(StageImages, RegionColoursAreDeterministicAndNeighboursDiffer) {
  std::set<std::tuple<int, int, int>> seen;
  for (int id = 0; id < 40; ++id) {
    const cv::Vec3b c = regionColour(id);
    EXPECT_EQ(c, regionColour(id));
    EXPECT_NE(c, kColourFree);
    seen.insert({c[0], c[1], c[2]});
    const cv::Vec3b next = regionColour(id + 1);
    const int diff = std::abs(c[0] - next[0]) + std::abs(c[1] - next[1]) + std::abs(c[2] - next[2]);
    EXPECT_GT(diff, 40) << "regions " << id << " and " << id + 1 << " look alike";
  }
  EXPECT_EQ(seen.size(), 40u);
}

TEST(StageImages, UnwritableDirectoryGivesAClearError) {
  const OccupancyGrid grid = makeGrid();
  const GraphBuildResult result = makeResult(grid);
  // A directory below a regular file cannot be created, even as root.
  const std::string blocker = tempDir("blocker");
  { std::ofstream(blocker) << "not a directory\n"; }
  const std::string dir = blocker + "/stages";
  try {
    writeStageImages(grid, result, dir);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
  EXPECT_THROW(writePng(blocker + "/x.png", cv::Mat(4, 4, CV_8UC3, cv::Scalar(0, 0, 0))), FileError);
  fs::remove(blocker);
}

TEST(StageImages, RejectsAnEmptyGrid) {
  OccupancyGrid g;
  EXPECT_THROW(renderMap(g, 1), std::invalid_argument);
}

TEST(StageImages, PreprocessingPictureColoursWhatEachStepChanged) {
  // A 30 x 12 room at 0.1 m: walls around, a one-cell obstacle speck at (10, 6), a 2-cell gap in
  // an inner wall at x = 20 (rows 1..10 wall but rows 5 and 6 free), and a free 3 x 3 island
  // inside the thick right wall around (27, 6) (0.3 m wide: gap closing may trim its corners but
  // leaves its centre, which the island step then fills).
  OccupancyGrid g;
  g.width = 30;
  g.height = 12;
  g.resolution = 0.1;
  g.data.assign(static_cast<size_t>(g.width * g.height), kCellFree);
  auto set = [&](int x, int y, int8_t v) { g.data[static_cast<size_t>(g.index(x, y))] = v; };
  for (int x = 0; x < g.width; ++x) { set(x, 0, kCellOccupied); set(x, g.height - 1, kCellOccupied); }
  for (int y = 0; y < g.height; ++y) {
    set(0, y, kCellOccupied);
    for (int x = 25; x < 30; ++x) set(x, y, kCellOccupied);
    if (y != 5 && y != 6) set(20, y, kCellOccupied);
  }
  set(10, 6, kCellOccupied);
  for (int x = 26; x <= 28; ++x) for (int y = 5; y <= 7; ++y) set(x, y, kCellFree);
  PreprocessParams params;
  params.min_obstacle_area = 0.015;  // m^2: the 0.01 m^2 speck goes, walls stay
  params.min_free_area = 0.1;        // the 0.09 m^2 island is filled, the room stays
  params.close_gap_width = 0.25;     // the 0.2 m gap closes
  StageImageOptions options;
  options.scale = 10;
  options.captions = false;
  const cv::Mat image = renderPreprocessing(g, params, options);
  auto at = [&](int x, int y) { return pixel(image, x * 10 + 5, (g.height - 1 - y) * 10 + 5); };
  EXPECT_EQ(at(10, 6), kColourSpeckRemoved);
  EXPECT_EQ(at(20, 5), kColourGapClosed);
  EXPECT_EQ(at(20, 6), kColourGapClosed);
  EXPECT_EQ(at(27, 6), kColourIslandFilled);
  EXPECT_EQ(at(5, 5), kColourFree);       // untouched free space keeps the map's colour
  EXPECT_EQ(at(20, 2), kColourOccupied);  // the wall itself is unchanged
  // With nothing enabled the picture is the plain map.
  const cv::Mat plain = renderPreprocessing(g, PreprocessParams{}, options);
  EXPECT_EQ(pixel(plain, 10 * 10 + 5, (g.height - 1 - 6) * 10 + 5), kColourOccupied);
}
