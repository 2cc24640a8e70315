#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/util/numbers.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace mrg {

namespace {

// Orientations of the lines along which gap closing measures free runs (every 180/16 degrees):
// a wall at any angle is within 5.6 degrees of one of them.
constexpr int kGapOrientations = 16;

// Cell classes the steps work on. Negative values other than -1 (raw mode) count as unknown,
// 1..100 as occupied.
inline bool isFreeValue(int8_t v) { return v == kCellFree; }
inline bool isOccupiedValue(int8_t v) { return v > 0; }

std::string areaText(size_t cells, double resolution) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%zu cells = %.2f m^2", cells,
                static_cast<double>(cells) * resolution * resolution);
  return buf;
}

// 8-connected components of the cells for which `member(index)` holds. Calls
// `visit(cells, touches_other)` once per component, where touches_other is true when a cell
// next to the component (8-neighbourhood, or the map's edge) is not `neighbour_ok`.
template <class Member, class NeighbourOk, class Visit>
void forEachComponent(const OccupancyGrid& g, Member member, NeighbourOk neighbour_ok, Visit visit) {
  const int w = g.width, h = g.height;
  std::vector<char> seen(g.data.size(), 0);
  std::vector<int> stack, cells;
  for (int start = 0; start < w * h; ++start) {
    if (seen[start] || !member(start)) continue;
    cells.clear();
    stack.assign(1, start);
    seen[start] = 1;
    bool touches_other = false;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      cells.push_back(c);
      const int cx = c % w, cy = c / w;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0) continue;
          const int nx = cx + dx, ny = cy + dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) {
            touches_other = true;
            continue;
          }
          const int n = ny * w + nx;
          if (member(n)) {
            if (!seen[n]) {
              seen[n] = 1;
              stack.push_back(n);
            }
          } else if (!neighbour_ok(n)) {
            touches_other = true;
          }
        }
      }
    }
    visit(cells, touches_other);
  }
}

// Distance (in cells) from the centre of (x, y) along the unit direction (ux, uy) to the
// boundary of the first occupied cell, or `limit` if there is none within `limit` (leaving the
// map counts as none). Amanatides-Woo grid traversal, so no cell the ray crosses is skipped.
double distanceToBlocked(const OccupancyGrid& g, int x, int y, double ux, double uy, double limit) {
  const double ox = x + 0.5, oy = y + 0.5;
  int cx = x, cy = y;
  const int step_x = ux > 0 ? 1 : -1, step_y = uy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double delta_x = std::abs(ux) > 1e-12 ? 1.0 / std::abs(ux) : inf;
  const double delta_y = std::abs(uy) > 1e-12 ? 1.0 / std::abs(uy) : inf;
  double next_x = std::abs(ux) > 1e-12 ? ((ux > 0 ? (cx + 1) - ox : ox - cx) * delta_x) : inf;
  double next_y = std::abs(uy) > 1e-12 ? ((uy > 0 ? (cy + 1) - oy : oy - cy) * delta_y) : inf;
  while (true) {
    double t;
    if (next_x < next_y) {
      t = next_x;
      next_x += delta_x;
      cx += step_x;
    } else {
      t = next_y;
      next_y += delta_y;
      cy += step_y;
    }
    if (t >= limit || !g.inBounds(cx, cy)) return limit;
    if (isOccupiedValue(g.at(cx, cy))) return t;
  }
}

}  // namespace

std::vector<ParamField> PreprocessParams::fields() {
  return {
      ParamField::realField("min_obstacle_area", "m^2",
                            "occupied specks smaller than this with only free cells around become "
                            "free (0: off)",
                            &min_obstacle_area, 0.0, 1e6),
      ParamField::realField("min_free_area", "m^2",
                            "free components smaller than this become occupied (0: off)",
                            &min_free_area, 0.0, 1e9),
      ParamField::realField("close_gap_width", "m",
                            "free passages narrower than this between occupied cells are closed "
                            "(wall gaps; keep it below door widths; 0: off)",
                            &close_gap_width, 0.0, 100.0),
      ParamField::flagField("unknown_is_free", "treat unknown cells as free space before the other steps",
                            &unknown_is_free),
  };
}

