#include "multi_robot_guidance/topology/stage_images.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "multi_robot_guidance/util/atomic_file.h"

namespace mrg {

namespace {

constexpr int kMaxAutoScale = 64;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar scalar(const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); }

// Pixel centres are integers in OpenCV's drawing coordinates; 4 fractional bits keep lines
// between cell centres exact at any scale.
constexpr int kShift = 4;
cv::Point shifted(const cv::Point& pixel) {
  return cv::Point(pixel.x * (1 << kShift), pixel.y * (1 << kShift));
}

void drawOutlinedText(cv::Mat& image, const std::string& text, cv::Point origin, double font_scale,
                      const cv::Vec3b& colour) {
  const int thin = std::max(1, static_cast<int>(std::lround(font_scale * 2)));
  cv::putText(image, text, origin, kFont, font_scale, cv::Scalar(255, 255, 255), thin + 2,
              cv::LINE_AA);
  cv::putText(image, text, origin, kFont, font_scale, scalar(colour), thin, cv::LINE_AA);
}

std::string countsCaption(const std::string& name, const Graph& g) {
  return name + ": " + std::to_string(g.numVertices()) + " vertices, " +
         std::to_string(g.numEdges()) + " edges";
}

}  // namespace

int stageImageScale(const OccupancyGrid& grid, const StageImageOptions& options) {
  if (options.scale > 0) return options.scale;
  const int long_side = std::max(grid.width, grid.height);
  if (long_side <= 0) return 1;
  const int wanted = (options.min_long_side + long_side - 1) / long_side;
  return std::clamp(wanted, 1, kMaxAutoScale);
}

cv::Point MapCanvas::pixelOf(const Point2& p) const {
  const double cx = (p.x - origin_x) / resolution;  // continuous cell coordinates
  const double cy = (p.y - origin_y) / resolution;
  return cv::Point(static_cast<int>(std::floor(cx * scale)),
                   static_cast<int>(std::floor((grid_height - cy) * scale)));
}

cv::Point MapCanvas::pixelOf(const Cell& c) const {
  return cv::Point(c.x * scale + scale / 2, (grid_height - 1 - c.y) * scale + scale / 2);
}

void MapCanvas::fillCell(const Cell& c, const cv::Vec3b& colour) {
  if (c.x < 0 || c.y < 0 || c.x >= grid_width || c.y >= grid_height) return;
  const int row0 = (grid_height - 1 - c.y) * scale;
  const int col0 = c.x * scale;
  image(cv::Rect(col0, row0, scale, scale)).setTo(scalar(colour));
}

MapCanvas renderMap(const OccupancyGrid& grid, int scale) {
  if (grid.width <= 0 || grid.height <= 0 || grid.resolution <= 0 ||
      grid.data.size() != static_cast<size_t>(grid.width) * static_cast<size_t>(grid.height)) {
    throw std::invalid_argument("renderMap: the grid is empty or its data does not match " +
                                std::to_string(grid.width) + " x " + std::to_string(grid.height));
  }
  if (scale < 1) throw std::invalid_argument("renderMap: scale must be at least 1");
  MapCanvas canvas;
  canvas.scale = scale;
  canvas.grid_width = grid.width;
  canvas.grid_height = grid.height;
  canvas.resolution = grid.resolution;
  canvas.origin_x = grid.origin_x;
  canvas.origin_y = grid.origin_y;
  cv::Mat cells(grid.height, grid.width, CV_8UC3);
  for (int y = 0; y < grid.height; ++y) {
    cv::Vec3b* row = cells.ptr<cv::Vec3b>(grid.height - 1 - y);
    for (int x = 0; x < grid.width; ++x) {
      const int v = grid.at(x, y);
      if (v == kCellFree) {
        row[x] = kColourFree;
      } else if (v == kCellUnknown || v < 0 || v > 100) {
        row[x] = kColourUnknown;
      } else if (v >= kCellOccupied) {
        row[x] = kColourOccupied;
      } else {
        const auto shade = static_cast<uchar>(255 - (255 * v) / 100);
        row[x] = cv::Vec3b(shade, shade, shade);
      }
    }
  }
  cv::resize(cells, canvas.image, cv::Size(grid.width * scale, grid.height * scale), 0, 0,
             cv::INTER_NEAREST);
  return canvas;
}

