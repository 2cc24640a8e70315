// fleet_controller: guides a person with a fleet of robots online. At each of the person's
// locations (PersonLocation on graph nodes) it builds the fleet state from the robots' tf poses
// (robot_i/base_link) and task reports (robot_i/status), asks the planner (~planner:
// single_robot, heuristic or uct) for actions until WAIT, and carries them out: ASSIGN and LEAD
// as move_base goals (robot_i/move_base), DIRECT and LEAD on the robot's screen
// (robot_i/set_screen), RELEASE as a cancel (a robot showing its screen keeps it until the person
// has left the node: their tf ~person_frame). A goal that is aborted, preempted by someone else
// or late, and a robot whose tf stops for ~robot_timeout (taken out of the fleet), make it
// replan; each is logged and counted in ~state. Parameters, topics and services: docs/fleet.md.
#include <cmath>
#include <memory>
#include <set>

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "lib/fleet_setup.h"
#include "lib/node_help.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/FleetDecision.h"
#include "multi_robot_guidance/FleetGuidanceState.h"
#include "multi_robot_guidance/FleetRobotStatus.h"
#include "multi_robot_guidance/PersonLocation.h"
#include "multi_robot_guidance/RobotScreen.h"
#include "multi_robot_guidance/SetRobotScreen.h"
#include "multi_robot_guidance/StartEpisode.h"
#include "multi_robot_guidance/experiment/experiment.h"
#include "multi_robot_guidance/fleet/fleet_planners.h"

namespace {

using Screen = multi_robot_guidance::RobotScreen;
using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

struct FleetRobot {
  int id = 0;
  mrg::VertexId home = mrg::kNoVertex;
  bool in_fleet = true;
  std::unique_ptr<MoveBaseClient> client;
  ros::ServiceClient screen_client;
  ros::Subscriber status_sub;
  multi_robot_guidance::FleetRobotStatus status;
  bool have_status = false;
  mrg::VertexId help_node = mrg::kNoVertex;  // where the controller sent it
  mrg::VertexId goal_node = mrg::kNoVertex;  // its move_base goal in flight (kNoVertex: none)
  ros::Time goal_deadline;
  uint8_t screen = Screen::NONE;
  uint64_t goal_serial = 0;  // which goal the done callback belongs to
  bool pending_release = false;  // released while showing its screen: leaves once the person has left
  ros::Time released_at;         // when it was released (~screen_hold_max counts from here)
  ros::Time first_missing;       // when tf was first found missing (zero: seen)
};

class FleetControllerNode {
 public:
  FleetControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(std::move(nh)), pnh_(std::move(pnh)) {}

