#pragma once
// Topological graphs and graph-building stages as rviz markers (visualization_msgs/MarkerArray).
//
// Namespaces, so that displays can switch them and tests can count them:
//   "vertices"        one SPHERE per vertex, marker id = vertex id
//   "edges"           one LINE_LIST marker (2 points) per edge u < v, ids 0.. in (u, v) order
//   "labels"          one TEXT_VIEW_FACING per vertex (its id), marker id = vertex id
//   "voronoi"         one POINTS marker (id 0) with every Voronoi point (graph builder only)
//   "critical_lines"  one LINE_LIST marker (id 0): each critical point to its basis cells
// Every array starts with a DELETEALL marker (namespace "", id 0), so that a new, smaller graph
// leaves no stale markers behind.
#include <string>

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include "multi_robot_guidance/graph/graph.h"
#include "multi_robot_guidance/map/occupancy_grid.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace mrg_ros {

struct GraphMarkerOptions {
  std::string frame_id = "map";
  double vertex_diameter = 0.35;  // m
  double edge_width = 0.06;       // m
  double label_height = 0.45;     // m, text height
  double voronoi_point_size = 0.05;  // m
  double critical_line_width = 0.04; // m
  bool voronoi = true;            // add the "voronoi" marker (buildResultMarkers)
  bool critical_lines = true;     // add the "critical_lines" marker (buildResultMarkers)
  // Every size times `factor` (markerScaleFor).
  GraphMarkerOptions scaled(double factor) const;
};

// DELETEALL, then vertices, edges and labels.
visualization_msgs::MarkerArray graphMarkers(const mrg::Graph& graph, const ros::Time& stamp,
                                             const GraphMarkerOptions& options = {});

// graphMarkers(result.graph) plus, as the options say, the Voronoi points and critical lines
// (in world coordinates of `grid`, the map the result was built from). Empty point sets add no
// marker (rviz warns about empty POINTS / LINE_LIST markers).
visualization_msgs::MarkerArray buildResultMarkers(const mrg::OccupancyGrid& grid,
                                                   const mrg::GraphBuildResult& result,
                                                   const ros::Time& stamp,
                                                   const GraphMarkerOptions& options = {});

}  // namespace mrg_ros
