#pragma once
// Clean-up of maps made by SLAM before graph building: obstacle specks in free space,
// free-space islands, small gaps in walls, unknown margins. Each step has a parameter and
// can be switched off; the defaults leave clean drawn maps unchanged.
#include <string>
#include <vector>

#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct PreprocessParams {
  double min_obstacle_area = 0.0;  // m^2: occupied components smaller than this become free
  double min_free_area = 0.0;      // m^2: free components smaller than this become occupied
  double close_gap_width = 0.0;    // m: wall gaps narrower than this are closed
  bool unknown_is_free = false;    // treat unknown cells as free space (default: not walkable)
  std::vector<ParamField> fields();
  bool enabled() const;
};

struct PreprocessReport {
  int obstacle_specks_removed = 0;
  int free_islands_removed = 0;
  int gap_cells_closed = 0;
  std::vector<std::string> log;
};

OccupancyGrid preprocessMap(const OccupancyGrid& grid, const PreprocessParams& params,
                            PreprocessReport* report = nullptr);

}  // namespace mrg
