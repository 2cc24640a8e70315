// Test node of guidance_controller.test: a scripted person walks fixed routes past the running
// guidance controllers (one with the value-iteration policy from policy_solver's files, one with
// the heuristic), publishing PersonLocation and waiting for each GuidanceState echo, and checks
// that every placement and arrow the controller publishes is exactly what the policy gives for
// the MDP state of that moment (computed here from the core: the policy file, Alg. 1), that the
// published state is that state, that the robots not yet released are the ones the state has,
// and that bad locations are answered without changing anything.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "multi_robot_guidance/GuidanceState.h"
#include "multi_robot_guidance/PersonLocation.h"
#include "multi_robot_guidance/RobotPlacement.h"
#include "multi_robot_guidance/StartEpisode.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

using multi_robot_guidance::GuidanceState;
using multi_robot_guidance::PersonLocation;
using multi_robot_guidance::RobotPlacement;
using namespace mrg;

namespace {

double g_timeout = 15.0;  // s per wait

// One controller under test, in its own namespace.
class ControllerClient {
 public:
  ControllerClient(const std::string& ns, const Graph* graph) : nh_(ns), graph_(graph) {
    location_pub_ = nh_.advertise<PersonLocation>("person_location", 10);
    pose_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("person_pose", 10);
    placement_sub_ = nh_.subscribe("robot_placements", 100, &ControllerClient::onPlacement, this);
    state_sub_ = nh_.subscribe("guidance_controller/guidance_state", 10, &ControllerClient::onState, this);
    marker_sub_ = nh_.subscribe("guidance_controller/markers", 10, &ControllerClient::onMarkers, this);
    start_client_ = nh_.serviceClient<multi_robot_guidance::StartEpisode>("guidance_controller/start_episode");
  }

  ~ControllerClient() {
    // Blocks until callbacks in progress have finished.
    placement_sub_.shutdown();
    state_sub_.shutdown();
    marker_sub_.shutdown();
  }
  ControllerClient(const ControllerClient&) = delete;
  ControllerClient& operator=(const ControllerClient&) = delete;

  bool waitForController() {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while (ros::ok() && ros::WallTime::now() < deadline) {
      // robot_placements is not latched: our subscriptions must be connected before an
      // episode starts, or its first placements are missed.
      if (location_pub_.getNumSubscribers() > 0 && pose_pub_.getNumSubscribers() > 0 &&
          placement_sub_.getNumPublishers() > 0 &&
          state_sub_.getNumPublishers() > 0 && marker_sub_.getNumPublishers() > 0 &&
          start_client_.exists()) {
        return true;
      }
      ros::WallDuration(0.05).sleep();
    }
    return false;
  }

  multi_robot_guidance::StartEpisode::Response start(int goal, int robots, int start_node, int start_dir) {
    multi_robot_guidance::StartEpisode srv;
    srv.request.goal = goal;
    srv.request.robots = robots;
    srv.request.start_node = start_node;
    srv.request.start_dir = start_dir;
    EXPECT_TRUE(start_client_.call(srv)) << "start_episode call failed";
    return srv.response;
  }

  // The state with locations_processed == `processed` of `episode` (0: the start state), after
  // all the placements it follows from have arrived.
  std::optional<GuidanceState> waitForState(uint32_t episode, uint32_t processed) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(g_timeout);
    const bool ok = cv_.wait_until(lock, deadline, [&] {
      auto it = states_.find(episode);
      if (it == states_.end() || it->second.locations_processed != processed) return false;
      return events_[episode].size() >= it->second.events_published;
    });
    if (!ok) return std::nullopt;
    return states_[episode];
  }

  std::optional<GuidanceState> locate(uint32_t episode, uint32_t seq, VertexId node,
                                      std::optional<double> yaw = std::nullopt) {
    PersonLocation msg;
    msg.header.stamp = ros::Time::now();
    msg.header.frame_id = "map";
    msg.seq_in_episode = seq;
    msg.node = node;
    if (graph_ && graph_->contains(node)) {
      msg.pose.position.x = graph_->position(node).x;
      msg.pose.position.y = graph_->position(node).y;
    }
    if (yaw) {
      msg.pose.orientation.z = std::sin(*yaw / 2);
      msg.pose.orientation.w = std::cos(*yaw / 2);
    }
    location_pub_.publish(msg);
    auto state = waitForState(episode, seq + 1);
    if (state) {
      EXPECT_EQ(state->location_seq, seq);
    }
    return state;
  }