bool PreprocessParams::enabled() const {
  return min_obstacle_area > 0.0 || min_free_area > 0.0 || close_gap_width > 0.0 || unknown_is_free;
}

namespace {

// Step 1, unknown as free: first, so that the later steps see the space it opens.
void unknownAsFree(OccupancyGrid& out, PreprocessReport& rep) {
  size_t changed = 0;
  for (auto& v : out.data) {
    if (v < 0) {
      v = kCellFree;
      ++changed;
    }
  }
  rep.log.push_back("unknown_is_free: " + areaText(changed, out.resolution) + " of unknown space made free");
}

// Per cell, the distance (cells, centre to centre) to the nearest occupied cell: only a cell
// within half the gap width of one can be on a run shorter than the width.
cv::Mat occupiedDistance(const OccupancyGrid& g) {
  cv::Mat clear_mask(g.height, g.width, CV_8U);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      clear_mask.at<uint8_t>(y, x) = isOccupiedValue(g.at(x, y)) ? 0 : 255;
    }
  }
  cv::Mat dist;
  if (cv::countNonZero(clear_mask) == clear_mask.rows * clear_mask.cols) {
    dist = cv::Mat(g.height, g.width, CV_32F, cv::Scalar(1e9f));  // no obstacle at all
  } else {
    cv::distanceTransform(clear_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  }
  return dist;
}

// The free cells on a run between two occupied cells shorter than width_cells along one of the
// kGapOrientations orientations, in grid index order.
std::vector<int> gapCells(const OccupancyGrid& g, double width_cells) {
  const cv::Mat dist = occupiedDistance(g);
  std::vector<double> ux(kGapOrientations), uy(kGapOrientations);
  for (int k = 0; k < kGapOrientations; ++k) {
    ux[k] = std::cos(kPi * k / kGapOrientations);
    uy[k] = std::sin(kPi * k / kGapOrientations);
  }
  std::vector<int> closed;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (!isFreeValue(g.at(x, y))) continue;
      // Centre-to-centre distance; the boundary of that cell is at most ~0.71 cells nearer.
      if (dist.at<float>(y, x) - 1.0 >= width_cells / 2.0) continue;
      for (int k = 0; k < kGapOrientations; ++k) {
        const double forward = distanceToBlocked(g, x, y, ux[k], uy[k], width_cells);
        if (forward >= width_cells) continue;
        // The run is forward + backward < width; compared this way, "no hit" (which returns
        // the limit itself) can never pass as a hit through rounding.
        const double limit = width_cells - forward;
        const double backward = distanceToBlocked(g, x, y, -ux[k], -uy[k], limit);
        if (backward < limit) {
          closed.push_back(g.index(x, y));
          break;
        }
      }
    }
  }
  return closed;
}

// Step 2, gap closing: a free cell is closed when, along one of kGapOrientations line
// orientations, the run through it between two occupied cells is shorter than close_gap_width.
// That closes gaps in walls of any thickness and passages narrower than the width, and never a
// corridor at least as wide as it (every run across such a corridor is at least its width).
// Unknown cells and the map's edge do not end a run: free rays reaching into unknown space in
// SLAM maps are not wall gaps. Concave wall corners are trimmed slightly (an astroid of about
// 0.29 * width^2 per right angle).
void closeWallGaps(OccupancyGrid& out, const PreprocessParams& params, PreprocessReport& rep) {
  // Decided on the map before closing, so that the result does not depend on scan order.
  const std::vector<int> closed = gapCells(out, params.close_gap_width / out.resolution);
  const size_t free_before = out.countFree();
  for (int c : closed) out.data[static_cast<size_t>(c)] = kCellOccupied;
  rep.gap_cells_closed = static_cast<int>(closed.size());
  // The share of the free space filled: a width that closes aisles or room interiors shows here
  // (docs/real_maps.md, "Tuning a SLAM map").
  char share[64];
  std::snprintf(share, sizeof(share), "%.1f", free_before > 0 ? 100.0 * static_cast<double>(closed.size()) /
                                                                     static_cast<double>(free_before)
                                                               : 0.0);
  rep.log.push_back("close_gap_width " + shortestDecimal(params.close_gap_width) + " m: " +
                    areaText(closed.size(), out.resolution) + " closed (" + share + " % of the free space)");
}

