#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/map/map_preprocessing.h"

using namespace mrg;

namespace {

// All-free grid at 0.05 m (a cell is 0.0025 m^2).
OccupancyGrid freeGrid(int w, int h) {
  OccupancyGrid g;
  g.width = w;
  g.height = h;
  g.resolution = 0.05;
  g.data.assign(static_cast<size_t>(w) * h, kCellFree);
  return g;
}

void setRect(OccupancyGrid& g, int x0, int y0, int x1, int y1, int8_t v) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g.data[static_cast<size_t>(g.index(x, y))] = v;
  }
}

// Whether free cell b can be reached from free cell a through 8-connected free cells.
bool freeConnected(const OccupancyGrid& g, Cell a, Cell b) {
  if (!g.isFree(a) || !g.isFree(b)) return false;
  std::vector<char> seen(g.data.size(), 0);
  std::queue<Cell> q;
  q.push(a);
  seen[static_cast<size_t>(g.index(a.x, a.y))] = 1;
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop();
    if (c == b) return true;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{c.x + dx, c.y + dy};
        if (!g.isFree(n)) continue;
        auto& s = seen[static_cast<size_t>(g.index(n.x, n.y))];
        if (!s) {
          s = 1;
          q.push(n);
        }
      }
    }
  }
  return false;
}

size_t countValue(const OccupancyGrid& g, int8_t v) {
  return static_cast<size_t>(std::count(g.data.begin(), g.data.end(), v));
}

}  // namespace

TEST(MapPreprocessing, DefaultsAreIdentityAndDisabled) {
  PreprocessParams params;
  EXPECT_FALSE(params.enabled());
  OccupancyGrid g = freeGrid(20, 10);
  setRect(g, 3, 3, 3, 3, kCellOccupied);  // a speck
  setRect(g, 10, 0, 10, 9, kCellOccupied);  // a wall
  g.data[static_cast<size_t>(g.index(10, 4))] = kCellFree;  // with a 1-cell gap
  setRect(g, 15, 5, 16, 6, kCellUnknown);
  setRect(g, 18, 8, 18, 8, 50);  // an intermediate value
  PreprocessReport report;
  const OccupancyGrid out = preprocessMap(g, params, &report);
  EXPECT_EQ(out.data, g.data);
  EXPECT_EQ(report.obstacle_specks_removed, 0);
  EXPECT_EQ(report.free_islands_removed, 0);
  EXPECT_EQ(report.gap_cells_closed, 0);
  EXPECT_TRUE(report.log.empty());
  for (double PreprocessParams::*field : {&PreprocessParams::min_obstacle_area,
                                          &PreprocessParams::min_free_area,
                                          &PreprocessParams::close_gap_width}) {
    PreprocessParams p;
    p.*field = 0.01;
    EXPECT_TRUE(p.enabled());
  }
  PreprocessParams u;
  u.unknown_is_free = true;
  EXPECT_TRUE(u.enabled());
}

TEST(MapPreprocessing, SmallSpeckRemovedLargeBlockKept) {
  OccupancyGrid g = freeGrid(40, 40);
  setRect(g, 5, 5, 7, 5, kCellOccupied);      // 3 cells = 0.0075 m^2
  setRect(g, 20, 20, 24, 25, kCellOccupied);  // 30 cells = 0.075 m^2
  setRect(g, 0, 30, 1, 30, kCellOccupied);    // 2 cells on the map's edge: a wall end, kept
  setRect(g, 30, 5, 31, 5, kCellOccupied);    // 2 cells touching unknown space, kept
  setRect(g, 32, 5, 34, 5, kCellUnknown);
  setRect(g, 10, 30, 10, 30, 40);             // an intermediate-value speck counts as occupied
  PreprocessParams params;
  params.min_obstacle_area = 0.02;  // 8 cells
  PreprocessReport report;
  const OccupancyGrid out = preprocessMap(g, params, &report);
  EXPECT_EQ(report.obstacle_specks_removed, 2);
  for (int x = 5; x <= 7; ++x) EXPECT_EQ(out.at(x, 5), kCellFree);
  EXPECT_EQ(out.at(10, 30), kCellFree);
  EXPECT_EQ(countValue(out, kCellOccupied), 30u + 2u + 2u);
  EXPECT_EQ(out.at(20, 20), kCellOccupied);
  EXPECT_EQ(out.at(0, 30), kCellOccupied);
  EXPECT_EQ(out.at(30, 5), kCellOccupied);
  EXPECT_EQ(countValue(out, kCellUnknown), 3u);
  ASSERT_EQ(report.log.size(), 1u);
  EXPECT_NE(report.log[0].find("2 specks (4 cells"), std::string::npos) << report.log[0];

  // The threshold is strict: a 30-cell block goes once the limit exceeds 0.075 m^2.
  params.min_obstacle_area = 0.0751;
  EXPECT_EQ(countValue(preprocessMap(g, params), kCellOccupied), 4u);
}

