// build_graph: occupancy-grid map (map_server YAML) -> topological graph YAML, optionally with
// pictures of every stage. Every GraphBuilderParams / PreprocessParams field is a flag,
// generated from their fields() lists.
//
// Exit codes: 0 done, 1 the map, the build or an output failed (nothing half-written),
// 2 bad command line.
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/util/atomic_file.h"
#include "command_line.h"
#include "multi_robot_guidance/graph/graph_io.h"
#include "multi_robot_guidance/topology/graph_pipeline.h"
#include "multi_robot_guidance/map/map_loader.h"
#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/topology/stage_images.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace {

void printUsage(std::ostream& out, mrg::GraphBuilderParams builder, mrg::PreprocessParams pre) {
  out << "Usage: build_graph --map MAP.yaml --out GRAPH.yaml [--images DIR] [parameters]\n"
         "\n"
         "Builds the topological graph of a map (the paper's Topological Map Generation) and\n"
         "writes it as graph YAML ({id, x, y, size, edges} per vertex). Prints the vertex and\n"
         "edge counts after each stage.\n"
         "\n"
         "Options:\n"
         "  --map FILE          map_server YAML of the occupancy grid (required)\n"
         "  --out FILE          graph YAML to write, atomically (required)\n"
         "  --images DIR        also write the stage pictures 01_voronoi.png .. 09_graph.png\n"
         "  --image-scale N     pixels per map cell in the pictures (default 0: automatic, the\n"
         "                      longer side at least 1000 px)\n"
         "  --preset NAME       parameter preset, set before --config and the flags: paper (the\n"
         "                      default: the paper's algorithm) or slam (a SLAM-made map: safe\n"
         "                      preprocessing, the SLAM fixes, every free part covered)\n"
         "  --config FILE       parameter file (name: value per line, as --print-params writes;\n"
         "                      'preset: NAME' in it when no --preset is given), before the flags\n"
         "  --print-params      print the parameters (after the preset, file and flags given) as\n"
         "                      ROS parameter YAML, as in config/graph_builder.yaml, and exit\n"
         "  --help              this text\n"
         "\n"
         "Graph building parameters (defaults in parentheses):\n"
      << mrg::describeFields(builder.fields())
      << "\nMap preprocessing parameters, run before graph building when any is set:\n"
      << mrg::describeFields(pre.fields());
}

struct ToolOptions {
  std::string preset;  // "preset NAME[ + FILE]"
  bool print_params = false;
  std::string map_path;
  std::string out_path;
  std::string images_dir;
  int image_scale = 0;
};

// The parameter flags into `fields`' structs, the tool's own options into the result.
ToolOptions parseToolOptions(const std::vector<mrg::ParamField>& fields,
                             const std::vector<std::string>& args) {
  ToolOptions options;
  mrg::CommandLine command_line;
  options.preset = mrg::applyGraphPresetAndConfig(args, fields, command_line);
  command_line.params(fields)
      .flag("--print-params", &options.print_params)
      .option("--map", &options.map_path)
      .option("--out", &options.out_path)
      .option("--images", &options.images_dir)
      .option("--image-scale", [&](const std::string& text) {
        try {
          options.image_scale = mrg::parseInteger("--image-scale", text);
        } catch (const mrg::UsageError&) {
          options.image_scale = -1;
        }
        if (options.image_scale < 0) {
          throw mrg::UsageError("--image-scale: '" + text + "' is not a non-negative integer");
        }
      });
  command_line.parse(args);
  if (options.print_params) return options;
  command_line.require("--map");
  command_line.require("--out");
  return options;
}

// Fails before the (possibly long) build when an output cannot be written or would replace an
// input (the map YAML or its image).
void checkOutputs(const ToolOptions& options) {
  namespace fs = std::filesystem;
  std::vector<mrg::ToolFile> outputs = {{"--out", options.out_path}};
  if (!options.images_dir.empty()) {
    outputs.push_back({"--images", options.images_dir});
    for (const std::string& name : mrg::pipelineImageNames()) {
      outputs.push_back({"the picture", (fs::path(options.images_dir) / name).string()});
    }
  }
  mrg::refuseOverwritingInputs(outputs, mrg::mapInputFiles("--map", options.map_path));
  const fs::path out(options.out_path);
  const fs::path out_dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(out_dir, ec)) {
    throw mrg::FileError(options.out_path + ": directory " + out_dir.string() + " does not exist");
  }
  if (fs::is_directory(out, ec)) throw mrg::FileError(options.out_path + ": is a directory");
  // The picture folder is replaced whole at the end (its new set is written into a temporary
  // folder beside it): it may hold only pictures, and its parent is created now, so that a
  // folder that cannot be made fails before the graph is written.
  if (!options.images_dir.empty()) {
    mrg::checkPipelineImageDir(options.images_dir);
    mrg::makeDirectories(fs::absolute(options.images_dir).lexically_normal().parent_path().string());
    for (size_t i = 2; i < outputs.size(); ++i) {
      if (fs::is_directory(outputs[i].path, ec)) throw mrg::FileError(outputs[i].path + ": is a directory");
    }
  }
}

