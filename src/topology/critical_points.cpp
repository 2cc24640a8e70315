// Critical points of the Voronoi diagram (the paper's definition and the authors' additions, see
// critical_points.h and docs/graph_generation.md, step 4).
#include "multi_robot_guidance/topology/critical_points.h"

#include <algorithm>
#include <cmath>

#include "multi_robot_guidance/util/numbers.h"

namespace mrg {

namespace {

// The angle a-p-b in [0, pi].
double angleAt(const Cell& p, const Cell& a, const Cell& b) {
  const double ax = a.x - p.x, ay = a.y - p.y, bx = b.x - p.x, by = b.y - p.y;
  const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
  if (na == 0 || nb == 0) return 0.0;
  return std::acos(std::clamp((ax * bx + ay * by) / (na * nb), -1.0, 1.0));
}

}  // namespace

std::vector<CriticalPoint> findCriticalPoints(const OccupancyGrid& grid,
                                              const std::vector<VoronoiPoint>& voronoi,
                                              const CriticalPointOptions& options) {
  const int w = grid.width, h = grid.height;
  std::vector<int> voronoi_at(static_cast<size_t>(w) * h, -1);
  for (size_t i = 0; i < voronoi.size(); ++i) {
    voronoi_at[static_cast<size_t>(grid.index(voronoi[i].cell.x, voronoi[i].cell.y))] = static_cast<int>(i);
  }
  // At least the 8 neighbouring cells: on a coarse grid (epsilon under a cell) a neighbourhood
  // without any other cell would make no point critical.
  const double radius = std::max(options.epsilon / grid.resolution, 1.5);
  const int reach = static_cast<int>(std::floor(radius + 1e-9));
  const double radius_squared = radius * radius + 1e-6;
  const double min_opposite = kPi - options.opposite_tolerance;

  struct Candidate {
    size_t voronoi;
    double below_mean;  // m: neighbours' mean clearance minus its own
    Cell basis_a, basis_b;
  };
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < voronoi.size(); ++i) {
    const VoronoiPoint& p = voronoi[i];
    double sum = 0.0;
    int count = 0;
    bool lower_nearby = false;
    for (int dy = -reach; dy <= reach && !lower_nearby; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if ((dx == 0 && dy == 0) || dx * dx + dy * dy > radius_squared) continue;
        const int x = p.cell.x + dx, y = p.cell.y + dy;
        if (!grid.inBounds(x, y)) continue;
        const int j = voronoi_at[static_cast<size_t>(grid.index(x, y))];
        if (j < 0) continue;
        if (voronoi[static_cast<size_t>(j)].clearance < p.clearance) {
          lower_nearby = true;
          break;
        }
        sum += voronoi[static_cast<size_t>(j)].clearance;
        ++count;
      }
    }
    if (lower_nearby || count == 0) continue;
    const double mean = sum / count;
    if (p.clearance >= options.clearance_ratio * mean) continue;
    // The two basis points spanning the widest angle must lie on opposite sides, so that the
    // critical line runs across the passage through the point.
    double best_angle = -1.0;
    size_t best_a = 0, best_b = 0;
    for (size_t a = 0; a < p.basis.size(); ++a) {
      for (size_t b = a + 1; b < p.basis.size(); ++b) {
        const double angle = angleAt(p.cell, p.basis[a], p.basis[b]);
        if (angle > best_angle) {
          best_angle = angle;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (best_angle < min_opposite) continue;
    candidates.push_back({i, mean - p.clearance, p.basis[best_a], p.basis[best_b]});
  }
  // Of critical points within epsilon of each other keep the one furthest below its mean.
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.below_mean > b.below_mean; });
  std::vector<char> accepted_at(static_cast<size_t>(w) * h, 0);
  std::vector<Candidate> accepted;
  for (const Candidate& c : candidates) {
    const Cell cell = voronoi[c.voronoi].cell;
    bool near_accepted = false;
    for (int dy = -reach; dy <= reach && !near_accepted; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if (dx * dx + dy * dy > radius_squared) continue;
        const int x = cell.x + dx, y = cell.y + dy;
        if (grid.inBounds(x, y) && accepted_at[static_cast<size_t>(grid.index(x, y))]) {
          near_accepted = true;
          break;
        }
      }
    }
    if (near_accepted) continue;
    accepted_at[static_cast<size_t>(grid.index(cell.x, cell.y))] = 1;
    accepted.push_back(c);
  }
  // Report them in Voronoi (grid index) order, so the numbering is easy to follow on a picture.
  std::sort(accepted.begin(), accepted.end(),
            [](const Candidate& a, const Candidate& b) { return a.voronoi < b.voronoi; });
  std::vector<CriticalPoint> points;
  for (const Candidate& c : accepted) {
    CriticalPoint cp;
    cp.cell = voronoi[c.voronoi].cell;
    cp.clearance = voronoi[c.voronoi].clearance;
    cp.basis = {c.basis_a, c.basis_b};
    points.push_back(cp);
  }
  return points;
}

}  // namespace mrg