TEST(MapPreprocessing, IsolatedFreeIslandFilled) {
  // A 30 x 20 room (walls 1 cell) holding a walled 6 x 6 block whose 4 x 4 inside is free.
  OccupancyGrid g = freeGrid(30, 20);
  setRect(g, 0, 0, 29, 0, kCellOccupied);
  setRect(g, 0, 19, 29, 19, kCellOccupied);
  setRect(g, 0, 0, 0, 19, kCellOccupied);
  setRect(g, 29, 0, 29, 19, kCellOccupied);
  setRect(g, 10, 5, 15, 10, kCellOccupied);
  setRect(g, 11, 6, 14, 9, kCellFree);  // the island: 16 cells = 0.04 m^2
  PreprocessParams params;
  params.min_free_area = 0.1;
  PreprocessReport report;
  const OccupancyGrid out = preprocessMap(g, params, &report);
  EXPECT_EQ(report.free_islands_removed, 1);
  for (int y = 6; y <= 9; ++y) {
    for (int x = 11; x <= 14; ++x) EXPECT_EQ(out.at(x, y), kCellOccupied);
  }
  // The room itself (28 x 18 - 36 cells) stays.
  EXPECT_EQ(out.countFree(), static_cast<size_t>(28 * 18 - 36));
  EXPECT_EQ(out.countFree(), g.countFree() - 16);
}

TEST(MapPreprocessing, TwoCellWallGapClosedTenCellCorridorOpen) {
  // 40 x 30: a vertical 1-cell wall at x = 20 (full height) with a 2-cell gap at y = 20..21;
  // left of it a corridor 10 cells wide (y = 6..15) between walls at y = 5 and y = 16.
  OccupancyGrid g = freeGrid(40, 30);
  setRect(g, 20, 0, 20, 29, kCellOccupied);
  setRect(g, 20, 20, 20, 21, kCellFree);
  setRect(g, 0, 5, 19, 5, kCellOccupied);
  setRect(g, 0, 16, 19, 16, kCellOccupied);
  ASSERT_TRUE(freeConnected(g, {10, 25}, {30, 25}));
  PreprocessParams params;
  params.close_gap_width = 0.2;  // 4 cells
  PreprocessReport report;
  const OccupancyGrid out = preprocessMap(g, params, &report);
  EXPECT_EQ(out.at(20, 20), kCellOccupied);
  EXPECT_EQ(out.at(20, 21), kCellOccupied);
  EXPECT_FALSE(freeConnected(out, {10, 25}, {30, 25}));
  EXPECT_GE(report.gap_cells_closed, 2);
  // The corridor's cross-section away from its corners is untouched.
  for (int x = 3; x <= 16; ++x) {
    for (int y = 6; y <= 15; ++y) EXPECT_TRUE(out.isFree(x, y)) << x << "," << y;
  }
  EXPECT_TRUE(freeConnected(out, {1, 10}, {18, 10}));
  // Besides the gap only the 4 concave corners where the corridor walls meet the long wall are
  // trimmed (4 or 5 cells each at this width); the map's edge is no wall.
  EXPECT_EQ(g.countFree() - out.countFree(), static_cast<size_t>(report.gap_cells_closed));
  EXPECT_GE(report.gap_cells_closed, 2 + 4 * 3);
  EXPECT_LE(report.gap_cells_closed, 2 + 4 * 6);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (!g.isFree(x, y) || out.isFree(x, y)) continue;
      bool near_blocked = false;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) near_blocked |= !g.isFree(x + dx, y + dy);
      }
      EXPECT_TRUE(near_blocked) << x << "," << y;
    }
  }
}