  bool start() {
    try {
      mrg_ros::NodeParams params(pnh_);
      world_ = mrg_ros::loadFleetWorld(params);
      planner_kind_ = params.string("planner", "uct");
      if (planner_kind_ != "single_robot" && planner_kind_ != "heuristic" && planner_kind_ != "uct") {
        throw mrg_ros::paramError(pnh_, "planner", "expected single_robot, heuristic or uct, got \"" + planner_kind_ + "\"");
      }
      uct_.rollouts = 1000;
      params.fields(uct_.fields());
      seed_ = static_cast<uint64_t>(params.integer("seed", 0, 0, 1 << 30));
      frame_id_ = params.string("frame_id", "map");
      robot_timeout_ = params.number("robot_timeout", 2.0, 0.05, 1e6);
      node_tolerance_ = params.number("node_tolerance", 0.3, 0.0, 1e6);
      late_factor_ = params.number("late_factor", 2.0, 1.0, 1e6);
      late_margin_ = params.number("late_margin", 5.0, 0.0, 1e6);
      server_timeout_ = params.number("server_timeout", 10.0, 0.0, 1e6);
      check_rate_ = params.number("check_rate", 10.0, 0.1, 1000.0);
      person_frame_ = params.string("person_frame", "person");
      screen_hold_max_ = params.number("screen_hold_max", 10.0, -1e6, 1e6);
      departure_radius_ = params.number("departure_radius", 1.0, 0.0, 1e6);
      params.warnUnknown();
    } catch (const std::exception& e) {
      ROS_FATAL("fleet_controller: %s", e.what());
      return false;
    }
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    robots_.resize(world_.home_bases.size());
    for (size_t i = 0; i < robots_.size(); ++i) {
      FleetRobot& r = robots_[i];
      r.id = static_cast<int>(i);
      r.home = world_.home_bases[i];
      const std::string ns = mrg_ros::robotName(r.id);
      r.client = std::make_unique<MoveBaseClient>(nh_, ns + "/move_base", /*spin_thread=*/false);
      r.screen_client = nh_.serviceClient<multi_robot_guidance::SetRobotScreen>(ns + "/set_screen", /*persistent=*/false);
      r.status_sub = nh_.subscribe<multi_robot_guidance::FleetRobotStatus>(
          ns + "/status", 10, boost::function<void(const multi_robot_guidance::FleetRobotStatus::ConstPtr&)>(
                                  [this, i](const multi_robot_guidance::FleetRobotStatus::ConstPtr& m) {
                                    robots_[i].status = *m;
                                    robots_[i].have_status = true;
                                  }));
    }
    // Goals sent before a client has connected to its server are lost (they would only show as
    // late): wait for the servers first (the spinner runs already, see main()).
    // In wall time: simulated time may run hundreds of times faster, or not yet at all.
    const ros::WallTime server_deadline = ros::WallTime::now() + ros::WallDuration(server_timeout_);
    for (FleetRobot& r : robots_) {
      while (!r.client->isServerConnected() && ros::WallTime::now() < server_deadline && ros::ok()) {
        ros::WallDuration(0.01).sleep();
      }
      if (!r.client->isServerConnected()) {
        ROS_WARN("fleet_controller: %s/move_base not connected within ~server_timeout (%.1f s); goals to it "
                 "may be lost (and then replanned as late)", mrg_ros::robotName(r.id).c_str(), server_timeout_);
      }
    }
    rebuildDomain();
    state_pub_ = pnh_.advertise<multi_robot_guidance::FleetGuidanceState>("state", 1, /*latch=*/true);
    decision_pub_ = pnh_.advertise<multi_robot_guidance::FleetDecision>("decisions", 100);
    location_sub_ = nh_.subscribe("person_location", 50, &FleetControllerNode::onLocation, this,
                                  ros::TransportHints().tcpNoDelay());
    start_srv_ = pnh_.advertiseService("start_episode", &FleetControllerNode::onStartEpisode, this);
    stop_srv_ = pnh_.advertiseService("stop_episode", &FleetControllerNode::onStopEpisode, this);
    check_timer_ = nh_.createTimer(ros::Duration(1.0 / check_rate_), &FleetControllerNode::onCheck, this);
    ROS_INFO("fleet_controller: %s planner, %zu robots, %zu vertices", planner_kind_.c_str(), robots_.size(),
             world_.graph.numVertices());
    publishState();
    return true;
  }

 private:
  // The domain and planner over the robots still in the fleet (domain robot k = active_[k]).
  void rebuildDomain() {
    active_.clear();
    std::vector<mrg::VertexId> homes;
    for (const FleetRobot& r : robots_) {
      if (!r.in_fleet) continue;
      active_.push_back(r.id);
      homes.push_back(r.home);
    }
    planner_.reset();
    domain_.reset();
    if (homes.empty()) return;
    domain_ = std::make_unique<mrg::FleetDomain>(world_.graph, world_.visibility, world_.params, homes);
    if (planner_kind_ == "single_robot") planner_ = std::make_unique<mrg::SingleRobotPlanner>(*domain_);
    else if (planner_kind_ == "heuristic") planner_ = std::make_unique<mrg::HeuristicPlanner>(*domain_);
    else planner_ = std::make_unique<mrg::UctPlanner>(*domain_, uct_, mrg::splitmix64(seed_ ^ episode_));
  }

