#include "multi_robot_guidance/topology/voronoi.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

namespace mrg {

double DistanceField::distanceCells(size_t index) const {
  return std::sqrt(static_cast<double>(squared_distance[index]));
}

namespace {

// Runs body(begin, end, part) over [0, n) split into `threads` contiguous parts, part 0 first.
template <typename Body>
void parallelFor(int n, unsigned threads, const Body& body) {
  if (threads <= 1 || n < 64) {
    body(0, n, 0u);
    return;
  }
  std::vector<std::thread> workers;
  const int parts = static_cast<int>(threads);
  for (int t = 0; t < parts; ++t) {
    const int begin = static_cast<int>(static_cast<long long>(n) * t / parts);
    const int end = static_cast<int>(static_cast<long long>(n) * (t + 1) / parts);
    workers.emplace_back([&body, begin, end, t] { body(begin, end, static_cast<unsigned>(t)); });
  }
  for (auto& w : workers) w.join();
}

// One-dimensional squared distance transform of the sampled function f over sites
// 0 .. n-1 (Felzenszwalb & Huttenlocher 2012): d[q] = min_p (q - p)^2 + f[p], arg[q] = the p.
// v, z are scratch buffers of size n and n + 1.
void distanceTransform1d(const std::vector<int64_t>& f, int n, std::vector<int64_t>& d,
                         std::vector<int>& arg, std::vector<int>& v, std::vector<double>& z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // Intersection of parabola q with the rightmost parabola of the envelope; z[0] = -inf
    // stops the loop at the first parabola.
    auto intersection = [&](int p) {
      return (static_cast<double>(f[q] + static_cast<int64_t>(q) * q) -
              static_cast<double>(f[p] + static_cast<int64_t>(p) * p)) /
             (2.0 * (q - p));
    };
    double s = intersection(v[k]);
    while (s <= z[k]) {
      --k;
      s = intersection(v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int p = v[k];
    d[q] = static_cast<int64_t>(q - p) * (q - p) + f[p];
    arg[q] = p;
  }
}

}  // namespace

DistanceField computeDistanceField(const OccupancyGrid& grid, unsigned threads) {
  DistanceField field;
  field.width = grid.width;
  field.height = grid.height;
  const int w = grid.width, h = grid.height;
  const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
  field.squared_distance.assign(n, 0);
  field.nearest.assign(n, Cell{});
  if (n == 0) return field;

  // Column pass: per cell the nearest obstacle in its own column, counting the rows -1 and h
  // (outside the map) as obstacles.
  std::vector<int> column_distance(n), column_obstacle_y(n);
  parallelFor(w, threads, [&](int x_begin, int x_end, unsigned) {
    for (int x = x_begin; x < x_end; ++x) {
      int last = -1;  // the wall below the map
      for (int y = 0; y < h; ++y) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (grid.data[i] != kCellFree) last = y;
        column_obstacle_y[i] = last;
        column_distance[i] = y - last;
      }
      int next = h;  // the wall above the map
      for (int y = h - 1; y >= 0; --y) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (grid.data[i] != kCellFree) next = y;
        if (next - y < column_distance[i]) {
          column_distance[i] = next - y;
          column_obstacle_y[i] = next;
        }
      }
    }
  });

  // Row pass over the sites x = -1 .. w (the columns outside the map are walls: f = 0).
  parallelFor(h, threads, [&](int y_begin, int y_end, unsigned) {
    const int sites = w + 2;
    std::vector<int64_t> f(sites), d(sites);
    std::vector<int> arg(sites), v(sites);
    std::vector<double> z(sites + 1);
    for (int y = y_begin; y < y_end; ++y) {
      f[0] = 0;
      f[sites - 1] = 0;
      for (int x = 0; x < w; ++x) {
        const int64_t g = column_distance[static_cast<size_t>(y) * w + x];
        f[x + 1] = g * g;
      }
      distanceTransform1d(f, sites, d, arg, v, z);
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        const int site = arg[x + 1];
        field.squared_distance[i] = static_cast<int32_t>(d[x + 1]);
        if (site == 0 || site == sites - 1) {
          field.nearest[i] = Cell{site - 1, y};
        } else {
          field.nearest[i] = Cell{site - 1, column_obstacle_y[static_cast<size_t>(y) * w + site - 1]};
        }
      }
    }
  });
  return field;
}