TEST(MapPreprocessing, GapThresholdIsStrictAndCorridorsAsWideAsTheWidthStayOpen) {
  // A 10-cell corridor (y = 6..15) running the whole map, open at both ends.
  OccupancyGrid g = freeGrid(40, 22);
  setRect(g, 0, 5, 39, 5, kCellOccupied);
  setRect(g, 0, 16, 39, 16, kCellOccupied);
  PreprocessParams params;
  params.close_gap_width = 0.5;  // exactly 10 cells: not narrower, stays open
  OccupancyGrid out = preprocessMap(g, params);
  for (int x = 0; x < 40; ++x) {
    for (int y = 6; y <= 15; ++y) EXPECT_TRUE(out.isFree(x, y)) << x << "," << y;
  }
  params.close_gap_width = 0.51;  // wider than the corridor: it closes
  out = preprocessMap(g, params);
  for (int y = 6; y <= 15; ++y) EXPECT_FALSE(out.isFree(20, y)) << y;

  // A wall gap of 5 cells stays open at width 4 cells and closes at 6.
  OccupancyGrid w = freeGrid(30, 30);
  setRect(w, 15, 0, 15, 29, kCellOccupied);
  setRect(w, 15, 12, 15, 16, kCellFree);
  params.close_gap_width = 0.2;
  EXPECT_TRUE(freeConnected(preprocessMap(w, params), {5, 14}, {25, 14}));
  params.close_gap_width = 0.3;
  EXPECT_FALSE(freeConnected(preprocessMap(w, params), {5, 14}, {25, 14}));
}

TEST(MapPreprocessing, FreeRaysBetweenUnknownAreNotWallGaps) {
  // A 2-cell free strip between unknown space (a SLAM ray) stays; the same strip between
  // occupied cells is a gap and closes.
  OccupancyGrid g = freeGrid(30, 30);
  setRect(g, 0, 0, 29, 13, kCellUnknown);
  setRect(g, 0, 16, 29, 29, kCellUnknown);
  PreprocessParams params;
  params.close_gap_width = 0.5;
  EXPECT_EQ(preprocessMap(g, params).data, g.data);
  setRect(g, 0, 13, 29, 13, kCellOccupied);
  setRect(g, 0, 16, 29, 16, kCellOccupied);
  const OccupancyGrid out = preprocessMap(g, params);
  EXPECT_EQ(out.countFree(), 0u);
}

TEST(MapPreprocessing, GapsInThickAndObliqueWallsClose) {
  // A 3-cell thick wall with a 2-cell gap.
  OccupancyGrid thick = freeGrid(30, 30);
  setRect(thick, 14, 0, 16, 29, kCellOccupied);
  setRect(thick, 14, 10, 16, 11, kCellFree);
  PreprocessParams params;
  params.close_gap_width = 0.2;
  EXPECT_TRUE(freeConnected(thick, {5, 10}, {25, 10}));
  EXPECT_FALSE(freeConnected(preprocessMap(thick, params), {5, 10}, {25, 10}));

  // A thin wall at about 30 degrees (8-connected digital line from (0, 5) to (59, 39)) with a
  // gap of 3 cells along it.
  OccupancyGrid oblique = freeGrid(60, 45);
  const int x0 = 0, y0 = 5, x1 = 59, y1 = 39;
  for (int x = x0; x <= x1; ++x) {
    const int y = y0 + static_cast<int>(std::lround((y1 - y0) * double(x - x0) / (x1 - x0)));
    if (x >= 29 && x <= 31) continue;  // the gap
    oblique.data[static_cast<size_t>(oblique.index(x, y))] = kCellOccupied;
  }
  const Cell above{20, 40}, below{40, 5};
  ASSERT_TRUE(freeConnected(oblique, above, below));
  params.close_gap_width = 0.3;  // 6 cells; the gap is about 3.5 cells long along the wall
  const OccupancyGrid closed = preprocessMap(oblique, params);
  EXPECT_FALSE(freeConnected(closed, above, below));
}