  // ---- episodes --------------------------------------------------------------------------------
  bool onStartEpisode(multi_robot_guidance::StartEpisode::Request& req,
                      multi_robot_guidance::StartEpisode::Response& res) {
    if (!world_.graph.contains(req.goal) || !world_.graph.contains(req.start_node)) {
      res.success = false;
      res.message = "goal and start_node must be vertices of the graph (0.." +
                    std::to_string(world_.graph.numVertices() - 1) + ")";
      ROS_ERROR("fleet_controller: start_episode: %s", res.message.c_str());
      return true;
    }
    stopEpisode();
    ++episode_;
    rebuildDomain();
    if (!domain_) {
      res.success = false;
      res.message = "no robot is left in the fleet";
      return true;
    }
    planner_->reset();
    goal_ = req.goal;
    person_node_ = req.start_node;
    prev_node_ = req.start_node;
    start_time_ = ros::Time::now();
    active_episode_ = true;
    at_goal_ = capped_ = false;
    decisions_ = replans_ = 0;
    last_replan_.clear();
    location_seq_ = 0;
    decided_any_ = false;
    waited_ = false;
    last_action_ = mrg::FleetAction{};
    released_from_.clear();
    res.success = true;
    res.episode = episode_;
    res.message = "episode " + std::to_string(episode_) + ": goal " + std::to_string(goal_) + ", " +
                  std::to_string(active_.size()) + " robots, " + planner_kind_ + " planner";
    ROS_INFO("fleet_controller: %s", res.message.c_str());
    publishState();
    return true;
  }

  bool onStopEpisode(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    res.success = true;
    res.message = active_episode_ ? "episode " + std::to_string(episode_) + " stopped" : "no episode running";
    stopEpisode();
    publishState();
    return true;
  }

  void stopEpisode() {
    for (FleetRobot& r : robots_) {
      if (r.help_node != mrg::kNoVertex || r.goal_node != mrg::kNoVertex) releaseRobot(r);
      setScreen(r, Screen::NONE, -1);
    }
    active_episode_ = false;
  }

  // ---- the state -------------------------------------------------------------------------------
  // Where `frame` is in ~frame_id (the latest tf); false when tf has none.
  bool framePoint(const std::string& frame, mrg::Point2& p, ros::Time* stamp = nullptr) {
    try {
      const auto t = tf_buffer_->lookupTransform(frame_id_, frame, ros::Time(0));
      p = mrg::Point2{t.transform.translation.x, t.transform.translation.y};
      if (stamp) *stamp = t.header.stamp;
      return true;
    } catch (const tf2::TransformException&) {
      return false;
    }
  }

  // Where robot r stands (from tf); false when tf has nothing recent.
  bool robotPoint(const FleetRobot& r, mrg::Point2& p, ros::Time* stamp = nullptr) {
    return framePoint(mrg_ros::robotName(r.id) + "/base_link", p, stamp);
  }

  mrg::FleetState buildState() {
    mrg::FleetState s = domain_->startState(person_node_, prev_node_, goal_, -1, world_.task_seed);
    s.time = (ros::Time::now() - start_time_).toSec();
    s.last_action = last_action_;
    s.released_from = released_from_;
    for (size_t k = 0; k < active_.size(); ++k) {
      FleetRobot& fr = robots_[static_cast<size_t>(active_[k])];
      mrg::RobotState& r = s.robots[k];
      if (fr.have_status) {
        r.task_node = world_.graph.contains(fr.status.task_node) ? fr.status.task_node : fr.home;
        r.task_time_left = std::max(0.0, fr.status.task_time_left);
        r.task_utility = fr.status.task_utility;
        r.task_count = std::max(0, fr.status.task_count);
      }
      r.help_node = fr.help_node;
      mrg::Point2 p{0.0, 0.0};
      if (robotPoint(fr, p)) {
        mrg_ros::placeOnGraph(*domain_, p, mrg::FleetDomain::destination(r), node_tolerance_, r);
      }
    }
    return s;
  }

