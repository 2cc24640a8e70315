#pragma once
// From a person tracker's poses to the graph nodes the person reaches, for the guidance
// controller (GuidanceTracker takes the nodes). A real tracker gives a noisy position at a
// fixed rate with gaps; taking the nearest visible vertex of every pose (locateVertex) then
// flickers between vertices near each other and reports vertices the person only walks past
// at a distance. Here the person *arrives* at a vertex only when a pose comes within
// ~arrival_radius of it, in sight, and at least ~hysteresis nearer to it than to the vertex the
// person is at (at most half the distance between the two, so that standing at a vertex always
// reaches it): noise must then move a pose by ~hysteresis against the walk to bring the person
// back, so ~hysteresis should be about 4 sigma of the tracker's noise.
// A vertex that a gap in the poses skipped is reported in between, so the sequence stays a walk
// on the graph: when the person arrives at a vertex that is not adjacent to the last one, the
// common neighbour of the two that the walk since the last arrival (the lines between
// consecutive poses, a gap's line included) came nearest to, if within twice the arrival radius.
// No pose for ~lost_timeout: the track is lost (the controller pauses the episode) until the
// next pose.
#include <vector>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/util/parameters.h"

namespace mrg {

struct PersonTrackParams {
  double arrival_radius = 1.0;  // m
  double hysteresis = 1.0;      // m
  double lost_timeout = 2.0;    // s; 0: never lost
  std::vector<ParamField> fields();
};

struct PoseUpdate {
  // The vertices reached with this pose, in order: usually none or one; a vertex a gap skipped
  // comes before the one the pose is at. Empty when the person stays near the same vertex.
  std::vector<VertexId> entered;
  bool resumed = false;  // the first pose after the track was lost
  double gap = 0.0;      // s since the pose before (0 for the first pose)
};

class PersonTrack {
 public:
  // `graph` and `grid` must outlive the track.
  PersonTrack(const Graph& graph, const OccupancyGrid& grid, const VisibilityOptions& visibility,
              const PersonTrackParams& params);

  // Forgets the poses (a new episode): the person is at `node` (kNoVertex: the first pose
  // decides, as the nearest visible vertex, locateVertex).
  void reset(VertexId node = kNoVertex);
  // The person is at `p` at `time` (s, any clock that does not go back).
  PoseUpdate observe(const Point2& p, double time);
  // True once when the track becomes lost: a pose has come and none for lost_timeout until
  // `time`. lost() stays true until the next observe().
  bool checkLost(double time);

  bool lost() const { return lost_; }
  bool hasPose() const { return has_pose_; }
  VertexId node() const { return node_; }
  double lastPoseTime() const { return last_time_; }
  const PersonTrackParams& params() const { return params_; }

 private:
  // The vertex `p` arrives at (arrival radius, sight, hysteresis), else kNoVertex.
  VertexId arrival(const Point2& p) const;
  // The common neighbour of node_ and `to` the walk came nearest to (passage_), else kNoVertex.
  VertexId skippedBefore(VertexId to) const;
  void enter(VertexId node);

  const Graph& graph_;
  const OccupancyGrid& grid_;
  VisibilityOptions visibility_;
  PersonTrackParams params_;
  VertexId node_ = kNoVertex;
  bool has_pose_ = false;
  bool lost_ = false;
  double last_time_ = 0.0;
  Point2 last_point_{};
  // Per neighbour of node_ (adjacentNodes order): the nearest the walk came to it since the
  // arrival at node_.
  std::vector<double> passage_;
};

}  // namespace mrg
