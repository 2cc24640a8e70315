// The message and marker conversions of nodes/lib, tested without a ROS master (as
// cartographer_ros tests its msg conversions): maps <-> nav_msgs, graphs and build stages ->
// markers, tracker events and state -> RobotPlacement / GuidanceState, poses -> points and
// direction bins, the live guidance -> markers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <geometry_msgs/Pose.h>
#include <visualization_msgs/MarkerArray.h>

#include "lib/graph_markers.h"
#include "lib/guidance_conversions.h"
#include "lib/guidance_markers.h"
#include "lib/map_conversions.h"
#include "lib/markers.h"
#include "multi_robot_guidance/guidance/guidance_tracker.h"
#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

namespace {

std::vector<const Marker*> markersIn(const MarkerArray& array, const std::string& ns) {
  std::vector<const Marker*> out;
  for (const Marker& m : array.markers) {
    if (m.ns == ns && m.action == Marker::ADD) out.push_back(&m);
  }
  return out;
}

mrg::OccupancyGrid smallGrid() {
  mrg::OccupancyGrid g;
  g.width = 4;
  g.height = 3;
  g.resolution = 0.05;
  g.origin_x = -1.65;
  g.origin_y = 2.5;
  g.origin_yaw = 0.75;
  g.data = {0, 100, -1, 0, 0, 0, 50, 100, -1, -1, 0, 0};
  return g;
}

// A free 20 m x 20 m map with a corridor graph 0 - 1 - 2 along x (4 m apart).
struct Corridor {
  Corridor() {
    grid.width = grid.height = 200;
    grid.resolution = 0.1;
    grid.data.assign(200 * 200, mrg::kCellFree);
    for (int i = 0; i < 3; ++i) graph.addVertex(2.0 + 4.0 * i, 10.0);
    graph.addEdge(0, 1);
    graph.addEdge(1, 2);
  }
  mrg::OccupancyGrid grid;
  mrg::Graph graph;
};

geometry_msgs::Pose poseWithYaw(double x, double y, double yaw) {
  geometry_msgs::Pose p;
  p.position.x = x;
  p.position.y = y;
  p.orientation.z = std::sin(yaw / 2);
  p.orientation.w = std::cos(yaw / 2);
  return p;
}

}  // namespace

TEST(GraphMarkers, OneMarkerPerVertexEdgeAndLabelAfterADeleteAll) {
  mrg::Graph g;
  g.addVertex(0.0, 0.0);
  g.addVertex(2.0, 0.0);
  g.addVertex(2.0, 3.0);
  g.addEdge(0, 1);
  g.addEdge(1, 2);
  g.addEdge(0, 2);
  mrg_ros::GraphMarkerOptions options;
  options.frame_id = "world";
  const MarkerArray a = mrg_ros::graphMarkers(g, ros::Time(5.0), options);
  ASSERT_EQ(a.markers.size(), 1u + 3u + 3u + 3u);
  EXPECT_EQ(a.markers[0].action, Marker::DELETEALL);
  const auto edges = markersIn(a, "edges");
  ASSERT_EQ(edges.size(), 3u);
  // Edges in (u, v) order: 0-1, 0-2, 1-2.
  EXPECT_DOUBLE_EQ(edges[1]->points[1].x, 2.0);
  EXPECT_DOUBLE_EQ(edges[1]->points[1].y, 3.0);
  EXPECT_EQ(edges[2]->points[0].x, 2.0);
  EXPECT_EQ(edges[2]->points[0].y, 0.0);
  for (const Marker& m : a.markers) EXPECT_EQ(m.header.frame_id, "world");
  EXPECT_EQ(markersIn(a, "vertices")[2]->pose.position.y, 3.0);
  EXPECT_EQ(markersIn(a, "labels")[2]->text, "2");
}

