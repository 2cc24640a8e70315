#include "multi_robot_guidance/topology/graph_pipeline.h"

#include <filesystem>

namespace mrg {

std::vector<ParamField> GraphPipelineParams::fields() {
  std::vector<ParamField> all = builder.fields();
  for (const ParamField& f : preprocess.fields()) all.push_back(f);
  return all;
}

GraphPipelineResult buildGraphFromMap(const OccupancyGrid& map, const GraphPipelineParams& params,
                                      const BuildProgress& progress) {
  GraphPipelineResult result;
  result.loaded = map;
  result.preprocessed = params.preprocess.enabled();
  if (result.preprocessed) {
    result.grid = preprocessMap(map, params.preprocess, &result.preprocess_report);
    if (progress) {
      for (const std::string& line : result.preprocess_report.log) progress("preprocess: " + line);
      const PreprocessReport& r = result.preprocess_report;
      progress("preprocess: " + std::to_string(r.obstacle_specks_removed) + " obstacle specks removed, " +
               std::to_string(r.free_islands_removed) + " free islands removed, " +
               std::to_string(r.gap_cells_closed) + " gap cells closed");
    }
  } else {
    result.grid = map;
  }
  result.build = buildTopologicalGraph(result.grid, params.builder, progress);
  return result;
}

std::vector<std::string> writePipelineImages(const GraphPipelineResult& result,
                                             const GraphPipelineParams& params,
                                             const std::string& dir,
                                             const StageImageOptions& options) {
  std::vector<std::string> paths = writeStageImages(result.grid, result.build, dir, options);
  if (result.preprocessed) {
    const std::string path = (std::filesystem::path(dir) / "00_preprocessing.png").string();
    writePng(path, renderPreprocessing(result.loaded, params.preprocess, options));
    paths.insert(paths.begin(), path);
  }
  return paths;
}

}  // namespace mrg
