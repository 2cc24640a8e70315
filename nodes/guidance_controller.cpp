// guidance_controller: runs guidance episodes. It tracks the MDP state from the person's
// locations (PersonLocation on graph nodes, or poses mapped to nodes), applies the policy's
// actions until it says wait (GuidanceTracker), and publishes every robot change
// (RobotPlacement, with the pose to stand at and the arrow's angle), where every robot should be
// (RobotAssignments, latched), the state after each location (GuidanceState, latched) and rviz
// markers (the graph, latched, and the live guidance). Poses become nodes through PersonTrack
// (arrival radius, hysteresis, lost-track timeout).
// Value-iteration policies come from the policy_solver's files; parameters, topics and
// services are documented in docs/nodes.md.
//
// Threads: ~start_episode runs on a callback queue of its own (one AsyncSpinner thread), so that
// loading a policy, which may wait minutes for the solver, never delays a location: locations,
// poses, tf and ~stop_episode are handled by ros::spin on the global queue meanwhile. mutex_
// guards the episode (tracker and counters); a policy is loaded before it is taken.
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include <geometry_msgs/PoseStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "lib/node_help.h"
#include "lib/guidance_conversions.h"
#include "lib/graph_markers.h"
#include "lib/guidance_markers.h"
#include "lib/markers.h"
#include "lib/ros_params.h"
#include "multi_robot_guidance/GetPolicy.h"
#include "multi_robot_guidance/GuidanceState.h"
#include "multi_robot_guidance/PersonLocation.h"
#include "multi_robot_guidance/RobotAssignments.h"
#include "multi_robot_guidance/RobotPlacement.h"
#include "multi_robot_guidance/StartEpisode.h"
#include "multi_robot_guidance/guidance/guidance_problem.h"
#include "multi_robot_guidance/guidance/guidance_tracker.h"
#include "multi_robot_guidance/guidance/heuristic_policy.h"
#include "multi_robot_guidance/guidance/person_track.h"
#include "multi_robot_guidance/guidance/policy_file.h"
#include "multi_robot_guidance/guidance/policy_solving.h"
#include "multi_robot_guidance/guidance/value_iteration.h"

namespace {

class GuidanceControllerNode {
 public:
  GuidanceControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(std::move(nh)), pnh_(std::move(pnh)) {}

