#include "lib/guidance_markers.h"

#include <algorithm>
#include <cmath>

#include "lib/markers.h"

namespace mrg_ros {

GuidanceMarkerOptions GuidanceMarkerOptions::scaled(double factor) const {
  GuidanceMarkerOptions o = *this;
  for (double* size : {&o.robot_diameter, &o.robot_height, &o.arrow_length, &o.arrow_width,
                       &o.label_height, &o.person_diameter, &o.goal_diameter}) {
    *size *= factor;
  }
  return o;
}

visualization_msgs::MarkerArray guidanceMarkers(const mrg::GuidanceTracker& tracker,
                                                const std::optional<mrg::Point2>& person,
                                                const ros::Time& stamp,
                                                const GuidanceMarkerOptions& o) {
  const mrg::Graph& graph = tracker.model().graph();
  visualization_msgs::MarkerArray array;
  array.markers.push_back(deleteAllMarker(o.frame_id, stamp));

  for (const mrg::GuideRobot& r : tracker.robots()) {
    const mrg::Point2 p = graph.position(r.node);
    auto m = makeMarker(o.frame_id, "robots", r.id, visualization_msgs::Marker::CYLINDER, stamp);
    m.pose.position.x = p.x;
    m.pose.position.y = p.y;
    m.pose.position.z = o.robot_height / 2;
    m.scale.x = m.scale.y = o.robot_diameter;
    m.scale.z = o.robot_height;
    m.color = colour(0.1f, 0.3f, 0.9f);
    array.markers.push_back(m);
    auto label = makeMarker(o.frame_id, "robot_ids", r.id, visualization_msgs::Marker::TEXT_VIEW_FACING, stamp);
    label.pose.position = point(p.x + o.robot_diameter, p.y + o.robot_diameter, o.robot_height + 0.5);
    label.scale.z = o.label_height;
    label.color = colour(0.2f, 0.5f, 1.0f);
    label.text = "R" + std::to_string(r.id);
    array.markers.push_back(label);
    if (r.point_to != mrg::kNoVertex && graph.contains(r.point_to)) {
      const mrg::Point2 t = graph.position(r.point_to);
      const double dx = t.x - p.x, dy = t.y - p.y;
      const double d = std::hypot(dx, dy);
      const double len = std::min(o.arrow_length, d);
      auto a = makeMarker(o.frame_id, "arrows", r.id, visualization_msgs::Marker::ARROW, stamp);
      geometry_msgs::Point from, to;
      from.x = p.x;
      from.y = p.y;
      from.z = o.robot_height + 0.1;
      to.x = d > 0 ? p.x + dx / d * len : p.x;
      to.y = d > 0 ? p.y + dy / d * len : p.y;
      to.z = from.z;
      a.points = {from, to};
      a.scale.x = o.arrow_width;      // shaft diameter
      a.scale.y = 2 * o.arrow_width;  // head diameter
      a.scale.z = 2 * o.arrow_width;  // head length
      a.color = colour(1.0f, 0.85f, 0.0f);
      array.markers.push_back(a);
    }
  }

  std::optional<mrg::Point2> person_at = person;
  if (!person_at && tracker.hasState()) person_at = graph.position(tracker.state().cur_node);
  if (person_at) {
    auto m = makeMarker(o.frame_id, "person", 0, visualization_msgs::Marker::SPHERE, stamp);
    m.pose.position.x = person_at->x;
    m.pose.position.y = person_at->y;
    m.pose.position.z = o.robot_height + 0.2 + o.person_diameter / 2;  // above any robot
    m.scale.x = m.scale.y = m.scale.z = o.person_diameter;
    m.color = colour(1.0f, 0.45f, 0.0f);
    array.markers.push_back(m);
  }
  if (graph.contains(tracker.goal())) {
    const mrg::Point2 g = graph.position(tracker.goal());
    auto m = makeMarker(o.frame_id, "goal", 0, visualization_msgs::Marker::CYLINDER, stamp);
    m.pose.position.x = g.x;
    m.pose.position.y = g.y;
    m.pose.position.z = 0.025;
    m.scale.x = m.scale.y = o.goal_diameter;
    m.scale.z = 0.05;
    m.color = colour(0.1f, 0.8f, 0.2f, 0.8f);
    array.markers.push_back(m);
  }
  return array;
}


}  // namespace mrg_ros
