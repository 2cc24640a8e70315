// map_publisher: serves a map file like map_server does (map_server is not packaged for Debian).
//
// Map file: the first command-line argument if there is one, else the private parameter
// ~map_file. Private parameter ~frame_id (default "map") is the header frame.
// Publishes, latched, once: map (nav_msgs/OccupancyGrid) and map_metadata (nav_msgs/MapMetaData);
// serves static_map (nav_msgs/GetMap) as map_server does.
// A map that cannot be loaded is reported with the loader's message (ROS_FATAL, naming the file
// and the problem) and the node exits with status 1.
#include <string>
#include <vector>

#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "lib/node_help.h"
#include "lib/map_conversions.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/util/parameters.h"

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "map_publisher",
                                "Serves a map file (map_server YAML + PGM/PNG) like map_server: "
                                "latched map and map_metadata, the static_map service.", "[MAP.yaml]")) {
    return 0;
  }
  const std::vector<std::string> command_line = mrg_ros::OwnParams::fromCommandLine(argc, argv);
  ros::init(argc, argv, "map_publisher");
  mrg_ros::OwnParams own(ros::NodeHandle("~"), command_line, {});
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");

  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);  // args[0] is the program
  std::string map_file;
  std::string frame_id;
  mrg_ros::NodeParams params(pnh);
  try {
    map_file = params.string("map_file", "");
    frame_id = params.string("frame_id", "map");
    params.warnUnknown();
  } catch (const mrg::ParameterError& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  if (args.size() > 2) {
    ROS_FATAL("usage: map_publisher [MAP.yaml]  (or set ~map_file); got %zu arguments",
              args.size() - 1);
    return 1;
  }
  if (args.size() == 2) map_file = args[1];
  if (map_file.empty()) {
    ROS_FATAL("no map: give the map YAML as the first argument or set %s",
              pnh.resolveName("map_file").c_str());
    return 1;
  }
  if (frame_id.empty()) {
    ROS_FATAL("%s must not be empty", pnh.resolveName("frame_id").c_str());
    return 1;
  }

  mrg::OccupancyGrid grid;
  try {
    grid = mrg::loadMap(map_file);
  } catch (const mrg::MapLoadError& e) {
    ROS_FATAL("%s", e.what());
    return 1;
  }

  const ros::Time now = ros::Time::now();
  nav_msgs::GetMap::Response map_response;
  map_response.map = mrg_ros::toOccupancyGridMsg(grid, frame_id, now);

  ros::Publisher map_pub = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  ros::Publisher meta_pub = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  map_pub.publish(map_response.map);
  meta_pub.publish(map_response.map.info);
  ros::ServiceServer service = nh.advertiseService<nav_msgs::GetMap::Request, nav_msgs::GetMap::Response>(
      "static_map", [&map_response](nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
        res = map_response;
        return true;
      });
  ROS_INFO("map_publisher: %s: %d x %d cells at %.3f m (%.1f m x %.1f m), %zu free, frame '%s'",
           map_file.c_str(), grid.width, grid.height, grid.resolution, grid.widthMetres(),
           grid.heightMetres(), grid.countFree(), frame_id.c_str());
  ros::spin();
  return 0;
}
