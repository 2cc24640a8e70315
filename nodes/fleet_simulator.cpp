// fleet_simulator: N simulated fleet robots and, optionally, the simulated person they guide.
// Each robot i lives in the namespace robot_i: a move_base action server (a goal is a graph
// vertex; the robot drives there along shortest paths at ~robot_speed with the core's
// FleetDomain::advanceRobot, waits there until a new goal or a cancel, then returns to its
// background tasks, drawn from ~task_seed as in the batch evaluator), odom, tf map ->
// robot_i/base_link, status (task and goal), its screen (set_screen, shown on screen and as
// markers), and the fault services abort_goal and set_alive. The person (~person) walks the
// graph at ~person_speed by the fleet human model: on their own, in the direction of an arrow
// shown by a robot at their node, or with a robot whose screen says "follow me";
// ~start_instance runs the batch evaluator's instance i of a seed, and ~fixed_step with
// ~hold_for_controller makes simulated time the batch's (actions take none). Parameters,
// topics and services: docs/fleet.md ("ROS nodes").
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>

#include <actionlib/server/simple_action_server.h>
#include <actionlib_msgs/GoalID.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "lib/fleet_setup.h"
#include "lib/graph_markers.h"
#include "lib/markers.h"
#include "lib/node_help.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/EpisodeResult.h"
#include "multi_robot_guidance/FleetGuidanceState.h"
#include "multi_robot_guidance/FleetRobotStatus.h"
#include "multi_robot_guidance/PersonLocation.h"
#include "multi_robot_guidance/RobotScreen.h"
#include "multi_robot_guidance/SetRobotScreen.h"
#include "multi_robot_guidance/StartEpisode.h"
#include "multi_robot_guidance/StartFleetInstance.h"
#include "multi_robot_guidance/StartSimulatedEpisode.h"
#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/fleet/fleet_experiment.h"
#include "multi_robot_guidance/graph/direction.h"

namespace {

using Screen = multi_robot_guidance::RobotScreen;
using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

struct SimRobot {
  int id = 0;
  mrg::RobotState state;
  bool alive = true;
  bool goal_active = false;  // a move_base goal is being driven to (help_node is its vertex)
  Screen screen;
  double yaw = 0.0;
  std::unique_ptr<MoveBaseServer> server;
  ros::Publisher odom_pub, status_pub, screen_pub;
  ros::Subscriber cancel_sub;
  ros::ServiceServer screen_srv, abort_srv, alive_srv;
};

// Starting: an instance is being set up (~start_instance); WaitingForEcho: at a node, waiting
// for the controller's answer; Walking: on an edge.
enum class PersonPhase { Idle, Starting, WaitingForEcho, Walking };

class FleetSimulatorNode {
 public:
  FleetSimulatorNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(std::move(nh)), pnh_(std::move(pnh)) {}

