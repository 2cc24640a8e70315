#pragma once
// The building blocks of every rviz marker the nodes publish (graph_markers.h,
// guidance_markers.h): one place for the identity orientation rviz needs, colours and points.
#include <string>

#include <geometry_msgs/Point.h>
#include <ros/time.h>
#include <std_msgs/ColorRGBA.h>
#include <visualization_msgs/Marker.h>

#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg_ros {

// An ADD marker with an identity orientation (rviz rejects an all-zero quaternion).
visualization_msgs::Marker makeMarker(const std::string& frame_id, const std::string& ns, int id,
                                      int type, const ros::Time& stamp);
// The DELETEALL marker every array starts with, so that a smaller update leaves nothing stale.
visualization_msgs::Marker deleteAllMarker(const std::string& frame_id, const ros::Time& stamp);
std_msgs::ColorRGBA colour(float r, float g, float b, float a = 1.0f);
geometry_msgs::Point point(double x, double y, double z);
// How much larger than their defaults markers are drawn on `grid` so that they stay readable
// when rviz shows the whole map (rviz_view): 1 up to a 50 m map (the project maps), then in
// proportion to the map's larger side.
double markerScaleFor(const mrg::OccupancyGrid& grid);

}  // namespace mrg_ros
