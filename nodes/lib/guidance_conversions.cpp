#include "lib/guidance_conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <xmlrpcpp/XmlRpcValue.h>

#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

namespace mrg_ros {

std::string policyFileParamName(mrg::VertexId goal) {
  return "policy_files/goal_" + std::to_string(goal);
}

std::vector<mrg::VertexId> goalsParam(const ros::NodeHandle& nh, const std::string& name,
                                      size_t num_vertices) {
  const std::string resolved = nh.resolveName(name);
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return mrg::parseGoalList("all", num_vertices, resolved);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    return mrg::parseGoalList(static_cast<std::string>(value), num_vertices, resolved);
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    return mrg::parseGoalList(std::to_string(static_cast<int>(value)), num_vertices, resolved);
  }
  if (value.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    std::string list;
    for (int i = 0; i < value.size(); ++i) {
      if (value[i].getType() != XmlRpc::XmlRpcValue::TypeInt) {
        throw mrg::ParameterError(resolved + ": element " + std::to_string(i) +
                                  " is not an integer vertex id");
      }
      list += std::to_string(static_cast<int>(value[i])) + ",";
    }
    return mrg::parseGoalList(list, num_vertices, resolved);
  }
  throw mrg::ParameterError(resolved + ": expected \"all\", a list of vertex ids or \"3,7,12\"");
}

