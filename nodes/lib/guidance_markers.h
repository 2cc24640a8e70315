#pragma once
// The live guidance as rviz markers (visualization_msgs/MarkerArray), from the tracker's state.
//
// Namespaces of guidanceMarkers() (the array starts with a DELETEALL marker):
//   "robots"     one CYLINDER per placed robot (blue; graph vertices are red), id = robot id
//   "robot_ids"  one TEXT_VIEW_FACING per robot ("R<id>") above it, id = robot id
//   "arrows"     one ARROW per robot showing an arrow (yellow, from its node towards the
//                target, above the robot), id = robot id
//   "person"     one SPHERE (orange, id 0) where the person is, drawn above the robots so that
//                a robot at the person's node does not hide it
//   "goal"       one flat CYLINDER (green, id 0) at the goal node
// Sizes are for building scale (a corridor of a few metres seen whole in rviz).
#include <optional>
#include <string>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "multi_robot_guidance/guidance/guidance_tracker.h"
#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg_ros {

struct GuidanceMarkerOptions {
  std::string frame_id = "map";
  double robot_diameter = 1.2;  // m (twice a graph vertex of the controller's graph markers)
  double robot_height = 1.0;    // m
  double arrow_length = 3.0;    // m, shortened to the distance to the target when nearer
  double arrow_width = 0.4;     // m, shaft diameter (the head is twice as wide)
  double label_height = 1.2;    // m, text height of the robot ids
  double person_diameter = 1.0;  // m
  double goal_diameter = 1.8;   // m
  // Every size times `factor` (markerScaleFor).
  GuidanceMarkerOptions scaled(double factor) const;
};
// Robots of the tracker, the person (at `person` when given, else at its state's node) and the
// goal.
visualization_msgs::MarkerArray guidanceMarkers(const mrg::GuidanceTracker& tracker,
                                                const std::optional<mrg::Point2>& person,
                                                const ros::Time& stamp,
                                                const GuidanceMarkerOptions& options = {});

}  // namespace mrg_ros
