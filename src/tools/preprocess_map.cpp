// preprocess_map: map_server map in, cleaned-up map_server map out (map preprocessing for SLAM
// maps: obstacle specks, free islands, wall gaps, unknown as free). Every PreprocessParams
// field is a flag, generated from its fields() list, so the values tried here are the ones to
// give build_graph or the graph_builder node.
//
// Exit codes: 0 done, 1 the map could not be read or written (nothing half-written),
// 2 bad command line.
#include <iostream>
#include <string>
#include <vector>

#include "command_line.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/util/parameters.h"

namespace {

void printUsage(std::ostream& out, mrg::PreprocessParams params) {
  out << "Usage: preprocess_map IN.yaml OUT.yaml [parameters]\n"
         "\n"
         "Loads IN.yaml (map_server format), cleans it up and writes OUT.yaml + OUT.pgm\n"
         "(trinary: free 254, occupied 0, unknown 205) atomically. Prints what each step did.\n"
         "Steps, in this order, each off at 0: unknown as free, wall-gap closing, obstacle\n"
         "specks, free islands.\n"
         "\n"
         "Parameters (defaults in parentheses):\n"
      << mrg::describeFields(params.fields());
}

int run(const std::vector<std::string>& args) {
  mrg::PreprocessParams params;
  if (mrg::wantsHelp(args)) {
    printUsage(std::cout, params);
    return 0;
  }
  std::vector<std::string> paths;
  mrg::CommandLine command_line;
  command_line.params(params.fields()).positionals(&paths);
  command_line.parse(args);
  if (paths.size() != 2) {
    throw mrg::UsageError("expected IN.yaml OUT.yaml, got " + std::to_string(paths.size()) +
                          " paths (see --help)");
  }
  mrg::refuseOverwritingInputs({{"OUT.yaml", paths[1]}, {"its image", mrg::savedMapImagePath(paths[1])}},
                               mrg::mapInputFiles("IN.yaml", paths[0]));
  const mrg::OccupancyGrid grid = mrg::loadMap(paths[0]);
  mrg::PreprocessReport report;
  const mrg::OccupancyGrid out = mrg::preprocessMap(grid, params, &report);
  for (const std::string& line : report.log) std::cout << line << "\n";
  std::cout << "free cells: " << grid.countFree() << " -> " << out.countFree() << "\n";
  mrg::saveMap(out, paths[1]);
  std::cout << "wrote " << paths[1] << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return mrg::runTool(argc, argv, "preprocess_map", run); }