// Step 3, obstacle specks: small occupied components with free cells all around (speckle in
// free space). After gap closing, so that the fragments of a broken wall are joined into one
// wall first. Components that touch unknown space or the map's edge are left alone: they may be
// the visible end of a wall or a real obstacle's shadowed side.
void removeObstacleSpecks(OccupancyGrid& out, const PreprocessParams& params, PreprocessReport& rep) {
  const double cell_area = out.resolution * out.resolution;
  size_t cells_removed = 0;
  const OccupancyGrid before = out;
  forEachComponent(
      before, [&](int i) { return isOccupiedValue(before.data[i]); },
      [&](int i) { return isFreeValue(before.data[i]); },
      [&](const std::vector<int>& cells, bool touches_other) {
        if (touches_other || static_cast<double>(cells.size()) * cell_area >= params.min_obstacle_area) {
          return;
        }
        for (int c : cells) out.data[static_cast<size_t>(c)] = kCellFree;
        ++rep.obstacle_specks_removed;
        cells_removed += cells.size();
      });
  rep.log.push_back("min_obstacle_area " + shortestDecimal(params.min_obstacle_area) + " m^2: " +
                    std::to_string(rep.obstacle_specks_removed) + " specks (" +
                    areaText(cells_removed, out.resolution) + ") made free");
}

// Step 4, free islands: last, so that pockets cut off by gap closing go too.
void removeFreeIslands(OccupancyGrid& out, const PreprocessParams& params, PreprocessReport& rep) {
  const double cell_area = out.resolution * out.resolution;
  size_t cells_filled = 0;
  const OccupancyGrid before = out;
  size_t largest = 0;
  forEachComponent(
      before, [&](int i) { return isFreeValue(before.data[i]); }, [](int) { return true; },
      [&](const std::vector<int>& cells, bool) {
        largest = std::max(largest, cells.size());
        if (static_cast<double>(cells.size()) * cell_area >= params.min_free_area) return;
        for (int c : cells) out.data[static_cast<size_t>(c)] = kCellOccupied;
        ++rep.free_islands_removed;
        cells_filled += cells.size();
      });
  rep.log.push_back("min_free_area " + shortestDecimal(params.min_free_area) + " m^2: " +
                    std::to_string(rep.free_islands_removed) + " free islands (" +
                    areaText(cells_filled, out.resolution) + ") made occupied; largest free "
                    "component " + areaText(largest, out.resolution));
}

}  // namespace

OccupancyGrid preprocessMap(const OccupancyGrid& grid, const PreprocessParams& params,
                            PreprocessReport* report) {
  PreprocessReport local;
  PreprocessReport& rep = report ? *report : local;
  rep = PreprocessReport();
  if (grid.width <= 0 || grid.height <= 0 || grid.resolution <= 0.0 ||
      grid.data.size() != static_cast<size_t>(grid.width) * grid.height) {
    throw std::invalid_argument("preprocessMap: inconsistent grid (" + std::to_string(grid.width) +
                                " x " + std::to_string(grid.height) + ", " +
                                std::to_string(grid.data.size()) + " values)");
  }
  OccupancyGrid out = grid;
  if (params.unknown_is_free) unknownAsFree(out, rep);
  if (params.close_gap_width > 0.0) closeWallGaps(out, params, rep);
  if (params.min_obstacle_area > 0.0) removeObstacleSpecks(out, params, rep);
  if (params.min_free_area > 0.0) removeFreeIslands(out, params, rep);
  return out;
}

}  // namespace mrg
