#pragma once
// Pictures of the graph-building stages over the map, as the paper's Fig. 1a-1h: the Voronoi
// points, the critical points and lines with the regions they make, G0 .. G5 and the final
// graph. Also the pieces they are made of (map rendering, drawing any Graph), for docs and
// other tools. Images are BGR cv::Mat; PNGs are written atomically.
//
// Pixel convention: the map is drawn as map_server images are, row 0 at the top (largest y),
// each cell a `scale` x `scale` block; cell (x, y) covers columns x*scale .. x*scale+scale-1 and
// rows (height-1-y)*scale .. (height-y)*scale-1. A world point is drawn at the pixel holding it.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace mrg {

// Colours (BGR). Public so that tests and other drawings can look for them.
const cv::Vec3b kColourFree(255, 255, 255);
const cv::Vec3b kColourOccupied(0, 0, 0);
const cv::Vec3b kColourUnknown(170, 170, 170);
const cv::Vec3b kColourVoronoi(255, 0, 0);          // blue, as in Fig. 1a
const cv::Vec3b kColourCriticalPoint(255, 0, 255);  // magenta
const cv::Vec3b kColourCriticalLine(0, 0, 160);     // dark red
const cv::Vec3b kColourVertex(0, 0, 230);           // red
const cv::Vec3b kColourEdge(0, 120, 0);             // dark green
const cv::Vec3b kColourLabel(0, 0, 0);              // black with a white outline
// What each preprocessing step changed (00_preprocessing.png).
const cv::Vec3b kColourUnknownMadeFree(230, 170, 60);  // light blue
const cv::Vec3b kColourGapClosed(0, 140, 255);         // orange
const cv::Vec3b kColourSpeckRemoved(60, 200, 60);      // green
const cv::Vec3b kColourIslandFilled(200, 60, 200);     // purple

struct StageImageOptions {
  // Pixels per cell; 0 picks the smallest scale that makes the longer side at least
  // `min_long_side` pixels (so vertex labels stay legible on small maps), at most 64.
  int scale = 0;
  int min_long_side = 1000;
  int vertex_radius = 5;      // pixels
  int edge_thickness = 2;     // pixels
  double label_font_scale = 0.5;  // cv::FONT_HERSHEY_SIMPLEX; about 10 px tall digits at 0.5
  bool labels = true;         // vertex ids beside the vertices
  bool captions = true;       // "G3: 14 vertices, 25 edges" in a corner (see drawCaption)
};

// The scale writeStageImages uses for this grid (options.scale when it is positive).
int stageImageScale(const OccupancyGrid& grid, const StageImageOptions& options = {});

// A bound on the pixels of one stage picture (100 M: a 10000 x 10000 cell map at 1 px per cell),
// checked before any is drawn: a scale of 100000 would otherwise ask for terabytes.
constexpr uint64_t kMaxStageImagePixels = 100000000;
// The pixels of one picture of this grid at stageImageScale(grid, options).
uint64_t stageImagePixels(const OccupancyGrid& grid, const StageImageOptions& options = {});
// Throws FileError "DIR: the stage pictures would be W x H = P pixels (S px per cell), above the
// limit of kMaxStageImagePixels pixels" when they are.
void checkStageImageSize(const OccupancyGrid& grid, const StageImageOptions& options,
                         const std::string& dir);

// A rendered map and the geometry to draw world points on it.
struct MapCanvas {
  cv::Mat image;  // CV_8UC3, (height*scale) rows x (width*scale) columns
  int scale = 1;
  int grid_width = 0, grid_height = 0;
  double resolution = 1.0, origin_x = 0.0, origin_y = 0.0;

  // The pixel (column, row) holding the world point; may lie outside the image.
  cv::Point pixelOf(const Point2& p) const;
  // The pixel at the centre of the cell's block.
  cv::Point pixelOf(const Cell& c) const;
  // Fills the cell's block (ignored when out of the map).
  void fillCell(const Cell& c, const cv::Vec3b& colour);
};

// Free white, occupied black, unknown grey, 1..99 shades between white and black.
MapCanvas renderMap(const OccupancyGrid& grid, int scale);
// Blends each region's cells with its colour (alpha 0..1); cells of region -1 are left as they are.
void drawRegions(MapCanvas& canvas, const std::vector<int>& region_of_cell, double alpha = 1.0);
// A deterministic colour per region id: golden-ratio hue steps, so neighbouring ids differ.
cv::Vec3b regionColour(int region_id);

// Edges, then vertices, then (when options.labels) the vertex ids.
void drawGraph(MapCanvas& canvas, const Graph& g, const StageImageOptions& options = {});
// A caption on a white box in the corner that hides the least drawing (fewest pixels that are
// not plain free / occupied / unknown map; the top-left one on ties).
void drawCaption(MapCanvas& canvas, const std::string& text);
// The map with the graph on it, at stageImageScale(grid, options).
cv::Mat renderGraph(const OccupancyGrid& grid, const Graph& g, const StageImageOptions& options = {},
                    const std::string& caption = "");

// Encodes as PNG and writes it atomically; throws FileError naming the path on failure.
void writePng(const std::string& path, const cv::Mat& image);
// The PNG bytes of `image`; throws FileError naming `path` when it cannot be encoded.
std::string encodePng(const std::string& path, const cv::Mat& image);

// The stage file names, in order: 01_voronoi.png, 02_critical.png, 03_g0.png .. 08_g5.png,
// 09_graph.png.
std::vector<std::string> stageImageNames();

// The nine stage pictures, in stageImageNames() order (no size check: see checkStageImageSize).
std::vector<cv::Mat> renderStageImages(const OccupancyGrid& grid, const GraphBuildResult& result,
                                       const StageImageOptions& options = {});

// Writes the nine stage pictures into `dir` (created when missing) and returns their paths.
// Throws FileError naming the directory or file when it cannot be written.
std::vector<std::string> writeStageImages(const OccupancyGrid& grid, const GraphBuildResult& result,
                                          const std::string& dir,
                                          const StageImageOptions& options = {});

// The preprocessing picture (00_preprocessing.png): the map as loaded, with the cells each step
// of preprocessMap changed in that step's colour: unknown made free, wall gaps closed, obstacle
// specks removed, free islands filled. The steps run cumulatively in preprocessMap's order, so
// each colour shows exactly what its step did to the map the previous steps left.
cv::Mat renderPreprocessing(const OccupancyGrid& original, const PreprocessParams& params,
                            const StageImageOptions& options = {});

}  // namespace mrg