  // ---- locations and decisions -------------------------------------------------------------
  void onLocation(const multi_robot_guidance::PersonLocation::ConstPtr& msg) {
    if (!world_.graph.contains(msg->node)) {
      ROS_ERROR("fleet_controller: person_location seq %u: node %d is not a vertex of the graph; ignored",
                msg->seq_in_episode, msg->node);
      return;
    }
    if (!active_episode_ || !domain_) {
      location_seq_ = msg->seq_in_episode;
      publishState();
      return;
    }
    if (decided_any_ && msg->seq_in_episode <= location_seq_) {
      publishState();  // a re-sent location: answer again, change nothing
      return;
    }
    location_seq_ = msg->seq_in_episode;
    if (!decided_any_ && msg->node == person_node_) {
      // The first location at the start: the heading its pose carries (none: no heading).
      prev_node_ = mrg_ros::cameFrom(world_.graph, msg->node, msg->pose);
    } else if (msg->node != person_node_) {
      prev_node_ = person_node_;
      person_node_ = msg->node;
      last_action_ = mrg::FleetAction{};
      released_from_.clear();
    }
    if (!decided_any_) adoptRobotAtStart();
    // The screens of the last step are cleared; released robots that showed them leave now.
    for (FleetRobot& r : robots_) {
      if (r.screen != Screen::NONE) setScreen(r, Screen::NONE, -1);
      if (r.pending_release) releaseRobot(r);
    }
    decide("plan");
    decided_any_ = true;
    publishState();
  }

  // A robot standing at the person's first node (the lowest id) is sent to them (a goal there), as the
  // batch evaluator's instances start with the person at a robot that is assigned to them.
  void adoptRobotAtStart() {
    const mrg::Point2 at = world_.graph.position(person_node_);
    for (FleetRobot& r : robots_) {
      mrg::Point2 p{0.0, 0.0};
      if (!r.in_fleet || r.help_node != mrg::kNoVertex || !robotPoint(r, p)) continue;
      if (std::hypot(p.x - at.x, p.y - at.y) > node_tolerance_) continue;
      r.help_node = person_node_;
      sendGoal(r, person_node_, 0.0);  // it stays there
      ROS_INFO("fleet_controller: %s stands at the person's start %d: sent to them", mrg_ros::robotName(r.id).c_str(),
               person_node_);
      return;
    }
  }

  void decide(const std::string& reason) {
    if (!active_episode_ || !domain_) return;
    mrg::FleetState s = buildState();
    // The WAIT decided at the last location led to this state (the batch evaluator's planner
    // observes every action, WAIT too; UCT re-roots its tree on it).
    if (waited_ && reason == "plan") planner_->observe(mrg::FleetAction{}, s);
    waited_ = false;
    if (domain_->isTerminal(s)) {
      at_goal_ = s.person().node == s.goal;
      capped_ = !at_goal_;
      ROS_INFO("fleet_controller: episode %u over: %s at %.1f s", episode_,
               at_goal_ ? "the person reached the goal" : "time cap", s.time);
      stopEpisode();
      return;
    }
    for (int n = 0; n < 4 * static_cast<int>(active_.size()) + 8; ++n) {
      const mrg::FleetAction a = planner_->decide(s);
      std::string why;
      if (!domain_->isApplicable(s, a, &why)) {
        ROS_ERROR("fleet_controller: the planner chose %s, which does not apply: %s; waiting",
                  mrg::toString(a).c_str(), why.c_str());
        break;
      }
      ++decisions_;
      publishDecision(s, a, reason);
      if (a.type == mrg::FleetActionType::Wait) {
        waited_ = true;
        break;
      }
      domain_->applyInstant(s, a);
      carryOut(s, a);
      planner_->observe(a, s);
    }
    last_action_ = s.last_action;
    released_from_ = s.released_from;
    for (FleetRobot& r : robots_) {
      if (!r.pending_release) continue;
      if (r.help_node != mrg::kNoVertex) r.pending_release = false;  // sent again
      else if (r.screen == Screen::NONE) releaseRobot(r);
    }
  }

