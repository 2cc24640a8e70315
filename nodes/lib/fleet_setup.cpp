#include "lib/fleet_setup.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "multi_robot_guidance/graph/direction.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/map/map_loader.h"

namespace mrg_ros {

FleetWorld loadFleetWorld(NodeParams& params) {
  FleetWorld w;
  w.map_file = params.requiredString("map_file");
  w.graph_file = params.requiredString("graph_file");
  const int robots = params.integer("robots", 3, 1, 1000);
  const std::string homes = params.string("home_bases", "");
  w.task_seed = static_cast<uint64_t>(params.integer("task_seed", 0, 0, std::numeric_limits<int>::max()));
  params.fields(w.params.fields());
  mrg::GraphLoadReport report;
  w.graph = mrg::loadGraphYaml(w.graph_file, &report);
  const mrg::OccupancyGrid grid = mrg::loadMap(w.map_file);
  mrg::checkGraphWithinMap(w.graph, grid, w.graph_file, w.map_file);
  if (homes.empty()) {
    if (static_cast<size_t>(robots) > w.graph.numVertices()) {
      throw paramError(params.handle(), "robots", std::to_string(robots) + " robots but the graph " +
                                                      w.graph_file + " has only " +
                                                      std::to_string(w.graph.numVertices()) + " vertices");
    }
    w.home_bases = mrg::spreadHomeBases(w.graph, robots);
  } else {
    std::istringstream list(homes);
    std::string item;
    while (std::getline(list, item, ',')) {
      size_t used = 0;
      int v = -1;
      try {
        v = std::stoi(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      while (used < item.size() && item[used] == ' ') ++used;
      if (used != item.size() || item.empty() || !w.graph.contains(v)) {
        throw paramError(params.handle(), "home_bases", "\"" + item + "\" is not a vertex of " + w.graph_file +
                                                            " (" + std::to_string(w.graph.numVertices()) +
                                                            " vertices); expected a list such as \"3,7,12\"");
      }
      w.home_bases.push_back(v);
    }
    if (params.has("robots") && static_cast<int>(w.home_bases.size()) != robots) {
      throw paramError(params.handle(), "home_bases", "lists " + std::to_string(w.home_bases.size()) +
                                                          " vertices but ~robots is " + std::to_string(robots));
    }
  }
  w.visibility = mrg::VisibilityTable(w.graph, grid);
  return w;
}

std::string robotName(int robot) { return "robot_" + std::to_string(robot); }

void placeOnGraph(const mrg::FleetDomain& d, const mrg::Point2& p, mrg::VertexId destination,
                  double tolerance, mrg::RobotState& r) {
  const mrg::Graph& g = d.graph();
  const mrg::VertexId nearest = mrg::nearestVertex(g, p);
  const mrg::Point2 np = g.position(nearest);
  if (std::hypot(p.x - np.x, p.y - np.y) <= tolerance) {
    r.from = r.to = nearest;
    r.progress = 0.0;
    return;
  }
  // The nearest edge (segment distance), its endpoints by id.
  double best = std::numeric_limits<double>::infinity();
  mrg::VertexId ba = nearest, bb = nearest;
  double bt = 0.0;
  for (size_t u = 0; u < g.numVertices(); ++u) {
    const mrg::VertexId a = static_cast<mrg::VertexId>(u);
    for (mrg::VertexId b : g.adjacentNodes(a)) {
      if (b < a) continue;
      const mrg::Point2 pa = g.position(a), pb = g.position(b);
      const double dx = pb.x - pa.x, dy = pb.y - pa.y, l2 = dx * dx + dy * dy;
      const double t = l2 > 0.0 ? std::clamp(((p.x - pa.x) * dx + (p.y - pa.y) * dy) / l2, 0.0, 1.0) : 0.0;
      const double dist = std::hypot(pa.x + t * dx - p.x, pa.y + t * dy - p.y);
      if (dist < best) best = dist, ba = a, bb = b, bt = t;
    }
  }
  if (ba == bb) {
    r.from = r.to = nearest;
    r.progress = 0.0;
    return;
  }
  const double len = mrg::euclidDist(g, ba, bb);
  bool toward_b = bt >= 0.5;
  if (destination != mrg::kNoVertex) {
    toward_b = (1.0 - bt) * len + d.pathDistance(bb, destination) <= bt * len + d.pathDistance(ba, destination);
  }
  r.from = toward_b ? ba : bb;
  r.to = toward_b ? bb : ba;
  r.progress = (toward_b ? bt : 1.0 - bt) * len;
}

double headingYaw(const mrg::Graph& g, mrg::VertexId prev, mrg::VertexId node) {
  return prev == node ? 0.0 : mrg::nodeAngle(g, prev, node);
}

mrg::VertexId cameFrom(const mrg::Graph& g, mrg::VertexId node, const geometry_msgs::Pose& pose) {
  const auto& q = pose.orientation;
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (!std::isfinite(norm) || norm < 1e-9) return node;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  mrg::VertexId best = node;
  double best_diff = std::numeric_limits<double>::infinity();
  for (mrg::VertexId a : g.adjacentNodes(node)) {
    const double diff = mrg::absAngleDiff(mrg::nodeAngle(g, node, a), yaw + mrg::kPi);
    if (diff < best_diff) best_diff = diff, best = a;
  }
  return best;
}

}  // namespace mrg_ros