  bool start() {
    try {
      mrg_ros::NodeParams params(pnh_);
      world_ = mrg_ros::loadFleetWorld(params);
      frame_id_ = params.string("frame_id", "map");
      rate_ = params.number("rate", 20.0, 1.0, 1000.0);
      publish_clock_ = params.boolean("publish_clock", false);
      time_scale_ = params.number("time_scale", 1.0, 0.01, 1000.0);
      fixed_step_ = params.boolean("fixed_step", false);
      hold_ = params.boolean("hold_for_controller", false);
      hold_timeout_ = params.number("hold_timeout", 1.0, 0.0, 1e6);
      if ((fixed_step_ || hold_) && !publish_clock_) {
        throw mrg_ros::paramError(pnh_, fixed_step_ ? "fixed_step" : "hold_for_controller",
                                  "needs ~publish_clock true (this node must own simulated time)");
      }
      goal_tolerance_ = params.number("goal_tolerance", 0.5, 0.0, 1e6);
      simulate_person_ = params.boolean("person", true);
      person_seed_ = static_cast<uint64_t>(params.integer("person_seed", 0, 0, 1 << 30));
      person_frame_ = params.string("person_frame", "person");
      controller_ns_ = params.string("controller_ns", "/fleet_controller");
      resend_period_ = params.number("resend_period", 1.0, 0.01, 1e6);
      echo_timeout_ = params.number("echo_timeout", 30.0, 0.1, 1e6);
      params.warnUnknown();
      domain_ = std::make_unique<mrg::FleetDomain>(world_.graph, world_.visibility, world_.params, world_.home_bases);
      task_seed_ = world_.task_seed;
    } catch (const std::exception& e) {
      ROS_FATAL("fleet_simulator: %s", e.what());
      return false;
    }
    if (publish_clock_) {
      clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 1);
      sim_time_ = ros::Time(1.0);
      publishClock();
    }
    const mrg::FleetState start = domain_->startState(0, 0, 0, -1, world_.task_seed);
    robots_.resize(world_.home_bases.size());
    for (size_t i = 0; i < robots_.size(); ++i) setUpRobot(static_cast<int>(i), start.robots[i]);
    markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1);
    graph_markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("graph_markers", 1, /*latch=*/true);
    {
      mrg_ros::GraphMarkerOptions options;
      options.frame_id = frame_id_;
      graph_markers_pub_.publish(mrg_ros::graphMarkers(world_.graph, ros::Time::now(), options));
    }
    if (simulate_person_) {
      location_pub_ = nh_.advertise<multi_robot_guidance::PersonLocation>("person_location", 50);
      result_pub_ = pnh_.advertise<multi_robot_guidance::EpisodeResult>("episode_result", 1, /*latch=*/true);
      state_sub_ = nh_.subscribe(ros::names::append(controller_ns_, "state"), 10,
                                 &FleetSimulatorNode::onControllerState, this, ros::TransportHints().tcpNoDelay());
      // On a queue of its own: it calls the controller, which may call this node's services.
      ros::NodeHandle start_nh(pnh_);
      start_nh.setCallbackQueue(&start_queue_);
      start_srv_ = start_nh.advertiseService("start_episode", &FleetSimulatorNode::onStartEpisode, this);
      instance_srv_ = start_nh.advertiseService("start_instance", &FleetSimulatorNode::onStartInstance, this);
      start_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &start_queue_);
      start_spinner_->start();
    }
    last_wall_ = ros::WallTime::now();
    timer_ = nh_.createWallTimer(ros::WallDuration(1.0 / rate_), &FleetSimulatorNode::onTick, this);
    ROS_INFO("fleet_simulator: %zu robots (home bases %s), %zu vertices, robot speed %.2f m/s%s",
             robots_.size(), homesText().c_str(), world_.graph.numVertices(), world_.params.robot_speed,
             publish_clock_ ? (", publishing /clock at " + std::to_string(time_scale_) + "x").c_str() : "");
    return true;
  }

 private:
  std::string homesText() const {
    std::string s;
    for (mrg::VertexId h : world_.home_bases) s += (s.empty() ? "" : ",") + std::to_string(h);
    return s;
  }

  void setUpRobot(int i, const mrg::RobotState& initial) {
    SimRobot& r = robots_[static_cast<size_t>(i)];
    r.id = i;
    r.state = initial;
    r.screen.mode = Screen::NONE;
    r.screen.toward = -1;
    ros::NodeHandle rnh(nh_, mrg_ros::robotName(i));
    r.odom_pub = rnh.advertise<nav_msgs::Odometry>("odom", 10);
    r.status_pub = rnh.advertise<multi_robot_guidance::FleetRobotStatus>("status", 10, /*latch=*/true);
    r.screen_pub = rnh.advertise<Screen>("screen", 1, /*latch=*/true);
    using ScreenReq = multi_robot_guidance::SetRobotScreen::Request;
    using ScreenRes = multi_robot_guidance::SetRobotScreen::Response;
    r.screen_srv = rnh.advertiseService<ScreenReq, ScreenRes>(
        "set_screen", boost::function<bool(ScreenReq&, ScreenRes&)>(
                          [this, i](ScreenReq& req, ScreenRes& res) { return onSetScreen(i, req, res); }));
    r.abort_srv = rnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "abort_goal", boost::function<bool(std_srvs::Trigger::Request&, std_srvs::Trigger::Response&)>(
                          [this, i](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
                            return onAbort(i, res);
                          }));
    r.alive_srv = rnh.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
        "set_alive", boost::function<bool(std_srvs::SetBool::Request&, std_srvs::SetBool::Response&)>(
                         [this, i](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
                           return onSetAlive(i, req, res);
                         }));
    // A cancel of a goal already reached releases the robot to its tasks (an active goal's
    // cancel comes as a preempt).
    r.cancel_sub = rnh.subscribe<actionlib_msgs::GoalID>(
        "move_base/cancel", 10, boost::function<void(const actionlib_msgs::GoalID::ConstPtr&)>(
                                    [this, i](const actionlib_msgs::GoalID::ConstPtr&) { release(i, "cancelled"); }));
    r.server = std::make_unique<MoveBaseServer>(rnh, "move_base", false);
    r.server->registerGoalCallback([this, i]() { onGoal(i); });
    r.server->registerPreemptCallback([this, i]() { onPreempt(i); });
    r.server->start();
    publishScreen(r);
  }

  // ---- move_base -------------------------------------------------------------------------------
  void onGoal(int i) {
    std::lock_guard<std::mutex> lock(mutex_);
    SimRobot& r = robots_[static_cast<size_t>(i)];
    const auto goal = r.server->acceptNewGoal();
    const mrg::Point2 p{goal->target_pose.pose.position.x, goal->target_pose.pose.position.y};
    const std::string& frame = goal->target_pose.header.frame_id;
    const mrg::VertexId v = mrg::nearestVertex(world_.graph, p);
    const mrg::Point2 vp = world_.graph.position(v);
    std::string why;
    if (!frame.empty() && frame != frame_id_) {
      why = "target_pose in frame '" + frame + "', expected '" + frame_id_ + "'";
    } else if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      why = "target_pose is not finite";
    } else if (std::hypot(p.x - vp.x, p.y - vp.y) > goal_tolerance_) {
      why = "target (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ") is farther than ~goal_tolerance from every graph vertex";
    } else if (!r.alive) {
      why = "robot is not alive (set_alive false)";
    } else if (!std::isfinite(domain_->robotDistance(r.state, v))) {
      why = "vertex " + std::to_string(v) + " cannot be reached from where the robot is";
    }
    if (!why.empty()) {
      ROS_WARN("fleet_simulator: %s: goal aborted: %s", mrg_ros::robotName(i).c_str(), why.c_str());
      r.state.help_node = mrg::kNoVertex;
      r.goal_active = false;
      r.server->setAborted(move_base_msgs::MoveBaseResult(), why);
      return;
    }
    r.state.help_node = v;
    r.goal_active = true;
    ROS_INFO("fleet_simulator: %s: goal vertex %d", mrg_ros::robotName(i).c_str(), v);
  }

  void onPreempt(int i) {
    std::lock_guard<std::mutex> lock(mutex_);
    SimRobot& r = robots_[static_cast<size_t>(i)];
    if (r.server->isActive()) r.server->setPreempted();
    r.goal_active = false;
    r.state.help_node = mrg::kNoVertex;
  }

  void release(int i, const char* why) {
    std::lock_guard<std::mutex> lock(mutex_);
    SimRobot& r = robots_[static_cast<size_t>(i)];
    if (r.goal_active) return;
    if (r.state.help_node != mrg::kNoVertex) {
      ROS_INFO("fleet_simulator: %s: %s, back to its task at %d", mrg_ros::robotName(i).c_str(), why,
               r.state.task_node);
    }
    r.state.help_node = mrg::kNoVertex;
  }

  bool onAbort(int i, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    SimRobot& r = robots_[static_cast<size_t>(i)];
    if (!r.server->isActive()) {
      res.success = false;
      res.message = mrg_ros::robotName(i) + " has no active goal";
      return true;
    }
    r.server->setAborted(move_base_msgs::MoveBaseResult(), "aborted on request (abort_goal)");
    r.goal_active = false;
    r.state.help_node = mrg::kNoVertex;
    res.success = true;
    res.message = mrg_ros::robotName(i) + ": goal aborted";
    ROS_WARN("fleet_simulator: %s", res.message.c_str());
    return true;
  }

  bool onSetAlive(int i, std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    SimRobot& r = robots_[static_cast<size_t>(i)];
    r.alive = req.data;
    if (!r.alive && r.server->isActive()) r.server->setAborted(move_base_msgs::MoveBaseResult(), "robot died");
    if (!r.alive) r.goal_active = false;
    res.success = true;
    res.message = mrg_ros::robotName(i) + (r.alive ? " alive" : " dead: no tf, odom or status, stands still");
    ROS_WARN("fleet_simulator: %s", res.message.c_str());
    return true;
  }

  bool onSetScreen(int i, multi_robot_guidance::SetRobotScreen::Request& req,
                   multi_robot_guidance::SetRobotScreen::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    SimRobot& r = robots_[static_cast<size_t>(i)];
    const Screen& s = req.screen;
    if (s.mode > Screen::FOLLOW_ME || (s.mode != Screen::NONE && !world_.graph.contains(s.toward)) ||
        !std::isfinite(s.angle)) {
      res.success = false;
      res.message = "bad screen: mode " + std::to_string(s.mode) + ", toward " + std::to_string(s.toward);
      ROS_ERROR("fleet_simulator: %s set_screen: %s", mrg_ros::robotName(i).c_str(), res.message.c_str());
      return true;
    }
    r.screen = s;
    if (s.mode == Screen::NONE) r.screen.toward = -1;
    publishScreen(r);
    res.success = true;
    return true;
  }

  void publishScreen(SimRobot& r) {
    r.screen.header.stamp = ros::Time::now();
    r.screen.header.frame_id = mrg_ros::robotName(r.id) + "/base_link";
    r.screen_pub.publish(r.screen);
  }

  // ---- the step ----------------------------------------------------------------------------------
  void publishClock() {
    rosgraph_msgs::Clock c;
    c.clock = sim_time_;
    clock_pub_.publish(c);
  }

  // Simulated time stands still (~hold_for_controller) while an instance is set up and while the
  // person waits at a node for the controller's answer, as the batch evaluator's actions take
  // no time.
  bool holding() const {
    return hold_ && simulate_person_ && (phase_ == PersonPhase::Starting || phase_ == PersonPhase::WaitingForEcho);
  }

  void onTick(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now_wall = ros::WallTime::now();
    double dt = fixed_step_ ? time_scale_ / rate_ : (now_wall - last_wall_).toSec() * time_scale_;
    last_wall_ = now_wall;
    if (holding()) {
      if (phase_ == PersonPhase::WaitingForEcho) checkEcho();
      if (holding()) return;
    }
    // A fixed step ends where the person reaches the end of their edge (an event of the batch
    // evaluator's time), so the arrival time is not rounded up to a step.
    if (fixed_step_ && simulate_person_ && phase_ == PersonPhase::Walking) dt = std::min(dt, personTimeLeft());
    if (publish_clock_) {
      sim_time_ += ros::Duration(dt);
      publishClock();
    } else {
      const ros::Time now = ros::Time::now();
      dt = last_time_.isZero() ? 0.0 : (now - last_time_).toSec();
      last_time_ = now;
    }
    if (dt <= 0.0) return;
    const ros::Time stamp = publish_clock_ ? sim_time_ : ros::Time::now();
    std::vector<geometry_msgs::TransformStamped> transforms;
    moveRobots(dt, stamp, transforms);
    if (simulate_person_) stepPerson(dt, stamp, transforms);
    tf_.sendTransform(transforms);
    if (++tick_ % std::max(1, static_cast<int>(rate_ / 5.0)) == 0) publishMarkers(stamp);
  }

  // Moves every live robot dt seconds (dt 0: publishes where they stand), with its tf, odom,
  // status and move_base feedback or result.
  void moveRobots(double dt, const ros::Time& stamp, std::vector<geometry_msgs::TransformStamped>& transforms) {
    for (SimRobot& r : robots_) {
      if (!r.alive) continue;
      const mrg::Point2 before = mrg::robotPosition(world_.graph, r.state);
      // As the batch evaluator's WAIT (FleetDomain::stepRobot): a robot with a help node loses
      // its task's utility for the delay.
      mrg::FleetStep step;
      step.duration = dt;
      utility_loss_ += domain_->stepRobot(r.state, r.id, step, /*led=*/false, task_seed_);
      const mrg::Point2 after = mrg::robotPosition(world_.graph, r.state);
      const double moved = std::hypot(after.x - before.x, after.y - before.y);
      if (moved > 1e-9) r.yaw = std::atan2(after.y - before.y, after.x - before.x);
      if (r.goal_active && r.state.atNode() && r.state.from == r.state.help_node) {
        r.goal_active = false;
        if (r.server->isActive()) r.server->setSucceeded();
        ROS_INFO("fleet_simulator: %s: arrived at %d", mrg_ros::robotName(r.id).c_str(), r.state.help_node);
      } else if (r.goal_active && r.server->isActive()) {
        move_base_msgs::MoveBaseFeedback fb;
        fb.base_position.header.frame_id = frame_id_;
        fb.base_position.header.stamp = stamp;
        fb.base_position.pose = mrg_ros::planarPose(after, r.yaw);
        r.server->publishFeedback(fb);
      }
      const std::string child = mrg_ros::robotName(r.id) + "/base_link";
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = frame_id_;
      t.child_frame_id = child;
      const geometry_msgs::Pose pose = mrg_ros::planarPose(after, r.yaw);
      t.transform.translation.x = pose.position.x;
      t.transform.translation.y = pose.position.y;
      t.transform.rotation = pose.orientation;
      transforms.push_back(t);
      nav_msgs::Odometry odom;
      odom.header = t.header;
      odom.child_frame_id = child;
      odom.pose.pose = pose;
      odom.twist.twist.linear.x = dt > 0.0 ? moved / dt : 0.0;
      r.odom_pub.publish(odom);
      publishStatus(r, stamp);
    }
  }

  void publishStatus(const SimRobot& r, const ros::Time& stamp) {
    multi_robot_guidance::FleetRobotStatus s;
    s.header.stamp = stamp;
    s.header.frame_id = frame_id_;
    s.robot = r.id;
    s.node = r.state.atNode() ? r.state.from : -1;
    s.from = r.state.from;
    s.to = r.state.to;
    s.progress = r.state.progress;
    s.home = r.state.home;
    s.task_node = r.state.task_node;
    s.task_time_left = r.state.task_time_left;
    s.task_utility = r.state.task_utility;
    s.task_count = r.state.task_count;
    s.goal_node = r.state.help_node;
    r.status_pub.publish(s);
  }

  // ---- the person ------------------------------------------------------------------------------
  bool onStartEpisode(multi_robot_guidance::StartSimulatedEpisode::Request& req,
                      multi_robot_guidance::StartSimulatedEpisode::Response& res) {
    if (!world_.graph.contains(req.start_node) || !world_.graph.contains(req.goal)) {
      res.success = false;
      res.message = "start_node and goal must be vertices of the graph (0.." +
                    std::to_string(world_.graph.numVertices() - 1) + ")";
      return true;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      phase_ = PersonPhase::Idle;
    }
    const uint32_t episode = startControllerEpisode(req.start_node, req.start_dir, req.goal, req.robots, res.message);
    if (episode == 0) {
      res.success = false;
      return true;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    startPerson(episode, req.start_node, req.start_node, req.goal, req.start_dir, req.robots,
                mrg::splitmix64(person_seed_ ^ mrg::splitmix64(episode)));
    res.success = true;
    res.episode = episode_;
    res.message = "episode " + std::to_string(episode_) + ": person at " + std::to_string(req.start_node) +
                  ", goal " + std::to_string(req.goal);
    ROS_INFO("fleet_simulator: %s", res.message.c_str());
    return true;
  }

  // Instance `instance` of randomFleetInstances(graph, home bases, ..., seed), as evaluate_fleet
  // runs it: every robot back at its home base with its first task of the instance's task seed,
  // the assigned robot sent to the start, the person at the start having come from the
  // instance's previous node, drawing their moves from the instance's person seed.
  bool onStartInstance(multi_robot_guidance::StartFleetInstance::Request& req,
                       multi_robot_guidance::StartFleetInstance::Response& res) {
    if (req.instance < 0) {
      res.success = false;
      res.message = "instance must be >= 0, got " + std::to_string(req.instance);
      return true;
    }
    mrg::FleetInstance inst;
    mrg::FleetState start;
    try {
      inst = mrg::randomFleetInstances(world_.graph, world_.home_bases, req.instance + 1, req.seed).back();
      start = domain_->startState(inst.start, inst.prev, inst.goal, inst.assigned, inst.task_seed);
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      return true;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      phase_ = PersonPhase::Starting;
      task_seed_ = inst.task_seed;
      for (SimRobot& r : robots_) {
        if (r.server->isActive()) r.server->setAborted(move_base_msgs::MoveBaseResult(), "fleet reset to an instance");
        r.goal_active = false;
        r.state = start.robots[static_cast<size_t>(r.id)];
        r.yaw = 0.0;
        r.screen.mode = Screen::NONE;
        r.screen.toward = -1;
        publishScreen(r);
      }
      // The robots' new places, stamped after every earlier tf (tf drops a repeated stamp).
      if (publish_clock_) sim_time_ += ros::Duration(0.001);
      const ros::Time stamp = publish_clock_ ? sim_time_ : ros::Time::now();
      std::vector<geometry_msgs::TransformStamped> transforms;
      moveRobots(0.0, stamp, transforms);
      tf_.sendTransform(transforms);
      if (publish_clock_) publishClock();
    }
    // Lets tf and the status reach the controller before it plans the first location.
    ros::WallDuration(0.05).sleep();
    const int dir = mrg::discretizeAngle(mrg_ros::headingYaw(world_.graph, inst.prev, inst.start));
    const uint32_t episode = startControllerEpisode(inst.start, dir, inst.goal, 0, res.message);
    std::lock_guard<std::mutex> lock(mutex_);
    if (episode == 0) {
      phase_ = PersonPhase::Idle;
      res.success = false;
      return true;
    }
    startPerson(episode, inst.start, inst.prev, inst.goal, dir, 0, inst.person_seed);
    res.success = true;
    res.episode = episode;
    res.start_node = inst.start;
    res.prev_node = inst.prev;
    res.goal = inst.goal;
    res.assigned = inst.assigned;
    res.shortest_time = domain_->pathDistance(inst.start, inst.goal) / world_.params.person_speed;
    res.message = "episode " + std::to_string(episode) + ": instance " + std::to_string(req.instance) + " of seed " +
                  std::to_string(req.seed) + ", person at " + std::to_string(inst.start) + " from " +
                  std::to_string(inst.prev) + ", goal " + std::to_string(inst.goal) + ", " +
                  mrg_ros::robotName(inst.assigned) + " with them";
    ROS_INFO("fleet_simulator: %s", res.message.c_str());
    return true;
  }

  // Calls the controller's start_episode; its episode, or 0 with `message` saying why not.
  uint32_t startControllerEpisode(int start, int dir, int goal, int robots, std::string& message) {
    const std::string service = ros::names::append(controller_ns_, "start_episode");
    if (!ros::service::waitForService(service, ros::Duration(10.0))) {
      message = "the controller's " + service + " is not available";
      return 0;
    }
    multi_robot_guidance::StartEpisode srv;
    srv.request.goal = goal;
    srv.request.robots = robots;
    srv.request.start_node = start;
    srv.request.start_dir = dir;
    if (!ros::service::call(service, srv) || !srv.response.success) {
      message = "calling " + service + " failed: " + srv.response.message;
      return 0;
    }
    return srv.response.episode;
  }

  // With the lock held: the person at `start` (coming from `prev`; == start: no heading) starts
  // episode `episode` by publishing their first location.
  void startPerson(uint32_t episode, int start, int prev, int goal, int dir, int robots, uint64_t seed) {
    episode_ = episode;
    rng_.seed(seed);
    person_ = mrg::PersonState{};
    person_.node = start;
    person_.prev_node = prev;
    person_yaw_ = mrg_ros::headingYaw(world_.graph, prev, start);
    goal_ = goal;
    start_ = start;
    start_dir_ = dir;
    robots_asked_ = robots;
    seq_ = 0;
    steps_ = 0;
    walked_ = 0.0;
    utility_loss_ = 0.0;
    publishLocation();
  }

  void publishLocation() {
    multi_robot_guidance::PersonLocation loc;
    loc.header.stamp = publish_clock_ ? sim_time_ : ros::Time::now();
    loc.header.frame_id = frame_id_;
    loc.seq_in_episode = seq_;
    loc.node = person_.node;
    loc.pose = mrg_ros::planarPose(world_.graph.position(person_.node), person_yaw_);
    // The first location carries the heading (the controller takes the node behind it as the
    // one the person came from); a zero quaternion says there is none.
    if (seq_ == 0 && person_.prev_node == person_.node) loc.pose.orientation = geometry_msgs::Quaternion();
    location_pub_.publish(loc);
    phase_ = PersonPhase::WaitingForEcho;
    sent_wall_ = first_sent_wall_ = ros::WallTime::now();
  }

  void onControllerState(const multi_robot_guidance::FleetGuidanceState::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_state_ = *msg;
    have_state_ = true;
  }

  void finishEpisode(bool reached) {
    multi_robot_guidance::EpisodeResult r;
    r.header.stamp = publish_clock_ ? sim_time_ : ros::Time::now();
    r.episode = episode_;
    r.start_node = start_;
    r.start_dir = start_dir_;
    r.goal = goal_;
    r.robots = robots_asked_;
    r.reached_goal = reached;
    r.distance = walked_;
    r.steps = steps_;
    r.utility_loss = utility_loss_;
    result_pub_.publish(r);
    phase_ = PersonPhase::Idle;
    ROS_INFO("fleet_simulator: episode %u over: %s after %d steps, %.1f m, utility lost %.1f", episode_,
             reached ? "goal reached" : "not reached", steps_, walked_, utility_loss_);
  }

  // What the person sees at their node: a robot standing there showing "follow me" (led) or an
  // arrow (directed), else nothing.
  void perceive() {
    person_.assistance = mrg::Assistance::None;
    person_.assisting_robot = -1;
    person_.toward = mrg::kNoVertex;
    const auto& adj = world_.graph.adjacentNodes(person_.node);
    for (int pass = 0; pass < 2; ++pass) {
      const uint8_t mode = pass == 0 ? Screen::FOLLOW_ME : Screen::ARROW;
      for (const SimRobot& r : robots_) {
        // At the person's node, or (its goal already received) just leaving it.
        if (!r.alive || r.state.from != person_.node || r.screen.mode != mode) continue;
        if (std::find(adj.begin(), adj.end(), r.screen.toward) == adj.end()) continue;
        person_.assistance = pass == 0 ? mrg::Assistance::Led : mrg::Assistance::Directed;
        person_.assisting_robot = r.id;
        person_.toward = r.screen.toward;
        return;
      }
    }
  }

  // The robots the controller's state sends somewhere have their goals (or stand there), and
  // those it released have their cancels: what the controller did for the last location has
  // arrived (goals and cancels travel on topics of their own, after the state may have).
  bool controllerActionsArrived() const {
    const size_t n = std::min(last_state_.robots.size(), last_state_.help_nodes.size());
    for (size_t k = 0; k < n; ++k) {
      const int id = last_state_.robots[k];
      if (id < 0 || static_cast<size_t>(id) >= robots_.size()) continue;
      const SimRobot& r = robots_[static_cast<size_t>(id)];
      const mrg::VertexId h = last_state_.help_nodes[k];
      if (!r.alive) continue;
      if (h >= 0 && r.state.help_node != h && !(r.state.atNode() && r.state.from == h)) return false;
      if (h < 0 && r.state.help_node != mrg::kNoVertex && !r.goal_active && r.screen.mode == Screen::NONE) return false;
    }
    return true;
  }

  // The person at a node: has the controller answered? Then perceive and choose the next node.
  void checkEcho() {
    const ros::WallTime now = ros::WallTime::now();
    // The state start_episode publishes (location_seq 0, no decision yet) answers no location.
    if (have_state_ && last_state_.episode == episode_ && last_state_.location_seq >= seq_ &&
        (seq_ > 0 || last_state_.decisions > 0 || !last_state_.active)) {
      if (!last_state_.active) {
        finishEpisode(person_.node == goal_);
        return;
      }
      if (hold_ && !controllerActionsArrived()) {
        if (echo_wall_.isZero()) echo_wall_ = now;
        if ((now - echo_wall_).toSec() <= hold_timeout_) return;
        ROS_WARN("fleet_simulator: the goals and cancels of the controller's answer to location %u have not all "
                 "arrived within ~hold_timeout; walking on", seq_);
      }
      echo_wall_ = ros::WallTime();
      perceive();
      // As the batch evaluator (FleetDomain::personMove): one draw per move that is not led.
      next_ = person_.assistance == mrg::Assistance::Led ? person_.toward
                                                          : domain_->sampleNext(person_, mrg::uniformUnit(rng_));
      progress_ = 0.0;
      phase_ = PersonPhase::Walking;
    } else if ((now - first_sent_wall_).toSec() > echo_timeout_) {
        ROS_ERROR("fleet_simulator: no answer from the controller to location %u within ~echo_timeout; "
                  "episode abandoned", seq_);
        finishEpisode(false);
    } else if ((now - sent_wall_).toSec() > resend_period_) {
      const ros::WallTime first = first_sent_wall_;
      publishLocation();
      first_sent_wall_ = first;
    }
  }

  double personSpeed() const {
    return person_.assistance == mrg::Assistance::Led ? std::min(world_.params.person_speed, world_.params.robot_speed)
                                                      : world_.params.person_speed;
  }

  // Seconds the walking person needs to the end of their edge (at least 1 us).
  double personTimeLeft() const {
    return std::max(1e-6, (mrg::euclidDist(world_.graph, person_.node, next_) - progress_) / personSpeed());
  }

  void stepPerson(double dt, const ros::Time& stamp, std::vector<geometry_msgs::TransformStamped>& transforms) {
    if (phase_ == PersonPhase::WaitingForEcho) checkEcho();
    if (!world_.graph.contains(person_.node)) return;  // no episode yet
    mrg::Point2 at = world_.graph.position(person_.node);
    if (phase_ == PersonPhase::Walking) {
      const double len = mrg::euclidDist(world_.graph, person_.node, next_);
      const bool led = person_.assistance == mrg::Assistance::Led;
      const double speed = personSpeed();
      double limit = len;
      if (led) {
        // Walks with the leader: never ahead of it on this edge, and waits while it has not left.
        const mrg::RobotState& leader = robots_[static_cast<size_t>(person_.assisting_robot)].state;
        if (leader.atNode() && leader.from == person_.node) limit = 0.0;
        else if (!leader.atNode() && leader.from == person_.node && leader.to == next_) limit = leader.progress;
      }
      progress_ = std::min({progress_ + dt * speed, limit, len});
      const mrg::Point2 a = world_.graph.position(person_.node), b = world_.graph.position(next_);
      person_yaw_ = std::atan2(b.y - a.y, b.x - a.x);
      const double f = len > 0.0 ? progress_ / len : 1.0;
      at = mrg::Point2{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
      if (progress_ >= len - 1e-9) {
        walked_ += len;
        ++steps_;
        mrg::FleetDomain::finishPersonMove(person_, next_);
        ++seq_;
        publishLocation();
      }
    }
    {
      geometry_msgs::TransformStamped t;
      t.header.stamp = stamp;
      t.header.frame_id = frame_id_;
      t.child_frame_id = person_frame_;
      const geometry_msgs::Pose pose = mrg_ros::planarPose(at, person_yaw_);
      t.transform.translation.x = pose.position.x;
      t.transform.translation.y = pose.position.y;
      t.transform.rotation = pose.orientation;
      transforms.push_back(t);
      person_point_ = at;
    }
  }

  // ---- markers ---------------------------------------------------------------------------------
  // Marker sizes grow with the building (a fortieth of the graph's larger extent, at least
  // 0.5 m), so robots, screens and the person stay visible in rviz's view fitted to the map.
  double markerUnit() const {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (size_t v = 0; v < world_.graph.numVertices(); ++v) {
      const mrg::Point2 p = world_.graph.position(static_cast<mrg::VertexId>(v));
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
    return std::max(0.5, std::max(x1 - x0, y1 - y0) / 40.0);
  }

  // Namespaces (rviz/fleet.rviz lists them): fleet_robots (bodies: blue on their tasks, orange
  // sent to help, grey dead), fleet_labels (name, screen, help or task node), fleet_destinations
  // (a line to the help node, orange, or to the task node, blue), fleet_screens (ARROW as an
  // arrow, FOLLOW_ME as a ring), fleet_person, fleet_goal.
  void publishMarkers(const ros::Time& stamp) {
    if (marker_unit_ <= 0.0) marker_unit_ = markerUnit();
    const double u = marker_unit_;
    using Marker = visualization_msgs::Marker;
    visualization_msgs::MarkerArray array;
    array.markers.push_back(mrg_ros::deleteAllMarker(frame_id_, stamp));
    int id = 0;
    const auto orange = mrg_ros::colour(1.0f, 0.5f, 0.0f), blue = mrg_ros::colour(0.2f, 0.5f, 1.0f);
    for (const SimRobot& r : robots_) {
      const mrg::Point2 p = mrg::robotPosition(world_.graph, r.state);
      const bool helping = r.state.help_node != mrg::kNoVertex;
      auto body = mrg_ros::makeMarker(frame_id_, "fleet_robots", id++, Marker::CYLINDER, stamp);
      body.pose.position = mrg_ros::point(p.x, p.y, 0.5 * u);
      body.scale.x = body.scale.y = u;
      body.scale.z = u;
      body.color = r.alive ? (helping ? orange : blue) : mrg_ros::colour(0.4f, 0.4f, 0.4f);
      array.markers.push_back(body);
      auto text = mrg_ros::makeMarker(frame_id_, "fleet_labels", id++, Marker::TEXT_VIEW_FACING, stamp);
      text.pose.position = mrg_ros::point(p.x, p.y + 1.1 * u, 1.5 * u);
      text.scale.z = 0.9 * u;
      text.color = mrg_ros::colour(1.0f, 1.0f, 1.0f);
      std::string label = mrg_ros::robotName(r.id);
      if (!r.alive) label += " (dead)";
      if (r.screen.mode == Screen::FOLLOW_ME) label += ": follow me";
      if (r.screen.mode == Screen::ARROW) label += ": arrow";
      label += helping ? " -> " + std::to_string(r.state.help_node) : " task " + std::to_string(r.state.task_node);
      text.text = label;
      array.markers.push_back(text);
      const mrg::VertexId dest = mrg::FleetDomain::destination(r.state);
      if (r.alive && world_.graph.contains(dest)) {
        auto line = mrg_ros::makeMarker(frame_id_, "fleet_destinations", id++, Marker::LINE_LIST, stamp);
        const mrg::Point2 d = world_.graph.position(dest);
        line.points.push_back(mrg_ros::point(p.x, p.y, 0.2 * u));
        line.points.push_back(mrg_ros::point(d.x, d.y, 0.2 * u));
        line.scale.x = (helping ? 0.25 : 0.12) * u;
        line.color = helping ? orange : blue;
        line.color.a = 0.8f;
        array.markers.push_back(line);
      }
      if (r.screen.mode == Screen::ARROW) {
        auto arrow = mrg_ros::makeMarker(frame_id_, "fleet_screens", id++, Marker::ARROW, stamp);
        arrow.points.push_back(mrg_ros::point(p.x, p.y, 1.2 * u));
        arrow.points.push_back(mrg_ros::point(p.x + 2.5 * u * std::cos(r.screen.angle),
                                              p.y + 2.5 * u * std::sin(r.screen.angle), 1.2 * u));
        arrow.scale.x = 0.3 * u;
        arrow.scale.y = 0.7 * u;
        arrow.scale.z = 0.7 * u;
        arrow.color = mrg_ros::colour(1.0f, 1.0f, 0.0f);
        array.markers.push_back(arrow);
      } else if (r.screen.mode == Screen::FOLLOW_ME) {
        auto ring = mrg_ros::makeMarker(frame_id_, "fleet_screens", id++, Marker::LINE_STRIP, stamp);
        for (int k = 0; k <= 24; ++k) {
          const double a = 2.0 * M_PI * k / 24.0;
          ring.points.push_back(mrg_ros::point(p.x + 0.9 * u * std::cos(a), p.y + 0.9 * u * std::sin(a), 1.1 * u));
        }
        ring.scale.x = 0.2 * u;
        ring.color = mrg_ros::colour(1.0f, 1.0f, 0.0f);
        array.markers.push_back(ring);
      }
    }
    if (simulate_person_ && episode_ > 0) {
      auto person = mrg_ros::makeMarker(frame_id_, "fleet_person", id++, Marker::SPHERE, stamp);
      // Above the robots (a led person walks where their robot is), so a top-down view shows both.
      person.pose.position = mrg_ros::point(person_point_.x, person_point_.y, 2.0 * u);
      person.scale.x = person.scale.y = person.scale.z = 0.9 * u;
      person.color = mrg_ros::colour(0.1f, 0.9f, 0.1f);
      array.markers.push_back(person);
      auto goal = mrg_ros::makeMarker(frame_id_, "fleet_goal", id++, Marker::CUBE, stamp);
      const mrg::Point2 g = world_.graph.position(goal_);
      goal.pose.position = mrg_ros::point(g.x, g.y, 0.1 * u);
      goal.scale.x = goal.scale.y = 1.5 * u;
      goal.scale.z = 0.2 * u;
      goal.color = mrg_ros::colour(1.0f, 0.0f, 0.0f, 0.8f);
      array.markers.push_back(goal);
      auto label = mrg_ros::makeMarker(frame_id_, "fleet_goal", id++, Marker::TEXT_VIEW_FACING, stamp);
      label.pose.position = mrg_ros::point(g.x, g.y - 1.3 * u, 1.5 * u);
      label.scale.z = 0.9 * u;
      label.color = mrg_ros::colour(1.0f, 0.3f, 0.3f);
      label.text = "goal " + std::to_string(goal_);
      array.markers.push_back(label);
    }
    markers_pub_.publish(array);
  }

  ros::NodeHandle nh_, pnh_;
  mrg_ros::FleetWorld world_;
  std::unique_ptr<mrg::FleetDomain> domain_;
  std::string frame_id_, person_frame_, controller_ns_;
  double rate_ = 20.0, time_scale_ = 1.0, goal_tolerance_ = 0.5, resend_period_ = 1.0, echo_timeout_ = 30.0;
  double hold_timeout_ = 1.0, marker_unit_ = 0.0;
  bool publish_clock_ = false, simulate_person_ = true, fixed_step_ = false, hold_ = false;
  uint64_t task_seed_ = 0;  // of the robots' tasks: ~task_seed, or the instance's (~start_instance)
  uint64_t person_seed_ = 0;
  std::vector<SimRobot> robots_;
  std::mutex mutex_;
  ros::Time sim_time_, last_time_;
  ros::WallTime last_wall_;
  uint64_t tick_ = 0;
  ros::Publisher clock_pub_, markers_pub_, graph_markers_pub_, location_pub_, result_pub_;
  ros::Subscriber state_sub_;
  ros::ServiceServer start_srv_, instance_srv_;
  ros::CallbackQueue start_queue_;
  std::unique_ptr<ros::AsyncSpinner> start_spinner_;
  ros::WallTimer timer_;
  tf2_ros::TransformBroadcaster tf_;
  // The person.
  PersonPhase phase_ = PersonPhase::Idle;
  mrg::PersonState person_;
  mrg::VertexId next_ = mrg::kNoVertex, goal_ = mrg::kNoVertex, start_ = mrg::kNoVertex;
  int start_dir_ = 0, robots_asked_ = 0, steps_ = 0;
  double progress_ = 0.0, walked_ = 0.0, person_yaw_ = 0.0;
  double utility_loss_ = 0.0;  // the robots' tasks lost in this episode (EpisodeResult.utility_loss)
  mrg::Point2 person_point_{0.0, 0.0};
  uint32_t episode_ = 0, seq_ = 0;
  std::mt19937_64 rng_;
  ros::WallTime sent_wall_, first_sent_wall_, echo_wall_;
  multi_robot_guidance::FleetGuidanceState last_state_;
  bool have_state_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "fleet_simulator",
                                "Simulates fleet robots (robot_i/move_base, odom, tf, status, screen) "
                                "doing background tasks over the graph, and a person who follows "
                                "their screens (~start_episode, or evaluate_fleet's instance i of a "
                                "seed: ~start_instance).")) {
    return 0;
  }
  ros::init(argc, argv, "fleet_simulator");
  FleetSimulatorNode node{ros::NodeHandle(), ros::NodeHandle("~")};
  if (!node.start()) return 1;
  ros::spin();
  return 0;
}