  // Waits until the latest marker array shows `robots` robot markers (namespace "robots"),
  // starts with DELETEALL and has the goal at `goal` and a person marker; false on time-out.
  bool waitForMarkers(size_t robots, const Point2& goal) {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(g_timeout);
    return cv_.wait_until(lock, deadline, [&] {
      if (markers_.markers.empty() ||
          markers_.markers.front().action != visualization_msgs::Marker::DELETEALL) {
        return false;
      }
      size_t n = 0;
      bool goal_ok = false, person = false;
      for (const auto& m : markers_.markers) {
        if (m.ns == "robots") ++n;
        if (m.ns == "person") person = true;
        if (m.ns == "goal") {
          goal_ok = std::abs(m.pose.position.x - goal.x) < 1e-6 && std::abs(m.pose.position.y - goal.y) < 1e-6;
        }
      }
      return n == robots && goal_ok && person;
    });
  }

  void publishPose(const Point2& p, double yaw, const std::string& frame) {
    geometry_msgs::PoseStamped pose;
    pose.header.stamp = ros::Time::now();
    pose.header.frame_id = frame;
    pose.pose.position.x = p.x;
    pose.pose.position.y = p.y;
    pose.pose.orientation.z = std::sin(yaw / 2);
    pose.pose.orientation.w = std::cos(yaw / 2);
    pose_pub_.publish(pose);
  }

  std::optional<GuidanceState> latestState() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (states_.empty()) return std::nullopt;
    return states_.rbegin()->second;
  }

  std::vector<RobotPlacement> events(uint32_t episode) {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_[episode];
  }

 private:
  void onPlacement(const RobotPlacement::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    events_[msg->episode].push_back(*msg);
    cv_.notify_all();
  }
  void onMarkers(const visualization_msgs::MarkerArray::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    markers_ = *msg;
    cv_.notify_all();
  }
  void onState(const GuidanceState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    states_[msg->episode] = *msg;
    cv_.notify_all();
  }

  // The data the callbacks touch is declared before the subscribers, so that it is destroyed
  // after them (the destructor also shuts them down first: a callback still running on the
  // spinner's threads must not meet a destroyed mutex).
  std::mutex mutex_;
  std::condition_variable cv_;
  std::map<uint32_t, std::vector<RobotPlacement>> events_;
  std::map<uint32_t, GuidanceState> states_;
  visualization_msgs::MarkerArray markers_;
  ros::NodeHandle nh_;
  const Graph* graph_;
  ros::Publisher location_pub_, pose_pub_;
  ros::Subscriber placement_sub_, state_sub_, marker_sub_;
  ros::ServiceClient start_client_;
};

// What the controller must do, computed from the core alone: the MDP state, the placements and
// arrows the policy gives (with the robot ids they must carry) and which robots stand where.
class ExpectedEpisode {
 public:
  ExpectedEpisode(const GuidanceModel& model, const Policy& policy, int robots)
      : model_(model), policy_(policy), robots_(robots) {}

  // Placements / arrows (type, robot id, node, target) as the controller must publish them.
  struct Change {
    uint8_t event;
    int robot_id;
    int node;
    int point_to;
    bool operator==(const Change& o) const {
      return event == o.event && robot_id == o.robot_id && node == o.node && point_to == o.point_to;
    }
  };