TEST(GraphMarkers, VoronoiAndCriticalLinesFollowTheOptions) {
  mrg::OccupancyGrid grid;
  grid.width = 4;
  grid.height = 4;
  grid.resolution = 0.5;
  grid.origin_x = -1.0;
  grid.origin_y = 2.0;
  grid.data.assign(16, mrg::kCellFree);
  mrg::GraphBuildResult result;
  result.graph.addVertex(0.0, 3.0);
  mrg::VoronoiPoint vp;
  vp.cell = mrg::Cell{1, 2};
  result.voronoi.push_back(vp);
  mrg::CriticalPoint cp;
  cp.cell = mrg::Cell{2, 2};
  cp.basis = {mrg::Cell{2, 0}, mrg::Cell{2, 3}};
  result.critical_points.push_back(cp);
  mrg_ros::GraphMarkerOptions options;
  MarkerArray a = mrg_ros::buildResultMarkers(grid, result, ros::Time(1.0), options);
  const auto voronoi = markersIn(a, "voronoi");
  ASSERT_EQ(voronoi.size(), 1u);
  ASSERT_EQ(voronoi[0]->points.size(), 1u);
  EXPECT_DOUBLE_EQ(voronoi[0]->points[0].x, -1.0 + 1.5 * 0.5);  // cell centre
  EXPECT_DOUBLE_EQ(voronoi[0]->points[0].y, 2.0 + 2.5 * 0.5);
  const auto lines = markersIn(a, "critical_lines");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]->points.size(), 4u);  // two segments
  options.voronoi = false;
  options.critical_lines = false;
  a = mrg_ros::buildResultMarkers(grid, result, ros::Time(1.0), options);
  EXPECT_TRUE(markersIn(a, "voronoi").empty());
  EXPECT_TRUE(markersIn(a, "critical_lines").empty());
  EXPECT_EQ(markersIn(a, "vertices").size(), 1u);
}

TEST(MapConversions, RoundTripKeepsEverything) {
  const mrg::OccupancyGrid g = smallGrid();
  const ros::Time stamp(12.5);
  const nav_msgs::OccupancyGrid msg = mrg_ros::toOccupancyGridMsg(g, "world", stamp);
  EXPECT_EQ(msg.header.frame_id, "world");
  EXPECT_EQ(msg.header.stamp, stamp);
  EXPECT_EQ(msg.info.map_load_time, stamp);
  EXPECT_EQ(msg.info.width, 4u);
  EXPECT_EQ(msg.info.height, 3u);
  EXPECT_NEAR(msg.info.origin.orientation.z, std::sin(0.375), 1e-12);
  EXPECT_NEAR(msg.info.origin.orientation.w, std::cos(0.375), 1e-12);
  // Row-major from the lower-left cell on both sides.
  EXPECT_EQ(msg.data[static_cast<size_t>(g.index(2, 1))], 50);
  const mrg::OccupancyGrid back = mrg_ros::fromOccupancyGridMsg(msg);
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.height, g.height);
  EXPECT_DOUBLE_EQ(back.resolution, 0.05);  // not the float 0.0500000007
  EXPECT_DOUBLE_EQ(back.origin_x, g.origin_x);
  EXPECT_DOUBLE_EQ(back.origin_y, g.origin_y);
  EXPECT_NEAR(back.origin_yaw, g.origin_yaw, 1e-12);
  EXPECT_EQ(back.data, g.data);
  const nav_msgs::MapMetaData info = mrg_ros::toMapMetaDataMsg(g);
  EXPECT_EQ(info.width, 4u);
  EXPECT_FLOAT_EQ(info.resolution, 0.05f);
}

