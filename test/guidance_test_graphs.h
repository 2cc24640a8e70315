#pragma once
// Small synthetic inputs shared by the guidance tests (test_guidance_model,
// test_value_iteration, test_heuristic_policy): an all-free grid, the 3 x 3 grid graph and a
// State built field by field. Known answers in those tests depend on these exact coordinates.
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg_test {

// All-free square grid at 0.1 m (the default: 10 m x 10 m): every node sees every other.
inline mrg::OccupancyGrid freeGrid(int cells = 100) {
  mrg::OccupancyGrid grid;
  grid.width = cells;
  grid.height = cells;
  grid.resolution = 0.1;
  grid.data.assign(static_cast<size_t>(cells * cells), mrg::kCellFree);
  return grid;
}

// 3 x 3 grid graph (2 m spacing), node r * 3 + c at (1 + 2c, 1 + 2r):
//   6 7 8
//   3 4 5
//   0 1 2
inline mrg::Graph gridGraph() {
  mrg::Graph g;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) g.addVertex(1 + 2 * c, 1 + 2 * r);
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (c < 2) g.addEdge(r * 3 + c, r * 3 + c + 1);
      if (r < 2) g.addEdge(r * 3 + c, (r + 1) * 3 + c);
    }
  }
  return g;
}

inline mrg::State makeState(mrg::VertexId node, mrg::DirectionBin dir, mrg::VertexId vis, int point_to,
                            int robots) {
  mrg::State s;
  s.cur_node = node;
  s.cur_dir = dir;
  s.vis_robot = vis;
  s.point_to = point_to;
  s.robots_left = robots;
  return s;
}

}  // namespace mrg_test