int intParam(const ros::NodeHandle& nh, const std::string& name, int default_value, int min,
             int max) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return default_value;
  const std::string resolved = nh.resolveName(name);
  if (value.getType() != XmlRpc::XmlRpcValue::TypeInt) {
    throw mrg::ParameterError(resolved + ": expected an integer");
  }
  const int v = static_cast<int>(value);
  if (v < min || v > max) {
    throw mrg::ParameterError(resolved + ": " + std::to_string(v) + " is outside [" +
                              std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v;
}

double doubleParam(const ros::NodeHandle& nh, const std::string& name, double default_value,
                   double min, double max) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return default_value;
  const std::string resolved = nh.resolveName(name);
  double v = 0;
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) {
    v = static_cast<int>(value);
  } else if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) {
    v = static_cast<double>(value);
  } else {
    throw mrg::ParameterError(resolved + ": expected a number");
  }
  if (!(v >= min && v <= max)) {
    throw mrg::ParameterError(resolved + ": " + std::to_string(v) + " is outside [" +
                              std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return v;
}

multi_robot_guidance::RobotPlacement toMsg(const mrg::RobotEvent& event, uint32_t episode,
                                           const ros::Time& stamp, const std::string& frame_id) {
  multi_robot_guidance::RobotPlacement msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.episode = episode;
  msg.robot_id = event.robot_id;
  switch (event.type) {
    case mrg::RobotEvent::Type::Placed: msg.event = multi_robot_guidance::RobotPlacement::PLACED; break;
    case mrg::RobotEvent::Type::Pointed: msg.event = multi_robot_guidance::RobotPlacement::POINTED; break;
    case mrg::RobotEvent::Type::Released: msg.event = multi_robot_guidance::RobotPlacement::RELEASED; break;
  }
  msg.node = event.node;
  msg.point_to = event.point_to;
  return msg;
}

double expectedDistance(const mrg::Policy* policy, const mrg::State& state) {
  const auto* vi = dynamic_cast<const mrg::ValueIterationPolicy*>(policy);
  if (!vi) return std::numeric_limits<double>::quiet_NaN();
  try {
    return vi->expectedDistance(state);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

multi_robot_guidance::GuidanceState toMsg(const mrg::GuidanceTracker& tracker,
                                          const GuidanceStateInfo& info, const ros::Time& stamp,
                                          const std::string& frame_id) {
  multi_robot_guidance::GuidanceState msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.episode = info.episode;
  msg.location_seq = info.location_seq;
  msg.locations_processed = info.locations_processed;
  msg.events_published = info.events_published;
  msg.policy = tracker.policy() ? tracker.policy()->name() : "";
  msg.goal = tracker.goal();
  msg.robots_available = tracker.robotsAvailable();
  msg.active = tracker.episodeActive();
  if (tracker.hasState()) {
    const mrg::State& s = tracker.state();
    msg.cur_node = s.cur_node;
    msg.cur_dir = s.cur_dir;
    msg.vis_robot = s.vis_robot;
    msg.point_to = s.point_to;
    msg.robots_left = s.robots_left;
    msg.at_goal = tracker.atGoal();
    msg.expected_distance = expectedDistance(tracker.policy(), s);
  } else {
    msg.cur_node = mrg::kNoVertex;
    msg.cur_dir = 0;
    msg.vis_robot = mrg::kNoVertex;
    msg.point_to = mrg::kPointNone;
    msg.robots_left = tracker.robotsAvailable();
    msg.at_goal = false;
    msg.expected_distance = std::numeric_limits<double>::quiet_NaN();
  }
  return msg;
}

namespace {

visualization_msgs::Marker baseMarker(const std::string& ns, int id, int type,
                                      const ros::Time& stamp, const std::string& frame_id) {
  visualization_msgs::Marker m;
  m.header.stamp = stamp;
  m.header.frame_id = frame_id;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.color.a = 1.0;
  return m;
}

void setColor(visualization_msgs::Marker& m, float r, float g, float b, float a = 1.0f) {
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = a;
}

}  // namespace

visualization_msgs::MarkerArray guidanceMarkers(const mrg::GuidanceTracker& tracker,
                                                const std::optional<mrg::Point2>& person,
                                                const ros::Time& stamp,
                                                const GuidanceMarkerOptions& o) {
  const mrg::Graph& graph = tracker.model().graph();
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker clear;
  clear.header.stamp = stamp;
  clear.header.frame_id = o.frame_id;
  clear.action = visualization_msgs::Marker::DELETEALL;
  array.markers.push_back(clear);

  for (const mrg::GuideRobot& r : tracker.robots()) {
    const mrg::Point2 p = graph.position(r.node);
    auto m = baseMarker("robots", r.id, visualization_msgs::Marker::CYLINDER, stamp, o.frame_id);
    m.pose.position.x = p.x;
    m.pose.position.y = p.y;
    m.pose.position.z = o.robot_height / 2;
    m.scale.x = m.scale.y = o.robot_diameter;
    m.scale.z = o.robot_height;
    setColor(m, 0.1f, 0.3f, 0.9f);
    array.markers.push_back(m);
    if (r.point_to != mrg::kNoVertex && graph.contains(r.point_to)) {
      const mrg::Point2 t = graph.position(r.point_to);
      const double dx = t.x - p.x, dy = t.y - p.y;
      const double d = std::hypot(dx, dy);
      const double len = std::min(o.arrow_length, d);
      auto a = baseMarker("arrows", r.id, visualization_msgs::Marker::ARROW, stamp, o.frame_id);
      geometry_msgs::Point from, to;
      from.x = p.x;
      from.y = p.y;
      from.z = o.robot_height + 0.1;
      to.x = d > 0 ? p.x + dx / d * len : p.x;
      to.y = d > 0 ? p.y + dy / d * len : p.y;
      to.z = from.z;
      a.points = {from, to};
      a.scale.x = 0.12;  // shaft diameter
      a.scale.y = 0.3;   // head diameter
      a.scale.z = 0.3;   // head length
      setColor(a, 1.0f, 0.85f, 0.0f);
      array.markers.push_back(a);
    }
  }

  std::optional<mrg::Point2> person_at = person;
  if (!person_at && tracker.hasState()) person_at = graph.position(tracker.state().cur_node);
  if (person_at) {
    auto m = baseMarker("person", 0, visualization_msgs::Marker::SPHERE, stamp, o.frame_id);
    m.pose.position.x = person_at->x;
    m.pose.position.y = person_at->y;
    m.pose.position.z = o.person_diameter / 2;
    m.scale.x = m.scale.y = m.scale.z = o.person_diameter;
    setColor(m, 1.0f, 0.45f, 0.0f);
    array.markers.push_back(m);
  }
  if (graph.contains(tracker.goal())) {
    const mrg::Point2 g = graph.position(tracker.goal());
    auto m = baseMarker("goal", 0, visualization_msgs::Marker::CYLINDER, stamp, o.frame_id);
    m.pose.position.x = g.x;
    m.pose.position.y = g.y;
    m.pose.position.z = 0.025;
    m.scale.x = m.scale.y = o.goal_diameter;
    m.scale.z = 0.05;
    setColor(m, 0.1f, 0.8f, 0.2f, 0.8f);
    array.markers.push_back(m);
  }
  return array;
}

mrg::Point2 toPoint(const geometry_msgs::Pose& pose) {
  return mrg::Point2{pose.position.x, pose.position.y};
}

std::optional<mrg::DirectionBin> directionFromPose(const geometry_msgs::Pose& pose) {
  const auto& q = pose.orientation;
  const double norm2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(norm2) || norm2 < 1e-9) return std::nullopt;
  // Homogeneous in the quaternion's scale, so an unnormalised quaternion gives the same yaw.
  const double yaw =
      std::atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z);
  return mrg::discretizeAngle(yaw);
}

}  // namespace mrg_ros
