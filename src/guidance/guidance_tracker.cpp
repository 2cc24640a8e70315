#include "multi_robot_guidance/guidance/guidance_tracker.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mrg {

double placementYaw(const Graph& graph, VertexId node, const State& person) {
  if (node == person.cur_node || !graph.contains(person.cur_node)) {
    return std::remainder(binCenterAngle(person.cur_dir) + kPi, 2.0 * kPi);
  }
  const Point2 p = graph.position(node), q = graph.position(person.cur_node);
  return std::atan2(q.y - p.y, q.x - p.x);
}

double arrowAngle(const Graph& graph, VertexId node, VertexId point_to) {
  if (!graph.contains(node) || !graph.contains(point_to)) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const Point2 p = graph.position(node), q = graph.position(point_to);
  return std::atan2(q.y - p.y, q.x - p.x);
}

std::string toString(const RobotEvent& e) {
  const char* type = e.type == RobotEvent::Type::Placed    ? "placed"
                     : e.type == RobotEvent::Type::Pointed ? "pointed"
                                                           : "released";
  std::string s = "robot " + std::to_string(e.robot_id) + " " + type + " at " + std::to_string(e.node);
  if (e.point_to != kNoVertex) s += " -> " + std::to_string(e.point_to);
  return s;
}

TrackerUpdate GuidanceTracker::start(std::shared_ptr<const Policy> policy, int robots,
                                     VertexId start, DirectionBin dir) {
  if (!policy) throw std::invalid_argument("GuidanceTracker::start: no policy");
  if (!model_.graph().contains(policy->goal())) {
    throw std::invalid_argument("GuidanceTracker::start: goal " + std::to_string(policy->goal()) +
                                " is not a vertex of the graph");
  }
  if (robots < 1 || robots > model_.maxRobots()) {
    throw std::invalid_argument("GuidanceTracker::start: robots must be in 1.." +
                                std::to_string(model_.maxRobots()) + ", got " +
                                std::to_string(robots));
  }
  if (start != kNoVertex && !model_.graph().contains(start)) {
    throw std::invalid_argument("GuidanceTracker::start: start node " + std::to_string(start) +
                                " is not a vertex of the graph");
  }
  if (dir < 0 || dir >= kNumDirections) {
    throw std::invalid_argument("GuidanceTracker::start: direction bin " + std::to_string(dir) +
                                " is not in 0..15");
  }
  if (start != kNoVertex) {
    const std::string unreachable = unreachableReason(model_.graph(), start, policy->goal());
    if (!unreachable.empty()) throw std::invalid_argument("GuidanceTracker::start: " + unreachable);
  }
  TrackerUpdate update;
  releaseAll(update);
  policy_ = std::move(policy);
  robots_ = robots;
  next_robot_id_ = 0;
  over_ = false;
  has_state_ = false;
  pending_dir_ = dir;
  state_ = State{};
  if (start != kNoVertex) {
    state_ = model_.startState(start, dir, robots);
    has_state_ = true;
    act(update);
  }
  return update;
}