  void carryOut(const mrg::FleetState& s, const mrg::FleetAction& a) {
    FleetRobot& r = robots_[static_cast<size_t>(active_[static_cast<size_t>(a.robot)])];
    const mrg::VertexId at = s.person().node;
    switch (a.type) {
      case mrg::FleetActionType::AssignRobot:
        r.help_node = a.node;
        sendGoal(r, a.node, domain_->robotTime(s.robots[static_cast<size_t>(a.robot)], a.node));
        break;
      case mrg::FleetActionType::DirectPerson:
        r.help_node = at;
        setScreen(r, Screen::ARROW, a.node);
        break;
      case mrg::FleetActionType::LeadPerson: {
        r.help_node = a.node;
        const double walk = mrg::euclidDist(world_.graph, at, a.node) /
                            std::min(world_.params.person_speed, world_.params.robot_speed);
        setScreen(r, Screen::FOLLOW_ME, a.node);
        sendGoal(r, a.node, walk);
        break;
      }
      case mrg::FleetActionType::ReleaseRobot:
        // Cancelled at the end of the decision unless sent again in it (a cancel and a later
        // goal travel on two topics and could arrive the other way round); a robot showing its
        // screen stays until the person has left (releaseOnceLeft).
        r.help_node = mrg::kNoVertex;
        r.pending_release = true;
        r.released_at = ros::Time::now();
        break;
      case mrg::FleetActionType::Wait:
        break;
    }
  }

  void sendGoal(FleetRobot& r, mrg::VertexId v, double expected) {
    r.pending_release = false;
    move_base_msgs::MoveBaseGoal goal;
    goal.target_pose.header.frame_id = frame_id_;
    goal.target_pose.header.stamp = ros::Time::now();
    goal.target_pose.pose = mrg_ros::planarPose(world_.graph.position(v), 0.0);
    r.goal_node = v;
    r.goal_deadline = ros::Time::now() + ros::Duration(expected * late_factor_ + late_margin_);
    const uint64_t serial = ++r.goal_serial;
    const int id = r.id;
    r.client->sendGoal(goal, [this, id, serial](const actionlib::SimpleClientGoalState& st,
                                                const move_base_msgs::MoveBaseResultConstPtr&) {
      onGoalDone(id, serial, st);
    });
  }

  void releaseRobot(FleetRobot& r) {
    r.pending_release = false;
    r.help_node = mrg::kNoVertex;
    r.goal_node = mrg::kNoVertex;
    ++r.goal_serial;  // the done callback of the cancelled goal is not a fault
    r.client->cancelAllGoals();
  }

  void setScreen(FleetRobot& r, uint8_t mode, mrg::VertexId toward) {
    if (mode == Screen::NONE && r.screen == Screen::NONE) return;
    multi_robot_guidance::SetRobotScreen srv;
    srv.request.screen.header.stamp = ros::Time::now();
    srv.request.screen.mode = mode;
    srv.request.screen.toward = toward;
    srv.request.screen.angle = mode == Screen::NONE ? 0.0 : mrg::nodeAngle(world_.graph, person_node_, toward);
    if (!r.screen_client.call(srv) || !srv.response.success) {
      ROS_WARN("fleet_controller: %s/set_screen failed: %s", mrg_ros::robotName(r.id).c_str(),
               srv.response.message.c_str());
    }
    r.screen = mode;
  }

  // ---- faults ----------------------------------------------------------------------------------
  void onGoalDone(int id, uint64_t serial, const actionlib::SimpleClientGoalState& st) {
    FleetRobot& r = robots_[static_cast<size_t>(id)];
    if (serial != r.goal_serial) return;  // a goal replaced or cancelled by this node
    r.goal_node = mrg::kNoVertex;
    if (st == actionlib::SimpleClientGoalState::SUCCEEDED) return;
    // Replanned from the check timer: a goal sent from inside actionlib's done callback
    // confuses its client state machine.
    faults_.push_back({id, mrg_ros::robotName(id) + "'s goal to " + std::to_string(r.help_node) + " ended " +
                               st.toString() + (st.getText().empty() ? "" : " (" + st.getText() + ")")});
    check_now_timer_ = nh_.createTimer(ros::Duration(0.001), &FleetControllerNode::onCheck, this, /*oneshot=*/true);
  }

  void replan(FleetRobot& r, const std::string& why) {
    r.help_node = mrg::kNoVertex;
    if (r.screen != Screen::NONE) setScreen(r, Screen::NONE, -1);
    ++replans_;
    last_replan_ = why;
    ROS_WARN("fleet_controller: %s; replanning", why.c_str());
    if (planner_) planner_->reset();
    // A new decision point: the restrictions that follow DIRECT or a RELEASE (by robot index,
    // which a removal renumbers) do not carry over.
    last_action_ = mrg::FleetAction{};
    released_from_.clear();
    decide("replan: " + why);
    publishState();
  }

