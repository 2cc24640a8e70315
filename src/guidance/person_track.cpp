#include "multi_robot_guidance/guidance/person_track.h"

#include <algorithm>
#include <cmath>

namespace mrg {

namespace {

double distance(const Point2& a, const Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

double distanceToSegment(const Point2& p, const Point2& a, const Point2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return distance(p, Point2{a.x + t * dx, a.y + t * dy});
}

}  // namespace

std::vector<ParamField> PersonTrackParams::fields() {
  return {
      ParamField::realField("arrival_radius", "m",
                            "a pose reaches a vertex when this near to it and in sight", &arrival_radius,
                            0.01, 1e6),
      ParamField::realField("hysteresis", "m",
                            "and this much nearer to it than to the vertex the person is at (at most half their distance)",
                            &hysteresis, 0.0, 1e6),
      ParamField::realField("lost_timeout", "s",
                            "no pose for this long: the track is lost and the episode paused (0: never)",
                            &lost_timeout, 0.0, 1e6),
  };
}

PersonTrack::PersonTrack(const Graph& graph, const OccupancyGrid& grid,
                         const VisibilityOptions& visibility, const PersonTrackParams& params)
    : graph_(graph), grid_(grid), visibility_(visibility), params_(params) {}

void PersonTrack::reset(VertexId node) {
  enter(graph_.contains(node) ? node : kNoVertex);
  has_pose_ = false;
  lost_ = false;
  last_time_ = 0.0;
}

PoseUpdate PersonTrack::observe(const Point2& p, double time) {
  PoseUpdate update;
  if (has_pose_) update.gap = std::max(0.0, time - last_time_);
  update.resumed = lost_;
  lost_ = false;
  const Point2 before = has_pose_ ? last_point_ : p;
  has_pose_ = true;
  last_time_ = time;
  last_point_ = p;
  if (graph_.numVertices() == 0) return update;
  if (node_ == kNoVertex) {
    enter(locateVertex(graph_, grid_, p, visibility_));
    update.entered.push_back(node_);
    return update;
  }
  // How near the walk since the arrival at node_ (the lines between consecutive poses) came to
  // each neighbour of node_.
  const std::vector<VertexId>& neighbours = graph_.adjacentNodes(node_);
  for (size_t i = 0; i < neighbours.size(); ++i) {
    passage_[i] = std::min(passage_[i], distanceToSegment(graph_.position(neighbours[i]), before, p));
  }
  const VertexId next = arrival(p);
  if (next == kNoVertex) return update;
  if (!graph_.hasEdge(node_, next)) {
    const VertexId skipped = skippedBefore(next);
    if (skipped != kNoVertex) update.entered.push_back(skipped);
  }
  update.entered.push_back(next);
  enter(next);
  return update;
}

bool PersonTrack::checkLost(double time) {
  if (lost_ || !has_pose_ || params_.lost_timeout <= 0) return false;
  if (time - last_time_ < params_.lost_timeout) return false;
  lost_ = true;
  return true;
}

VertexId PersonTrack::arrival(const Point2& p) const {
  const double from_current = distance(p, graph_.position(node_));
  VertexId best = kNoVertex;
  double best_d = params_.arrival_radius;
  for (size_t i = 0; i < graph_.numVertices(); ++i) {
    const auto v = static_cast<VertexId>(i);
    if (v == node_) continue;
    const double d = distance(p, graph_.position(v));
    // At most half the two vertices' distance, so that standing at a vertex always reaches it.
    const double hysteresis = std::min(params_.hysteresis, 0.5 * distance(graph_.position(v), graph_.position(node_)));
    if (d > best_d || d + hysteresis > from_current) continue;
    if (!isVisible(grid_, p, graph_.position(v), visibility_)) continue;
    best = v;
    best_d = d;
  }
  return best;
}

VertexId PersonTrack::skippedBefore(VertexId to) const {
  VertexId best = kNoVertex;
  double best_d = 2.0 * params_.arrival_radius;
  const std::vector<VertexId>& neighbours = graph_.adjacentNodes(node_);
  for (size_t i = 0; i < neighbours.size(); ++i) {
    if (graph_.hasEdge(neighbours[i], to) && passage_[i] <= best_d) {
      best = neighbours[i];
      best_d = passage_[i];
    }
  }
  return best;
}

void PersonTrack::enter(VertexId node) {
  node_ = node;
  passage_.assign(node == kNoVertex ? 0 : graph_.adjacentNodes(node).size(), kInfinity);
}

}  // namespace mrg