TEST(MapConversions, InconsistentMessagesAreRejectedWithTheReason) {
  const nav_msgs::OccupancyGrid good = mrg_ros::toOccupancyGridMsg(smallGrid(), "map");
  const auto expectError = [](const nav_msgs::OccupancyGrid& m, const std::string& part) {
    try {
      mrg_ros::fromOccupancyGridMsg(m, "/test_map");
      ADD_FAILURE() << "accepted a message that should fail with '" << part << "'";
    } catch (const mrg_ros::MapMessageError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("/test_map"), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  nav_msgs::OccupancyGrid m = good;
  m.data.pop_back();
  expectError(m, "data has 11 values");
  m = good;
  m.info.resolution = 0.0f;
  expectError(m, "resolution");
  m = good;
  m.info.resolution = std::nanf("");
  expectError(m, "resolution");
  m = good;
  m.info.width = 0;
  m.data.clear();
  expectError(m, "empty map");
  m = good;
  m.info.origin.position.x = std::nan("");
  expectError(m, "not finite");
  m = good;
  m.info.origin.orientation.x = 0.7;
  m.info.origin.orientation.w = 0.7;
  m.info.origin.orientation.z = 0.0;
  expectError(m, "out of the x-y plane");
  // An all-zero quaternion (a default message) is read as no rotation.
  m = good;
  m.info.origin.orientation = geometry_msgs::Quaternion();
  EXPECT_DOUBLE_EQ(mrg_ros::fromOccupancyGridMsg(m).origin_yaw, 0.0);
}

TEST(GuidanceConversions, RobotEventsBecomePlacementMessages) {
  const Corridor c;
  mrg::RobotEvent e;
  e.robot_id = 3;
  e.type = mrg::RobotEvent::Type::Pointed;
  e.node = 1;
  e.point_to = 2;
  e.yaw = M_PI / 2;
  const auto msg = mrg_ros::toMsg(e, c.graph, 12, ros::Time(4.0), "world");
  EXPECT_EQ(msg.header.frame_id, "world");
  EXPECT_EQ(msg.header.stamp, ros::Time(4.0));
  EXPECT_EQ(msg.episode, 12u);
  EXPECT_EQ(msg.robot_id, 3);
  EXPECT_EQ(msg.event, multi_robot_guidance::RobotPlacement::POINTED);
  EXPECT_EQ(msg.node, 1);
  EXPECT_EQ(msg.point_to, 2);
  // The pose of node 1 (6, 10) facing +y, the arrow along +x towards node 2.
  EXPECT_DOUBLE_EQ(msg.pose.position.x, 6.0);
  EXPECT_DOUBLE_EQ(msg.pose.position.y, 10.0);
  EXPECT_NEAR(2.0 * std::atan2(msg.pose.orientation.z, msg.pose.orientation.w), M_PI / 2, 1e-12);
  EXPECT_NEAR(msg.arrow_angle, 0.0, 1e-12);
  e.type = mrg::RobotEvent::Type::Released;
  e.point_to = mrg::kNoVertex;
  const auto released = mrg_ros::toMsg(e, c.graph, 1, ros::Time(1.0), "map");
  EXPECT_EQ(released.event, multi_robot_guidance::RobotPlacement::RELEASED);
  EXPECT_TRUE(std::isnan(released.arrow_angle));
}

// Places one robot at node 2 and one at the person's node 0 (with an arrow to 1) at the start.
class PlaceTwo : public mrg::Policy {
 public:
  mrg::Action act(const mrg::State& s) const override {
    if (s.point_to == mrg::kPointUnassigned) return {mrg::ActionType::DirectHuman, 1};
    if (s.cur_node == 0 && s.robots_left == 2) return {mrg::ActionType::PlaceRobot, 2};
    if (s.cur_node == 0 && s.robots_left == 1) return {mrg::ActionType::PlaceRobot, 0};
    return {};
  }
  std::string name() const override { return "place-two"; }
  mrg::VertexId goal() const override { return 2; }
};

TEST(GuidanceConversions, AssignmentsListThePlacedRobotsWithTheirPoses) {
  const Corridor c;
  const mrg::GuidanceModel model(c.graph, c.grid, mrg::ModelParams{}, 2);
  mrg::GuidanceTracker tracker(model);
  EXPECT_TRUE(mrg_ros::assignmentsMsg(tracker, 0, ros::Time(1.0), "map").placements.empty());
  tracker.start(std::make_shared<PlaceTwo>(), 2, 0, 0);
  ASSERT_EQ(tracker.robots().size(), 2u);
  const auto msg = mrg_ros::assignmentsMsg(tracker, 5, ros::Time(1.0), "map");
  EXPECT_EQ(msg.episode, 5u);
  EXPECT_EQ(msg.robots, 2);
  ASSERT_EQ(msg.placements.size(), tracker.robots().size());
  for (size_t i = 0; i < msg.placements.size(); ++i) {
    const auto& p = msg.placements[i];
    const mrg::GuideRobot& r = tracker.robots()[i];
    EXPECT_EQ(p.robot_id, r.id);
    EXPECT_EQ(p.node, r.node);
    EXPECT_EQ(p.event, r.point_to == mrg::kNoVertex ? multi_robot_guidance::RobotPlacement::PLACED
                                                    : multi_robot_guidance::RobotPlacement::POINTED);
    EXPECT_DOUBLE_EQ(p.pose.position.x, c.graph.position(r.node).x);
    // Both face -x: the one ahead towards the person at node 0, the one at node 0 against the
    // person's heading +x.
    EXPECT_NEAR(std::fabs(2.0 * std::atan2(p.pose.orientation.z, p.pose.orientation.w)), M_PI, 1e-9);
  }
  EXPECT_EQ(msg.placements[0].event, multi_robot_guidance::RobotPlacement::PLACED);
  EXPECT_EQ(msg.placements[1].event, multi_robot_guidance::RobotPlacement::POINTED);
  EXPECT_NEAR(msg.placements[1].arrow_angle, 0.0, 1e-12);
  tracker.stop();
  EXPECT_TRUE(mrg_ros::assignmentsMsg(tracker, 5, ros::Time(2.0), "map").placements.empty());
}

TEST(GuidanceConversions, PosesGivePointsAndDirectionBins) {
  const geometry_msgs::Pose east = poseWithYaw(1.5, -2.0, 0.0);
  EXPECT_DOUBLE_EQ(mrg_ros::toPoint(east).x, 1.5);
  EXPECT_DOUBLE_EQ(mrg_ros::toPoint(east).y, -2.0);
  EXPECT_EQ(mrg_ros::directionFromPose(east), 0);
  EXPECT_EQ(mrg_ros::directionFromPose(poseWithYaw(0, 0, M_PI / 2)), 4);
  EXPECT_EQ(mrg_ros::directionFromPose(poseWithYaw(0, 0, -M_PI / 4)), 14);
  geometry_msgs::Pose scaled = poseWithYaw(0, 0, M_PI);
  scaled.orientation.z *= 3.0;  // unnormalised: the same yaw
  scaled.orientation.w *= 3.0;
  EXPECT_EQ(mrg_ros::directionFromPose(scaled), 8);
  EXPECT_FALSE(mrg_ros::directionFromPose(geometry_msgs::Pose()).has_value());
  geometry_msgs::Pose nan_pose = east;
  nan_pose.orientation.w = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(mrg_ros::directionFromPose(nan_pose).has_value());
}

TEST(GuidanceConversions, StateCarriesTheExpectedDistanceOnlyWhereThePolicyKnowsIt) {
  const Corridor c;
  const mrg::GuidanceModel model(c.graph, c.grid, mrg::ModelParams{}, 1);
  mrg::GuidanceTracker tracker(model);
  mrg_ros::GuidanceStateInfo info;
  info.episode = 2;
  // Before any episode: no node, NaN distance.
  auto msg = mrg_ros::toMsg(tracker, info, ros::Time(1.0), "map");
  EXPECT_EQ(msg.cur_node, mrg::kNoVertex);
  EXPECT_TRUE(std::isnan(msg.expected_distance));

  auto heuristic = std::make_shared<mrg::HeuristicPolicy>(model, 2);
  tracker.start(heuristic, 1, 0, 0);
  msg = mrg_ros::toMsg(tracker, info, ros::Time(1.0), "map");
  EXPECT_EQ(msg.episode, 2u);
  EXPECT_EQ(msg.cur_node, 0);
  EXPECT_TRUE(std::isnan(msg.expected_distance)) << "the heuristic knows no expected distance";

  auto solution = std::make_shared<const mrg::ValueIterationSolution>(
      mrg::solveValueIteration(model, 2, mrg::ValueIterationParams{}));
  auto vi = std::make_shared<mrg::ValueIterationPolicy>(model, solution);
  tracker.start(vi, 1, 0, 0);
  msg = mrg_ros::toMsg(tracker, info, ros::Time(1.0), "map");
  ASSERT_FALSE(std::isnan(msg.expected_distance));
  EXPECT_NEAR(msg.expected_distance, vi->expectedDistance(tracker.state()), 1e-9);
  EXPECT_GE(msg.expected_distance, 8.0 - 1e-6);  // at least the 8 m to the goal
}

TEST(GuidanceMarkers, RobotsArrowsPersonAndGoal) {
  const Corridor c;
  const mrg::GuidanceModel model(c.graph, c.grid, mrg::ModelParams{}, 2);
  mrg::GuidanceTracker tracker(model);
  auto solution = std::make_shared<const mrg::ValueIterationSolution>(
      mrg::solveValueIteration(model, 2, mrg::ValueIterationParams{}));
  tracker.start(std::make_shared<mrg::ValueIterationPolicy>(model, solution), 2, 0, 0);
  mrg_ros::GuidanceMarkerOptions options;
  options.frame_id = "world";
  const MarkerArray a =
      mrg_ros::guidanceMarkers(tracker, mrg::Point2{3.0, 10.5}, ros::Time(2.0), options);
  ASSERT_FALSE(a.markers.empty());
  EXPECT_EQ(a.markers[0].action, Marker::DELETEALL);
  EXPECT_EQ(markersIn(a, "robots").size(), tracker.robots().size());
  const auto person = markersIn(a, "person");
  ASSERT_EQ(person.size(), 1u);
  EXPECT_DOUBLE_EQ(person[0]->pose.position.x, 3.0);  // where the person is, not the node
  const auto goal = markersIn(a, "goal");
  ASSERT_EQ(goal.size(), 1u);
  EXPECT_DOUBLE_EQ(goal[0]->pose.position.x, 10.0);
  for (const Marker* arrow : markersIn(a, "arrows")) {
    ASSERT_EQ(arrow->points.size(), 2u);
    const double len = std::hypot(arrow->points[1].x - arrow->points[0].x,
                                  arrow->points[1].y - arrow->points[0].y);
    EXPECT_LE(len, options.arrow_length + 1e-9);
  }
  for (const Marker& m : a.markers) EXPECT_EQ(m.header.frame_id, "world");
  // Robot ids beside the robots; the person above any robot (one stands at the person's node);
  // robots not in the vertices' red.
  mrg::GuidanceTracker two(model);
  two.start(std::make_shared<PlaceTwo>(), 2, 0, 0);
  const MarkerArray b = mrg_ros::guidanceMarkers(two, std::nullopt, ros::Time(2.0), options);
  const auto ids = markersIn(b, "robot_ids");
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_EQ(ids[0]->text, "R0");
  EXPECT_EQ(ids[1]->text, "R1");
  const Marker* drawn = markersIn(b, "person").at(0);
  EXPECT_GT(drawn->pose.position.z - drawn->scale.z / 2, options.robot_height);
  const MarkerArray graph = mrg_ros::graphMarkers(c.graph, ros::Time(2.0));
  const Marker* vertex = markersIn(graph, "vertices").at(0);
  ASSERT_EQ(markersIn(b, "robots").size(), 2u);
  for (const Marker* robot : markersIn(b, "robots")) {
    EXPECT_GT(std::fabs(robot->color.r - vertex->color.r) + std::fabs(robot->color.b - vertex->color.b), 0.5);
  }
  // Without a position the person is drawn at its node.
  const MarkerArray at_node = mrg_ros::guidanceMarkers(tracker, std::nullopt, ros::Time(2.0));
  EXPECT_DOUBLE_EQ(markersIn(at_node, "person")[0]->pose.position.x, 2.0);
}

TEST(Markers, SizesGrowWithTheMapBeyondFiftyMetres) {
  mrg::OccupancyGrid grid;
  grid.width = 500;
  grid.height = 200;
  grid.resolution = 0.1;  // 50 m x 20 m: the project maps' size, defaults kept
  EXPECT_DOUBLE_EQ(mrg_ros::markerScaleFor(grid), 1.0);
  grid.width = 2100;  // 210 m
  EXPECT_DOUBLE_EQ(mrg_ros::markerScaleFor(grid), 4.2);
  const mrg_ros::GuidanceMarkerOptions g = mrg_ros::GuidanceMarkerOptions{}.scaled(2.0);
  EXPECT_DOUBLE_EQ(g.arrow_length, 2.0 * mrg_ros::GuidanceMarkerOptions{}.arrow_length);
  EXPECT_DOUBLE_EQ(g.label_height, 2.0 * mrg_ros::GuidanceMarkerOptions{}.label_height);
  EXPECT_EQ(g.frame_id, "map");
  const mrg_ros::GraphMarkerOptions v = mrg_ros::GraphMarkerOptions{}.scaled(3.0);
  EXPECT_DOUBLE_EQ(v.vertex_diameter, 3.0 * mrg_ros::GraphMarkerOptions{}.vertex_diameter);
  EXPECT_DOUBLE_EQ(v.label_height, 3.0 * mrg_ros::GraphMarkerOptions{}.label_height);
}