double widestClearance(const OccupancyGrid& grid, const DistanceField& field) {
  int32_t widest = 0;
  for (size_t i = 0; i < grid.data.size(); ++i) {
    if (grid.data[i] == kCellFree) widest = std::max(widest, field.squared_distance[i]);
  }
  return std::sqrt(static_cast<double>(widest)) * grid.resolution;
}

std::vector<VoronoiPoint> findVoronoiPoints(const OccupancyGrid& grid, const DistanceField& field,
                                            const VoronoiOptions& options) {
  const int w = grid.width, h = grid.height;
  if (w <= 0 || h <= 0 || grid.resolution <= 0) return {};
  const double min_cells = options.min_clearance / grid.resolution;
  // Strictly further than min_clearance (as the authors' inflation by ceil(0.3 m / res) cells);
  // the epsilon keeps 0.3 / 0.05 = 5.999.. from admitting cells at exactly 6 cells.
  const double min_squared = min_cells * min_cells + 1e-6;
  const double cos_max = std::cos(options.min_basis_angle);
  const double same_basis_squared = 4.0 * min_cells * min_cells;
  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

  struct Candidate {
    Cell cell;
    double distance;
  };
  // Rows are independent: each worker scans a band of rows, the bands are joined in order.
  const unsigned workers = std::max(1u, std::min(options.threads, 16u));
  std::vector<std::vector<VoronoiPoint>> bands(workers);
  parallelFor(h, workers, [&](int y_begin, int y_end, unsigned band) {
    std::vector<VoronoiPoint>& points = bands[band];
    std::vector<Candidate> candidates;
    for (int y = y_begin; y < y_end; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        const int32_t own_squared = field.squared_distance[i];
        if (grid.data[i] != kCellFree || own_squared <= min_squared) continue;
        const Cell a = field.nearest[i];
        const long long ax = a.x - x, ay = a.y - y;
        const double da = std::sqrt(static_cast<double>(own_squared));
        // |p - b| <= da + tolerance, squared, as an exact integer bound first.
        const double reach = da + options.equidistance_tolerance;
        const double reach_squared = reach * reach;
        candidates.clear();
        for (int k = 0; k < 8; ++k) {
          const int qx = x + kDx[k], qy = y + kDy[k];
          if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const Cell b = field.nearest[static_cast<size_t>(qy) * w + qx];
          if (b == a) continue;
          const long long bx = b.x - x, by = b.y - y;
          const long long b_squared = bx * bx + by * by;
          if (static_cast<double>(b_squared) > reach_squared) continue;
          const double db = std::sqrt(static_cast<double>(b_squared));
          // Too small an angle between the two: the same wall.
          if (static_cast<double>(ax * bx + ay * by) > cos_max * da * db) continue;
          candidates.push_back({b, db});
        }
        if (candidates.empty()) continue;
        std::sort(candidates.begin(), candidates.end(), [](const Candidate& p, const Candidate& q) {
          if (p.distance != q.distance) return p.distance < q.distance;
          if (p.cell.y != q.cell.y) return p.cell.y < q.cell.y;
          return p.cell.x < q.cell.x;
        });
        VoronoiPoint vp;
        vp.cell = Cell{x, y};
        vp.clearance = da * grid.resolution;
        vp.basis.push_back(a);
        for (const Candidate& c : candidates) {
          bool distinct = true;
          for (const Cell& existing : vp.basis) {
            const double ex = c.cell.x - existing.x, ey = c.cell.y - existing.y;
            if (ex * ex + ey * ey < same_basis_squared) {
              distinct = false;
              break;
            }
          }
          if (distinct) vp.basis.push_back(c.cell);
        }
        if (vp.basis.size() >= 2) points.push_back(std::move(vp));
      }
    }
  });
  std::vector<VoronoiPoint> points;
  for (auto& band : bands) {
    points.insert(points.end(), std::make_move_iterator(band.begin()), std::make_move_iterator(band.end()));
  }
  return points;
}

}  // namespace mrg
