#include "lib/markers.h"

#include <algorithm>

namespace mrg_ros {

visualization_msgs::Marker makeMarker(const std::string& frame_id, const std::string& ns, int id,
                                      int type, const ros::Time& stamp) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame_id;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.frame_locked = false;
  return m;
}

visualization_msgs::Marker deleteAllMarker(const std::string& frame_id, const ros::Time& stamp) {
  visualization_msgs::Marker clear;
  clear.header.frame_id = frame_id;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.pose.orientation.w = 1.0;
  return clear;
}

std_msgs::ColorRGBA colour(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}

double markerScaleFor(const mrg::OccupancyGrid& grid) {
  const double side = std::max(grid.width, grid.height) * grid.resolution;
  return std::max(1.0, side / 50.0);
}

}  // namespace mrg_ros