  std::vector<Change> begin(VertexId start, DirectionBin dir) {
    s_ = model_.startState(start, dir, robots_);
    return act();
  }
  std::vector<Change> move(VertexId next) {
    s_ = model_.moveTo(s_, next);
    // Reaching the tracked robot makes it the robot at the person's node; the one there before
    // has been passed.
    at_person_ = s_.point_to == kPointUnassigned ? tracked_ : -1;
    if (s_.vis_robot == kNoVertex) tracked_ = -1;
    return act();
  }
  const State& state() const { return s_; }
  bool atGoal() const { return s_.cur_node == policy_.goal(); }
  // robot id -> node of the robots the state says are placed and not passed / lost.
  std::map<int, int> standing() const {
    std::map<int, int> out;
    if (atGoal()) return out;
    if (s_.point_to != kPointNone && at_person_ >= 0) out[at_person_] = s_.cur_node;
    if (s_.vis_robot != kNoVertex && tracked_ >= 0) out[tracked_] = s_.vis_robot;
    return out;
  }

 private:
  std::vector<Change> act() {
    std::vector<Change> out;
    for (int i = 0; i < 2 * robots_ + 2 && !atGoal(); ++i) {
      const Action a = policy_.act(s_);
      if (a.type == ActionType::Wait) break;
      if (a.type == ActionType::PlaceRobot) {
        const int id = next_id_++;
        if (a.target == s_.cur_node) at_person_ = id; else tracked_ = id;
        out.push_back({RobotPlacement::PLACED, id, a.target, -1});
      } else {
        out.push_back({RobotPlacement::POINTED, at_person_, s_.cur_node, a.target});
      }
      s_ = model_.applyDeterministic(s_, a);
    }
    return out;
  }

  const GuidanceModel& model_;
  const Policy& policy_;
  int robots_;
  State s_;
  int next_id_ = 0;
  int at_person_ = -1;
  int tracked_ = -1;
};

std::ostream& operator<<(std::ostream& out, const ExpectedEpisode::Change& c) {
  return out << "{event " << int(c.event) << ", robot " << c.robot_id << ", node " << c.node
             << ", point_to " << c.point_to << "}";
}

// Checks one step: the events published since the last one (placements and arrows exactly as
// expected, releases only of robots standing), the state, and the robots left standing.
class StepChecker {
 public:
  StepChecker(ControllerClient& client, uint32_t episode, const Policy& policy)
      : client_(client), episode_(episode), policy_(policy) {}

  void check(const std::optional<GuidanceState>& state, const ExpectedEpisode& expected,
             const std::vector<ExpectedEpisode::Change>& changes, const std::string& what) {
    ASSERT_TRUE(state.has_value()) << what << ": no guidance_state echo within " << g_timeout << " s";
    const std::vector<RobotPlacement> all = client_.events(episode_);
    ASSERT_GE(all.size(), state->events_published) << what;
    std::vector<ExpectedEpisode::Change> got;
    for (size_t i = seen_; i < state->events_published; ++i) {
      const RobotPlacement& e = all[i];
      if (e.event == RobotPlacement::RELEASED) {
        EXPECT_TRUE(standing_.count(e.robot_id)) << what << ": released robot " << e.robot_id
                                                 << " that was not standing";
        standing_.erase(e.robot_id);
      } else {
        got.push_back({e.event, e.robot_id, e.node, e.point_to});
        if (e.event == RobotPlacement::PLACED) standing_[e.robot_id] = e.node;
      }
    }
    seen_ = state->events_published;
    EXPECT_EQ(got, changes) << what << ": placements differ from the policy's actions";
    total_changes_ += changes.size();

    const State& s = expected.state();
    EXPECT_EQ(state->cur_node, s.cur_node) << what;
    EXPECT_EQ(state->cur_dir, s.cur_dir) << what;
    EXPECT_EQ(state->vis_robot, s.vis_robot) << what;
    EXPECT_EQ(state->point_to, s.point_to) << what;
    EXPECT_EQ(state->robots_left, s.robots_left) << what;
    EXPECT_EQ(state->at_goal, expected.atGoal()) << what;
    EXPECT_EQ(state->active, !expected.atGoal()) << what;
    EXPECT_EQ(state->goal, policy_.goal()) << what;
    EXPECT_EQ(state->policy, policy_.name()) << what;
    if (const auto* vi = dynamic_cast<const ValueIterationPolicy*>(&policy_)) {
      if (!expected.atGoal()) {
        EXPECT_NEAR(state->expected_distance, vi->expectedDistance(s), 1e-6) << what;
      }
    } else {
      EXPECT_TRUE(std::isnan(state->expected_distance)) << what;
    }
    EXPECT_EQ(standing_, expected.standing()) << what << ": robots standing";
  }

