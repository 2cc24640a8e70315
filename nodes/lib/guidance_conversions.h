#pragma once
// Guidance messages <-> core types, for the policy_solver and guidance_controller nodes: robot
// events -> RobotPlacement, the tracker's state -> GuidanceState, guide robots / person / goal ->
// rviz markers, poses -> points and direction bins, and the parameters the two nodes share.
//
// Marker namespaces of guidanceMarkers() (the array starts with a DELETEALL marker):
//   "robots"  one CYLINDER per placed robot, id = robot id
//   "arrows"  one ARROW per robot showing an arrow (from its node towards the target), id = robot id
//   "person"  one SPHERE (id 0) where the person is
//   "goal"    one flat CYLINDER (id 0) at the goal node
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <ros/node_handle.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "multi_robot_guidance/GuidanceState.h"
#include "multi_robot_guidance/RobotPlacement.h"
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/guidance_tracker.h"
#include "multi_robot_guidance/guidance/policy.h"

namespace mrg_ros {

// The parameter (under the policy solver's namespace) naming a goal's policy file.
std::string policyFileParamName(mrg::VertexId goal);  // "policy_files/goal_<id>"

// ~goals: the string "all", a list of ints, or a string "3,7,12"; sorted, duplicates removed.
// Absent: every vertex. Throws mrg::ParameterError naming the resolved parameter.
std::vector<mrg::VertexId> goalsParam(const ros::NodeHandle& nh, const std::string& name,
                                      size_t num_vertices);
// An int parameter with a default and inclusive bounds; throws mrg::ParameterError naming the
// resolved parameter when it is set but not an integer or out of bounds.
int intParam(const ros::NodeHandle& nh, const std::string& name, int default_value, int min,
             int max);
// A number parameter (int or double) with a default and bounds.
double doubleParam(const ros::NodeHandle& nh, const std::string& name, double default_value,
                   double min, double max);

multi_robot_guidance::RobotPlacement toMsg(const mrg::RobotEvent& event, uint32_t episode,
                                           const ros::Time& stamp, const std::string& frame_id);

// What the controller publishes after each location: the tracker's state (cur_node = -1 and
// the rest NONE while the start node is not known yet).
struct GuidanceStateInfo {
  uint32_t episode = 0;
  uint32_t location_seq = 0;
  uint32_t locations_processed = 0;
  uint32_t events_published = 0;
};
multi_robot_guidance::GuidanceState toMsg(const mrg::GuidanceTracker& tracker,
                                          const GuidanceStateInfo& info, const ros::Time& stamp,
                                          const std::string& frame_id);

// Minus V(s) for a value-iteration policy, NaN for any other policy or state.
double expectedDistance(const mrg::Policy* policy, const mrg::State& state);

struct GuidanceMarkerOptions {
  std::string frame_id = "map";
  double robot_diameter = 0.5;  // m
  double robot_height = 1.0;    // m
  double arrow_length = 1.5;    // m, shortened to the distance to the target when nearer
  double person_diameter = 0.45;  // m
  double goal_diameter = 0.8;   // m
};
// Robots of the tracker, the person (at `person` when given, else at its state's node) and the
// goal.
visualization_msgs::MarkerArray guidanceMarkers(const mrg::GuidanceTracker& tracker,
                                                const std::optional<mrg::Point2>& person,
                                                const ros::Time& stamp,
                                                const GuidanceMarkerOptions& options = {});

mrg::Point2 toPoint(const geometry_msgs::Pose& pose);
// The direction bin of the pose's heading (yaw about z); nullopt for a zero or non-finite
// quaternion (a pose without orientation).
std::optional<mrg::DirectionBin> directionFromPose(const geometry_msgs::Pose& pose);

}  // namespace mrg_ros