  void onCheck(const ros::TimerEvent&) {
    const auto faults = std::move(faults_);
    faults_.clear();
    for (const auto& f : faults) {
      FleetRobot& r = robots_[static_cast<size_t>(f.first)];
      if (r.in_fleet && active_episode_) replan(r, f.second);
    }
    const ros::Time now = ros::Time::now();
    if (active_episode_) releaseOnceLeft(now);
    for (FleetRobot& r : robots_) {
      if (!r.in_fleet) continue;
      mrg::Point2 p{0.0, 0.0};
      ros::Time stamp;
      const bool seen = robotPoint(r, p, &stamp);
      if (!seen) {
        if (!r.first_missing.isZero() && (now - r.first_missing).toSec() > robot_timeout_) {
          removeRobot(r, "no tf of " + mrg_ros::robotName(r.id) + "/base_link");
        } else if (r.first_missing.isZero()) {
          r.first_missing = now;
        }
        continue;
      }
      r.first_missing = ros::Time();
      if ((now - stamp).toSec() > robot_timeout_) {
        removeRobot(r, mrg_ros::robotName(r.id) + "'s tf is " + std::to_string((now - stamp).toSec()) + " s old");
        continue;
      }
      if (active_episode_ && r.goal_node != mrg::kNoVertex && now > r.goal_deadline) {
        ++r.goal_serial;
        r.goal_node = mrg::kNoVertex;
        r.client->cancelAllGoals();
        replan(r, mrg_ros::robotName(r.id) + " is late for " + std::to_string(r.help_node));
      }
    }
  }

  // A released robot showing its screen goes back to its task once the person has left their
  // node (the batch's goes at once, and every second it stays costs its task's utility; the
  // person must see the screen first): their tf farther than ~departure_radius from the node
  // (a real tracker's pose jitters around a person standing there: some 4 sigma of its noise),
  // stamped after the release (a tf from before the arrival is not a departure), or
  // ~screen_hold_max s after the release; else at the next location (a tracker with no tf).
  void releaseOnceLeft(const ros::Time& now) {
    mrg::Point2 p{0.0, 0.0};
    ros::Time stamp;
    const mrg::Point2 at = world_.graph.position(person_node_);
    const bool away = framePoint(person_frame_, p, &stamp) && std::hypot(p.x - at.x, p.y - at.y) > departure_radius_;
    bool released = false;
    for (FleetRobot& r : robots_) {
      if (!r.pending_release) continue;
      const bool left = away && stamp > r.released_at;
      if (!left && !(screen_hold_max_ > 0.0 && (now - r.released_at).toSec() >= screen_hold_max_)) continue;
      ROS_INFO("fleet_controller: %s leaves: %s", mrg_ros::robotName(r.id).c_str(),
               left ? "the person has left their node" : "~screen_hold_max is over");
      // The cancel before the screen's service round trip, which at 300 steps a second cost a step now and then.
      releaseRobot(r);
      setScreen(r, Screen::NONE, -1);
      released = true;
    }
    if (released) publishState();
  }

  void removeRobot(FleetRobot& r, const std::string& why) {
    r.in_fleet = false;
    removed_.push_back(r.id);
    if (r.goal_node != mrg::kNoVertex) {
      ++r.goal_serial;
      r.client->cancelAllGoals();
    }
    r.goal_node = mrg::kNoVertex;
    ROS_WARN("fleet_controller: %s: %s taken out of the fleet", why.c_str(), mrg_ros::robotName(r.id).c_str());
    rebuildDomain();
    if (active_episode_ && !domain_) {
      ROS_ERROR("fleet_controller: no robot left; episode %u stopped", episode_);
      stopEpisode();
    }
    replan(r, why + " (removed)");
  }