  size_t totalChanges() const { return total_changes_; }

 private:
  ControllerClient& client_;
  uint32_t episode_;
  const Policy& policy_;
  size_t seen_ = 0;
  size_t total_changes_ = 0;
  std::map<int, int> standing_;
};

struct Setup {
  std::string map_file, graph_file, solver_ns, fixture_dir;
  int max_robots = 3;
  int robots = 2;
  std::unique_ptr<GuidanceModel> model;
};

Setup& setup() {
  static Setup s;
  return s;
}

std::vector<VertexId> routeWithDetour(const Graph& g, VertexId start, VertexId goal) {
  // The node off the direct way that makes the longest walk start -> it -> goal.
  VertexId detour = kNoVertex;
  double best = -1;
  for (VertexId v = 0; v < static_cast<VertexId>(g.numVertices()); ++v) {
    if (v == start || v == goal) continue;
    const double d = pathDist(g, start, v) + pathDist(g, v, goal);
    if (d > best) {
      best = d;
      detour = v;
    }
  }
  std::vector<VertexId> route = shortestPath(g, start, detour);
  const std::vector<VertexId> back = shortestPath(g, detour, goal);
  route.insert(route.end(), back.begin() + 1, back.end());
  return route;
}

std::shared_ptr<const Policy> viPolicy(VertexId goal) {
  ros::NodeHandle nh;
  std::string file;
  const std::string param = ros::names::append(setup().solver_ns, "policy_files/goal_" + std::to_string(goal));
  if (!nh.getParam(param, file)) {
    ADD_FAILURE() << param << " is not set";
    return nullptr;
  }
  const GuidanceModel& model = *setup().model;
  // Checked against the test's own model: the controller and the solver must have used it too.
  PolicyFileExpectation expected;
  expected.graph_hash = model.graph().hash();
  expected.visibility_hash = visibilityHash(model.visibility());
  expected.model_hash = model.params().hash();
  expected.goal = goal;
  expected.max_robots = model.maxRobots();
  expected.num_states = model.numStates();
  auto solution = std::make_shared<const ValueIterationSolution>(loadPolicyFile(file, expected));
  return std::make_shared<ValueIterationPolicy>(model, solution);
}

// Episode along a fixed route from node 0 to the node furthest from it, through a detour, with
// a location that is no graph node on the way.
void runRouteEpisode(const std::string& ns, const std::string& kind) {
  const GuidanceModel& model = *setup().model;
  const Graph& g = model.graph();
  ControllerClient client(ns, &g);
  ASSERT_TRUE(client.waitForController()) << ns << ": controller not up";
  const VertexId start = 0;
  VertexId goal = 1;
  for (VertexId v = 0; v < static_cast<VertexId>(g.numVertices()); ++v) {
    if (pathDist(g, start, v) > pathDist(g, start, goal)) goal = v;
  }
  const auto response = client.start(goal, setup().robots, start, 0);
  ASSERT_TRUE(response.success) << response.message;
  // The controller has its policy now (solved on demand if it was not precomputed).
  std::shared_ptr<const Policy> policy =
      kind == "vi" ? viPolicy(goal) : std::make_shared<HeuristicPolicy>(model, goal);
  ASSERT_TRUE(policy);
  ExpectedEpisode expected(model, *policy, setup().robots);
  StepChecker checker(client, response.episode, *policy);
  checker.check(client.waitForState(response.episode, 0), expected, expected.begin(start, 0), "start");

  const std::vector<VertexId> route = routeWithDetour(g, start, goal);
  ASSERT_GE(route.size(), 3u);
  uint32_t seq = 0;
  checker.check(client.locate(response.episode, seq++, start), expected, {}, "at the start again");
  for (size_t i = 1; i < route.size() && !expected.atGoal(); ++i) {
    if (i == 2) {
      // Not a graph node: logged, answered, nothing changes.
      checker.check(client.locate(response.episode, seq++, static_cast<VertexId>(g.numVertices()) + 5),
                    expected, {}, "bad node");
    }
    const auto changes = expected.move(route[i]);
    checker.check(client.locate(response.episode, seq++, route[i]), expected, changes,
                  ns + " step " + std::to_string(i) + " to node " + std::to_string(route[i]));
  }
  EXPECT_TRUE(expected.atGoal());
  // After the goal: answered, ignored.
  const auto after = client.locate(response.episode, seq++, route[route.size() - 2]);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->cur_node, goal);
  EXPECT_TRUE(after->at_goal);
  EXPECT_TRUE(client.waitForMarkers(0, g.position(goal))) << "markers after the goal: robots left standing";
  ROS_INFO("scripted_person_check: %s: route of %zu nodes, %zu placements/arrows checked", ns.c_str(),
           route.size(), checker.totalChanges());
  EXPECT_GT(checker.totalChanges(), 0u) << "the route never made the policy act";
}