TrackerUpdate GuidanceTracker::observe(VertexId node, DirectionBin dir) {
  TrackerUpdate update;
  if (!policy_) {
    update.ignored = true;
    update.warning = "no episode started (call start_episode first)";
    return update;
  }
  if (over_) {
    update.ignored = true;
    return update;  // the episode is over: later locations are expected and not an error
  }
  if (!model_.graph().contains(node)) {
    update.ignored = true;
    update.warning = "node " + std::to_string(node) + " is not a vertex of the graph (0.." +
                     std::to_string(static_cast<long long>(model_.graph().numVertices()) - 1) +
                     "); location ignored";
    return update;
  }
  if (!has_state_) {
    const std::string unreachable = unreachableReason(model_.graph(), node, goal());
    if (!unreachable.empty()) {
      // A first location in another wing than the goal cannot start the episode.
      update.ignored = true;
      update.warning = unreachable + "; location ignored, the episode waits for one in the goal's part";
      return update;
    }
    if (dir < 0 || dir >= kNumDirections) dir = pending_dir_;
    state_ = model_.startState(node, dir, robots_);
    has_state_ = true;
    update.moved = true;
    act(update);
    return update;
  }
  if (node == state_.cur_node) return update;  // still at the same node: nothing changes
  if (!model_.graph().hasEdge(state_.cur_node, node)) {
    update.resynchronised = true;
    update.warning = "jump from node " + std::to_string(state_.cur_node) + " to node " +
                     std::to_string(node) +
                     ", which is not adjacent; state re-synchronised at node " +
                     std::to_string(node);
  }
  // Alg. 1; for a jump the same rules put the state at the new node (direction of the jump,
  // the tracked robot kept only while still visible).
  enterState(model_.moveTo(state_, node), update);
  update.moved = true;
  act(update);
  return update;
}

TrackerUpdate GuidanceTracker::stop() {
  TrackerUpdate update;
  releaseAll(update);
  if (policy_ && !over_) update.episode_over = true;
  over_ = true;
  return update;
}

void GuidanceTracker::enterState(const State& next, TrackerUpdate& update) {
  // Robots of the old state: the one at the person's old node has been passed; the tracked one
  // is reached (it becomes the robot at the person's node), still visible, or lost from sight.
  for (size_t i = 0; i < robots_active_.size();) {
    GuideRobot& r = robots_active_[i];
    if (r.at_person || (next.vis_robot != r.node &&
                        !(next.point_to == kPointUnassigned && r.node == next.cur_node))) {
      release(i, update);
      continue;
    }
    r.at_person = next.point_to == kPointUnassigned && r.node == next.cur_node;
    ++i;
  }
  state_ = next;
}

void GuidanceTracker::act(TrackerUpdate& update) {
  // Each placeRobot uses a robot and directHuman follows at most one placement or arrival, so
  // a policy that keeps acting longer without waiting is broken; stop it rather than loop.
  const int limit = 2 * robots_ + 2;
  for (int i = 0; i < limit; ++i) {
    if (state_.cur_node == goal()) break;
    const Action a = policy_->act(state_);
    if (a.type == ActionType::Wait) break;
    const State next = model_.applyDeterministic(state_, a);
    update.actions.push_back(a);
    if (a.type == ActionType::PlaceRobot) {
      GuideRobot r;
      r.id = next_robot_id_++;
      r.node = a.target;
      r.at_person = a.target == state_.cur_node;
      r.yaw = placementYaw(model_.graph(), r.node, state_);
      robots_active_.push_back(r);
      update.events.push_back(RobotEvent{RobotEvent::Type::Placed, r.id, r.node, kNoVertex, r.yaw});
    } else {  // DirectHuman: the robot at the person's node shows its arrow
      for (GuideRobot& r : robots_active_) {
        if (r.at_person) {
          r.point_to = a.target;
          update.events.push_back(RobotEvent{RobotEvent::Type::Pointed, r.id, r.node, r.point_to, r.yaw});
        }
      }
    }
    state_ = next;
    if (i + 1 == limit) update.warning = "the policy did not wait after " + std::to_string(limit) + " actions";
  }
  if (state_.cur_node == goal()) {
    over_ = true;
    update.episode_over = true;
    releaseAll(update);
  }
}

void GuidanceTracker::release(size_t i, TrackerUpdate& update) {
  const GuideRobot r = robots_active_[i];
  robots_active_.erase(robots_active_.begin() + static_cast<long>(i));
  update.events.push_back(RobotEvent{RobotEvent::Type::Released, r.id, r.node, r.point_to, r.yaw});
}

void GuidanceTracker::releaseAll(TrackerUpdate& update) {
  while (!robots_active_.empty()) release(0, update);
}

}  // namespace mrg
