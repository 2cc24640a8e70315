#include "multi_robot_guidance/topology/graph_sanity.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "multi_robot_guidance/map/free_parts.h"
#include "multi_robot_guidance/topology/voronoi.h"

namespace mrg {

namespace {

// Clearances are compared with a little slack so that a vertex exactly at the threshold (a
// distance computed from an integer squared distance) passes however it was rounded.
constexpr double kClearanceSlack = 1e-9;

std::string fmt(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string pointText(const Point2& p) {
  return "(" + fmt("%.2f", p.x) + ", " + fmt("%.2f", p.y) + ")";
}

// The Bresenham line isVisible walks (graph.h), counted instead of stopped at the first
// blocking cell, so a blocked edge can be described (how much of it runs through walls).
BlockedEdge describeLine(const OccupancyGrid& grid, const Point2& a, const Point2& b,
                         bool unknown_blocks) {
  BlockedEdge info;
  bool first = true;
  walkLineCells(grid, a, b, [&](int x, int y) {
    ++info.line_cells;
    if (blocksSight(grid, x, y, unknown_blocks)) {
      ++info.blocked_cells;
      if (first) {
        info.first_blocked = grid.cellToWorld(x, y);
        first = false;
      }
    }
    return true;
  });
  return info;
}

// 8-connected components of the cells at or above the clearance: label per cell (-1 for none)
// and each component's cell count and coordinate sums.
struct Components {
  std::vector<int> label;
  std::vector<long long> cells;
  std::vector<double> sum_x, sum_y;
};

Components labelComponents(const OccupancyGrid& grid, const std::vector<float>& clearance,
                           double min_clearance) {
  const int w = grid.width, h = grid.height;
  Components comp;
  comp.label.assign(static_cast<size_t>(w) * h, -1);
  std::vector<int> stack;
  for (int start = 0; start < w * h; ++start) {
    if (comp.label[start] != -1 || clearance[start] + kClearanceSlack < min_clearance ||
        grid.data[start] != kCellFree) {
      continue;
    }
    const int id = static_cast<int>(comp.cells.size());
    comp.cells.push_back(0);
    comp.sum_x.push_back(0.0);
    comp.sum_y.push_back(0.0);
    comp.label[start] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % w, y = i / w;
      ++comp.cells[id];
      comp.sum_x[id] += x;
      comp.sum_y[id] += y;
      for (int ny = y - 1; ny <= y + 1; ++ny) {
        for (int nx = x - 1; nx <= x + 1; ++nx) {
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          const int j = ny * w + nx;
          if (comp.label[j] != -1 || grid.data[j] != kCellFree ||
              clearance[j] + kClearanceSlack < min_clearance) {
            continue;
          }
          comp.label[j] = id;
          stack.push_back(j);
        }
      }
    }
  }
  return comp;
}

// The component a vertex belongs to: that of its cell, else of the nearest labelled cell within
// `radius` cells (a vertex just below the clearance still serves the room it stands in).
int componentOfVertex(const OccupancyGrid& grid, const Components& comp, const Cell& c, int radius) {
  if (grid.inBounds(c) && comp.label[grid.index(c.x, c.y)] >= 0) return comp.label[grid.index(c.x, c.y)];
  int best = -1;
  long long best_d = -1;
  for (int y = c.y - radius; y <= c.y + radius; ++y) {
    for (int x = c.x - radius; x <= c.x + radius; ++x) {
      if (!grid.inBounds(x, y) || comp.label[grid.index(x, y)] < 0) continue;
      const long long d = static_cast<long long>(x - c.x) * (x - c.x) + static_cast<long long>(y - c.y) * (y - c.y);
      if (d <= static_cast<long long>(radius) * radius && (best_d < 0 || d < best_d)) {
        best_d = d;
        best = comp.label[grid.index(x, y)];
      }
    }
  }
  return best;
}

}  // namespace

std::vector<ParamField> GraphSanityParams::fields() {
  return {
      ParamField::realField("min_clearance", "m", "every vertex at least this far from a non-free cell",
                            &min_clearance, 0.0, 1e300),
      ParamField::realField("merge_distance", "m", "no two mutually visible vertices closer than this",
                            &merge_distance, 0.0, 1e300),
      ParamField::realField("min_line_of_sight_share", "", "share of edges that must be a clear line of sight",
                            &min_line_of_sight_share, 0.0, 1.0),
      ParamField::realField("min_vertices_per_100m2", "1/(100 m^2)",
                            "lowest vertex count per 100 m^2 of served free area", &min_vertices_per_100m2,
                            0.0, 1e300),
      ParamField::realField("max_vertices_per_100m2", "1/(100 m^2)",
                            "highest vertex count per 100 m^2 of served free area", &max_vertices_per_100m2,
                            0.0, 1e300),
      ParamField::flagField("close_pairs_through_walls_fail",
                            "close vertices that do not see each other also fail the separation rule",
                            &close_pairs_through_walls_fail),
      ParamField::flagField("unknown_blocks_sight", "unknown cells block the line of sight",
                            &unknown_blocks_sight),
      ParamField::realField("list_dropped_min_area", "m^2",
                            "free parts without a vertex smaller than this are only counted",
                            &list_dropped_min_area, 0.0, 1e300),
      ParamField::realField("min_part_area", "m^2",
                            "every free part at least this large must hold a vertex (inf: the largest)",
                            &min_part_area, 0.0, 1e300),
      ParamField::realField("exterior_border_share", "",
                            "a free part holding this share of the map border's cells is the outside of a plan (above 1: none)",
                            &exterior_border_share, 0.001, 2.0),
  };
}

std::vector<float> clearanceMap(const OccupancyGrid& grid) {
  const DistanceField field = computeDistanceField(grid, 1);
  std::vector<float> clearance(field.squared_distance.size());
  for (size_t i = 0; i < clearance.size(); ++i) {
    clearance[i] = grid.data[i] == kCellFree
                       ? static_cast<float>(std::sqrt(static_cast<double>(field.squared_distance[i])) *
                                            grid.resolution)
                       : 0.0f;
  }
  return clearance;
}

bool GraphSanityReport::passed() const {
  for (const SanityRule& r : rules) {
    if (!r.passed) return false;
  }
  return true;
}

const SanityRule* GraphSanityReport::rule(const std::string& name) const {
  for (const SanityRule& r : rules) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

namespace {

// Rule 1: every vertex on a free cell at least min_clearance from the nearest non-free cell.
void clearanceRule(const OccupancyGrid& grid, const Graph& graph, const std::vector<float>& clearance,
                   const GraphSanityParams& params, GraphSanityReport& report) {
  const size_t n = graph.numVertices();
  report.min_vertex_clearance = kInfinity;
  for (size_t v = 0; v < n; ++v) {
    const Point2 p = graph.position(static_cast<VertexId>(v));
    const Cell c = grid.worldToCell(p);
    VertexClearanceIssue issue;
    issue.vertex = static_cast<VertexId>(v);
    issue.position = p;
    if (!grid.inBounds(c)) {
      issue.problem = "outside the map";
    } else if (grid.at(c) != kCellFree) {
      issue.problem = grid.at(c) == kCellUnknown ? "on an unknown cell" : "on an occupied cell";
    } else {
      issue.clearance = clearance[static_cast<size_t>(grid.index(c.x, c.y))];
      if (issue.clearance + kClearanceSlack < params.min_clearance) issue.problem = "below the clearance";
    }
    if (issue.clearance < report.min_vertex_clearance) {
      report.min_vertex_clearance = issue.clearance;
      report.min_clearance_vertex = issue.vertex;
    }
    if (!issue.problem.empty()) report.clearance_issues.push_back(issue);
  }
  SanityRule r;
  r.name = "clearance";
  r.passed = report.clearance_issues.empty();
  r.summary = std::to_string(n - report.clearance_issues.size()) + "/" + std::to_string(n) +
              " vertices on free cells with clearance >= " + fmt("%.2f", params.min_clearance) +
              " m; lowest " + fmt("%.2f", report.min_vertex_clearance) + " m (vertex " +
              std::to_string(report.min_clearance_vertex) + ")";
  report.rules.push_back(r);
}

// Rule 2: at least min_line_of_sight_share of the edges a clear line of sight; the others listed.
void lineOfSightRule(const OccupancyGrid& grid, const Graph& graph, const GraphSanityParams& params,
                     GraphSanityReport& report) {
  VisibilityOptions sight;
  sight.unknown_blocks = params.unknown_blocks_sight;
  size_t clear_edges = 0, edges = 0;
  for (size_t u = 0; u < graph.numVertices(); ++u) {
    for (VertexId v : graph.adjacentNodes(static_cast<VertexId>(u))) {
      if (static_cast<size_t>(v) <= u) continue;
      ++edges;
      const Point2 a = graph.position(static_cast<VertexId>(u)), b = graph.position(v);
      if (isVisible(grid, a, b, sight)) {
        ++clear_edges;
        continue;
      }
      BlockedEdge e = describeLine(grid, a, b, params.unknown_blocks_sight);
      e.a = static_cast<VertexId>(u);
      e.b = v;
      e.length = euclidDist(graph, e.a, e.b);
      report.blocked_edges.push_back(e);
    }
  }
  report.line_of_sight_share = edges == 0 ? 1.0 : static_cast<double>(clear_edges) / edges;
  SanityRule r;
  r.name = "line_of_sight";
  r.passed = report.line_of_sight_share + 1e-12 >= params.min_line_of_sight_share;
  r.summary = std::to_string(clear_edges) + "/" + std::to_string(edges) + " edges clear (" +
              fmt("%.1f", 100.0 * report.line_of_sight_share) + "%, need >= " +
              fmt("%.0f", 100.0 * params.min_line_of_sight_share) + "%)";
  report.rules.push_back(r);
}

// The free components at the clearance, each with its vertex count, largest first; the served
// and dropped areas follow from them (rules 3 and 5).
void freeComponents(const OccupancyGrid& grid, const Graph& graph, const std::vector<float>& clearance,
                    const GraphSanityParams& params, GraphSanityReport& report) {
  const double cell_area = grid.resolution * grid.resolution;
  const Components comp = labelComponents(grid, clearance, params.min_clearance);
  const FreeParts parts = findFreeParts(grid, params.exterior_border_share);
  std::vector<int> vertices_in(comp.cells.size(), 0);
  std::vector<std::vector<int>> graph_components(comp.cells.size());
  std::vector<int> component_of(graph.numVertices(), -1);
  const auto components = graph.connectedComponents();
  for (size_t c = 0; c < components.size(); ++c) {
    for (VertexId v : components[c]) component_of[static_cast<size_t>(v)] = static_cast<int>(c);
  }
  const int search_radius = std::max(1, static_cast<int>(std::ceil(1.0 / grid.resolution)));
  for (size_t v = 0; v < graph.numVertices(); ++v) {
    const int id = componentOfVertex(grid, comp, grid.worldToCell(graph.position(static_cast<VertexId>(v))),
                                     search_radius);
    if (id < 0) continue;
    ++vertices_in[static_cast<size_t>(id)];
    std::vector<int>& in = graph_components[static_cast<size_t>(id)];
    if (std::find(in.begin(), in.end(), component_of[v]) == in.end()) in.push_back(component_of[v]);
  }
  std::vector<int> first_cell(comp.cells.size(), -1);
  for (size_t i = 0; i < comp.label.size(); ++i) {
    if (comp.label[i] >= 0 && first_cell[static_cast<size_t>(comp.label[i])] < 0) {
      first_cell[static_cast<size_t>(comp.label[i])] = static_cast<int>(i);
    }
  }
  for (size_t i = 0; i < comp.cells.size(); ++i) {
    FreeComponent fc;
    fc.area = static_cast<double>(comp.cells[i]) * cell_area;
    const double cx = comp.sum_x[i] / static_cast<double>(comp.cells[i]);
    const double cy = comp.sum_y[i] / static_cast<double>(comp.cells[i]);
    fc.centroid = Point2{grid.origin_x + (cx + 0.5) * grid.resolution, grid.origin_y + (cy + 0.5) * grid.resolution};
    fc.vertices = vertices_in[i];
    fc.graph_components = graph_components[i];
    std::sort(fc.graph_components.begin(), fc.graph_components.end());
    const int part = parts.label[static_cast<size_t>(first_cell[i])];
    fc.exterior = part >= 0 && parts.parts[static_cast<size_t>(part)].exterior;
    if (fc.vertices > 0) {
      report.served_area += fc.area;
    } else if (fc.exterior) {
      report.exterior_area += fc.area;
    } else {
      report.dropped_area += fc.area;
      ++report.dropped_components;
    }
    report.free_components.push_back(fc);
  }
  std::stable_sort(report.free_components.begin(), report.free_components.end(),
                   [](const FreeComponent& a, const FreeComponent& b) { return a.area > b.area; });
  report.free_area = static_cast<double>(grid.countFree()) * cell_area;
}

// Rule 3: one connected graph (with min_part_area finite, one component per free part); the free
// space it does not reach is reported alongside.
void connectedRule(const OccupancyGrid& grid, const Graph& graph, const std::vector<float>& clearance,
                   const GraphSanityParams& params, GraphSanityReport& report) {
  for (const auto& component : graph.connectedComponents()) report.component_sizes.push_back(component.size());
  freeComponents(grid, graph, clearance, params, report);
  SanityRule r;
  r.name = "connected";
  const bool per_part = std::isfinite(params.min_part_area);
  size_t split_parts = 0;
  for (const FreeComponent& c : report.free_components) split_parts += c.graph_components.size() > 1 ? 1 : 0;
  r.passed = per_part ? split_parts == 0 : report.component_sizes.size() == 1;
  r.summary = std::to_string(report.component_sizes.size()) + " connected component" +
              (report.component_sizes.size() == 1 ? "" : "s") +
              (per_part ? " (one per free part wanted; " + std::to_string(split_parts) + " parts hold several)"
                        : std::string()) +
              "; free area at the clearance: " + fmt("%.1f", report.served_area) + " m^2 served, " +
              fmt("%.1f", report.dropped_area) + " m^2 in " + std::to_string(report.dropped_components) +
              " parts without a vertex" +
              (report.exterior_area > 0 ? ", " + fmt("%.1f", report.exterior_area) + " m^2 outside the building"
                                        : std::string());
  report.rules.push_back(r);
}

// Rule 6: every free part of min_part_area (the largest with infinity) holds a vertex, the
// outside of a floor plan excepted.
void coveredRule(const GraphSanityParams& params, GraphSanityReport& report) {
  const FreeComponent* largest = nullptr;
  size_t wanted = 0;
  for (const FreeComponent& c : report.free_components) {  // largest first
    if (c.exterior) continue;
    const bool needs = largest == nullptr || c.area >= params.min_part_area;
    if (largest == nullptr) largest = &c;
    if (!needs) continue;
    ++wanted;
    if (c.vertices == 0) report.uncovered_parts.push_back(c);
  }
  SanityRule r;
  r.name = "covered";
  r.passed = report.uncovered_parts.empty();
  r.summary = std::to_string(wanted - report.uncovered_parts.size()) + "/" + std::to_string(wanted) +
              " free parts " +
              (std::isfinite(params.min_part_area) ? "of >= " + fmt("%.1f", params.min_part_area) + " m^2"
                                                   : std::string("(the largest)")) +
              " hold a vertex";
  report.rules.push_back(r);
}

// The largest clique (Bron-Kerbosch with pivoting; graphs of a few hundred sparse vertices).
void growClique(const Graph& g, std::vector<VertexId> r, std::vector<VertexId> p, std::vector<VertexId> x,
                size_t& best) {
  if (p.empty() && x.empty()) {
    best = std::max(best, r.size());
    return;
  }
  if (r.size() + p.size() <= best) return;
  VertexId pivot = !p.empty() ? p.front() : x.front();
  size_t pivot_degree = 0;
  for (const auto* set : {&p, &x}) {
    for (VertexId u : *set) {
      size_t k = 0;
      for (VertexId v : p) k += g.hasEdge(u, v) ? 1 : 0;
      if (k > pivot_degree) {
        pivot_degree = k;
        pivot = u;
      }
    }
  }
  const std::vector<VertexId> candidates = p;
  for (VertexId v : candidates) {
    if (g.hasEdge(pivot, v)) continue;
    std::vector<VertexId> np, nx;
    for (VertexId u : p) if (g.hasEdge(u, v)) np.push_back(u);
    for (VertexId u : x) if (g.hasEdge(u, v)) nx.push_back(u);
    r.push_back(v);
    growClique(g, r, np, nx, best);
    r.pop_back();
    p.erase(std::find(p.begin(), p.end(), v));
    x.push_back(v);
  }
}

// The shape of the graph in open halls (no rule): degree, crossing edges, the largest clique.
void measureShape(const Graph& graph, GraphSanityReport& report) {
  const size_t n = graph.numVertices();
  std::vector<std::pair<VertexId, VertexId>> edges;
  for (size_t u = 0; u < n; ++u) {
    const auto& adjacent = graph.adjacentNodes(static_cast<VertexId>(u));
    if (adjacent.size() > report.max_degree) {
      report.max_degree = adjacent.size();
      report.max_degree_vertex = static_cast<VertexId>(u);
    }
    for (VertexId v : adjacent) {
      if (static_cast<size_t>(v) > u) edges.emplace_back(static_cast<VertexId>(u), v);
    }
  }
  std::vector<char> crosses(edges.size(), 0);
  for (size_t i = 0; i < edges.size(); ++i) {
    for (size_t j = i + 1; j < edges.size(); ++j) {
      if (edgesCross(graph, edges[i].first, edges[i].second, edges[j].first, edges[j].second)) {
        crosses[i] = crosses[j] = 1;
      }
    }
  }
  for (char c : crosses) report.crossing_edges += c ? 1 : 0;
  std::vector<VertexId> all;
  for (size_t v = 0; v < n; ++v) all.push_back(static_cast<VertexId>(v));
  growClique(graph, {}, all, {}, report.largest_clique);
}

// Rule 4: no two vertices that see each other closer than merge_distance (pairs with a wall
// between them fail only when close_pairs_through_walls_fail).
void separationRule(const OccupancyGrid& grid, const Graph& graph, const GraphSanityParams& params,
                    GraphSanityReport& report) {
  VisibilityOptions sight;
  sight.unknown_blocks = params.unknown_blocks_sight;
  const size_t n = graph.numVertices();
  for (size_t u = 0; u < n; ++u) {
    for (size_t v = u + 1; v < n; ++v) {
      const double d = euclidDist(graph, static_cast<VertexId>(u), static_cast<VertexId>(v));
      report.min_vertex_distance = std::min(report.min_vertex_distance, d);
      if (d >= params.merge_distance) continue;
      ClosePair pair;
      pair.a = static_cast<VertexId>(u);
      pair.b = static_cast<VertexId>(v);
      pair.distance = d;
      pair.adjacent = graph.hasEdge(pair.a, pair.b);
      pair.visible = isVisible(grid, graph.position(pair.a), graph.position(pair.b), sight);
      report.close_pairs.push_back(pair);
    }
  }
  std::stable_sort(report.close_pairs.begin(), report.close_pairs.end(),
                   [](const ClosePair& a, const ClosePair& b) { return a.distance < b.distance; });
  size_t failing = 0, behind_walls = 0;
  for (const ClosePair& p : report.close_pairs) {
    if (p.visible || params.close_pairs_through_walls_fail) ++failing;
    if (!p.visible) ++behind_walls;
  }
  SanityRule r;
  r.name = "separation";
  r.passed = failing == 0;
  r.summary = std::to_string(report.close_pairs.size()) + " vertex pairs closer than " +
              fmt("%.2f", params.merge_distance) + " m (" + std::to_string(behind_walls) +
              " with a wall between" + (params.close_pairs_through_walls_fail ? ", counted" : ", allowed") +
              "); nearest pair " + (n > 1 ? fmt("%.2f", report.min_vertex_distance) + " m" : "none");
  report.rules.push_back(r);
}

// Rule 5: vertices per 100 m^2 of the served free area within [min, max] (after rule 3, which
// measures that area).
void proportionRule(size_t n, const GraphSanityParams& params, GraphSanityReport& report) {
  report.vertices_per_100m2 = report.served_area > 0 ? 100.0 * static_cast<double>(n) / report.served_area : kInfinity;
  SanityRule r;
  r.name = "proportion";
  r.passed = report.vertices_per_100m2 >= params.min_vertices_per_100m2 &&
             report.vertices_per_100m2 <= params.max_vertices_per_100m2;
  r.summary = std::to_string(n) + " vertices for " + fmt("%.1f", report.served_area) + " m^2 served: " +
              fmt("%.2f", report.vertices_per_100m2) + " per 100 m^2 (allowed " +
              fmt("%.2f", params.min_vertices_per_100m2) + " .. " + fmt("%.2f", params.max_vertices_per_100m2) + ")";
  report.rules.push_back(r);
}

}  // namespace

GraphSanityReport checkGraphSanity(const OccupancyGrid& grid, const Graph& graph,
                                   const GraphSanityParams& params) {
  if (graph.numVertices() == 0) throw std::invalid_argument("graph sanity: the graph has no vertices");
  if (grid.width <= 0 || grid.height <= 0 || grid.resolution <= 0 ||
      grid.data.size() != static_cast<size_t>(grid.width) * grid.height) {
    throw std::invalid_argument("graph sanity: the map is empty or malformed");
  }
  GraphSanityReport report;
  report.num_vertices = graph.numVertices();
  report.num_edges = graph.numEdges();
  const std::vector<float> clearance = clearanceMap(grid);
  clearanceRule(grid, graph, clearance, params, report);
  lineOfSightRule(grid, graph, params, report);
  connectedRule(grid, graph, clearance, params, report);
  separationRule(grid, graph, params, report);
  proportionRule(graph.numVertices(), params, report);
  coveredRule(params, report);
  measureShape(graph, report);
  return report;
}

std::string GraphSanityReport::text(const GraphSanityParams& params) const {
  std::ostringstream out;
  out << "graph: " << num_vertices << " vertices, " << num_edges << " edges; map free area "
      << fmt("%.1f", free_area) << " m^2\n";
  for (const SanityRule& r : rules) {
    out << (r.passed ? "PASS " : "FAIL ") << r.name << ": " << r.summary << "\n";
  }
  out << "shape: highest degree " << max_degree << " (vertex " << max_degree_vertex << "), " << crossing_edges
      << " of " << num_edges << " edges cross another edge, largest clique " << largest_clique << " vertices\n";
  for (const std::string& note : notes) out << "  note: " << note << "\n";
  for (const VertexClearanceIssue& i : clearance_issues) {
    out << "  clearance: vertex " << i.vertex << " at " << pointText(i.position) << " " << i.problem;
    if (i.problem == "below the clearance") out << " (" << fmt("%.2f", i.clearance) << " m)";
    out << "\n";
  }
  for (const BlockedEdge& e : blocked_edges) {
    out << "  line_of_sight: edge " << e.a << "-" << e.b << " (" << fmt("%.2f", e.length) << " m) blocked at "
        << pointText(e.first_blocked) << ", " << e.blocked_cells << "/" << e.line_cells << " cells\n";
  }
  if (component_sizes.size() > 1) {
    out << "  connected: component sizes";
    for (size_t s : component_sizes) out << " " << s;
    out << "\n";
  }
  int unlisted = 0;
  double unlisted_area = 0.0;
  for (const FreeComponent& c : uncovered_parts) {
    out << "  covered: free part of " << fmt("%.1f", c.area) << " m^2 around " << pointText(c.centroid)
        << " has no vertex\n";
  }
  for (const FreeComponent& c : free_components) {
    if (c.vertices > 0 || c.exterior) continue;
    if (c.area < params.list_dropped_min_area) {
      ++unlisted;
      unlisted_area += c.area;
      continue;
    }
    out << "  dropped: free part of " << fmt("%.1f", c.area) << " m^2 around " << pointText(c.centroid)
        << " has no vertex\n";
  }
  if (unlisted > 0) {
    out << "  dropped: " << unlisted << " smaller free parts (< " << fmt("%.1f", params.list_dropped_min_area)
        << " m^2), " << fmt("%.1f", unlisted_area) << " m^2 together\n";
  }
  for (const ClosePair& p : close_pairs) {
    out << "  separation: vertices " << p.a << " and " << p.b << " " << fmt("%.2f", p.distance) << " m apart"
        << (p.adjacent ? ", joined by an edge" : "") << (p.visible ? ", see each other" : ", wall between")
        << "\n";
  }
  return out.str();
}

}  // namespace mrg