TEST(MapPreprocessing, UnknownIsFreeAndStepOrder) {
  // Unknown patch inside a room becomes free; with min_free_area a pocket cut off by gap
  // closing is filled afterwards.
  OccupancyGrid g = freeGrid(30, 20);
  setRect(g, 5, 5, 8, 8, kCellUnknown);
  PreprocessParams params;
  params.unknown_is_free = true;
  PreprocessReport report;
  OccupancyGrid out = preprocessMap(g, params, &report);
  EXPECT_EQ(countValue(out, kCellUnknown), 0u);
  EXPECT_EQ(out.countFree(), g.data.size());
  ASSERT_EQ(report.log.size(), 1u);
  EXPECT_NE(report.log[0].find("16 cells"), std::string::npos) << report.log[0];

  // A 4 x 4 pocket behind a 2-cell-wide opening in a wall: the opening closes (width 0.15 m =
  // 3 cells), the pocket is then an island of 16 cells and min_free_area fills it.
  OccupancyGrid h = freeGrid(30, 20);
  setRect(h, 19, 9, 24, 14, kCellOccupied);
  setRect(h, 20, 10, 23, 13, kCellFree);
  setRect(h, 19, 11, 19, 12, kCellFree);  // the opening
  PreprocessParams both;
  both.close_gap_width = 0.15;
  both.min_free_area = 0.05;  // 20 cells
  PreprocessReport r2;
  out = preprocessMap(h, both, &r2);
  EXPECT_EQ(r2.free_islands_removed, 1);
  EXPECT_EQ(out.at(21, 11), kCellOccupied);
  EXPECT_TRUE(out.isFree(10, 10));
  EXPECT_EQ(r2.log.size(), 2u);
}

TEST(MapPreprocessing, BrokenWallIsJoinedBeforeSpecksAreRemoved) {
  // A wall of 3-cell fragments with 1-cell gaps between two rooms: gap closing runs first and
  // joins it, so min_obstacle_area (larger than a fragment) does not erase the wall.
  OccupancyGrid g = freeGrid(41, 20);
  for (int y = 0; y < 20; ++y) {
    if (y % 4 != 3) g.data[static_cast<size_t>(g.index(20, y))] = kCellOccupied;
  }
  setRect(g, 8, 8, 8, 8, kCellOccupied);  // and one real speck
  PreprocessParams params;
  params.min_obstacle_area = 0.02;  // 8 cells
  params.close_gap_width = 0.1;     // 2 cells
  PreprocessReport report;
  const OccupancyGrid out = preprocessMap(g, params, &report);
  EXPECT_EQ(report.gap_cells_closed, 4);
  EXPECT_EQ(report.obstacle_specks_removed, 1);
  for (int y = 0; y < 19; ++y) EXPECT_EQ(out.at(20, y), kCellOccupied) << y;
  EXPECT_TRUE(out.isFree(20, 19));  // the map's edge does not end a run
  EXPECT_EQ(out.at(8, 8), kCellFree);
  // Without gap closing the fragments are specks and the wall goes (all but the fragment at
  // y = 0..2, which touches the map's edge).
  params.close_gap_width = 0.0;
  EXPECT_EQ(preprocessMap(g, params).countFree(), g.data.size() - 3);
}

TEST(MapPreprocessing, FieldsListEveryParameterWithUnits) {
  PreprocessParams params;
  const auto fields = params.fields();
  ASSERT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields[0].name, "min_obstacle_area");
  EXPECT_EQ(fields[0].unit, "m^2");
  EXPECT_EQ(fields[1].name, "min_free_area");
  EXPECT_EQ(fields[1].unit, "m^2");
  EXPECT_EQ(fields[2].name, "close_gap_width");
  EXPECT_EQ(fields[2].unit, "m");
  EXPECT_EQ(fields[3].name, "unknown_is_free");
  EXPECT_EQ(fields[3].kind, ParamField::Kind::Flag);
  for (const auto& f : fields) EXPECT_FALSE(f.description.empty()) << f.name;
  const auto rest = applyFlags(fields, {"--min-obstacle-area", "0.05", "--close-gap-width=0.4",
                                        "--unknown-is-free", "--min-free-area", "2", "map.yaml"});
  EXPECT_EQ(rest, std::vector<std::string>{"map.yaml"});
  EXPECT_DOUBLE_EQ(params.min_obstacle_area, 0.05);
  EXPECT_DOUBLE_EQ(params.close_gap_width, 0.4);
  EXPECT_DOUBLE_EQ(params.min_free_area, 2.0);
  EXPECT_TRUE(params.unknown_is_free);
  EXPECT_THROW(applyFlags(fields, {"--min-free-area", "-1"}), ParameterError);
}