TEST(GuidanceController, ValueIterationPlacementsFollowThePolicyFile) { runRouteEpisode("vi", "vi"); }

TEST(GuidanceController, HeuristicPlacementsFollowTheHeuristic) { runRouteEpisode("heuristic", "heuristic"); }

// Start taken from the first location (node and pose heading), then a jump to a node that is
// not adjacent (re-synchronised as Alg. 1 would), then the shortest way to a precomputed goal.
TEST(GuidanceController, StartFromLocationAndJump) {
  const GuidanceModel& model = *setup().model;
  const Graph& g = model.graph();
  ControllerClient client("vi", &g);
  ASSERT_TRUE(client.waitForController());
  const VertexId goal = 1;  // precomputed by the solver (~goals)
  const auto response = client.start(goal, setup().robots, kNoVertex, 0);
  ASSERT_TRUE(response.success) << response.message;
  auto policy = viPolicy(goal);
  ASSERT_TRUE(policy);
  ExpectedEpisode expected(model, *policy, setup().robots);
  StepChecker checker(client, response.episode, *policy);
  auto start_state = client.waitForState(response.episode, 0);
  ASSERT_TRUE(start_state);
  EXPECT_EQ(start_state->cur_node, -1);  // not known before the first location
  EXPECT_TRUE(start_state->active);

  // Start at the node furthest from the goal, heading bin 5 (from the pose's yaw).
  VertexId start = 0;
  for (VertexId v = 0; v < static_cast<VertexId>(g.numVertices()); ++v) {
    if (pathDist(g, v, goal) > pathDist(g, start, goal)) start = v;
  }
  uint32_t seq = 0;
  checker.check(client.locate(response.episode, seq++, start, binCenterAngle(5) + 0.05), expected,
                expected.begin(start, 5), "first location");
  EXPECT_TRUE(client.waitForMarkers(expected.standing().size(), g.position(goal)))
      << "markers do not show the " << expected.standing().size() << " robots standing";
  // Jump to the first node that is neither adjacent nor the start nor the goal.
  VertexId jump = kNoVertex;
  for (VertexId v = 0; v < static_cast<VertexId>(g.numVertices()) && jump == kNoVertex; ++v) {
    if (v != start && v != goal && !g.hasEdge(start, v)) jump = v;
  }
  ASSERT_NE(jump, kNoVertex);
  const auto changes = expected.move(jump);
  checker.check(client.locate(response.episode, seq++, jump), expected, changes, "jump");
  const std::vector<VertexId> way = shortestPath(g, jump, goal);
  for (size_t i = 1; i < way.size() && !expected.atGoal(); ++i) {
    const auto step = expected.move(way[i]);
    checker.check(client.locate(response.episode, seq++, way[i]), expected, step,
                  "way step " + std::to_string(i));
  }
  EXPECT_TRUE(expected.atGoal());
}

