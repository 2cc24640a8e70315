#pragma once
// Guidance messages <-> core types, for the policy_solver and guidance_controller nodes: robot
// events -> RobotPlacement (with the robot's pose and arrow angle), the robots' current places ->
// RobotAssignments, the tracker's state -> GuidanceState (with the policy's expected
// distance where it knows one), poses -> points and direction bins. Markers are in
// guidance_markers.h, parameters in ros_params.h.
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <ros/time.h>

#include "multi_robot_guidance/GuidanceState.h"
#include "multi_robot_guidance/RobotAssignments.h"
#include "multi_robot_guidance/RobotPlacement.h"
#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/guidance_tracker.h"
#include "multi_robot_guidance/guidance/policy.h"

namespace mrg_ros {

// The parameter (under the policy solver's namespace) naming a goal's policy file.
std::string policyFileParamName(mrg::VertexId goal);  // "policy_files/goal_<id>"

// With the pose where the robot stands (its node in `graph`, the event's yaw) and its arrow's
// angle (NaN without an arrow).
multi_robot_guidance::RobotPlacement toMsg(const mrg::RobotEvent& event, const mrg::Graph& graph,
                                           uint32_t episode, const ros::Time& stamp,
                                           const std::string& frame_id);
// Every robot of the tracker that has a place now (RobotAssignments.msg).
multi_robot_guidance::RobotAssignments assignmentsMsg(const mrg::GuidanceTracker& tracker,
                                                      uint32_t episode, const ros::Time& stamp,
                                                      const std::string& frame_id);
// A pose in the x-y plane with the given yaw.
geometry_msgs::Pose planarPose(const mrg::Point2& p, double yaw);

// What the controller publishes after each location: the tracker's state (cur_node = -1 and
// the rest NONE while the start node is not known yet).
struct GuidanceStateInfo {
  uint32_t episode = 0;
  uint32_t location_seq = 0;
  uint32_t locations_processed = 0;
  uint32_t events_published = 0;
  bool track_lost = false;  // PersonTrack::lost(): the episode is paused
};
multi_robot_guidance::GuidanceState toMsg(const mrg::GuidanceTracker& tracker,
                                          const GuidanceStateInfo& info, const ros::Time& stamp,
                                          const std::string& frame_id);

mrg::Point2 toPoint(const geometry_msgs::Pose& pose);
// The direction bin of the pose's heading (yaw about z); nullopt for a zero or non-finite
// quaternion (a pose without orientation).
std::optional<mrg::DirectionBin> directionFromPose(const geometry_msgs::Pose& pose);

}  // namespace mrg_ros
