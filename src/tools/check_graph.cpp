// check_graph: judges a topological graph against its map with the sanity rules of
// graph_sanity.h (clearance, line of sight along edges, one component, separation, vertex count
// in proportion to the free area) and prints the report.
//
// The map is preprocessed with the same flags build_graph took (--min-obstacle-area ...), so the
// graph is checked against the map it was built from.
//
// Exit codes: 0 every rule passed, 1 a rule failed (or the map / graph / image could not be
// read or written), 2 bad command line.
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "command_line.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/graph/visibility.h"
#include "multi_robot_guidance/topology/graph_sanity.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/topology/stage_images.h"

namespace {

using mrg::kExitFailure;

void printUsage(std::ostream& out, mrg::GraphSanityParams sanity, mrg::PreprocessParams pre) {
  out << "Usage: check_graph --map MAP.yaml --graph GRAPH.yaml [--image OUT.png] [--write-map OUT.yaml]\n"
         "                   [parameters]\n"
         "\n"
         "Checks a topological graph against its map and prints one PASS/FAIL line per rule,\n"
         "then the details of every failure (vertices below the clearance, blocked edges, close\n"
         "vertex pairs, free space without a vertex). Exit status 1 when a rule fails.\n"
         "\n"
         "Options:\n"
         "  --map FILE      map_server YAML of the occupancy grid (required)\n"
         "  --graph FILE    graph YAML to check (required)\n"
         "  --image FILE    also write a PNG of the map and graph with the failures marked\n"
         "                  (blocked edges and bad vertices magenta, close pairs orange)\n"
         "  --write-map FILE  also write the map as checked (after preprocessing) as a\n"
         "                  map_server YAML + PGM pair, for the tools that follow (visibility)\n"
         "  --preset NAME   the preset the graph was built with (paper, the default, or slam):\n"
         "                  its preprocessing and min_part_area, before --config and the flags\n"
         "  --config FILE   the parameter file the graph was built with (build_graph --config;\n"
         "                  its sanity, preprocessing and shared fields apply, the rest is skipped)\n"
         "  --help          this text\n"
         "\n"
         "Sanity rules (default in brackets):\n"
      << mrg::describeFields(sanity.fields())
      << "\nMap preprocessing, as given to build_graph (run first when any is set):\n"
      << mrg::describeFields(pre.fields());
}

struct ToolOptions {
  std::string preset;  // "preset NAME[ + FILE]"
  std::string map_path;
  std::string graph_path;
  std::string image_path;
  std::string write_map_path;
};

// The parameter flags into `fields`' structs, the tool's own options into the result.
ToolOptions parseToolOptions(const std::vector<mrg::ParamField>& fields,
                             const std::vector<std::string>& args) {
  ToolOptions options;
  mrg::CommandLine command_line;
  options.preset = mrg::applyGraphPresetAndConfig(args, fields, command_line);
  command_line.params(fields)
      .option("--map", &options.map_path)
      .option("--graph", &options.graph_path)
      .option("--image", &options.image_path)
      .option("--write-map", &options.write_map_path);
  command_line.parse(args);
  command_line.require("--map");
  command_line.require("--graph");
  std::vector<mrg::ToolFile> inputs = mrg::mapInputFiles("--map", options.map_path);
  inputs.push_back({"--graph", options.graph_path});
  std::vector<mrg::ToolFile> outputs = {{"--image", options.image_path}};
  if (!options.write_map_path.empty()) {
    outputs.push_back({"--write-map", options.write_map_path});
    outputs.push_back({"the image of --write-map", mrg::savedMapImagePath(options.write_map_path)});
  }
  mrg::refuseOverwritingInputs(outputs, inputs);
  return options;
}

// The map with the graph, and over it what failed: bad vertices and blocked edges in magenta,
// close pairs in orange.
cv::Mat renderFailures(const mrg::OccupancyGrid& grid, const mrg::Graph& graph,
                       const mrg::GraphSanityReport& report) {
  mrg::StageImageOptions options;
  options.scale = mrg::stageImageScale(grid, options);
  mrg::MapCanvas canvas = mrg::renderMap(grid, options.scale);
  mrg::drawGraph(canvas, graph, options);
  const cv::Scalar bad(255, 0, 255), close(0, 140, 255);
  for (const mrg::BlockedEdge& e : report.blocked_edges) {
    cv::line(canvas.image, canvas.pixelOf(graph.position(e.a)), canvas.pixelOf(graph.position(e.b)), bad,
             options.edge_thickness + 1, cv::LINE_AA);
  }
  for (const mrg::ClosePair& p : report.close_pairs) {
    cv::line(canvas.image, canvas.pixelOf(graph.position(p.a)), canvas.pixelOf(graph.position(p.b)), close,
             options.edge_thickness + 1, cv::LINE_AA);
  }
  for (const mrg::VertexClearanceIssue& i : report.clearance_issues) {
    cv::circle(canvas.image, canvas.pixelOf(i.position), options.vertex_radius + 4, bad, 2, cv::LINE_AA);
  }
  int failed = 0;
  for (const mrg::SanityRule& r : report.rules) failed += r.passed ? 0 : 1;
  mrg::drawCaption(canvas, std::to_string(graph.numVertices()) + " vertices, " +
                               std::to_string(graph.numEdges()) + " edges: " +
                               (failed == 0 ? std::string("all rules pass")
                                            : std::to_string(failed) + " rule(s) fail"));
  return canvas.image;
}

int run(const std::vector<std::string>& args) {
  mrg::GraphSanityParams sanity_params;
  mrg::PreprocessParams preprocess_params;
  if (mrg::wantsHelp(args)) {
    printUsage(std::cout, sanity_params, preprocess_params);
    return 0;
  }
  std::vector<mrg::ParamField> fields = sanity_params.fields();
  for (const auto& f : preprocess_params.fields()) fields.push_back(f);
  const ToolOptions options = parseToolOptions(fields, args);

  mrg::OccupancyGrid grid = mrg::loadMap(options.map_path);
  std::cout << "map " << options.map_path << ": " << grid.width << " x " << grid.height << " cells at "
            << grid.resolution << " m (" << options.preset << ")\n";
  if (preprocess_params.enabled()) {
    mrg::PreprocessReport pre;
    grid = mrg::preprocessMap(grid, preprocess_params, &pre);
    std::cout << "preprocess: " << pre.obstacle_specks_removed << " obstacle specks removed, "
              << pre.free_islands_removed << " free islands removed, " << pre.gap_cells_closed
              << " gap cells closed\n";
  }
  if (!options.write_map_path.empty()) {
    mrg::saveMap(grid, options.write_map_path);
    std::cout << "map as checked -> " << options.write_map_path << "\n";
  }
  mrg::GraphLoadReport load_report;
  const mrg::Graph graph = mrg::loadGraphYaml(options.graph_path, &load_report);
  for (const std::string& warning : load_report.warnings) std::cerr << "check_graph: warning: " << warning << "\n";
  if (graph.numVertices() == 0) {
    std::cerr << "check_graph: " << options.graph_path << ": the graph has no vertices\n";
    return kExitFailure;
  }
  // A vertex far off the map is a graph in the wrong frame (or units), not one to judge rule by
  // rule: its lines of sight would run far beyond the map.
  mrg::checkGraphWithinMap(graph, grid, options.graph_path, options.map_path);
  std::cout << "graph " << options.graph_path << "\n";
  mrg::GraphSanityReport report = mrg::checkGraphSanity(grid, graph, sanity_params);
  report.notes = load_report.warnings;  // what the reader changed: notes, not rules
  std::cout << report.text(sanity_params);
  if (!options.image_path.empty()) {
    mrg::writePng(options.image_path, renderFailures(grid, graph, report));
    std::cout << "image -> " << options.image_path << "\n";
  }
  std::cout << (report.passed() ? "all rules pass\n" : "some rules FAIL\n");
  return report.passed() ? 0 : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) { return mrg::runTool(argc, argv, "check_graph", run); }