TEST(MapPreprocessing, InconsistentGridThrows) {
  OccupancyGrid g = freeGrid(4, 4);
  g.data.pop_back();
  PreprocessParams params;
  params.min_free_area = 1.0;
  EXPECT_THROW(preprocessMap(g, params), std::invalid_argument);
}

// ---- The project's noisy maps with the parameters docs/maps.md suggests ---------------------

namespace {
// Sizes of the 8-connected free components, largest first.
std::vector<size_t> freeComponentSizes(const OccupancyGrid& g) {
  std::vector<char> seen(g.data.size(), 0);
  std::vector<size_t> sizes;
  std::vector<int> stack;
  for (int start = 0; start < g.width * g.height; ++start) {
    if (seen[start] || g.data[static_cast<size_t>(start)] != kCellFree) continue;
    size_t n = 0;
    stack.assign(1, start);
    seen[start] = 1;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      ++n;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = c % g.width + dx, y = c / g.width + dy;
          if (!g.isFree(x, y)) continue;
          const int i = g.index(x, y);
          if (!seen[i]) {
            seen[i] = 1;
            stack.push_back(i);
          }
        }
      }
    }
    sizes.push_back(n);
  }
  std::sort(sizes.rbegin(), sizes.rend());
  return sizes;
}

PreprocessParams suggestedForNoisyMaps() {
  PreprocessParams p;
  p.min_obstacle_area = 0.02;
  p.min_free_area = 5.0;
  p.close_gap_width = 0.3;
  return p;
}
}  // namespace

TEST(MapPreprocessingProjectMaps, NoisyMapsCleanUpToOneFreeComponent) {
  const std::string maps = MRG_SOURCE_DIR "/maps/";
  for (const auto& [clean_name, noisy_name] :
       std::vector<std::pair<std::string, std::string>>{{"grid", "noisy_grid"},
                                                        {"open_spaces", "noisy_open_spaces"}}) {
    SCOPED_TRACE(noisy_name);
    const OccupancyGrid clean = loadMap(maps + clean_name + ".yaml");
    const OccupancyGrid noisy = loadMap(maps + noisy_name + ".yaml");
    EXPECT_GT(freeComponentSizes(noisy).size(), 100u);
    PreprocessReport report;
    const OccupancyGrid out = preprocessMap(noisy, suggestedForNoisyMaps(), &report);
    const auto sizes = freeComponentSizes(out);
    ASSERT_EQ(sizes.size(), 1u) << "free islands left";
    EXPECT_GT(report.obstacle_specks_removed, 150);
    EXPECT_GT(report.free_islands_removed, 150);
    EXPECT_GT(report.gap_cells_closed, 0);
    // The building's free space is kept: 90..100 % of the clean map's (the unexplored corner
    // and the clutter take the rest).
    const double ratio = static_cast<double>(sizes[0]) / static_cast<double>(clean.countFree());
    EXPECT_GT(ratio, 0.9);
    EXPECT_LT(ratio, 1.0);
    // Obstacle specks in the middle of corridors are gone: the centre of the first corridor
    // crossing (1.5 m, 1.5 m in the building) is free in both.
    EXPECT_TRUE(out.isFree(out.worldToCell(1.5, 1.5)));
  }
}

TEST(MapPreprocessingProjectMaps, SuggestedParametersBarelyTouchACleanMap) {
  const OccupancyGrid clean = loadMap(MRG_SOURCE_DIR "/maps/grid.yaml");
  PreprocessReport report;
  const OccupancyGrid out = preprocessMap(clean, suggestedForNoisyMaps(), &report);
  EXPECT_EQ(report.obstacle_specks_removed, 0);
  EXPECT_EQ(report.free_islands_removed, 0);
  // Only the concave corners of the outer wall and where nothing else is near: < 0.1 %.
  EXPECT_LT(static_cast<double>(report.gap_cells_closed), 0.001 * clean.countFree());
  EXPECT_EQ(freeComponentSizes(out).size(), 1u);
}
