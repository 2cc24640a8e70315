#pragma once
// Maps in the ROS map_server format: a YAML file (image, resolution, origin, negate,
// occupied_thresh, free_thresh, optional mode: trinary | scale | raw) naming a PGM (P5 8/16-bit,
// P2) or PNG image relative to the YAML. Cells map to world coordinates as map_server does:
// image row 0 is the top of the map; `origin` is the lower-left corner of the lower-left cell.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg {

struct MapLoadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bounds on a map image, checked before its pixels are read (from the PGM or PNG header):
// 1 GiB of file and 100 M pixels (10000 x 10000 cells, 500 m square at 5 cm), far above any
// building, so that a corrupt header or a device cannot make the loader allocate without end.
constexpr uint64_t kMaxMapImageBytes = uint64_t(1) << 30;
constexpr uint64_t kMaxMapImagePixels = 100000000;
// Bound on a map YAML (a few hundred bytes of fields), checked before it is read.
constexpr uint64_t kMaxMapYamlBytes = uint64_t(1) << 20;

struct MapMetadata {
  std::string image;  // as written in the YAML
  double resolution = 0.0;
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
};

// Reads and checks the YAML; throws MapLoadError naming the file and the field that is wrong, or
// what is wrong with the file (missing, not a regular file, above kMaxMapYamlBytes).
MapMetadata loadMapMetadata(const std::string& yaml_path);
// Loads the whole map; throws MapLoadError naming the file and the problem (missing or
// unreadable file, not a regular file, wrong or truncated image data, zero size, an image above
// the bounds, out of memory, invalid fields, no free cell).
OccupancyGrid loadMap(const std::string& yaml_path);
// Converts an image file with the given metadata (used by loadMap).
OccupancyGrid loadMapImage(const std::string& image_path, const MapMetadata& meta);

// The image file loadMap reads for this YAML: meta.image, relative to the YAML's folder.
std::string mapImagePath(const std::string& yaml_path, const MapMetadata& meta);

// Writes a trinary PGM (P5) + YAML pair atomically; `yaml_path`'s stem names the image.
void saveMap(const OccupancyGrid& grid, const std::string& yaml_path);
// The image file saveMap writes beside `yaml_path` (its stem + ".pgm").
std::string savedMapImagePath(const std::string& yaml_path);

}  // namespace mrg
