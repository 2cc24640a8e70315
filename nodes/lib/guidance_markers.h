#pragma once
// The live guidance as rviz markers (visualization_msgs/MarkerArray), from the tracker's state.
//
// Namespaces of guidanceMarkers() (the array starts with a DELETEALL marker):
//   "robots"  one CYLINDER per placed robot, id = robot id
//   "arrows"  one ARROW per robot showing an arrow (from its node towards the target), id = robot id
//   "person"  one SPHERE (id 0) where the person is
//   "goal"    one flat CYLINDER (id 0) at the goal node
#include <optional>
#include <string>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "multi_robot_guidance/guidance/guidance_tracker.h"
#include "multi_robot_guidance/map/occupancy_grid.h"

namespace mrg_ros {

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

}  // namespace mrg_ros
