#pragma once
// The first stage of graph building: the exact Euclidean distance from every cell to its nearest
// obstacle cell (and which cell that is), and from it the Voronoi diagram of free space - the
// free cells equidistant to two or more nearest obstacles on different walls.
//
// Obstacles are all non-free cells (occupied and unknown alike: unknown space is not walkable)
// and everything outside the map, as if the map had a one-cell wall around it. So nearest
// obstacle cells may lie one cell outside the grid (x or y = -1, width or height).
#include <cstdint>
#include <vector>

#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topology_types.h"

namespace mrg {

// Per grid index (y * width + x): the squared distance in cells (an exact integer) to the
// nearest obstacle cell centre and that cell. Obstacle cells have distance 0 and themselves.
struct DistanceField {
  int width = 0;
  int height = 0;
  std::vector<int32_t> squared_distance;  // cells^2
  std::vector<Cell> nearest;              // nearest obstacle cell (may be just outside the map)

  double distanceCells(size_t index) const;  // sqrt(squared_distance[index])
};

// Exact Euclidean distance transform with nearest-obstacle labels (Felzenszwalb & Huttenlocher's
// lower envelope of parabolas, one column pass and one row pass): O(cells). `threads` > 1
// splits the passes over that many std::threads (the result does not depend on it).
DistanceField computeDistanceField(const OccupancyGrid& grid, unsigned threads = 1);

struct VoronoiOptions {
  double min_clearance = 0.3;  // m: only cells further than this from every obstacle
  // Two nearest obstacles count as different basis points (different walls) only when the
  // angle they span at the cell is at least this. 90 degrees is the corner of a square room:
  // the corner's bisector is equidistant to two cells of one wall, which is not a Voronoi edge
  // between walls.
  double min_basis_angle = 1.7453292519943295;  // rad (100 degrees)
  // A cell is on the diagram when another wall's nearest cell is at most this much further
  // away than its own nearest obstacle (in cells): the grid has no cell exactly on most
  // bisectors, so the diagram is the one or two cells nearest to it.
  double equidistance_tolerance = 1.0;  // cells
  unsigned threads = 1;                 // rows are scanned in this many bands at once
};

// The Voronoi points, in grid index order: cells whose clearance exceeds min_clearance and that
// have a neighbour (8-neighbourhood) whose nearest obstacle is another basis point (see
// VoronoiOptions), equidistant up to equidistance_tolerance. Each point's basis lists its
// distinct basis points nearest first (points closer than 2 * min_clearance to an earlier one
// count as the same); clearance is the distance to the nearest, in metres.
std::vector<VoronoiPoint> findVoronoiPoints(const OccupancyGrid& grid, const DistanceField& field,
                                            const VoronoiOptions& options);

// The largest clearance of any free cell in metres (0 when there is no free cell).
double widestClearance(const OccupancyGrid& grid, const DistanceField& field);

}  // namespace mrg