TEST(GuidanceController, BadStartRequestsAreRefused) {
  ControllerClient client("vi", &setup().model->graph());
  ASSERT_TRUE(client.waitForController());
  const int n = static_cast<int>(setup().model->graph().numVertices());
  EXPECT_FALSE(client.start(n + 3, 1, 0, 0).success);           // goal not in the graph
  EXPECT_FALSE(client.start(1, setup().max_robots + 1, 0, 0).success);  // more robots than solved
  EXPECT_FALSE(client.start(1, 1, n, 0).success);               // start not in the graph
  EXPECT_FALSE(client.start(1, 1, 0, 16).success);              // direction bin
  EXPECT_TRUE(client.start(1, 1, 0, 0).success);                // and it still works
  const auto running = client.start(1, 2, 0, 0);
  ASSERT_TRUE(running.success);
  ASSERT_TRUE(client.waitForState(running.episode, 0));
  // A refused request leaves the running episode alone.
  EXPECT_FALSE(client.start(1, setup().max_robots + 1, 0, 0).success);
  EXPECT_FALSE(client.start(n + 1, 1, 0, 0).success);
  const auto after = client.start(1, 1, 0, 0);
  ASSERT_TRUE(after.success);
  EXPECT_EQ(after.episode, running.episode + 1);  // no episode number used by the refusals
}

// Poses are mapped to graph nodes (PersonTrack) and acted on when the node changes; a pose in
// another frame is ignored without tf.
TEST(GuidanceController, PosesAreMappedToNodes) {
  const GuidanceModel& model = *setup().model;
  const Graph& g = model.graph();
  ControllerClient client("heuristic", &g);
  ASSERT_TRUE(client.waitForController());
  const VertexId goal = 1, a = 0;
  ASSERT_FALSE(g.adjacentNodes(a).empty());
  VertexId b = g.adjacentNodes(a).front();
  if (b == goal) b = g.adjacentNodes(a).back();
  const auto response = client.start(goal, 1, kNoVertex, 0);
  ASSERT_TRUE(response.success) << response.message;
  client.publishPose(g.position(a), binCenterAngle(11), "map");
  auto state = client.waitForState(response.episode, 1);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->cur_node, a);
  EXPECT_EQ(state->cur_dir, 11);  // the first pose's heading starts the episode
  EXPECT_EQ(state->location_seq, 0u);
  client.publishPose(g.position(b), 0.0, "odom");  // other frame, no tf: ignored
  client.publishPose(g.position(b), 0.0, "");      // no frame: taken as the map frame
  state = client.waitForState(response.episode, 2);
  ASSERT_TRUE(state);
  EXPECT_EQ(state->cur_node, b);
  EXPECT_EQ(state->cur_dir, discretizeAngle(nodeAngle(g, a, b)));
  EXPECT_EQ(state->location_seq, 1u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "scripted_person_check");
  ros::NodeHandle pnh("~");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  Setup& s = setup();
  pnh.param<std::string>("map_file", s.map_file, "");
  pnh.param<std::string>("graph_file", s.graph_file, "");
  pnh.param<std::string>("policy_solver_ns", s.solver_ns, "/policy_solver");
  pnh.param<std::string>("fixture_dir", s.fixture_dir, "");
  pnh.param("max_robots", s.max_robots, 3);
  pnh.param("robots", s.robots, 2);
  pnh.param("timeout", g_timeout, 15.0);
  // The solver precomputes at start-up; wait for it to say so.
  ros::NodeHandle nh;
  bool ready = false;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(90.0);
  while (ros::ok() && ros::WallTime::now() < deadline &&
         !(nh.getParam(ros::names::append(s.solver_ns, "ready"), ready) && ready)) {
    ros::WallDuration(0.1).sleep();
  }
  int result = 1;
  if (!ready) {
    ROS_FATAL("scripted_person_check: %s/ready not set within 90 s", s.solver_ns.c_str());
  } else {
    s.model = std::make_unique<GuidanceModel>(loadGraphYaml(s.graph_file), loadMap(s.map_file),
                                              ModelParams::preset("exp1"), s.max_robots);
    result = RUN_ALL_TESTS();
  }
  if (!s.fixture_dir.empty() && s.fixture_dir.rfind("/tmp/", 0) == 0) {
    std::error_code ec;
    std::filesystem::remove_all(s.fixture_dir, ec);
  }
  spinner.stop();
  return result;
}