cv::Vec3b regionColour(int region_id) {
  // Golden-ratio hue steps; saturation and value alternate a little so that ids far apart
  // with nearly the same hue still differ. Pastel enough for black ids and red vertices on top.
  const double golden = 0.6180339887498949;
  const double hue = std::fmod(0.11 + region_id * golden, 1.0);
  cv::Mat hsv(1, 1, CV_8UC3,
              cv::Scalar(hue * 180.0, region_id % 2 == 0 ? 110 : 80, region_id % 3 == 0 ? 235 : 250));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

void drawRegions(MapCanvas& canvas, const std::vector<int>& region_of_cell, double alpha) {
  const size_t n = static_cast<size_t>(canvas.grid_width) * static_cast<size_t>(canvas.grid_height);
  if (region_of_cell.size() != n) return;  // no region data (e.g. a hand-made result)
  alpha = std::clamp(alpha, 0.0, 1.0);
  const int max_region = region_of_cell.empty()
                             ? -1
                             : *std::max_element(region_of_cell.begin(), region_of_cell.end());
  std::vector<cv::Vec3b> colours;  // regionColour is a colour-space conversion: once per region
  for (int id = 0; id <= max_region; ++id) colours.push_back(regionColour(id));
  // Mix at cell resolution, then enlarge once: far faster than filling blocks cell by cell.
  cv::Mat cells(canvas.grid_height, canvas.grid_width, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat mask(canvas.grid_height, canvas.grid_width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < canvas.grid_height; ++y) {
    const int row = canvas.grid_height - 1 - y;
    for (int x = 0; x < canvas.grid_width; ++x) {
      const int region = region_of_cell[static_cast<size_t>(y) * canvas.grid_width + x];
      if (region < 0) continue;
      const cv::Vec3b colour = colours[static_cast<size_t>(region)];
      const cv::Point p = canvas.pixelOf(Cell{x, y});
      const cv::Vec3b under = canvas.image.at<cv::Vec3b>(p.y, p.x);
      cv::Vec3b& mixed = cells.at<cv::Vec3b>(row, x);
      for (int k = 0; k < 3; ++k) {
        mixed[k] = cv::saturate_cast<uchar>(alpha * colour[k] + (1.0 - alpha) * under[k]);
      }
      mask.at<uchar>(row, x) = 255;
    }
  }
  const cv::Size size(canvas.image.cols, canvas.image.rows);
  cv::Mat big_cells, big_mask;
  cv::resize(cells, big_cells, size, 0, 0, cv::INTER_NEAREST);
  cv::resize(mask, big_mask, size, 0, 0, cv::INTER_NEAREST);
  big_cells.copyTo(canvas.image, big_mask);
}

void drawGraph(MapCanvas& canvas, const Graph& g, const StageImageOptions& options) {
  for (VertexId u = 0; u < static_cast<VertexId>(g.numVertices()); ++u) {
    for (VertexId v : g.adjacentNodes(u)) {
      if (v <= u) continue;
      cv::line(canvas.image, shifted(canvas.pixelOf(g.position(u))),
               shifted(canvas.pixelOf(g.position(v))), scalar(kColourEdge), options.edge_thickness,
               cv::LINE_AA, kShift);
    }
  }
  const int r = std::max(1, options.vertex_radius);
  for (VertexId v = 0; v < static_cast<VertexId>(g.numVertices()); ++v) {
    const cv::Point p = canvas.pixelOf(g.position(v));
    cv::circle(canvas.image, p, r + 1, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
    cv::circle(canvas.image, p, r, scalar(kColourVertex), cv::FILLED, cv::LINE_AA);
  }
  if (!options.labels) return;
  for (VertexId v = 0; v < static_cast<VertexId>(g.numVertices()); ++v) {
    const cv::Point p = canvas.pixelOf(g.position(v));
    // Upper right of the vertex, clear of its disc.
    const cv::Point origin(p.x + r + 2, p.y - r - 1);
    drawOutlinedText(canvas.image, std::to_string(v), origin, options.label_font_scale,
                     kColourLabel);
  }
}

void drawCaption(MapCanvas& canvas, const std::string& text) {
  if (text.empty()) return;
  const double font_scale = 0.6;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, font_scale, 1, &baseline);
  const int w = std::min(canvas.image.cols, size.width + 12);
  const int h = std::min(canvas.image.rows, size.height + baseline + 10);
  // The corner hiding the least drawing: fewest pixels that are not plain map.
  const std::vector<cv::Point> corners = {{0, 0},
                                          {canvas.image.cols - w, 0},
                                          {0, canvas.image.rows - h},
                                          {canvas.image.cols - w, canvas.image.rows - h}};
  cv::Rect box(corners[0], cv::Size(w, h));
  long best = -1;
  for (const cv::Point& corner : corners) {
    const cv::Rect r(corner, cv::Size(w, h));
    long drawn = 0;
    for (int row = r.y; row < r.y + r.height; ++row) {
      const cv::Vec3b* px = canvas.image.ptr<cv::Vec3b>(row);
      for (int col = r.x; col < r.x + r.width; ++col) {
        if (px[col] != kColourFree && px[col] != kColourOccupied && px[col] != kColourUnknown) ++drawn;
      }
    }
    if (best < 0 || drawn < best) {
      best = drawn;
      box = r;
    }
  }
  canvas.image(box).setTo(cv::Scalar(255, 255, 255));
  cv::rectangle(canvas.image, box, cv::Scalar(90, 90, 90), 1);
  cv::putText(canvas.image, text, cv::Point(box.x + 6, box.y + 5 + size.height), kFont, font_scale,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

cv::Mat renderGraph(const OccupancyGrid& grid, const Graph& g, const StageImageOptions& options,
                    const std::string& caption) {
  MapCanvas canvas = renderMap(grid, stageImageScale(grid, options));
  drawGraph(canvas, g, options);
  if (options.captions) drawCaption(canvas, caption);
  return canvas.image;
}

void writePng(const std::string& path, const cv::Mat& image) {
  writeFileAtomically(path, encodePng(path, image), true);
}

std::string encodePng(const std::string& path, const cv::Mat& image) {
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    // Level 6: within 2% of level 9's size on these flat pictures, at half the time or less.
    ok = cv::imencode(".png", image, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6});
  } catch (const cv::Exception& e) {
    throw FileError(path + ": cannot encode the image as PNG: " + e.what());
  }
  if (!ok) throw FileError(path + ": cannot encode the image as PNG");
  return std::string(bytes.begin(), bytes.end());
}

std::vector<std::string> stageImageNames() {
  return {"01_voronoi.png", "02_critical.png", "03_g0.png", "04_g1.png", "05_g2.png",
          "06_g3.png",      "07_g4.png",       "08_g5.png", "09_graph.png"};
}

std::vector<std::string> writeStageImages(const OccupancyGrid& grid, const GraphBuildResult& result,
                                          const std::string& dir,
                                          const StageImageOptions& options) {
  checkStageImageSize(grid, options, dir);
  makeDirectories(dir);
  const std::vector<cv::Mat> images = renderStageImages(grid, result, options);
  const std::vector<std::string> names = stageImageNames();
  std::vector<std::string> paths;
  for (size_t i = 0; i < images.size(); ++i) {
    const std::string path = (std::filesystem::path(dir) / names[i]).string();
    writePng(path, images[i]);
    paths.push_back(path);
  }
  return paths;
}

uint64_t stageImagePixels(const OccupancyGrid& grid, const StageImageOptions& options) {
  const uint64_t scale = static_cast<uint64_t>(std::max(stageImageScale(grid, options), 1));
  return static_cast<uint64_t>(std::max(grid.width, 0)) * scale *
         (static_cast<uint64_t>(std::max(grid.height, 0)) * scale);
}

void checkStageImageSize(const OccupancyGrid& grid, const StageImageOptions& options,
                         const std::string& dir) {
  const uint64_t pixels = stageImagePixels(grid, options);
  if (pixels <= kMaxStageImagePixels) return;
  const uint64_t scale = static_cast<uint64_t>(stageImageScale(grid, options));
  throw FileError(dir + ": the stage pictures would be " + std::to_string(grid.width * scale) +
                  " x " + std::to_string(grid.height * scale) + " = " + std::to_string(pixels) +
                  " pixels (" + std::to_string(scale) + " px per cell), above the limit of " +
                  std::to_string(kMaxStageImagePixels) + " pixels");
}

std::vector<cv::Mat> renderStageImages(const OccupancyGrid& grid, const GraphBuildResult& result,
                                       const StageImageOptions& options) {
  const int scale = stageImageScale(grid, options);
  const MapCanvas base = renderMap(grid, scale);
  auto fresh = [&]() {
    MapCanvas c = base;
    c.image = base.image.clone();
    return c;
  };
  std::vector<cv::Mat> images;

  // 1: the Voronoi points in blue (Fig. 1a).
  {
    MapCanvas c = fresh();
    for (const VoronoiPoint& p : result.voronoi) c.fillCell(p.cell, kColourVoronoi);
    if (options.captions) drawCaption(c, "Voronoi: " + std::to_string(result.voronoi.size()) + " points");
    images.push_back(c.image);
  }
  // 2: the regions, the critical lines (each basis cell through its critical point) and the
  // critical points (Fig. 1b).
  {
    MapCanvas c = fresh();
    drawRegions(c, result.region_of_cell, 1.0);
    const int line_thickness = std::clamp(scale / 2, 1, 3);
    for (const CriticalPoint& p : result.critical_points) {
      for (const Cell& b : p.basis) {
        cv::line(c.image, shifted(c.pixelOf(b)), shifted(c.pixelOf(p.cell)),
                 scalar(kColourCriticalLine), line_thickness, cv::LINE_AA, kShift);
      }
    }
    const int r = std::max(2, options.vertex_radius - 2);
    for (const CriticalPoint& p : result.critical_points) {
      cv::circle(c.image, c.pixelOf(p.cell), r, scalar(kColourCriticalPoint), cv::FILLED, cv::LINE_AA);
    }
    if (options.captions) {
      drawCaption(c, std::to_string(result.critical_points.size()) + " critical points, " +
                         std::to_string(result.num_regions) + " regions");
    }
    images.push_back(c.image);
  }
  // 3 .. 8: G0 .. G5 (Fig. 1c-1h); G0 over its regions, faded, since its vertices are their centroids.
  for (size_t k = 0; k < result.stages.size(); ++k) {
    MapCanvas c = fresh();
    if (k == 0) drawRegions(c, result.region_of_cell, 0.6);
    drawGraph(c, result.stages[k], options);
    if (options.captions) drawCaption(c, countsCaption("G" + std::to_string(k), result.stages[k]));
    images.push_back(c.image);
  }
  // 9: the final graph (the largest connected component of G5).
  {
    MapCanvas c = fresh();
    drawGraph(c, result.graph, options);
    if (options.captions) drawCaption(c, countsCaption("graph", result.graph));
    images.push_back(c.image);
  }
  return images;
}

cv::Mat renderPreprocessing(const OccupancyGrid& original, const PreprocessParams& params,
                            const StageImageOptions& options) {
  // The steps in preprocessMap's order; step k runs with the parameters of steps 1..k only.
  struct Step {
    const char* what;
    cv::Vec3b colour;
    std::function<void(PreprocessParams&)> enable;
  };
  const std::vector<Step> steps = {
      {"unknown made free", kColourUnknownMadeFree,
       [&](PreprocessParams& p) { p.unknown_is_free = params.unknown_is_free; }},
      {"gap cells closed", kColourGapClosed,
       [&](PreprocessParams& p) { p.close_gap_width = params.close_gap_width; }},
      {"speck cells removed", kColourSpeckRemoved,
       [&](PreprocessParams& p) { p.min_obstacle_area = params.min_obstacle_area; }},
      {"island cells filled", kColourIslandFilled,
       [&](PreprocessParams& p) { p.min_free_area = params.min_free_area; }},
  };
  MapCanvas canvas = renderMap(original, stageImageScale(original, options));
  PreprocessParams cumulative;
  OccupancyGrid before = original;
  std::string caption = "preprocessing:";
  for (const Step& step : steps) {
    step.enable(cumulative);
    const OccupancyGrid after = preprocessMap(original, cumulative);
    size_t changed = 0;
    for (int y = 0; y < original.height; ++y) {
      for (int x = 0; x < original.width; ++x) {
        if (before.at(x, y) != after.at(x, y)) {
          canvas.fillCell(Cell{x, y}, step.colour);
          ++changed;
        }
      }
    }
    caption += " " + std::to_string(changed) + " " + step.what + (&step == &steps.back() ? "" : ",");
    before = after;
  }
  if (options.captions) drawCaption(canvas, caption);
  return canvas.image;
}

}  // namespace mrg
