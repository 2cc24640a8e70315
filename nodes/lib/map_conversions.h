#pragma once
// mrg::OccupancyGrid <-> nav_msgs/OccupancyGrid and nav_msgs/MapMetaData.
//
// Both sides use the same conventions (occupancy_grid.h): row-major data from the lower-left
// cell, 0 free, 100 occupied, -1 unknown; info.origin is the pose of the lower-left corner of
// cell (0, 0). The core keeps only the origin's yaw (a rotation about z); like map_server's
// consumers, its world <-> cell conversions ignore it.
#include <stdexcept>
#include <string>

#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>

#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg_ros {

// A message that cannot be turned into a core grid; what() says which field and why.
struct MapMessageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// info: width, height, resolution, origin (position z = 0, orientation from origin_yaw) and
// map_load_time = `load_time`.
nav_msgs::MapMetaData toMapMetaDataMsg(const mrg::OccupancyGrid& grid,
                                       const ros::Time& load_time = ros::Time());
nav_msgs::OccupancyGrid toOccupancyGridMsg(const mrg::OccupancyGrid& grid,
                                           const std::string& frame_id,
                                           const ros::Time& stamp = ros::Time());

// Checks the message (resolution > 0 and finite, width/height > 0, data.size() == width *
// height, finite origin, a rotation only about z) and converts it; throws MapMessageError.
// `what` names the message in errors, e.g. the topic.
mrg::OccupancyGrid fromOccupancyGridMsg(const nav_msgs::OccupancyGrid& msg,
                                        const std::string& what = "OccupancyGrid");

}  // namespace mrg_ros