  // ---- outputs -----------------------------------------------------------------------------
  void publishDecision(const mrg::FleetState& s, const mrg::FleetAction& a, const std::string& reason) {
    static const char* names[] = {"WAIT", "ASSIGN", "DIRECT", "LEAD", "RELEASE"};
    multi_robot_guidance::FleetDecision d;
    d.header.stamp = ros::Time::now();
    d.episode = episode_;
    d.action = names[static_cast<int>(a.type)];
    d.robot = a.robot >= 0 ? active_[static_cast<size_t>(a.robot)] : -1;
    d.node = a.node;
    d.person_node = s.person().node;
    d.robot_time = d.person_time = 0.0;
    if (a.type == mrg::FleetActionType::AssignRobot) {
      d.robot_time = domain_->robotTime(s.robots[static_cast<size_t>(a.robot)], a.node);
      d.person_time = domain_->pathDistance(s.person().node, a.node) / world_.params.person_speed;
    }
    d.reason = reason;
    ROS_INFO("fleet_controller: t=%.1f s person at %d: %s (%s)", s.time, s.person().node, mrg::toString(a).c_str(),
             reason.c_str());
    decision_pub_.publish(d);
  }

  void publishState() {
    multi_robot_guidance::FleetGuidanceState m;
    m.header.stamp = ros::Time::now();
    m.header.frame_id = frame_id_;
    m.episode = episode_;
    m.location_seq = location_seq_;
    m.planner = planner_kind_;
    m.goal = goal_;
    m.person_node = person_node_;
    m.time = episode_ > 0 ? (ros::Time::now() - start_time_).toSec() : 0.0;
    m.active = active_episode_;
    m.at_goal = at_goal_;
    m.capped = capped_;
    for (int id : active_) {
      m.robots.push_back(id);
      m.help_nodes.push_back(robots_[static_cast<size_t>(id)].help_node);
      m.screens.push_back(robots_[static_cast<size_t>(id)].screen);
    }
    m.removed = removed_;
    m.decisions = decisions_;
    m.replans = replans_;
    m.last_replan = last_replan_;
    state_pub_.publish(m);
  }

  ros::NodeHandle nh_, pnh_;
  mrg_ros::FleetWorld world_;
  std::string planner_kind_, frame_id_, person_frame_;
  mrg::UctParams uct_;
  uint64_t seed_ = 0;
  double server_timeout_ = 10.0, check_rate_ = 10.0, robot_timeout_ = 2.0, node_tolerance_ = 0.3, late_factor_ = 2.0, late_margin_ = 5.0;
  double screen_hold_max_ = 10.0, departure_radius_ = 1.0;
  std::vector<FleetRobot> robots_;
  std::vector<int> active_, removed_;
  std::unique_ptr<mrg::FleetDomain> domain_;
  std::unique_ptr<mrg::FleetPlanner> planner_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher state_pub_, decision_pub_;
  ros::Subscriber location_sub_;
  ros::ServiceServer start_srv_, stop_srv_;
  ros::Timer check_timer_, check_now_timer_;
  std::vector<std::pair<int, std::string>> faults_;  // goals that failed: (robot, why)
  uint32_t episode_ = 0, location_seq_ = 0, decisions_ = 0, replans_ = 0;
  std::string last_replan_;
  bool decided_any_ = false, active_episode_ = false, at_goal_ = false, capped_ = false;
  bool waited_ = false;  // the last decision was WAIT: the planner observes it with the next state
  mrg::VertexId goal_ = mrg::kNoVertex, person_node_ = mrg::kNoVertex, prev_node_ = mrg::kNoVertex;
  ros::Time start_time_;
  mrg::FleetAction last_action_;
  std::vector<mrg::VertexId> released_from_;
};

}  // namespace

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "fleet_controller",
                                "Guides a person with a fleet (~start_episode): person locations and "
                                "robot tf in, move_base goals and screens out; replans on faults.")) {
    return 0;
  }
  ros::init(argc, argv, "fleet_controller");
  FleetControllerNode node{ros::NodeHandle(), ros::NodeHandle("~")};
  // One spinner thread (callbacks stay serial); it runs while start() waits for the servers.
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (!node.start()) return 1;
  ros::waitForShutdown();
  return 0;
}
