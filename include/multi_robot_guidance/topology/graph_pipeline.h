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

// The names a folder of pipeline pictures holds: 00_preprocessing.png, then stageImageNames().
std::vector<std::string> pipelineImageNames();
// The folder of pipeline pictures is replaced whole (replacePipelineImages), so it may hold
// nothing else: throws FileError naming `dir` and the first other entry when it does (a missing
// or empty folder is fine).
void checkPipelineImageDir(const std::string& dir);
// Replaces the folder `dir` by a folder of exactly `files` (from encodePipelineImages; each
// written under its file name) in one step, util/atomic_file.h replaceDirectoryAtomically: a
// reader, or a run killed half way, sees the old set or the new one, never a mix, and a picture
// of the old set that the new one lacks is gone. Returns the paths in `dir`.
std::vector<std::string> replacePipelineImages(
    const std::string& dir, const std::vector<std::pair<std::string, std::string>>& files);

// encodePipelineImages, then checkPipelineImageDir and replacePipelineImages into `dir`;
// returns their paths in order. Throws FileError naming the folder or file that cannot be
// written.
std::vector<std::string> writePipelineImages(const GraphPipelineResult& result,
                                             const GraphPipelineParams& params,
                                             const std::string& dir,
                                             const StageImageOptions& options = {});

}  // namespace mrg
