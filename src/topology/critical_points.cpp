// Critical points of the Voronoi diagram (the paper's definition and the authors' additions, see
// critical_points.h and docs/graph_generation.md, step 4).
#include "multi_robot_guidance/topology/critical_points.h"

#include <algorithm>
#include <cmath>

#include "multi_robot_guidance/util/numbers.h"

namespace mrg {

namespace {

// The neighbourhood of a point in cells: the offsets (dx, dy) with dx^2 + dy^2 <= radius_squared.
struct Neighbourhood {
  int reach = 1;
  double radius_squared = 0.0;
};

Neighbourhood neighbourhoodOf(const OccupancyGrid& grid, double epsilon) {
  // At least the 8 neighbouring cells: on a coarse grid (epsilon under a cell) a neighbourhood
  // without any other cell would make no point critical.
  const double radius = std::max(epsilon / grid.resolution, 1.5);
  Neighbourhood n;
  n.reach = static_cast<int>(std::floor(radius + 1e-9));
  n.radius_squared = radius * radius + 1e-6;
  return n;
}

// A point that passed the tests, with how far its clearance lies below its neighbours' mean.
struct Candidate {
  size_t voronoi;
  double below_mean;  // m: neighbours' mean clearance minus its own
  Cell basis_a, basis_b;
};

// Per grid index: the Voronoi point on that cell, or -1.
std::vector<int> voronoiIndexOfCell(const OccupancyGrid& grid, const std::vector<VoronoiPoint>& voronoi) {
  std::vector<int> voronoi_at(static_cast<size_t>(grid.width) * grid.height, -1);
  for (size_t i = 0; i < voronoi.size(); ++i) {
    voronoi_at[static_cast<size_t>(grid.index(voronoi[i].cell.x, voronoi[i].cell.y))] = static_cast<int>(i);
  }
  return voronoi_at;
}

// The mean clearance of the Voronoi points in p's neighbourhood; false when one of them has a
// lower clearance than p (the paper's test) or there is none (the authors').
bool neighbourMeanClearance(const OccupancyGrid& grid, const std::vector<VoronoiPoint>& voronoi,
                            const std::vector<int>& voronoi_at, const Neighbourhood& around,
                            const VoronoiPoint& p, double& mean) {
  double sum = 0.0;
  int count = 0;
  for (int dy = -around.reach; dy <= around.reach; ++dy) {
    for (int dx = -around.reach; dx <= around.reach; ++dx) {
      if ((dx == 0 && dy == 0) || dx * dx + dy * dy > around.radius_squared) continue;
      const int x = p.cell.x + dx, y = p.cell.y + dy;
      if (!grid.inBounds(x, y)) continue;
      const int j = voronoi_at[static_cast<size_t>(grid.index(x, y))];
      if (j < 0) continue;
      if (voronoi[static_cast<size_t>(j)].clearance < p.clearance) return false;
      sum += voronoi[static_cast<size_t>(j)].clearance;
      ++count;
    }
  }
  if (count == 0) return false;
  mean = sum / count;
  return true;
}

// The angle a-p-b in [0, pi].
double angleAt(const Cell& p, const Cell& a, const Cell& b) {
  const double ax = a.x - p.x, ay = a.y - p.y, bx = b.x - p.x, by = b.y - p.y;
  const double na = std::hypot(ax, ay), nb = std::hypot(bx, by);
  if (na == 0 || nb == 0) return 0.0;
  return std::acos(std::clamp((ax * bx + ay * by) / (na * nb), -1.0, 1.0));
}

// The two basis points spanning the widest angle at p (the first such pair); returns the angle,
// or -1 when p has fewer than two.
double widestBasisPair(const VoronoiPoint& p, Cell& a, Cell& b) {
  double best_angle = -1.0;
  size_t best_a = 0, best_b = 0;
  for (size_t i = 0; i < p.basis.size(); ++i) {
    for (size_t j = i + 1; j < p.basis.size(); ++j) {
      const double angle = angleAt(p.cell, p.basis[i], p.basis[j]);
      if (angle > best_angle) {
        best_angle = angle;
        best_a = i;
        best_b = j;
      }
    }
  }
  if (best_angle >= 0.0) {
    a = p.basis[best_a];
    b = p.basis[best_b];
  }
  return best_angle;
}

std::vector<Candidate> candidatePoints(const OccupancyGrid& grid, const std::vector<VoronoiPoint>& voronoi,
                                       const Neighbourhood& around, const CriticalPointOptions& options) {
  const std::vector<int> voronoi_at = voronoiIndexOfCell(grid, voronoi);
  const double min_opposite = kPi - options.opposite_tolerance;
  std::vector<Candidate> candidates;
  for (size_t i = 0; i < voronoi.size(); ++i) {
    const VoronoiPoint& p = voronoi[i];
    double mean = 0.0;
    if (!neighbourMeanClearance(grid, voronoi, voronoi_at, around, p, mean)) continue;
    if (p.clearance >= options.clearance_ratio * mean) continue;
    // The basis points must lie on opposite sides, so that the critical line runs across the
    // passage through the point.
    Candidate c{i, mean - p.clearance, Cell{}, Cell{}};
    if (widestBasisPair(p, c.basis_a, c.basis_b) < min_opposite) continue;
    candidates.push_back(c);
  }
  return candidates;
}

// Of candidates within epsilon of each other, the one furthest below its mean (the first in
// input order among equals), so a door gets one critical line, not a band of them.
std::vector<Candidate> strongestApart(const OccupancyGrid& grid, const std::vector<VoronoiPoint>& voronoi,
                                      const Neighbourhood& around, std::vector<Candidate> candidates) {
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.below_mean > b.below_mean; });
  std::vector<char> accepted_at(static_cast<size_t>(grid.width) * grid.height, 0);
  std::vector<Candidate> accepted;
  for (const Candidate& c : candidates) {
    const Cell cell = voronoi[c.voronoi].cell;
    bool near_accepted = false;
    for (int dy = -around.reach; dy <= around.reach && !near_accepted; ++dy) {
      for (int dx = -around.reach; dx <= around.reach; ++dx) {
        if (dx * dx + dy * dy > around.radius_squared) continue;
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
  return accepted;
}

}  // namespace

std::vector<CriticalPoint> findCriticalPoints(const OccupancyGrid& grid,
                                              const std::vector<VoronoiPoint>& voronoi,
                                              const CriticalPointOptions& options) {
  const Neighbourhood around = neighbourhoodOf(grid, options.epsilon);
  std::vector<Candidate> accepted =
      strongestApart(grid, voronoi, around, candidatePoints(grid, voronoi, around, options));
  // Reported in Voronoi (grid index) order, so the numbering is easy to follow on a picture.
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
