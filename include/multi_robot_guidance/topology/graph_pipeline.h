#pragma once
// Map to graph as the tools and nodes run it: preprocessing (when any step is on), then the
// topological graph, then, when asked, the stage pictures. build_graph and the graph_builder
// node both call this, so a map gives the same graph and pictures either way.
#include <string>
#include <utility>
#include <vector>

#include "multi_robot_guidance/map/map_preprocessing.h"
#include "multi_robot_guidance/util/parameters.h"
#include "multi_robot_guidance/topology/stage_images.h"
#include "multi_robot_guidance/topology/topological_map.h"

namespace mrg {

struct GraphPipelineParams {
  PreprocessParams preprocess;
  GraphBuilderParams builder;
  // Every field of both, builder first (the flags of build_graph, the graph_builder node's params).
  std::vector<ParamField> fields();
};

struct GraphPipelineResult {
  OccupancyGrid loaded;          // the map as given
  OccupancyGrid grid;            // the map the graph was built on (preprocessed when enabled)
  bool preprocessed = false;
  PreprocessReport preprocess_report;
  GraphBuildResult build;
};

// Progress lines are prefixed by their stage ("preprocess: ..." and the builder's own lines).
// Throws GraphBuildError (or ParameterError) like buildTopologicalGraph.
GraphPipelineResult buildGraphFromMap(const OccupancyGrid& map, const GraphPipelineParams& params,
                                      const BuildProgress& progress = {});

// 00_preprocessing.png (when preprocessing ran) and the nine stage pictures for `dir`, drawn and
// encoded in memory and not written: (path, PNG bytes) in order. Throws FileError naming `dir`
// when the pictures are above kMaxStageImagePixels, or the file that cannot be encoded.
std::vector<std::pair<std::string, std::string>> encodePipelineImages(
    const GraphPipelineResult& result, const GraphPipelineParams& params, const std::string& dir,
    const StageImageOptions& options = {});

// encodePipelineImages, then each file written atomically into `dir` (created when missing);
// returns their paths in order. Throws FileError naming the file that cannot be written.
std::vector<std::string> writePipelineImages(const GraphPipelineResult& result,
                                             const GraphPipelineParams& params,
                                             const std::string& dir,
                                             const StageImageOptions& options = {});

}  // namespace mrg
