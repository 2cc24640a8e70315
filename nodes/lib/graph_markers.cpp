#include "lib/graph_markers.h"

#include "lib/markers.h"

namespace mrg_ros {

namespace {

using visualization_msgs::Marker;

Marker makeMarker(const std::string& ns, int id, int type, const ros::Time& stamp,
                  const GraphMarkerOptions& options) {
  return mrg_ros::makeMarker(options.frame_id, ns, id, type, stamp);
}

// Heights above the map plane, so that markers draw in a fixed order over the map.
constexpr double kZVoronoi = 0.01;
constexpr double kZCriticalLines = 0.02;
constexpr double kZEdges = 0.03;
constexpr double kZVertices = 0.05;
constexpr double kZLabels = 0.4;

}  // namespace

GraphMarkerOptions GraphMarkerOptions::scaled(double factor) const {
  GraphMarkerOptions o = *this;
  for (double* size : {&o.vertex_diameter, &o.edge_width, &o.label_height, &o.voronoi_point_size,
                       &o.critical_line_width}) {
    *size *= factor;
  }
  return o;
}

visualization_msgs::MarkerArray graphMarkers(const mrg::Graph& graph, const ros::Time& stamp,
                                             const GraphMarkerOptions& options) {
  visualization_msgs::MarkerArray array;
  array.markers.push_back(deleteAllMarker(options.frame_id, stamp));

  const auto n = static_cast<mrg::VertexId>(graph.numVertices());
  for (mrg::VertexId v = 0; v < n; ++v) {
    Marker m = makeMarker("vertices", v, Marker::SPHERE, stamp, options);
    m.pose.position = point(graph.vertex(v).x, graph.vertex(v).y, kZVertices);
    m.scale.x = m.scale.y = m.scale.z = options.vertex_diameter;
    m.color = colour(0.9f, 0.05f, 0.05f);
    array.markers.push_back(m);
  }
  int edge_id = 0;
  for (mrg::VertexId u = 0; u < n; ++u) {
    for (mrg::VertexId v : graph.adjacentNodes(u)) {
      if (v <= u) continue;
      Marker m = makeMarker("edges", edge_id++, Marker::LINE_LIST, stamp, options);
      m.scale.x = options.edge_width;
      m.color = colour(0.0f, 0.5f, 0.0f);
      m.points.push_back(point(graph.vertex(u).x, graph.vertex(u).y, kZEdges));
      m.points.push_back(point(graph.vertex(v).x, graph.vertex(v).y, kZEdges));
      array.markers.push_back(m);
    }
  }
  for (mrg::VertexId v = 0; v < n; ++v) {
    Marker m = makeMarker("labels", v, Marker::TEXT_VIEW_FACING, stamp, options);
    m.pose.position = point(graph.vertex(v).x + 0.5 * options.vertex_diameter,
                            graph.vertex(v).y + 0.5 * options.vertex_diameter, kZLabels);
    m.scale.z = options.label_height;
    m.color = colour(0.05f, 0.05f, 0.05f);
    m.text = std::to_string(v);
    array.markers.push_back(m);
  }
  return array;
}

visualization_msgs::MarkerArray buildResultMarkers(const mrg::OccupancyGrid& grid,
                                                   const mrg::GraphBuildResult& result,
                                                   const ros::Time& stamp,
                                                   const GraphMarkerOptions& options) {
  visualization_msgs::MarkerArray array = graphMarkers(result.graph, stamp, options);
  if (options.voronoi && !result.voronoi.empty()) {
    Marker m = makeMarker("voronoi", 0, Marker::POINTS, stamp, options);
    m.scale.x = m.scale.y = options.voronoi_point_size;
    m.color = colour(0.0f, 0.2f, 1.0f);
    m.points.reserve(result.voronoi.size());
    for (const mrg::VoronoiPoint& p : result.voronoi) {
      const mrg::Point2 w = grid.cellToWorld(p.cell);
      m.points.push_back(point(w.x, w.y, kZVoronoi));
    }
    array.markers.push_back(m);
  }
  if (options.critical_lines) {
    Marker m = makeMarker("critical_lines", 0, Marker::LINE_LIST, stamp, options);
    m.scale.x = options.critical_line_width;
    m.color = colour(0.65f, 0.0f, 0.0f);
    for (const mrg::CriticalPoint& p : result.critical_points) {
      const mrg::Point2 c = grid.cellToWorld(p.cell);
      for (const mrg::Cell& b : p.basis) {
        const mrg::Point2 w = grid.cellToWorld(b);
        m.points.push_back(point(w.x, w.y, kZCriticalLines));
        m.points.push_back(point(c.x, c.y, kZCriticalLines));
      }
    }
    if (!m.points.empty()) array.markers.push_back(m);
  }
  return array;
}

}  // namespace mrg_ros
