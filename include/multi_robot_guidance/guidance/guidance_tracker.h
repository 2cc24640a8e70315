#pragma once
// Live guidance as the paper's system runs it: track the MDP state while a person walks (Alg. 1,
// GuidanceModel::moveTo), take the policy's placeRobot / directHuman actions until it says wait,
// and keep account of the guide robots (placed, given an arrow, released), so that a ROS node
// (guidance_controller) only has to turn locations into observe() calls and the events into
// messages. Unlike the model, the tracker accepts the odd inputs a real person tracker gives:
// the same node again (no move), a jump to a node that is not adjacent (the state is
// re-synchronised there: Alg. 1 applied to the jump), a node id that is not in the graph
// (ignored with a warning).
#include <memory>
#include <string>
#include <vector>

#include "multi_robot_guidance/guidance/guidance_model.h"
#include "multi_robot_guidance/guidance/policy.h"

namespace mrg {

struct RobotEvent {
  // The values of multi_robot_guidance/RobotPlacement's constants.
  enum class Type : uint8_t { Placed = 0, Pointed = 1, Released = 2 };
  Type type = Type::Placed;
  int robot_id = 0;             // 0 .. robots-1 in placement order within the episode
  VertexId node = kNoVertex;    // where the robot stands
  VertexId point_to = kNoVertex;  // its arrow's target; kNoVertex while it shows none
  // Which way the robot stands (rad, map frame): facing the person's approach (placementYaw).
  // Follows from the rest and the state at placement, so operator== leaves it out.
  double yaw = 0.0;
  bool operator==(const RobotEvent& o) const {
    return type == o.type && robot_id == o.robot_id && node == o.node && point_to == o.point_to;
  }
};
std::string toString(const RobotEvent& e);

// A robot that is placed and not yet released.
struct GuideRobot {
  int id = 0;
  VertexId node = kNoVertex;
  VertexId point_to = kNoVertex;
  bool at_person = false;  // stands at the person's node (pointToDir), else it is visRobotLoc
  double yaw = 0.0;        // placementYaw at its placement
};

// The way a robot placed at `node` faces while the person is in `person` (rad, map frame,
// (-pi, pi]): towards the person's node; at the person's own node, against the person's
// direction of motion (towards where the person came from).
double placementYaw(const Graph& graph, VertexId node, const State& person);
// The direction of an arrow at `node` towards the adjacent `point_to` (rad, map frame,
// (-pi, pi]); NaN when point_to is kNoVertex or either is not a vertex.
double arrowAngle(const Graph& graph, VertexId node, VertexId point_to);

struct TrackerUpdate {
  std::vector<Action> actions;     // the policy's actions taken, in order
  std::vector<RobotEvent> events;  // the robot changes they and the move caused, in order
  bool moved = false;              // the state changed node
  bool resynchronised = false;     // moved to a node that is not adjacent
  bool ignored = false;            // the location was not used
  bool episode_over = false;       // this update ended the episode (goal reached or stopped)
  std::string warning;             // why the location was odd (for the log); empty when fine
};

class GuidanceTracker {
 public:
  explicit GuidanceTracker(const GuidanceModel& model) : model_(model) {}

  // Starts an episode guided by `policy` (its goal) with `robots` robots (1..maxRobots; throws
  // std::invalid_argument otherwise). start == kNoVertex: the state is set by the first
  // observe(), with `dir` as its direction. Releases the robots of an unfinished episode.
  TrackerUpdate start(std::shared_ptr<const Policy> policy, int robots, VertexId start,
                      DirectionBin dir);
  // The person is at `node` now. `dir` is used only when this location starts the episode.
  TrackerUpdate observe(VertexId node, DirectionBin dir);
  TrackerUpdate observe(VertexId node) { return observe(node, pending_dir_); }
  // Ends the episode, releasing every robot.
  TrackerUpdate stop();

  bool episodeActive() const { return policy_ && !over_; }  // started and not over
  bool hasState() const { return has_state_; }               // the start node is known
  bool atGoal() const { return has_state_ && state_.cur_node == goal(); }
  const State& state() const { return state_; }
  VertexId goal() const { return policy_ ? policy_->goal() : kNoVertex; }
  int robotsAvailable() const { return robots_; }
  const Policy* policy() const { return policy_.get(); }
  const std::vector<GuideRobot>& robots() const { return robots_active_; }
  const GuidanceModel& model() const { return model_; }

 private:
  // Applies the policy's actions until it waits (or the goal is reached).
  void act(TrackerUpdate& update);
  void releaseAll(TrackerUpdate& update);
  void release(size_t i, TrackerUpdate& update);
  void enterState(const State& next, TrackerUpdate& update);

  const GuidanceModel& model_;
  std::shared_ptr<const Policy> policy_;
  int robots_ = 0;
  int next_robot_id_ = 0;
  bool has_state_ = false;
  bool over_ = false;
  DirectionBin pending_dir_ = 0;
  State state_;
  std::vector<GuideRobot> robots_active_;
};

}  // namespace mrg