// The pictures' size at --image-scale, checked once the map is loaded, before the build: a bad
// scale for this map is a bad command line.
void checkImageScale(const ToolOptions& options, const mrg::OccupancyGrid& map,
                     const mrg::StageImageOptions& image_options) {
  if (options.images_dir.empty()) return;
  try {
    mrg::checkStageImageSize(map, image_options, options.images_dir);
  } catch (const mrg::FileError& e) {
    throw mrg::UsageError("--image-scale " + std::to_string(options.image_scale) + ": " + e.what());
  }
}

// "# description [unit]\nname: value" per field: loadable with rosparam / <rosparam>.
void printParamsYaml(std::ostream& out, const std::vector<mrg::ParamField>& fields) {
  for (const mrg::ParamField& f : fields) {
    out << "# " << f.description << (f.unit.empty() ? "" : " [" + f.unit + "]") << "\n";
    const std::string value = f.valueString();
    out << f.name << ": " << (value == "inf" ? "\"inf\"" : value) << "\n";
  }
}

class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

std::string stamp(const Stopwatch& watch) {
  std::ostringstream s;
  s << "[" << std::fixed << std::setprecision(1) << std::setw(6) << watch.seconds() << " s] ";
  return s.str();
}

int run(const std::vector<std::string>& args) {
  mrg::GraphPipelineParams params;
  if (mrg::wantsHelp(args)) {
    printUsage(std::cout, params.builder, params.preprocess);
    return 0;
  }

  const std::vector<mrg::ParamField> fields = params.fields();
  const ToolOptions options = parseToolOptions(fields, args);
  if (options.print_params) {
    std::cout << "# " << options.preset << "\n";
    printParamsYaml(std::cout, fields);
    return 0;
  }

  const Stopwatch watch;
  checkOutputs(options);
  const mrg::OccupancyGrid map = mrg::loadMap(options.map_path);
  std::cout << stamp(watch) << "map " << options.map_path << ": " << map.width << " x "
            << map.height << " cells at " << map.resolution << " m, " << map.countFree()
            << " free\n";
  mrg::StageImageOptions image_options;
  image_options.scale = options.image_scale;
  checkImageScale(options, map, image_options);
  std::cout << stamp(watch) << "parameters (" << options.preset << "):";
  for (const auto& f : params.builder.fields()) std::cout << " " << f.name << "=" << f.valueString();
  std::cout << "\n";
  std::vector<std::string> builder_lines;
  const mrg::GraphPipelineResult pipeline =
      mrg::buildGraphFromMap(map, params, [&](const std::string& line) {
        std::cout << stamp(watch) << line << "\n" << std::flush;
        if (line.rfind("preprocess: ", 0) != 0) builder_lines.push_back(line);
      });
  const mrg::GraphBuildResult& result = pipeline.build;
  // The stage log (counts after each stage and what was dropped), unless the progress lines
  // already said it all.
  if (result.log != builder_lines) {
    std::cout << "stages:\n";
    for (const std::string& line : result.log) std::cout << "  " << line << "\n";
  }

  // Every output is made in memory before the first is written, so that a failure in drawing
  // the pictures leaves no graph behind.
  std::vector<std::pair<std::string, std::string>> pictures;
  if (!options.images_dir.empty()) {
    pictures = mrg::encodePipelineImages(pipeline, params, options.images_dir, image_options);
  }
  mrg::saveGraphYaml(result.graph, options.out_path);
  std::cout << stamp(watch) << "graph: " << result.graph.numVertices() << " vertices, "
            << result.graph.numEdges() << " edges -> " << options.out_path << "\n";
  if (!options.images_dir.empty()) {
    mrg::replacePipelineImages(options.images_dir, pictures);
    std::cout << stamp(watch) << "stage images: " << pictures.size() << " PNGs ("
              << mrg::stageImageScale(pipeline.grid, image_options) << " px per cell) -> "
              << options.images_dir << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return mrg::runTool(argc, argv, "build_graph", run); }
