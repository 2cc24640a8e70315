#include "multi_robot_guidance/map/occupancy_grid.h"

#include <algorithm>
#include <cmath>

namespace mrg {

Cell OccupancyGrid::worldToCell(double wx, double wy) const {
  return Cell{static_cast<int>(std::floor((wx - origin_x) / resolution)),
              static_cast<int>(std::floor((wy - origin_y) / resolution))};
}

Point2 OccupancyGrid::cellToWorld(int x, int y) const {
  return Point2{origin_x + (x + 0.5) * resolution, origin_y + (y + 0.5) * resolution};
}

double OccupancyGrid::distanceOutside(const Point2& p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return INFINITY;
  const double dx = std::max({origin_x - p.x, p.x - (origin_x + widthMetres()), 0.0});
  const double dy = std::max({origin_y - p.y, p.y - (origin_y + heightMetres()), 0.0});
  return std::hypot(dx, dy);
}

size_t OccupancyGrid::countFree() const {
  return static_cast<size_t>(std::count(data.begin(), data.end(), kCellFree));
}

}  // namespace mrg
