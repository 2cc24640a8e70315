#include "lib/guidance_conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>


namespace mrg_ros {

std::string policyFileParamName(mrg::VertexId goal) {
  return "policy_files/goal_" + std::to_string(goal);
}

geometry_msgs::Pose planarPose(const mrg::Point2& p, double yaw) {
  geometry_msgs::Pose pose;
  pose.position.x = p.x;
  pose.position.y = p.y;
  pose.orientation.z = std::sin(yaw / 2.0);
  pose.orientation.w = std::cos(yaw / 2.0);
  return pose;
}

multi_robot_guidance::RobotPlacement toMsg(const mrg::RobotEvent& event, const mrg::Graph& graph,
                                           uint32_t episode, const ros::Time& stamp,
                                           const std::string& frame_id) {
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
  if (graph.contains(event.node)) msg.pose = planarPose(graph.position(event.node), event.yaw);
  msg.arrow_angle = mrg::arrowAngle(graph, event.node, event.point_to);
  return msg;
}

multi_robot_guidance::RobotAssignments assignmentsMsg(const mrg::GuidanceTracker& tracker,
                                                      uint32_t episode, const ros::Time& stamp,
                                                      const std::string& frame_id) {
  multi_robot_guidance::RobotAssignments msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame_id;
  msg.episode = episode;
  msg.robots = tracker.robotsAvailable();
  std::vector<mrg::GuideRobot> robots = tracker.robots();
  std::sort(robots.begin(), robots.end(),
            [](const mrg::GuideRobot& a, const mrg::GuideRobot& b) { return a.id < b.id; });
  for (const mrg::GuideRobot& r : robots) {
    const mrg::RobotEvent e{r.point_to == mrg::kNoVertex ? mrg::RobotEvent::Type::Placed
                                                         : mrg::RobotEvent::Type::Pointed,
                            r.id, r.node, r.point_to, r.yaw};
    msg.placements.push_back(toMsg(e, tracker.model().graph(), episode, stamp, frame_id));
  }
  return msg;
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
  msg.track_lost = info.track_lost;
  if (tracker.hasState()) {
    const mrg::State& s = tracker.state();
    msg.cur_node = s.cur_node;
    msg.cur_dir = s.cur_dir;
    msg.vis_robot = s.vis_robot;
    msg.point_to = s.point_to;
    msg.robots_left = s.robots_left;
    msg.at_goal = tracker.atGoal();
    const std::optional<double> expected =
        tracker.policy() ? tracker.policy()->expectedRemainingDistance(s) : std::nullopt;
    msg.expected_distance = expected.value_or(std::numeric_limits<double>::quiet_NaN());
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
