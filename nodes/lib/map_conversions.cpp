#include "lib/map_conversions.h"

#include "multi_robot_guidance/util/numbers.h"

#include <cmath>
#include <cstdlib>

namespace mrg_ros {

namespace {
// The message holds a float; the map file said e.g. 0.05. Reading the float's shortest decimal
// form back as a double gives 0.05 again rather than 0.0500000007, so that cell arithmetic on
// a map received over ROS agrees with the same map loaded from its file.
double floatAsWritten(float value) {
  return std::strtod(mrg::shortestDecimal(value).c_str(), nullptr);
}
}  // namespace

nav_msgs::MapMetaData toMapMetaDataMsg(const mrg::OccupancyGrid& grid, const ros::Time& load_time) {
  nav_msgs::MapMetaData info;
  info.map_load_time = load_time;
  info.resolution = static_cast<float>(grid.resolution);
  info.width = static_cast<uint32_t>(grid.width);
  info.height = static_cast<uint32_t>(grid.height);
  info.origin.position.x = grid.origin_x;
  info.origin.position.y = grid.origin_y;
  info.origin.position.z = 0.0;
  info.origin.orientation.x = 0.0;
  info.origin.orientation.y = 0.0;
  info.origin.orientation.z = std::sin(grid.origin_yaw / 2.0);
  info.origin.orientation.w = std::cos(grid.origin_yaw / 2.0);
  return info;
}

nav_msgs::OccupancyGrid toOccupancyGridMsg(const mrg::OccupancyGrid& grid,
                                           const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.info = toMapMetaDataMsg(grid, stamp);
  msg.data = grid.data;
  return msg;
}

mrg::OccupancyGrid fromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg, const std::string& what) {
  const auto& info = msg.info;
  if (!std::isfinite(info.resolution) || !(info.resolution > 0.0f)) {
    throw MapMessageError(what + ": info.resolution must be > 0 (got " +
                          std::to_string(info.resolution) + ")");
  }
  if (info.width == 0 || info.height == 0) {
    throw MapMessageError(what + ": empty map (" + std::to_string(info.width) + " x " +
                          std::to_string(info.height) + " cells)");
  }
  if (info.width > 1000000u || info.height > 1000000u) {
    throw MapMessageError(what + ": map size " + std::to_string(info.width) + " x " +
                          std::to_string(info.height) + " is implausibly large");
  }
  const size_t cells = static_cast<size_t>(info.width) * info.height;
  if (msg.data.size() != cells) {
    throw MapMessageError(what + ": data has " + std::to_string(msg.data.size()) +
                          " values, info says " + std::to_string(info.width) + " x " +
                          std::to_string(info.height) + " = " + std::to_string(cells));
  }
  const auto& p = info.origin.position;
  const auto& q = info.origin.orientation;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(q.x) ||
      !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
    throw MapMessageError(what + ": info.origin is not finite");
  }
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  double yaw = 0.0;
  if (norm > 1e-9) {
    // Only a rotation about z keeps the map in the plane.
    if (std::hypot(q.x, q.y) > 1e-6 * norm) {
      throw MapMessageError(what + ": info.origin is rotated out of the x-y plane");
    }
    yaw = 2.0 * std::atan2(q.z, q.w);
    yaw = std::remainder(yaw, 2.0 * M_PI);
  }  // an all-zero quaternion (a default-constructed message) reads as no rotation

  mrg::OccupancyGrid grid;
  grid.width = static_cast<int>(info.width);
  grid.height = static_cast<int>(info.height);
  grid.resolution = floatAsWritten(info.resolution);
  grid.origin_x = p.x;
  grid.origin_y = p.y;
  grid.origin_yaw = yaw;
  grid.data = msg.data;
  return grid;
}

}  // namespace mrg_ros