  bool start() {
    try {
      mrg_ros::NodeParams params(pnh_);
      policy_kind_ = params.string("policy", "vi");
      if (policy_kind_ != "vi" && policy_kind_ != "heuristic") {
        throw mrg_ros::paramError(pnh_, "policy", "expected \"vi\" or \"heuristic\", got \"" +
                                                      policy_kind_ + "\"");
      }
      solver_ns_ = params.string("policy_solver_ns", "/policy_solver");
      frame_id_ = params.string("frame_id", "map");
      use_tf_ = params.boolean("use_tf", false);
      person_frame_ = params.string("person_frame", "person");
      const double tf_rate = params.number("tf_rate", 10.0, 0.1, 1000.0);
      policy_timeout_ = params.number("policy_timeout", 120.0, 0.0, 1e6);
      params.fields(track_params_.fields());
      pose_margin_ = params.number("pose_margin", 2.0, 0.0, 1e6);
      problem_ = loadProblem(params);
      for (const std::string& warning : problem_->graphWarnings()) {
        ROS_WARN("guidance_controller: %s", warning.c_str());
      }
      params.warnUnknown();
      tracker_ = std::make_unique<mrg::GuidanceTracker>(problem_->model());
      ROS_INFO("guidance_controller: %s policy; %s", policy_kind_.c_str(),
               problem_->summary().c_str());

      placements_pub_ = nh_.advertise<multi_robot_guidance::RobotPlacement>("robot_placements", 50);
      // Queue 10: one pose can enter two vertices (a gap filled in), answered back to back.
      state_pub_ = pnh_.advertise<multi_robot_guidance::GuidanceState>("guidance_state", 10, /*latch=*/true);
      markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, /*latch=*/true);
      startPoseTrackAndAssignments();
      // No Nagle delay: each location is a small message the person waits on (the echo in
      // GuidanceState), so batching would only add latency to every step.
      const ros::TransportHints no_delay = ros::TransportHints().tcpNoDelay();
      location_sub_ = nh_.subscribe("person_location", 50, &GuidanceControllerNode::onLocation, this,
                                    no_delay);
      pose_sub_ = nh_.subscribe("person_pose", 10, &GuidanceControllerNode::onPose, this, no_delay);
      // On its own queue and thread: see the threads note at the top.
      ros::AdvertiseServiceOptions start_options;
      start_options.init<multi_robot_guidance::StartEpisode>(
          "start_episode", [this](multi_robot_guidance::StartEpisode::Request& req,
                                  multi_robot_guidance::StartEpisode::Response& res) {
            return onStartEpisode(req, res);
          });
      start_options.callback_queue = &start_queue_;
      start_srv_ = pnh_.advertiseService(start_options);
      stop_srv_ = pnh_.advertiseService("stop_episode", &GuidanceControllerNode::onStopEpisode, this);
      if (use_tf_) {
        tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
        tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
        tf_timer_ = nh_.createTimer(ros::Duration(1.0 / tf_rate), &GuidanceControllerNode::onTfTimer, this);
      }
    } catch (const std::exception& e) {
      ROS_FATAL("guidance_controller: %s", e.what());
      return false;
    }
    publishState();
    publishAssignments();
    start_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &start_queue_);
    start_spinner_->start();
    return true;
  }

 private:
  // The pose track (~arrival_radius ...) and its lost-track timer, the latched assignments and
  // the graph markers (published once, latched: from the node that always runs, so rviz shows
  // the graph with any person tracker).
  void startPoseTrackAndAssignments() {
    track_ = std::make_unique<mrg::PersonTrack>(problem_->graph(), problem_->grid(),
                                                problem_->params().model.visibilityOptions(),
                                                track_params_);
    if (track_params_.lost_timeout > 0) {
      lost_timer_ = nh_.createTimer(ros::Duration(std::min(0.1, track_params_.lost_timeout / 4)),
                                    &GuidanceControllerNode::onLostTimer, this);
    }
    assignments_pub_ =
        nh_.advertise<multi_robot_guidance::RobotAssignments>("robot_assignments", 1, /*latch=*/true);
    graph_markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("graph_markers", 1, /*latch=*/true);
    mrg_ros::GraphMarkerOptions graph_options;
    graph_options.frame_id = frame_id_;
    graph_options.vertex_diameter = 0.6;  // building scale: read in a view of a whole floor
    graph_options.edge_width = 0.12;
    graph_options.label_height = 1.0;
    marker_scale_ = mrg_ros::markerScaleFor(problem_->grid());
    graph_markers_pub_.publish(mrg_ros::graphMarkers(problem_->graph(), ros::Time::now(),
                                                     graph_options.scaled(marker_scale_)));
  }

  // ---- the problem ---------------------------------------------------------------------------
  // The problem this node guides on. With the heuristic it is the node's own (~map_file,
  // ~graph_file, ~model and the model fields, ~max_robots). With value iteration it is the one
  // the policy solver solved, read from the solver's policy index: the node needs none of those
  // parameters then, and one that it is given must agree with the solver's, or the node refuses
  // to start, naming both values (a mismatch would otherwise only show when the first episode
  // loads a policy).
  std::unique_ptr<mrg::GuidanceProblem> loadProblem(mrg_ros::NodeParams& params) {
    const std::string own_map = params.string("map_file", "");
    const std::string own_graph = params.string("graph_file", "");
    const bool own_preset = params.has("model");
    mrg::GuidanceProblemParams own =
        mrg::GuidanceProblemParams::fromModelOption(params.string("model", "exp1"));
    params.fields(own.fields());
    if (policy_kind_ == "heuristic") {
      if (own_map.empty()) throw mrg_ros::paramError(pnh_, "map_file", "is not set");
      if (own_graph.empty()) throw mrg_ros::paramError(pnh_, "graph_file", "is not set");
      return std::make_unique<mrg::GuidanceProblem>(own_map, own_graph, own);
    }
    index_file_ = waitForSolverIndex();
    index_ = mrg::loadPolicyIndex(index_file_);
    const mrg::GuidanceProblemParams solved = mrg::problemParamsFromIndex(index_, index_file_);
    // A field given here must agree; so must every field of a ~model preset given here.
    std::set<std::string> given;
    for (const mrg::ParamField& f : own.fields()) {
      if (params.has(f.name)) given.insert(f.name);
    }
    if (const auto conflict = mrg::firstConflict(own, given, own_preset, solved)) {
      const std::string from =
          conflict->from_preset
              ? " (from ~model " + (own.model_file.empty() ? own.preset : own.model_file) + ")"
              : "";
      throw mrg_ros::paramError(
          pnh_, conflict->from_preset ? "model" : conflict->field,
          conflict->field + " is " + conflict->given_value + " here" + from +
              ", but the policy solver (" + index_file_ + ") solved for " + conflict->field + " " +
              conflict->solved_value + "; leave it unset here or make the two agree");
    }
    auto problem = std::make_unique<mrg::GuidanceProblem>(
        own_map.empty() ? index_.map_file : own_map,
        own_graph.empty() ? index_.graph_file : own_graph, solved);
    const std::string mismatch = mrg::problemMismatch(index_, *problem);
    if (!mismatch.empty()) {
      throw std::runtime_error("the policy solver's index " + index_file_ +
                               " is for another problem than ~map_file / ~graph_file: " + mismatch);
    }
    return problem;
  }

  // The solver's ~index_file once it says ~ready (it solves its goals first), waiting up to
  // ~policy_timeout.
  std::string waitForSolverIndex() {
    const std::string ready_param = ros::names::append(solver_ns_, "ready");
    const std::string index_param = ros::names::append(solver_ns_, "index_file");
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(policy_timeout_);
    bool logged = false;
    while (ros::ok()) {
      bool ready = false;
      std::string index_file;
      if (nh_.getParam(ready_param, ready) && ready && nh_.getParam(index_param, index_file) &&
          !index_file.empty()) {
        return index_file;
      }
      if (ros::WallTime::now() > deadline) break;
      if (!logged) {
        ROS_INFO("guidance_controller: waiting for the policy solver (%s) ...", ready_param.c_str());
        logged = true;
      }
      ros::WallDuration(0.1).sleep();
    }
    throw std::runtime_error("the policy solver did not become ready within ~policy_timeout (" +
                             std::to_string(policy_timeout_) + " s): no " + ready_param +
                             " = true with " + index_param);
  }

  // ---- policies ------------------------------------------------------------------------------
  // Called on the ~start_episode thread only (policies_ needs no lock).
  std::shared_ptr<const mrg::Policy> policyFor(mrg::VertexId goal) {
    auto it = policies_.find(goal);
    if (it != policies_.end()) return it->second;
    std::shared_ptr<const mrg::Policy> policy;
    if (policy_kind_ == "heuristic") {
      policy = std::make_shared<mrg::HeuristicPolicy>(problem_->model(), goal);
    } else {
      // The file named by the solver's ~policy_files/goal_<id>; when there is none, or it cannot
      // be used (deleted, corrupted, or for another problem), the solver is asked for the goal
      // with get_policy: it checks the file and re-solves the goal when the file is not intact.
      const std::string param = ros::names::append(solver_ns_, mrg_ros::policyFileParamName(goal));
      std::string file;
      std::shared_ptr<const mrg::ValueIterationSolution> solution;
      if (nh_.getParam(param, file) && !file.empty()) {
        try {
          solution = loadSolution(goal, file);
        } catch (const std::exception& e) {
          ROS_WARN("guidance_controller: the policy file of goal %d (%s) cannot be used: %s; "
                   "asking the policy solver for it", goal, param.c_str(), e.what());
        }
      }
      if (!solution) {
        file = askSolver(goal, param);
        solution = loadSolution(goal, file);
      }
      policy = std::make_shared<mrg::ValueIterationPolicy>(problem_->model(), solution);
      ROS_INFO("guidance_controller: loaded the policy of goal %d from %s", goal, file.c_str());
    }
    policies_[goal] = policy;
    return policy;
  }

  // The file must be the one the solver's index describes: a file for another graph, map,
  // model or solver setting is refused, not used.
  std::shared_ptr<const mrg::ValueIterationSolution> loadSolution(mrg::VertexId goal,
                                                                   const std::string& file) const {
    return std::make_shared<const mrg::ValueIterationSolution>(
        mrg::loadPolicyFile(file, mrg::expectationFromIndex(index_, goal)));
  }

  // The file the solver's get_policy gives for `goal` (solving it there when it must).
  std::string askSolver(mrg::VertexId goal, const std::string& param) {
    const std::string service = ros::names::append(solver_ns_, "get_policy");
    if (!ros::service::waitForService(service, ros::Duration(policy_timeout_))) {
      throw std::runtime_error("no usable file in " + param + " and the service " + service +
                               " is not available");
    }
    multi_robot_guidance::GetPolicy srv;
    srv.request.goal = goal;
    if (!ros::service::call(service, srv)) throw std::runtime_error("calling " + service + " failed");
    if (!srv.response.success) {
      throw std::runtime_error(service + " could not give the policy of goal " +
                               std::to_string(goal) + ": " + srv.response.message);
    }
    return srv.response.policy_file;
  }

  // ---- episodes ------------------------------------------------------------------------------
  bool onStartEpisode(multi_robot_guidance::StartEpisode::Request& req,
                      multi_robot_guidance::StartEpisode::Response& res) {
    try {
      if (!problem_->graph().contains(req.goal)) {
        throw std::invalid_argument("goal " + std::to_string(req.goal) + " is not a vertex of the graph");
      }
      if (req.start_node != mrg::kNoVertex && !problem_->graph().contains(req.start_node)) {
        throw std::invalid_argument("start_node " + std::to_string(req.start_node) +
                                    " is not a vertex of the graph (-1: from the next location)");
      }
      if (req.start_dir < 0 || req.start_dir >= mrg::kNumDirections) {
        throw std::invalid_argument("start_dir " + std::to_string(req.start_dir) + " is not in 0..15");
      }
      if (req.robots < 1 || req.robots > problem_->maxRobots()) {
        throw std::invalid_argument("robots must be in 1.." + std::to_string(problem_->maxRobots()) +
                                    " (max_robots of the problem), got " + std::to_string(req.robots));
      }
      if (req.start_node == req.goal) {
        // The rule evaluate's instances follow too (docs/nodes.md#guidance_controller).
        throw std::invalid_argument("start_node " + std::to_string(req.start_node) +
                                    " is the goal: the person is there already (start != goal)");
      }
      if (req.start_node != mrg::kNoVertex) {  // guidance works within one part of the graph
        const std::string unreachable = mrg::unreachableReason(problem_->graph(), req.start_node, req.goal);
        if (!unreachable.empty()) throw std::invalid_argument(unreachable);
      }
      // Everything that can fail comes before the running episode is stopped. The policy may
      // take long (the solver may solve it now): locations are answered meanwhile.
      auto policy = policyFor(req.goal);
      std::lock_guard<std::mutex> lock(mutex_);
      // Robots of an unfinished episode are released under that episode's number.
      publishEvents(tracker_->stop());
      ++episode_;
      locations_processed_ = 0;
      events_published_ = 0;
      location_seq_ = 0;
      pose_location_count_ = 0;
      track_->reset(req.start_node);
      person_position_.reset();
      const mrg::TrackerUpdate update =
          tracker_->start(policy, req.robots, req.start_node, req.start_dir);
      publishEvents(update);
      publishState();
      publishAssignments();
      res.success = true;
      res.episode = episode_;
      res.message = "episode " + std::to_string(episode_) + ": goal " + std::to_string(req.goal) +
                    ", " + std::to_string(req.robots) + " robots, " + policy->name() + " policy";
      ROS_INFO("guidance_controller: %s", res.message.c_str());
    } catch (const std::exception& e) {
      res.success = false;
      res.message = e.what();
      ROS_ERROR("guidance_controller: start_episode: %s", e.what());
    }
    return true;
  }

  bool onStopEpisode(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool was_active = tracker_->episodeActive();
    publishEvents(tracker_->stop());
    publishState();
    publishAssignments();
    res.success = true;
    res.message = was_active ? "episode " + std::to_string(episode_) + " stopped" : "no episode running";
    return true;
  }

  // ---- locations -----------------------------------------------------------------------------
  void onLocation(const multi_robot_guidance::PersonLocation::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    location_seq_ = msg->seq_in_episode;
    // A default-constructed pose has an all-zero quaternion: then the message carries only the
    // node, and the person is drawn at it.
    const auto dir = mrg_ros::directionFromPose(msg->pose);
    if (dir && std::isfinite(msg->pose.position.x) && std::isfinite(msg->pose.position.y)) {
      person_position_ = mrg_ros::toPoint(msg->pose);
    } else {
      person_position_.reset();
    }
    handleLocation(msg->node, dir, "person_location seq " + std::to_string(msg->seq_in_episode));
  }

  void onPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    geometry_msgs::PoseStamped pose = *msg;
    if (!pose.header.frame_id.empty() && pose.header.frame_id != frame_id_) {
      if (!tf_buffer_) {
        ROS_WARN_THROTTLE(5.0, "guidance_controller: person_pose in frame '%s', expected '%s' "
                          "(set ~use_tf to transform); ignored",
                          pose.header.frame_id.c_str(), frame_id_.c_str());
        return;
      }
      try {
        pose = tf_buffer_->transform(pose, frame_id_, ros::Duration(0.1));
      } catch (const tf2::TransformException& e) {
        ROS_WARN_THROTTLE(5.0, "guidance_controller: cannot transform person_pose: %s", e.what());
        return;
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    handlePose(pose.pose, "person_pose");
  }

  void onTfTimer(const ros::TimerEvent&) {
    geometry_msgs::TransformStamped t;
    try {
      t = tf_buffer_->lookupTransform(frame_id_, person_frame_, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(10.0, "guidance_controller: no transform %s -> %s: %s", frame_id_.c_str(),
                        person_frame_.c_str(), e.what());
      return;
    }
    // The latest transform again is no new observation (it would hide a lost track).
    if (t.header.stamp == last_tf_stamp_) return;
    last_tf_stamp_ = t.header.stamp;
    geometry_msgs::Pose pose;
    pose.position.x = t.transform.translation.x;
    pose.position.y = t.transform.translation.y;
    pose.position.z = t.transform.translation.z;
    pose.orientation = t.transform.rotation;
    std::lock_guard<std::mutex> lock(mutex_);
    handlePose(pose, "tf " + person_frame_);
  }

  // A pose is turned into locations by PersonTrack: only the vertices the person arrives at
  // (a tracker publishing at a high rate does not flood the outputs, and its noise does not
  // make the node flicker); the first pose after a lost track resumes the episode.
  void handlePose(const geometry_msgs::Pose& pose, const std::string& source) {
    if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y)) {
      ROS_WARN_THROTTLE(5.0, "guidance_controller: %s: position is not finite; ignored", source.c_str());
      return;
    }
    const mrg::Point2 p = mrg_ros::toPoint(pose);
    if (outsideMap(p, source)) return;
    person_position_ = p;
    const mrg::PoseUpdate update = track_->observe(p, ros::Time::now().toSec());
    if (update.resumed) {
      ROS_INFO("guidance_controller: episode %u: %s again after %.1f s: episode resumed", episode_,
               source.c_str(), update.gap);
      if (update.entered.empty()) publishState();
    }
    if (update.entered.empty()) {
      publishMarkers();
      return;
    }
    for (size_t i = 0; i < update.entered.size(); ++i) {
      location_seq_ = pose_location_count_++;
      // A vertex a gap skipped has no pose of its own: the tracker takes the move's direction.
      const bool last = i + 1 == update.entered.size();
      handleLocation(update.entered[i], last ? mrg_ros::directionFromPose(pose) : std::nullopt,
                     source);
    }
  }

  // No pose for ~lost_timeout: the episode pauses (nothing is acted on until poses come back;
  // the robots keep their places), and the state says so (track_lost).
  void onLostTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!tracker_->episodeActive() || !track_->checkLost(ros::Time::now().toSec())) return;
    ROS_WARN("guidance_controller: episode %u: no person pose for %.1f s (~lost_timeout): track "
             "lost, episode paused until poses come back", episode_, track_params_.lost_timeout);
    publishState();
  }

  // A pose farther than ~pose_margin outside the map's rectangle is refused (with a throttled
  // warning): mapped to the nearest vertex it would move the person anywhere.
  bool outsideMap(const mrg::Point2& p, const std::string& source) const {
    const double outside = problem_->grid().distanceOutside(p);
    if (outside <= pose_margin_) return false;
    ROS_WARN_THROTTLE(5.0, "guidance_controller: %s: position (%g, %g) is %g m outside the map "
                      "(more than ~pose_margin %g m); ignored", source.c_str(), p.x, p.y, outside,
                      pose_margin_);
    return true;
  }

  void handleLocation(mrg::VertexId node, std::optional<mrg::DirectionBin> dir,
                      const std::string& source) {
    if (tracker_->policy() && !tracker_->episodeActive()) {
      // The episode is over: answer (so a waiting person does not hang) but change nothing.
      ++locations_processed_;
      publishState();
      return;
    }
    try {
      const mrg::TrackerUpdate update =
          dir ? tracker_->observe(node, *dir) : tracker_->observe(node);
      if (!update.warning.empty()) {
        ROS_WARN("guidance_controller: %s: %s", source.c_str(), update.warning.c_str());
      }
      if (tracker_->policy()) ++locations_processed_;
      publishEvents(update);
      if (update.episode_over && tracker_->atGoal()) {
        ROS_INFO("guidance_controller: episode %u: the person reached the goal %d", episode_,
                 tracker_->goal());
      }
    } catch (const std::exception& e) {
      // A bad location must not take the controller down: log it and keep the old state.
      ROS_ERROR("guidance_controller: %s: node %d not processed: %s", source.c_str(), node, e.what());
    }
    publishState();
  }

  // ---- outputs -------------------------------------------------------------------------------
  void publishEvents(const mrg::TrackerUpdate& update) {
    const ros::Time now = ros::Time::now();
    for (const mrg::RobotEvent& e : update.events) {
      placements_pub_.publish(mrg_ros::toMsg(e, problem_->graph(), episode_, now, frame_id_));
      ++events_published_;
    }
    if (!update.events.empty()) publishAssignments();
  }

  void publishAssignments() {
    assignments_pub_.publish(mrg_ros::assignmentsMsg(*tracker_, episode_, ros::Time::now(), frame_id_));
  }

  void publishState() {
    mrg_ros::GuidanceStateInfo info;
    info.episode = episode_;
    info.location_seq = location_seq_;
    info.locations_processed = locations_processed_;
    info.events_published = events_published_;
    info.track_lost = track_->lost();
    state_pub_.publish(mrg_ros::toMsg(*tracker_, info, ros::Time::now(), frame_id_));
    publishMarkers();
  }

  void publishMarkers() {
    mrg_ros::GuidanceMarkerOptions options;
    options.frame_id = frame_id_;
    markers_pub_.publish(mrg_ros::guidanceMarkers(*tracker_, person_position_, ros::Time::now(),
                                                  options.scaled(marker_scale_)));
  }

  ros::NodeHandle nh_, pnh_;
  std::string policy_kind_, solver_ns_, frame_id_, person_frame_, index_file_;
  bool use_tf_ = false;
  double policy_timeout_ = 120.0;
  double pose_margin_ = 2.0;
  std::mutex mutex_;  // the episode: tracker_, track_, the counters, person_position_, the publishers' order
  ros::CallbackQueue start_queue_;
  std::unique_ptr<mrg::GuidanceProblem> problem_;
  mrg::PolicyIndex index_;  // the solver's (value-iteration policy only)
  std::unique_ptr<mrg::GuidanceTracker> tracker_;
  std::map<mrg::VertexId, std::shared_ptr<const mrg::Policy>> policies_;
  uint32_t episode_ = 0;
  uint32_t location_seq_ = 0;
  uint32_t locations_processed_ = 0;
  uint32_t events_published_ = 0;
  uint32_t pose_location_count_ = 0;
  mrg::PersonTrackParams track_params_;
  std::unique_ptr<mrg::PersonTrack> track_;
  double marker_scale_ = 1.0;  // markerScaleFor the map
  ros::Time last_tf_stamp_;
  std::optional<mrg::Point2> person_position_;
  ros::Publisher placements_pub_, state_pub_, markers_pub_, assignments_pub_, graph_markers_pub_;
  ros::Subscriber location_sub_, pose_sub_;
  ros::ServiceServer start_srv_, stop_srv_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Timer tf_timer_, lost_timer_;
  // Last, so that its thread is stopped before anything it uses goes.
  std::unique_ptr<ros::AsyncSpinner> start_spinner_;
};

}  // namespace

int main(int argc, char** argv) {
  if (mrg_ros::printHelpIfAsked(argc, argv, "guidance_controller",
                                "Runs guidance episodes (~start_episode): person locations or poses "
                                "in, robot placements, arrows, the guidance state and rviz markers "
                                "out.")) {
    return 0;
  }
  const std::vector<std::string> command_line = mrg_ros::OwnParams::fromCommandLine(argc, argv);
  ros::init(argc, argv, "guidance_controller");
  mrg_ros::OwnParams own(ros::NodeHandle("~"), command_line, {});
  GuidanceControllerNode node{ros::NodeHandle(), ros::NodeHandle("~")};
  if (!node.start()) return 1;
  ros::spin();
  return 0;
}
