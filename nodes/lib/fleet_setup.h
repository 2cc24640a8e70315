#pragma once
// What fleet_simulator and fleet_controller share: the fleet world read from ROS parameters
// (map, graph, FleetParams, home bases, task seed), the robots' names (robot_i/...), and graph
// positions <-> map poses of the robots.
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>

#include "lib/guidance_conversions.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/fleet/fleet_domain.h"
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"

namespace mrg_ros {

struct FleetWorld {
  std::string map_file, graph_file;
  mrg::Graph graph;
  mrg::VisibilityTable visibility;
  mrg::FleetParams params;
  std::vector<mrg::VertexId> home_bases;  // one per robot
  uint64_t task_seed = 0;
};

// Reads ~map_file and ~graph_file (required), ~robots (3), ~home_bases ("": spreadHomeBases,
// else "3,7,12", as many as ~robots), ~task_seed (0) and the FleetParams fields (~robot_speed ...);
// throws mrg::ParameterError / std::runtime_error naming the parameter or file.
FleetWorld loadFleetWorld(NodeParams& params);

// "robot_<i>": the namespace of robot i (its move_base, screen, status, odom) and the prefix of
// its tf frame robot_<i>/base_link.
std::string robotName(int robot);


// A robot seen at `p`: at the nearest vertex when it is within `tolerance` m of it, else on the
// nearest edge (from the endpoint it is farther along from, heading toward the endpoint closer
// to `destination` by path distance; kNoVertex: toward the nearer endpoint). Sets from, to and
// progress only.
void placeOnGraph(const mrg::FleetDomain& d, const mrg::Point2& p, mrg::VertexId destination,
                  double tolerance, mrg::RobotState& r);

// The person's heading as a pose at `node`: the yaw of the edge prev -> node (0 for no heading,
// prev == node), and back: the neighbour of `node` the person came from, the one lying closest
// to the direction opposite the pose's yaw (exact for a yaw of headingYaw); `node` itself (no
// heading) for a pose without orientation (zero or non-finite quaternion).
double headingYaw(const mrg::Graph& g, mrg::VertexId prev, mrg::VertexId node);
mrg::VertexId cameFrom(const mrg::Graph& g, mrg::VertexId node, const geometry_msgs::Pose& pose);

}  // namespace mrg_ros
