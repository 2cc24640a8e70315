#include "multi_robot_guidance/map/free_parts.h"

namespace mrg {

FreeParts findFreeParts(const OccupancyGrid& grid, double exterior_border_share) {
  const int w = grid.width, h = grid.height;
  FreeParts result;
  result.label.assign(static_cast<size_t>(w) * static_cast<size_t>(h), -1);
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (result.label[static_cast<size_t>(start)] != -1 || grid.data[static_cast<size_t>(start)] != kCellFree) continue;
    const int id = static_cast<int>(result.parts.size());
    result.parts.emplace_back();
    FreePart& part = result.parts.back();
    result.label[static_cast<size_t>(start)] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      ++part.cells;
      const int x = i % w, y = i / w;
      for (int ny = y - 1; ny <= y + 1; ++ny) {
        for (int nx = x - 1; nx <= x + 1; ++nx) {
          if (!grid.inBounds(nx, ny)) continue;
          const size_t j = static_cast<size_t>(grid.index(nx, ny));
          if (result.label[j] != -1 || grid.data[j] != kCellFree) continue;
          result.label[j] = id;
          stack.push_back(static_cast<int>(j));
        }
      }
    }
  }
  // The border cells, each once (a map one cell wide or high has them all on the border).
  std::vector<long long> on_border(result.parts.size(), 0);
  long long border_cells = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (x != 0 && y != 0 && x != w - 1 && y != h - 1) {
        x = w - 2;  // jump to the last column of an inner row
        continue;
      }
      ++border_cells;
      const int k = result.label[static_cast<size_t>(grid.index(x, y))];
      if (k >= 0) ++on_border[static_cast<size_t>(k)];
    }
  }
  const double cell_area = grid.resolution * grid.resolution;
  for (size_t k = 0; k < result.parts.size(); ++k) {
    FreePart& part = result.parts[k];
    part.area = static_cast<double>(part.cells) * cell_area;
    part.border_share = border_cells > 0 ? static_cast<double>(on_border[k]) / static_cast<double>(border_cells) : 0.0;
    part.exterior = exterior_border_share <= 1.0 && part.border_share >= exterior_border_share;
  }
  return result;
}

}  // namespace mrg
