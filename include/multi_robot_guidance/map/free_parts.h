#pragma once
// The connected parts of a map's free space, and which of them is the outside of a building.
//
// A floor plan drawn in CAD and exported as an image often has a white outside: free cells all
// round the building, counted as free space although no person walks there. A SLAM map has its
// outside unknown (nothing was seen there), and its free space reaches the map border at most
// where laser rays went through a window or a door (Willow Garage: 2.5 % of the border cells).
// So a free part is taken to be the *exterior* when it holds at least `exterior_border_share` of
// the cells on the map's border (a CAD plan's outside holds nearly all of them). Contact with
// unknown cells cannot tell them apart: the main part of a SLAM map has a mostly unknown
// boundary too (Willow: 89 % of the non-free cells next to its free cells are unknown, Intel 49 %).
#include <vector>

#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg {

struct FreePart {
  long long cells = 0;
  double area = 0.0;             // m^2
  double border_share = 0.0;     // share of the map's border cells that belong to the part
  bool exterior = false;         // border_share >= the threshold given
};

struct FreeParts {
  std::vector<int> label;        // per grid index: the part (8-connected free cells), or -1
  std::vector<FreePart> parts;   // in label order (first cell in index order)
};

// The 8-connected parts of the free cells; `exterior_border_share` in (0, 1] marks the exterior
// (above 1: none is).
FreeParts findFreeParts(const OccupancyGrid& grid, double exterior_border_share);

}  // namespace mrg
